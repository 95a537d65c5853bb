//! Plane angles: stored in radians, read and written in degrees.

use std::ops::{Add, Mul, Neg, Sub};

/// A plane angle, counter-clockwise positive. Stored in radians; degrees only at I/O.
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Default)]
pub struct Angle {
    radians: f64,
}

impl Angle {
    /// The zero angle.
    pub const ZERO: Angle = Angle { radians: 0.0 };

    /// An angle from degrees.
    pub fn from_degrees(deg: f64) -> Self {
        Self {
            radians: deg.to_radians(),
        }
    }

    /// An angle from radians.
    pub const fn from_radians(radians: f64) -> Self {
        Self { radians }
    }

    /// The angle in degrees.
    pub fn degrees(self) -> f64 {
        self.radians.to_degrees()
    }

    /// The angle in degrees, chosen so that [`Angle::from_degrees`] gives back exactly this
    /// angle wherever such a value lies within a few ulps of [`Angle::degrees`] (for writing
    /// files that read back unchanged). A value with at most nine decimals is preferred, so an
    /// angle read as `29` is written as `29`, not `29.000000000000004`.
    pub fn degrees_for_round_trip(self) -> f64 {
        let d = self.degrees();
        let short = (d * 1e9).round() / 1e9;
        if Angle::from_degrees(short) == self {
            return short;
        }
        let (mut up, mut down) = (d, d);
        for _ in 0..16 {
            if Angle::from_degrees(up) == self {
                return up;
            }
            if Angle::from_degrees(down) == self {
                return down;
            }
            up = up.next_up();
            down = down.next_down();
        }
        d
    }

    /// The angle in radians.
    pub const fn radians(self) -> f64 {
        self.radians
    }

    /// `(sin, cos)` of the angle.
    pub fn sin_cos(self) -> (f64, f64) {
        self.radians.sin_cos()
    }

    /// Whether the angle is a finite number.
    pub fn is_finite(self) -> bool {
        self.radians.is_finite()
    }
}

impl Add for Angle {
    type Output = Angle;
    fn add(self, rhs: Angle) -> Angle {
        Angle::from_radians(self.radians + rhs.radians)
    }
}

impl Sub for Angle {
    type Output = Angle;
    fn sub(self, rhs: Angle) -> Angle {
        Angle::from_radians(self.radians - rhs.radians)
    }
}

impl Neg for Angle {
    type Output = Angle;
    fn neg(self) -> Angle {
        Angle::from_radians(-self.radians)
    }
}

impl Mul<f64> for Angle {
    type Output = Angle;
    fn mul(self, rhs: f64) -> Angle {
        Angle::from_radians(self.radians * rhs)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn degrees_round_trip_within_a_few_ulps(deg in -720.0..720.0f64) {
            let back = Angle::from_degrees(deg).degrees();
            prop_assert!((back - deg).abs() <= 4.0 * f64::EPSILON * deg.abs().max(1.0));
        }
    }

    proptest! {
        #[test]
        fn degrees_for_round_trip_reads_back_exactly(deg in -720.0..720.0f64) {
            let a = Angle::from_degrees(deg);
            prop_assert_eq!(Angle::from_degrees(a.degrees_for_round_trip()), a);
        }
    }

    #[test]
    fn short_degrees_are_preferred() {
        assert_eq!(Angle::from_degrees(29.0).degrees_for_round_trip(), 29.0);
        assert_eq!(Angle::from_degrees(46.25).degrees_for_round_trip(), 46.25);
    }

    #[test]
    fn ninety_degrees_is_a_quarter_turn() {
        assert_eq!(
            Angle::from_degrees(90.0).radians(),
            std::f64::consts::FRAC_PI_2
        );
    }
}
