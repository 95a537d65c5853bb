//! The problem's accessors, as a caller that builds a problem and reads it back uses them.

use lumbar_qp::faer::{col, mat};
use lumbar_qp::{ConstraintId, Problem};

/// Three variables, one equality, two inequalities, bounds finite on some sides only.
fn built() -> Problem {
    Problem::new(
        mat![[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 4.0]].as_ref(),
        col![1.0, -1.0, 0.5].as_ref(),
    )
    .unwrap()
    .with_equalities(mat![[1.0, 1.0, 1.0]].as_ref(), col![1.0].as_ref())
    .unwrap()
    .with_inequalities(
        mat![[1.0, 0.0, -1.0], [0.0, 2.0, 1.0]].as_ref(),
        col![-1.0, 0.25].as_ref(),
    )
    .unwrap()
    .with_bounds(&[0.0, f64::NEG_INFINITY, -2.0], &[f64::INFINITY, 5.0, 3.0])
    .unwrap()
}

#[test]
fn the_bounds_read_back_as_given() {
    let p = built();
    assert_eq!(p.lower_bounds(), &[0.0, f64::NEG_INFINITY, -2.0]);
    assert_eq!(p.upper_bounds(), &[f64::INFINITY, 5.0, 3.0]);
}

#[test]
fn a_constraint_exists_exactly_when_its_index_is_in_range_and_its_bound_finite() {
    let p = built();
    assert!(p.has_constraint(ConstraintId::Equality(0)));
    assert!(!p.has_constraint(ConstraintId::Equality(1)));
    assert!(p.has_constraint(ConstraintId::Inequality(0)));
    assert!(p.has_constraint(ConstraintId::Inequality(1)));
    assert!(!p.has_constraint(ConstraintId::Inequality(2)));
    let finite_lower = [true, false, true];
    let finite_upper = [false, true, true];
    for j in 0..3 {
        assert_eq!(
            p.has_constraint(ConstraintId::Lower(j)),
            finite_lower[j],
            "{j}"
        );
        assert_eq!(
            p.has_constraint(ConstraintId::Upper(j)),
            finite_upper[j],
            "{j}"
        );
    }
    assert!(!p.has_constraint(ConstraintId::Lower(3)));
    assert!(!p.has_constraint(ConstraintId::Upper(3)));
}
