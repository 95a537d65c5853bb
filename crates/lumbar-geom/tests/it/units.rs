//! Unit-carrying scalars: only the physically meaningful operators, each checked by hand.

use lumbar_geom::{InchPounds, Inches, Pounds, Psi, SquareInches};

#[test]
fn forces_add() {
    assert_eq!(Pounds(2.5) + Pounds(4.0), Pounds(6.5));
    assert_eq!(Pounds(2.5) + Pounds(-4.0), Pounds(-1.5));
}

#[test]
fn areas_add_and_sum() {
    assert_eq!(SquareInches(1.25) + SquareInches(2.0), SquareInches(3.25));
    let total: SquareInches = [SquareInches(1.0), SquareInches(2.5), SquareInches(0.5)]
        .into_iter()
        .sum();
    assert_eq!(total, SquareInches(4.0));
    let none: SquareInches = std::iter::empty().sum();
    assert_eq!(none, SquareInches(0.0));
}

#[test]
fn activity_times_area_and_force_times_arm() {
    assert_eq!(Psi(3.0) * SquareInches(4.0), Pounds(12.0));
    assert_eq!(Pounds(-2.0) * Inches(5.0), InchPounds(-10.0));
}
