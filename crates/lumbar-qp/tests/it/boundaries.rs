//! Edges of the solver's contract that the oracles do not reach: the positive-definiteness
//! threshold itself, and the report of a solve stopped at the iteration limit.

use crate::common::random_shape;
use lumbar_qp::faer::{Mat, col, mat};
use lumbar_qp::file::{Report, ReportStatus};
use lumbar_qp::{ActiveSetSolver, ConstraintId, Outcome, Problem, QpError, Settings, Status};

/// The solver's relative pivot threshold (`Status::NotPositiveDefinite`, "too small relative
/// to the largest diagonal entry"): a Cholesky pivot must exceed 1e-14 times the largest
/// diagonal entry of G, so that cond(G) stays below 1e14.
const PIVOT_TINY: f64 = 1e-14;

fn diagonal(d: &[f64]) -> Problem {
    let n = d.len();
    let g = Mat::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 });
    let c = Mat::<f64>::zeros(n, 1);
    Problem::new(g.as_ref(), c.col(0)).unwrap()
}

#[test]
fn a_pivot_exactly_at_the_threshold_is_not_positive_definite() {
    // Diagonal G: the pivots are the diagonal entries, exactly; the largest is 1, so the
    // threshold is PIVOT_TINY exactly. Two variables, and the thesis's seven.
    for n in [2, 7] {
        let mut d = vec![1.0; n];
        d[n - 1] = PIVOT_TINY;
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        let status = s.solve(&diagonal(&d)).unwrap();
        assert!(
            matches!(status, Status::NotPositiveDefinite { pivot, value }
                if pivot == n - 1 && value == PIVOT_TINY),
            "n = {n}: {status:?}"
        );
        d[n - 1] = 2.0 * PIVOT_TINY;
        assert_eq!(s.solve(&diagonal(&d)).unwrap(), Status::Optimal, "n = {n}");
    }
}

/// Below the threshold the failed pivot's value is reported as found, on every size of G:
/// the fixed-size kernels (n <= 8), the generic loop and faer's factorisation (n >= 24). G
/// is diagonal, so the last pivot is its entry of half the threshold (up to the rounding of
/// a square root and its square, when faer factorises).
#[test]
fn a_pivot_below_the_threshold_is_reported_with_its_value_on_every_path() {
    for n in [2, 7, 12, 30] {
        let mut d = vec![1.0; n];
        d[n - 1] = 0.5 * PIVOT_TINY;
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        let status = s.solve(&diagonal(&d)).unwrap();
        let Status::NotPositiveDefinite { pivot, value } = status else {
            panic!("n = {n}: {status:?}")
        };
        assert_eq!(pivot, n - 1, "n = {n}");
        assert!(
            (value - 0.5 * PIVOT_TINY).abs() <= 4.0 * f64::EPSILON * 0.5 * PIVOT_TINY,
            "n = {n}: {value:e}"
        );
    }
}

/// The threshold is relative to the largest diagonal entry wherever it sits: with the small
/// pivot first and the entry of 1 last, the first pivot, half the threshold, fails.
#[test]
fn the_threshold_is_relative_to_the_largest_diagonal_entry_wherever_it_is() {
    for n in [2, 7] {
        let mut d = vec![1.0; n];
        d[0] = 0.5 * PIVOT_TINY;
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        let status = s.solve(&diagonal(&d)).unwrap();
        assert!(
            matches!(status, Status::NotPositiveDefinite { pivot: 0, .. }),
            "n = {n}: {status:?}"
        );
    }
}

#[test]
fn the_report_of_an_iteration_limit_says_so_and_keeps_the_point() {
    // The shape of `the_iteration_limit_is_an_outcome_with_the_last_feasible_iterate`
    // (outcomes.rs): 20 variables, 40 rows and bounds, a feasible start found early.
    let dense = random_shape(7, 20, 0, 40, true);
    let p = dense.problem();
    let full = lumbar_qp::solve(&p).unwrap();
    let Outcome::Optimal(best) = &full else {
        panic!("{full:?}")
    };
    assert_eq!(Report::from_outcome(&full).status, ReportStatus::Optimal);
    // A limit that strikes in phase 2 stops at a feasible iterate; the report keeps it and
    // says it is not the optimum. One in phase 1 has no point to keep.
    let mut stopped_feasible = 0;
    for limit in 1..best.iterations {
        let mut s = ActiveSetSolver::new(Settings {
            max_iterations: limit,
            ..Settings::default()
        })
        .unwrap();
        assert!(matches!(
            s.solve(&p).unwrap(),
            Status::IterationLimit { .. }
        ));
        let outcome = s.outcome().unwrap();
        let report = Report::from_outcome(&outcome);
        assert_eq!(report.status, ReportStatus::IterationLimit, "limit {limit}");
        assert_eq!(report.iterations, limit);
        if let Outcome::IterationLimit {
            last: Some(last), ..
        } = &outcome
        {
            let x: Vec<f64> = (0..dense.n).map(|i| last.x[i]).collect();
            assert_eq!(report.x.as_deref(), Some(&x[..]));
            assert!(dense.violation(&x) < 1e-9, "limit {limit}: x is feasible");
            stopped_feasible += 1;
        } else {
            assert_eq!(report.x, None);
        }
    }
    assert!(
        stopped_feasible > 0,
        "no limit below {} struck in phase 2",
        best.iterations
    );
}

