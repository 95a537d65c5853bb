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
