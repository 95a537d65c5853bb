//! Unit tests of the solver on problems small enough to solve by hand.
#![allow(clippy::unwrap_used)]

use super::*;
use faer::{col, mat};

fn solver() -> ActiveSetSolver {
    ActiveSetSolver::new(Settings::default()).unwrap()
}

/// min (x - 3)^2 on [0, 1]: the upper bound is active with multiplier 2 (3 - 1) = 4.
#[test]
fn one_variable_against_its_upper_bound() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![-6.0].as_ref())
        .unwrap()
        .with_bounds(&[0.0], &[1.0])
        .unwrap();
    let mut s = solver();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.x()[0], 1.0);
    assert_eq!(s.working_set(), &[ConstraintId::Upper(0)]);
    assert!((s.multipliers().upper[0] - 4.0).abs() < 1e-15);
    assert!((s.objective() + 5.0).abs() < 1e-15);
}

/// min x0^2 + x1^2 s.t. x0 + x1 = 2: x = (1, 1), multiplier 2.
#[test]
fn an_equality_only() {
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_equalities(mat![[1.0, 1.0]].as_ref(), col![2.0].as_ref())
    .unwrap();
    let mut s = solver();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!((s.x()[0] - 1.0).abs() < 1e-15 && (s.x()[1] - 1.0).abs() < 1e-15);
    assert!((s.multipliers().equalities[0] - 2.0).abs() < 1e-15);
    assert_eq!(s.iterations(), 0);
}

/// A vertex where three rows meet in the plane (one of them redundant there), reached
/// from an infeasible start: min (x0 + 1)^2 + (x1 + 1)^2 s.t. x0 >= 1, x1 >= 1,
/// x0 + x1 >= 2. Optimum (1, 1); the redundant row gets multiplier 0 or is left out.
#[test]
fn a_degenerate_vertex_from_an_infeasible_start() {
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![2.0, 2.0].as_ref(),
    )
    .unwrap()
    .with_inequalities(
        mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]].as_ref(),
        col![1.0, 1.0, 2.0].as_ref(),
    )
    .unwrap();
    let mut s = solver();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!((s.x()[0] - 1.0).abs() < 1e-14 && (s.x()[1] - 1.0).abs() < 1e-14);
    let k = s.kkt();
    assert!(
        k.primal < 1e-14 && k.dual == 0.0 && k.stationarity < 1e-13,
        "{k:?}"
    );
    // 4 = l0 + l2 = l1 + l2, all >= 0
    let l = s.multipliers().inequalities;
    assert!((l[0] + l[2] - 4.0).abs() < 1e-12 && (l[1] + l[2] - 4.0).abs() < 1e-12);
}

/// The warm start check: the previous working set is reused and is still optimal.
#[test]
fn a_warm_start_from_the_optimal_working_set_takes_no_iteration() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![-6.0].as_ref())
        .unwrap()
        .with_bounds(&[0.0], &[1.0])
        .unwrap();
    let mut s = solver();
    s.solve(&p).unwrap();
    let ws = s.working_set().to_vec();
    let mut p2 = p.clone();
    p2.set_linear(&[-8.0]).unwrap();
    assert_eq!(s.solve_from(&p2, &ws).unwrap(), Status::Optimal);
    assert_eq!(s.iterations(), 0);
    assert!((s.multipliers().upper[0] - 6.0).abs() < 1e-15);
}

/// The general solver (the small path off), for tests that look at its workspace.
fn general() -> ActiveSetSolver {
    ActiveSetSolver::new(Settings {
        small_path: false,
        ..Settings::default()
    })
    .unwrap()
}

/// min (x - 1)^2 subject to the row x >= 0: the optimum x = 1 leaves the row inactive, and
/// x = 0 with the row in the working set is a stationary point that is not optimal (its
/// multiplier is g = 2 (0 - 1) = -2). The verification accepts the first and not the second,
/// whose Lagrangian gradient and complementarity are exactly 0: only its sign is wrong.
#[test]
fn the_verification_rejects_a_stationary_point_whose_row_multiplier_is_negative() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![-2.0].as_ref())
        .unwrap()
        .with_inequalities(mat![[1.0]].as_ref(), col![0.0].as_ref())
        .unwrap();
    let mut s = general();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!((s.x()[0] - 1.0).abs() < 1e-15);
    assert!(s.ws.kkt_verified(&p));
    s.ws.it.x[0] = 0.0;
    s.ws.out.working_set = vec![ConstraintId::Inequality(0)];
    s.ws.out.mult_ineq[0] = -2.0;
    s.ws.it.p[0] = 0.0;
    s.ws.out.kkt.complementarity = 0.0;
    assert!(!s.ws.kkt_verified(&p));
    // the same point with the multiplier's sign right (the problem min (x + 1)^2) passes
    let q = Problem::new(mat![[2.0]].as_ref(), col![2.0].as_ref())
        .unwrap()
        .with_inequalities(mat![[1.0]].as_ref(), col![0.0].as_ref())
        .unwrap();
    s.ws.out.mult_ineq[0] = 2.0;
    assert!(s.ws.kkt_verified(&q));
}

/// min (x + 1)^2 subject to the row x >= 0: the optimum x = 0 has the row in its working set,
/// active. Moved to x = 0.5 (residual 0.5, far beyond the feasibility tolerance of 1e-9 of
/// the row's scale), the member is no longer active.
#[test]
fn a_member_half_a_unit_off_its_row_is_not_active() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![2.0].as_ref())
        .unwrap()
        .with_inequalities(mat![[1.0]].as_ref(), col![0.0].as_ref())
        .unwrap();
    let mut s = general();
    let st = Settings::default();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.working_set(), &[ConstraintId::Inequality(0)]);
    assert!(s.ws.members_active(&p, &st));
    s.ws.it.x[0] = 0.5;
    s.ws.residuals(&p);
    assert!(!s.ws.members_active(&p, &st));
}