#[test]
fn a_warm_start_id_one_past_the_last_is_refused_and_the_last_is_not() {
    // n = 2, one equality x0 + x1 = 1, two inequalities, bounds on both variables.
    let p = Problem::new(
        mat![[1.0, 0.0], [0.0, 1.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_equalities(mat![[1.0, 1.0]].as_ref(), col![1.0].as_ref())
    .unwrap()
    .with_inequalities(
        mat![[1.0, 0.0], [0.0, 1.0]].as_ref(),
        col![-5.0, -5.0].as_ref(),
    )
    .unwrap()
    .with_bounds(&[-10.0, -10.0], &[10.0, 10.0])
    .unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    for id in [
        ConstraintId::Equality(1),
        ConstraintId::Inequality(2),
        ConstraintId::Lower(2),
        ConstraintId::Upper(2),
    ] {
        assert_eq!(
            s.solve_from(&p, &[id]),
            Err(QpError::UnknownConstraint { id }),
            "{id:?}"
        );
    }
    for id in [
        ConstraintId::Equality(0),
        ConstraintId::Inequality(1),
        ConstraintId::Lower(1),
        ConstraintId::Upper(1),
    ] {
        assert_eq!(s.solve_from(&p, &[id]), Ok(Status::Optimal), "{id:?}");
        let x = s.x();
        assert!(
            (x[0] - 0.5).abs() < 1e-12 && (x[1] - 0.5).abs() < 1e-12,
            "{id:?}"
        );
    }
}

#[test]
fn the_report_of_an_infeasible_problem_keeps_its_certificate_and_count() {
    // x0 + x1 >= 2 and x0 + x1 <= 1: the least largest violation is 0.5.
    let p = Problem::new(
        mat![[1.0, 0.0], [0.0, 1.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_inequalities(
        mat![[1.0, 1.0], [-1.0, -1.0]].as_ref(),
        col![2.0, -1.0].as_ref(),
    )
    .unwrap();
    let outcome = lumbar_qp::solve(&p).unwrap();
    let Outcome::Infeasible {
        conflicting,
        violation,
        iterations,
    } = &outcome
    else {
        panic!("{outcome:?}")
    };
    assert!(*iterations > 0, "phase 1 iterates");
    let report = Report::from_outcome(&outcome);
    assert_eq!(report.status, ReportStatus::Infeasible);
    assert_eq!(report.iterations, *iterations);
    assert_eq!(&report.conflicting, conflicting);
    assert_eq!(report.detail, Some(*violation));
    assert!((violation - 0.5).abs() < 1e-12, "{violation}");
    assert_eq!(report.x, None);
}

#[test]
fn the_report_of_a_failed_factorisation_or_a_breakdown_names_it() {
    let p = Problem::new(
        mat![[1.0, 2.0], [2.0, 1.0]].as_ref(),
        col![1.0, 1.0].as_ref(),
    )
    .unwrap();
    let outcome = lumbar_qp::solve(&p).unwrap();
    let Outcome::NotPositiveDefinite { value, .. } = outcome else {
        panic!("{outcome:?}")
    };
    // G - (2 x 2) / 1 leaves 1 - 4 = -3 at the second pivot.
    assert_eq!(value, -3.0);
    let report = Report::from_outcome(&outcome);
    assert_eq!(report.status, ReportStatus::NotPositiveDefinite);
    assert_eq!(report.detail, Some(-3.0));
    assert_eq!(report.x, None);
    let report = Report::from_outcome(&Outcome::NumericalBreakdown);
    assert_eq!(report.status, ReportStatus::NumericalBreakdown);
    assert_eq!((report.x, report.detail), (None, None));
}

/// A gradient whose `J'g` would overflow is rescaled by a power of 2 for the step, and the
/// step scaled back: min x^2 / 2 + 1e305 x with -1 <= x <= 5, warm-started by the general
/// solver from the upper bound. Worked by hand: at x = 5 the upper bound's multiplier is
/// -(5 + 1e305) < 0, so it is released (1 iteration) and the step towards the minimiser
/// -1e305 stops at the lower bound (2); there `g = -1 + 1e305 = 1e305` in f64 is the lower
/// bound's multiplier.
#[test]
fn a_step_whose_gradient_is_rescaled_for_overflow_reaches_the_bound() {
    let p = Problem::new(mat![[1.0]].as_ref(), col![1e305].as_ref())
        .unwrap()
        .with_bounds(&[-1.0], &[5.0])
        .unwrap();
    let mut s = ActiveSetSolver::new(Settings {
        small_path: false,
        ..Settings::default()
    })
    .unwrap();
    let status = s.solve_from(&p, &[ConstraintId::Upper(0)]).unwrap();
    assert_eq!(status, Status::Optimal);
    assert_eq!(s.x()[0], -1.0);
    assert_eq!(s.iterations(), 2);
    let lower = s
        .multipliers()
        .to_owned()
        .get(ConstraintId::Lower(0))
        .unwrap();
    assert!((lower - 1e305).abs() <= 1e-12 * 1e305, "{lower:e}");
}

/// An equality whose coefficients lie outside [2^-40, 2^40] is scaled by a power of 2 for the
/// solve, its right-hand side with it, and its multiplier scaled back: min x0^2 + x1^2
/// subject to 1e300 (x0 + x1) = 1e300, worked by hand: x = (0.5, 0.5), and stationarity
/// 2x = l 1e300 (1, 1) gives l = 1e-300. Two such equalities (the second 1e-300 (x0 - x1) =
/// 0, multiplier 0: its term l 1e-300 in the gradient is 0 to rounding) scale one row each.
#[test]
fn equalities_of_1e300_and_1e_300_are_scaled_for_the_solve_and_back() {
    let g = mat![[2.0, 0.0], [0.0, 2.0]];
    let c = col![0.0, 0.0];
    let p = Problem::new(g.as_ref(), c.as_ref())
        .unwrap()
        .with_equalities(mat![[1e300, 1e300]].as_ref(), col![1e300].as_ref())
        .unwrap();
    let two = Problem::new(g.as_ref(), c.as_ref())
        .unwrap()
        .with_equalities(
            mat![[1e300, 1e300], [1e-300, -1e-300]].as_ref(),
            col![1e300, 0.0].as_ref(),
        )
        .unwrap();
    for (p, m) in [(p, 1), (two, 2)] {
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal, "{m}");
        assert!(
            (s.x()[0] - 0.5).abs() < 1e-15 && (s.x()[1] - 0.5).abs() < 1e-15,
            "{m}"
        );
        let l = s.multipliers().to_owned();
        let l0 = l.get(ConstraintId::Equality(0)).unwrap();
        assert!((l0 - 1e-300).abs() <= 1e-12 * 1e-300, "{m}: {l0:e}");
        if m == 2 {
            let l1 = l.get(ConstraintId::Equality(1)).unwrap();
            assert!((l1 * 1e-300).abs() <= 1e-12, "{l1:e}");
        }
    }
}

/// A gradient far below the scale of G is rescaled by a power of 2 for the step as well:
/// min 2^899 x^2 - 2^-100 x on [0, 1], warm-started by the general solver from the lower
/// bound. Worked by hand: at x = 0 the bound's multiplier is -2^-100 < 0, so it is released
/// (1 iteration) and the step goes to the minimiser x = 2^-100 / 2^900 = 2^-1000 (2), exactly
/// representable.
#[test]
fn a_step_whose_gradient_is_rescaled_up_reaches_the_minimiser() {
    let p = Problem::new(
        mat![[2f64.powi(900)]].as_ref(),
        col![-(2f64.powi(-100))].as_ref(),
    )
    .unwrap()
    .with_bounds(&[0.0], &[1.0])
    .unwrap();
    let mut s = ActiveSetSolver::new(Settings {
        small_path: false,
        ..Settings::default()
    })
    .unwrap();
    let status = s.solve_from(&p, &[ConstraintId::Lower(0)]).unwrap();
    assert_eq!(status, Status::Optimal);
    assert_eq!(s.x()[0], 2f64.powi(-1000));
    assert_eq!(s.iterations(), 2);
    assert!(s.working_set().is_empty(), "{:?}", s.working_set());
}
