//! Regression tests for what the `qp_solve` fuzz target found (docs/reliability.md).

use lumbar_qp::faer::{Col, Mat};
use lumbar_qp::{ActiveSetSolver, Problem, Settings, Status};

/// fuzz/seeds/qp_solve/breakdown-linear-1e300: min 0.15 x^2 - 1e300 x subject to 0.785 x >=
/// -0.214. The optimum, 3.3e300, and the objective, -1.7e600, do not fit in f64: the solver
/// reports a numerical breakdown (no point), not a panic, not a NaN presented as an optimum.
/// The finding was the harness's, not the solver's: the target first counted every breakdown
/// as a failure (original message: `the solver answered NumericalBreakdown`); it now accepts
/// one when the data reach 1e150.
#[test]
fn a_linear_term_of_1e300_is_a_numerical_breakdown_not_a_panic() {
    let g = Mat::from_fn(1, 1, |_, _| 0.3016530694153644);
    let c = Col::from_fn(1, |_| -1e300);
    let a = Mat::from_fn(1, 1, |_, _| 0.7853871331482134);
    let b = Col::from_fn(1, |_| -0.2142030411466039);
    let p = Problem::new(g.as_ref(), c.as_ref())
        .unwrap()
        .with_inequalities(a.as_ref(), b.as_ref())
        .unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}
