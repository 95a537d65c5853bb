//! Outcomes that are values (infeasible, not positive definite, iteration limit) and bad
//! input that is a typed error; never a panic, never a NaN.

use crate::common::{Dense, quadprog_solve, random_shape, thesis_shape};
use lumbar_qp::faer::{col, mat};
use lumbar_qp::{
    ActiveSetSolver, ConstraintId, Outcome, Phase, Problem, QpError, Settings, SettingsError,
    Status,
};

fn solver() -> ActiveSetSolver {
    ActiveSetSolver::new(Settings::default()).unwrap()
}

#[test]
fn contradictory_rows_are_infeasible_and_named() {
    // x0 + x1 >= 2 and x0 + x1 <= 1, plus an irrelevant row x0 >= -10
    let p = Problem::new(
        mat![[1.0, 0.0], [0.0, 1.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_inequalities(
        mat![[-10.0, 0.0], [1.0, 1.0], [-1.0, -1.0]].as_ref(),
        col![-100.0, 2.0, -1.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    let status = s.solve(&p).unwrap();
    let Status::Infeasible { violation } = status else {
        panic!("{status:?}")
    };
    assert!(
        (violation - 0.5).abs() < 1e-12,
        "least largest violation is 0.5, got {violation}"
    );
    assert_eq!(
        s.conflicting(),
        &[ConstraintId::Inequality(1), ConstraintId::Inequality(2)]
    );
    let Some(Outcome::Infeasible { conflicting, .. }) = s.outcome() else {
        panic!()
    };
    assert_eq!(conflicting.len(), 2);
    assert!(s.x().iter().all(|v| v.is_finite()));
}

#[test]
fn an_equality_against_a_bound_is_infeasible() {
    // x0 = 3 with x0 <= 1
    let p = Problem::new(mat![[1.0]].as_ref(), col![0.0].as_ref())
        .unwrap()
        .with_equalities(mat![[1.0]].as_ref(), col![3.0].as_ref())
        .unwrap()
        .with_bounds(&[f64::NEG_INFINITY], &[1.0])
        .unwrap();
    let mut s = solver();
    assert!(matches!(s.solve(&p).unwrap(), Status::Infeasible { .. }));
    assert!(s.conflicting().contains(&ConstraintId::Upper(0)));
    assert!(s.conflicting().contains(&ConstraintId::Equality(0)));
}

#[test]
fn dependent_inconsistent_equalities_are_infeasible() {
    // x0 + x1 = 1 and 2 x0 + 2 x1 = 3
    let p = Problem::new(
        mat![[1.0, 0.0], [0.0, 1.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_equalities(
        mat![[1.0, 1.0], [2.0, 2.0]].as_ref(),
        col![1.0, 3.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    assert!(matches!(s.solve(&p).unwrap(), Status::Infeasible { .. }));
    assert_eq!(
        s.conflicting(),
        &[ConstraintId::Equality(1), ConstraintId::Equality(0)]
    );
}

#[test]
fn dependent_consistent_equalities_are_fine() {
    // x0 + x1 = 1 twice (scaled): min x0^2 + x1^2 -> (0.5, 0.5)
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_equalities(
        mat![[1.0, 1.0], [2.0, 2.0]].as_ref(),
        col![1.0, 2.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!((s.x()[0] - 0.5).abs() < 1e-14 && (s.x()[1] - 0.5).abs() < 1e-14);
    assert!(s.kkt().stationarity < 1e-14);
}

#[test]
fn random_infeasible_problems_agree_with_quadprog() {
    // the thesis shape with an impossible extra row: T_0 >= T_LIM_0 + 1 and T_0 <= T_LIM_0
    let mut s = solver();
    for seed in 0..300 {
        let mut p = thesis_shape(seed, true, seed % 2 == 0);
        let (a_up, b_up) = p.ineq.last().unwrap().clone(); // -H_4 K >= h_4 - TLIM_4
        p.ineq
            .push((a_up.iter().map(|v| -v).collect(), -b_up + 1.0)); // H_4 K >= TLIM_4 - h_4 + 1
        assert!(quadprog_solve(&p).is_none());
        let status = s.solve(&p.problem()).unwrap();
        assert!(
            matches!(status, Status::Infeasible { violation } if violation > 0.4),
            "seed {seed}: {status:?}"
        );
        let last = p.ineq.len() - 1;
        assert!(
            s.conflicting().contains(&ConstraintId::Inequality(last)),
            "seed {seed}: {:?}",
            s.conflicting()
        );
    }
}

#[test]
fn an_indefinite_hessian_is_an_outcome_with_its_pivot() {
    let p = Problem::new(
        mat![[1.0, 2.0], [2.0, 1.0]].as_ref(),
        col![1.0, 1.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    let status = s.solve(&p).unwrap();
    assert!(
        matches!(status, Status::NotPositiveDefinite { pivot: 1, value } if value < 0.0),
        "{status:?}"
    );
    assert!(matches!(
        lumbar_qp::solve(&p).unwrap(),
        Outcome::NotPositiveDefinite { pivot: 1, .. }
    ));
    // semidefinite is not strictly convex either
    let p = Problem::new(
        mat![[1.0, 1.0], [1.0, 1.0]].as_ref(),
        col![1.0, 1.0].as_ref(),
    )
    .unwrap();
    assert!(matches!(
        s.solve(&p).unwrap(),
        Status::NotPositiveDefinite { pivot: 1, .. }
    ));
    assert!(s.x().iter().all(|v| v.is_finite()));
}

/// The failed pivot and its value on every size of G (the fixed-size kernels, the generic
/// loop, faer's factorisation from 24 variables): G is the identity but for the block
/// [[1, 2], [2, 1]] in its last two rows, whose second pivot is 1 - 2 * 2 / 1 = -3 exactly.
#[test]
fn an_indefinite_hessian_reports_its_failed_pivot_on_every_path() {
    for n in [2, 7, 12, 30] {
        let mut g = lumbar_qp::faer::Mat::<f64>::identity(n, n);
        g[(n - 2, n - 1)] = 2.0;
        g[(n - 1, n - 2)] = 2.0;
        let c = lumbar_qp::faer::Mat::<f64>::zeros(n, 1);
        let p = Problem::new(g.as_ref(), c.col(0)).unwrap();
        let status = solver().solve(&p).unwrap();
        assert_eq!(
            status,
            Status::NotPositiveDefinite {
                pivot: n - 1,
                value: -3.0
            },
            "n = {n}"
        );
    }
}

#[test]
fn the_iteration_limit_is_an_outcome_with_the_last_feasible_iterate() {
    let p = random_shape(7, 20, 0, 40, true);
    let full = crate::common::ours(&p).2.iterations();
    assert!(
        full > 3,
        "needs a problem that takes a few iterations, took {full}"
    );
    let settings = Settings {
        max_iterations: full - 1,
        ..Settings::default()
    };
    let mut s = ActiveSetSolver::new(settings).unwrap();
    let status = s.solve(&p.problem()).unwrap();
    let Status::IterationLimit { phase } = status else {
        panic!("{status:?}")
    };
    assert_eq!(s.iterations(), full - 1);
    if phase == Phase::Minimise {
        assert!(p.violation(&s.x().iter().copied().collect::<Vec<_>>()) < 1e-9);
        assert!(matches!(
            s.outcome(),
            Some(Outcome::IterationLimit { last: Some(_), .. })
        ));
    }
    let mut s = ActiveSetSolver::new(Settings {
        max_iterations: 1,
        ..Settings::default()
    })
    .unwrap();
    assert!(matches!(
        s.solve(&p.problem()).unwrap(),
        Status::IterationLimit { .. }
    ));
    assert!(s.x().iter().all(|v| v.is_finite()) && s.objective().is_finite());
}

#[test]
fn bad_input_is_a_typed_error_naming_the_field() {
    let g = mat![[1.0, 0.0], [0.0, 1.0]];
    let err = Problem::new(g.as_ref(), col![1.0, f64::NAN].as_ref()).unwrap_err();
    assert!(matches!(
        err,
        QpError::NonFinite {
            field: "linear",
            row: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("linear[1][0] = NaN"), "{err}");
    let err = Problem::new(g.as_ref(), col![1.0, 2.0, 3.0].as_ref()).unwrap_err();
    assert_eq!(
        err,
        QpError::DimensionMismatch {
            field: "hessian rows",
            expected: 3,
            got: 2
        }
    );
    let p = Problem::new(g.as_ref(), col![1.0, 2.0].as_ref()).unwrap();
    let err = p
        .clone()
        .with_inequalities(mat![[1.0, 2.0, 3.0]].as_ref(), col![0.0].as_ref())
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::DimensionMismatch {
            field: "inequalities.matrix columns",
            expected: 2,
            got: 3
        }
    ));
    let err = p
        .clone()
        .with_inequalities(mat![[1.0, 2.0]].as_ref(), col![0.0, 1.0].as_ref())
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::DimensionMismatch {
            field: "inequalities.lower",
            ..
        }
    ));
    let err = p
        .clone()
        .with_equalities(mat![[1.0, f64::INFINITY]].as_ref(), col![0.0].as_ref())
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::NonFinite {
            field: "equalities.matrix",
            row: 0,
            col: 1,
            ..
        }
    ));
    let err = p.clone().with_bounds(&[1.0, 0.0], &[0.0, 1.0]).unwrap_err();
    assert!(matches!(err, QpError::BoundsCrossed { index: 0, .. }));
    let err = p
        .clone()
        .with_bounds(&[f64::INFINITY, 0.0], &[f64::INFINITY, 1.0])
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::NonFinite {
            field: "bounds.lower",
            ..
        }
    ));
    let err = Problem::new(
        mat![[1.0, 0.5], [0.0, 1.0]].as_ref(),
        col![1.0, 2.0].as_ref(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        QpError::AsymmetricHessian { row: 1, col: 0, .. }
    ));
    let err = Problem::new(
        mat![[1.0]].as_ref().subrows(0, 0).subcols(0, 0),
        col![1.0].as_ref().subrows(0, 0),
    )
    .unwrap_err();
    assert_eq!(err, QpError::Empty);
    let mut p2 = p.clone();
    assert!(p2.set_linear(&[1.0]).is_err());
    assert!(p2.set_linear(&[1.0, f64::NAN]).is_err());
    assert_eq!(p2, p, "a rejected update leaves the problem unchanged");
    let mut s = solver();
    let err = s
        .solve_from(&p, &[ConstraintId::Inequality(0)])
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::UnknownConstraint {
            id: ConstraintId::Inequality(0)
        }
    ));
    let err = ActiveSetSolver::new(Settings {
        feasibility_tolerance: -1.0,
        ..Settings::default()
    })
    .unwrap_err();
    assert!(matches!(
        err,
        QpError::Settings(SettingsError::Tolerance {
            field: "feasibility_tolerance",
            ..
        })
    ));
    let err = ActiveSetSolver::new(Settings {
        max_iterations: 0,
        ..Settings::default()
    })
    .unwrap_err();
    assert!(matches!(
        err,
        QpError::Settings(SettingsError::ZeroIterations)
    ));
}

#[test]
fn fixed_variables_and_ranged_rows() {
    // min (x0-3)^2 + (x1-3)^2 + (x2-3)^2, x1 fixed at 0.5 (lb == ub), 1 <= x0 + x2 <= 2
    let g = mat![[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]];
    let p = Problem::new(g.as_ref(), col![-6.0, -6.0, -6.0].as_ref())
        .unwrap()
        .with_inequalities(
            mat![[1.0, 0.0, 1.0], [-1.0, 0.0, -1.0]].as_ref(),
            col![1.0, -2.0].as_ref(),
        )
        .unwrap()
        .with_bounds(
            &[f64::NEG_INFINITY, 0.5, f64::NEG_INFINITY],
            &[f64::INFINITY, 0.5, f64::INFINITY],
        )
        .unwrap();
    let mut s = solver();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let x = s.x();
    assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 0.5).abs() < 1e-14 && (x[2] - 1.0).abs() < 1e-14);
    // x1 wants to go up: its upper bound holds it, with multiplier 2 * (3 - 0.5) = 5
    assert!((s.multipliers().upper[1] - 5.0).abs() < 1e-12);
    assert_eq!(s.multipliers().lower[1], 0.0);
    assert!((s.multipliers().inequalities[1] - 4.0).abs() < 1e-12);
    assert!(s.working_set().contains(&ConstraintId::Upper(1)));
    assert!(s.kkt().stationarity < 1e-13 && s.kkt().dual == 0.0);
}

#[test]
fn the_unconstrained_minimum_needs_no_iteration() {
    let p = Dense {
        n: 2,
        g: vec![2.0, 0.0, 0.0, 2.0],
        c: vec![-2.0, -4.0],
        eq: vec![],
        ineq: vec![(vec![1.0, 0.0], -5.0)],
        bounds: None,
    };
    let (status, x, s) = crate::common::ours(&p);
    assert_eq!(status, Status::Optimal);
    assert!(
        (x[0] - 1.0).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14,
        "{x:?}"
    );
    assert_eq!(s.iterations(), 0);
    assert!(s.working_set().is_empty());
    assert!((s.objective() + 5.0).abs() < 1e-15);
}

/// A problem updated in place (`set_hessian`, `set_linear`, `set_constant`,
/// `set_inequalities`) is the problem built from the same numbers, derived data included
/// (`Problem: PartialEq` compares every stored field), so its solve is the same to the bit;
/// a rejected update names its field and leaves the problem as it was.
#[test]
fn a_problem_updated_in_place_is_the_problem_built_from_the_same_numbers() {
    let build = |g: &lumbar_qp::faer::Mat<f64>,
                 c: &[f64],
                 k: f64,
                 a: &lumbar_qp::faer::Mat<f64>,
                 b: &[f64]| {
        Problem::new(g.as_ref(), lumbar_qp::faer::ColRef::from_slice(c))
            .unwrap()
            .with_constant(k)
            .unwrap()
            .with_bounds(&[0.0, 0.0], &[f64::INFINITY, f64::INFINITY])
            .unwrap()
            .with_inequalities(a.as_ref(), lumbar_qp::faer::ColRef::from_slice(b))
            .unwrap()
    };
    let first = build(
        &mat![[2.0, 0.5], [0.5, 1.0]],
        &[-1.0, -2.0],
        3.0,
        &mat![[-1.0, -1.0]],
        &[-1.5],
    );
    // a second G (asymmetric by rounding), other rows: one of them a single-nonzero row
    let (g, c, a, b) = (
        mat![[4.0, 1.0 + 1e-13], [1.0, 3.0]],
        [2.0, -7.0],
        mat![[-1.0, -2.0], [0.0, 1e-60]],
        [-4.0, -1.0],
    );
    let fresh = build(&g, &c, -1.0, &a, &b);
    let mut updated = first.clone();
    updated.set_hessian(g.as_ref()).unwrap();
    updated.set_linear(&c).unwrap();
    updated.set_constant(-1.0).unwrap();
    updated
        .set_inequalities(a.as_ref(), lumbar_qp::faer::ColRef::from_slice(&b))
        .unwrap();
    assert_eq!(updated, fresh);
    let (mut s1, mut s2) = (solver(), solver());
    assert_eq!(s1.solve(&fresh).unwrap(), Status::Optimal);
    assert_eq!(s2.solve(&updated).unwrap(), Status::Optimal);
    assert_eq!(s1.outcome(), s2.outcome());

    let mut rejected = fresh.clone();
    let err = rejected
        .set_hessian(mat![[1.0, 0.5], [0.0, 1.0]].as_ref())
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::AsymmetricHessian { row: 1, col: 0, .. }
    ));
    let err = rejected.set_hessian(mat![[1.0]].as_ref()).unwrap_err();
    assert!(matches!(
        err,
        QpError::DimensionMismatch {
            field: "hessian rows",
            ..
        }
    ));
    let err = rejected
        .set_inequalities(
            mat![[1.0, f64::NAN]].as_ref(),
            lumbar_qp::faer::ColRef::from_slice(&[0.0]),
        )
        .unwrap_err();
    assert!(matches!(
        err,
        QpError::NonFinite {
            field: "inequalities.matrix",
            ..
        }
    ));
    assert!(rejected.set_constant(f64::INFINITY).is_err());
    assert_eq!(
        rejected, fresh,
        "a rejected update leaves the problem unchanged"
    );
}

/// G must be symmetric to 1e-10 relative to its largest entry (`Problem::new`): with the
/// largest entry 4, an asymmetry of 2e-10 (5e-11 of 4) is accepted and symmetrised, 8e-10
/// (2e-10 of 4) is not; with the largest entry 1/4, an asymmetry of 5e-11 (2e-10 of 1/4) is
/// not accepted either.
#[test]
fn the_symmetry_tolerance_is_relative_to_the_largest_entry_of_g() {
    let c = col![0.0, 0.0];
    let with = |big: f64, off: f64, gap: f64| {
        Problem::new(mat![[big, off + gap], [off, big]].as_ref(), c.as_ref())
    };
    let p = with(4.0, 1.0, 2e-10).unwrap();
    assert_eq!(p.hessian()[(0, 1)], p.hessian()[(1, 0)]);
    assert!((p.hessian()[(0, 1)] - (1.0 + 1e-10)).abs() < 1e-15);
    assert!(matches!(
        with(4.0, 1.0, 8e-10).unwrap_err(),
        QpError::AsymmetricHessian { row: 1, col: 0, .. }
    ));
    assert!(matches!(
        with(0.25, 0.125, 5e-11).unwrap_err(),
        QpError::AsymmetricHessian { row: 1, col: 0, .. }
    ));
    assert!(with(0.25, 0.125, 1e-11).is_ok());
}

/// A solver reused on the same indefinite G finds it indefinite again (the cached factor of
/// the last G is kept only when that factorisation succeeded): G = [[1, 2], [2, 1]] fails at
/// its second pivot, 1 - 4 = -3, on every solve; the solver's own Debug output names its
/// parts.
#[test]
fn a_reused_solver_finds_the_same_indefinite_hessian_indefinite_again() {
    let p = Problem::new(
        mat![[1.0, 2.0], [2.0, 1.0]].as_ref(),
        col![1.0, 1.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    for _ in 0..3 {
        assert_eq!(
            s.solve(&p).unwrap(),
            Status::NotPositiveDefinite {
                pivot: 1,
                value: -3.0
            }
        );
    }
    let debug = format!("{s:?}");
    assert!(debug.contains("Scratch"), "{debug}");
}
