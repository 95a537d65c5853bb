//! Unit-carrying scalars. Only physically meaningful operators are implemented.

use std::ops::{Add, Mul};

use serde::{Deserialize, Serialize};

/// A length in inches.
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
pub struct Inches(pub f64);

/// A force in pounds (lbf).
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
pub struct Pounds(pub f64);

/// A pressure in lb/in²: muscle activity K and muscle stress (thesis ch. 5: activity is a
/// pressure, and activity × cross-sectional area is a force).
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
pub struct Psi(pub f64);

/// An area in square inches.
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
pub struct SquareInches(pub f64);

/// A moment in inch-pounds, counter-clockwise positive.
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default, Serialize, Deserialize)]
pub struct InchPounds(pub f64);

impl Mul<SquareInches> for Psi {
    type Output = Pounds;
    /// Activity × cross-sectional area = force (eq. B.1).
    fn mul(self, a: SquareInches) -> Pounds {
        Pounds(self.0 * a.0)
    }
}

impl Mul<Inches> for Pounds {
    type Output = InchPounds;
    /// Force × lever arm = moment.
    fn mul(self, d: Inches) -> InchPounds {
        InchPounds(self.0 * d.0)
    }
}

impl Add for SquareInches {
    type Output = SquareInches;
    fn add(self, rhs: SquareInches) -> SquareInches {
        SquareInches(self.0 + rhs.0)
    }
}

impl std::iter::Sum for SquareInches {
    fn sum<I: Iterator<Item = SquareInches>>(iter: I) -> SquareInches {
        SquareInches(iter.map(|a| a.0).sum())
    }
}

impl Add for Pounds {
    type Output = Pounds;
    fn add(self, rhs: Pounds) -> Pounds {
        Pounds(self.0 + rhs.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn activity_times_area_is_force() {
        assert_eq!(Psi(10.0) * SquareInches(2.46), Pounds(24.6));
        assert_eq!(Pounds(2.0) * Inches(3.0), InchPounds(6.0));
    }
}
