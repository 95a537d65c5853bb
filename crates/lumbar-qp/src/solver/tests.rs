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

/// The least-squares refit of the multipliers fits `Gx + c = N lam` on the members' normals:
/// at the optimum x = 0 of min (x + 1)^2 subject to 2 x >= 0, `Gx + c = 2` and the normal is
/// 2, so the multiplier is 1, whatever the workspace held before. With no member there is
/// nothing to fit.
#[test]
fn the_least_squares_refit_recovers_the_multiplier_of_a_member() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![2.0].as_ref())
        .unwrap()
        .with_inequalities(mat![[2.0]].as_ref(), col![0.0].as_ref())
        .unwrap();
    let mut s = general();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.working_set(), &[ConstraintId::Inequality(0)]);
    s.ws.it.lam[0] = 123.0;
    assert!(s.ws.least_squares_multipliers(&p));
    assert!((s.ws.it.lam[0] - 1.0).abs() < 1e-15, "{}", s.ws.it.lam[0]);
    let free = Problem::new(mat![[2.0]].as_ref(), col![2.0].as_ref()).unwrap();
    assert_eq!(s.solve(&free).unwrap(), Status::Optimal);
    assert!(s.working_set().is_empty());
    assert!(!s.ws.least_squares_multipliers(&free));
}

/// Two rows that block a step at the same length: from x = 0 along p = (-1, 0), the rows
/// x0 >= -1 (rate -a'p/|a| = 1) and x0 + x1 >= -1 (rate 1/sqrt 2) are both reached at
/// alpha = 1. The ratio test takes the steeper row, wherever it is in the list; under
/// Bland's rule, the one of smaller index. Two rows at the same step and the same rate
/// (x0 >= -1 twice) go to the first either way.
#[test]
fn a_tie_in_the_ratio_test_goes_to_the_steeper_row_or_under_bland_to_the_first() {
    let steep_first = mat![[1.0, 0.0], [1.0, 1.0]];
    let steep_second = mat![[1.0, 1.0], [1.0, 0.0]];
    let parallel = mat![[1.0, 0.0], [1.0, 0.0]];
    for (rows, steep) in [(steep_first, 0), (steep_second, 1), (parallel, 0)] {
        let p = Problem::new(
            mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
            col![0.0, 0.0].as_ref(),
        )
        .unwrap()
        .with_inequalities(rows.as_ref(), col![-1.0, -1.0].as_ref())
        .unwrap();
        let mut s = general();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert!(s.working_set().is_empty());
        s.ws.it.x[..2].copy_from_slice(&[0.0, 0.0]);
        s.ws.it.p[..2].copy_from_slice(&[-1.0, 0.0]);
        s.ws.residuals(&p);
        let ftol = Settings::default().feasibility_tolerance;
        assert_eq!(
            s.ws.ratio_test(&p, false, false, 1.0, ftol),
            (1.0, Some(steep))
        );
        assert_eq!(s.ws.ratio_test(&p, false, true, 1.0, ftol), (1.0, Some(0)));
    }
}

/// A row that a step reaches at a rate far above rounding blocks it, even where the full
/// step would cross it by less than the feasibility tolerance: from x = 0 along p = -1, the
/// row x >= -1 is reached at alpha = 1, and the full step of 1 + 1e-11 would leave it
/// violated by only 1e-11.
#[test]
fn a_row_reached_at_a_rate_above_rounding_blocks_a_step_that_would_cross_it_slightly() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![0.0].as_ref())
        .unwrap()
        .with_inequalities(mat![[1.0]].as_ref(), col![-1.0].as_ref())
        .unwrap();
    let mut s = general();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!(s.working_set().is_empty());
    s.ws.it.x[0] = 0.0;
    s.ws.it.p[0] = -1.0;
    s.ws.residuals(&p);
    let ftol = Settings::default().feasibility_tolerance;
    assert_eq!(
        s.ws.ratio_test(&p, false, false, 1.0 + 1e-11, ftol),
        (1.0, Some(0))
    );
}

/// A row reached at a rate of rounding level (`-a'p / |a|` below `1e-12 |p|`) does not block
/// unless the full step would leave it violated beyond the tolerance: from x = 0 along
/// p = (1e6, -1e-7), the row x1 >= -1e-3 (rate 1e-7 against |p| = 1e6) blocks a reach of 1e5,
/// which would take x1 to -1e-2, at alpha = 1e-3 / 1e-7 = 1e4; a reach of 1e2 (x1 to -1e-5,
/// feasible) leaves it out.
#[test]
fn a_row_reached_at_a_rounding_rate_blocks_only_a_step_that_would_violate_it() {
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![0.0, 0.0].as_ref(),
    )
    .unwrap()
    .with_inequalities(mat![[0.0, 1.0]].as_ref(), col![-1e-3].as_ref())
    .unwrap();
    let mut s = general();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!(s.working_set().is_empty());
    s.ws.it.x[..2].copy_from_slice(&[0.0, 0.0]);
    s.ws.it.p[..2].copy_from_slice(&[1e6, -1e-7]);
    s.ws.residuals(&p);
    let ftol = Settings::default().feasibility_tolerance;
    let (alpha, k) = s.ws.ratio_test(&p, false, false, 1e5, ftol);
    assert_eq!(k, Some(0));
    assert!((alpha - 1e4).abs() <= 1e-12 * 1e4, "{alpha}");
    assert_eq!(s.ws.ratio_test(&p, false, false, 1e2, ftol).1, None);
}

/// Members whose unit normals are parallel to 1e-13 cannot be certified: the rows
/// x0 + x1 >= 1 and x0 + (1 + 1e-13) x1 >= 1 meet at an angle theta of about 5e-14, so the
/// inverse of the triangular factor R = [[1, cos theta], [0, sin theta]] of their unit normals
/// has a 1-norm of about 2 / theta = 4e13, beyond 1 / dependency_tolerance = 1e11. The rows x0 >= 0 and x1 >= 0 (orthogonal) are well
/// conditioned.
#[test]
fn nearly_parallel_members_are_not_well_conditioned() {
    let st = Settings::default();
    for (rows, well) in [
        (mat![[1.0, 1.0], [1.0, 1.0 + 1e-13]], false),
        (mat![[1.0, 0.0], [0.0, 1.0]], true),
    ] {
        let p = Problem::new(
            mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
            col![0.0, 0.0].as_ref(),
        )
        .unwrap()
        .with_inequalities(rows.as_ref(), col![-1.0, -1.0].as_ref())
        .unwrap();
        let mut s = general();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert!(s.ws.members_well_conditioned(&p, &st));
        // both rows as the working set (internal indices 0 and 1: no equalities)
        s.ws.fac.w.clear();
        s.ws.fac.w.extend([0, 1]);
        s.ws.fac.t = 2;
        assert_eq!(s.ws.members_well_conditioned(&p, &st), well, "{rows:?}");
    }
}

/// min (x - 1)^2 with no constraint: the optimum x = 1 is verified. Moved to x = 0.5 (the
/// stored gradient left at 0), the Lagrangian's gradient afresh is 2 (0.5 - 1) = -1 against
/// a scale of |c| + |G| |x| = 2 + 2 x 0.5 = 3: not stationary. At x = f64::MAX the gradient
/// and its scale both overflow to infinity, and an infinite scale certifies nothing.
#[test]
fn the_verification_rejects_a_point_that_is_not_stationary_or_whose_scale_overflows() {
    let p = Problem::new(mat![[2.0]].as_ref(), col![-2.0].as_ref()).unwrap();
    let mut s = general();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!((s.x()[0] - 1.0).abs() < 1e-15);
    assert!(s.ws.kkt_verified(&p));
    for x in [0.5, f64::MAX] {
        s.ws.it.x[0] = x;
        s.ws.it.p[0] = 0.0;
        assert!(!s.ws.kkt_verified(&p), "x = {x:e}");
    }
}

/// min (x0 + 1)^2 + (x1 - 2)^2 subject to 1e6 x0 >= 0: the optimum (0, 2) has the row active,
/// and |x| = 2. A member is active while |a'x - b| <= 1e-9 (|b| + |a| |x|) = 1e-9 x 1e6 x 2 =
/// 2e-3: with x0 = 1.5e-9 (residual 1.5e-3) it is, with x0 = 2.5e-9 (2.5e-3) it is not. On the
/// row 1e6 x0 >= 1e6 (x0 = 1, |x| = 2) the allowance is 1e-9 (1e6 + 2e6) = 3e-3.
#[test]
fn a_member_is_active_within_the_tolerance_of_its_rows_scale_and_no_further() {
    let st = Settings::default();
    for (b, x0) in [(0.0, 0.0), (1e6, 1.0)] {
        let p = Problem::new(
            mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
            col![2.0, -4.0].as_ref(),
        )
        .unwrap()
        .with_inequalities(mat![[1e6, 0.0]].as_ref(), col![b].as_ref())
        .unwrap();
        let mut s = general();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert_eq!(s.working_set(), &[ConstraintId::Inequality(0)]);
        let allowance = 1e-9 * (b + 1e6 * 2.0);
        for (residual, active) in [(0.75 * allowance, true), (1.25 * allowance, false)] {
            s.ws.it.x[0] = x0 + residual / 1e6;
            s.ws.it.x[1] = 2.0;
            s.ws.residuals(&p);
            assert_eq!(
                s.ws.members_active(&p, &st),
                active,
                "b = {b:e}, residual {residual:e}"
            );
        }
        // a residual past f64's range is active at no scale
        s.ws.it.x[0] = f64::MAX;
        s.ws.residuals(&p);
        assert!(!s.ws.members_active(&p, &st), "b = {b:e}, x0 = f64::MAX");
    }
}

/// The tolerance of an active member is relative to its row's scale, `|b| + |a| |x|_inf`:
/// min (x0 + 1)^2 + (x1 - 1e6)^2 subject to 4 x0 >= 0 has the optimum (0, 1e6) with the row
/// active; at x0 = 1e-4 its residual 4e-4 is within 1e-9 (0 + 4 1e6) = 4e-3, and at
/// x0 = 2e-3 (residual 8e-3) it is not.
#[test]
fn a_members_tolerance_is_relative_to_its_row_and_the_answer() {
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![2.0, -2e6].as_ref(),
    )
    .unwrap()
    .with_inequalities(mat![[4.0, 0.0]].as_ref(), col![0.0].as_ref())
    .unwrap();
    let mut s = general();
    let st = Settings::default();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.working_set(), &[ConstraintId::Inequality(0)]);
    for (x0, active) in [(1e-4, true), (2e-3, false)] {
        s.ws.it.x[..2].copy_from_slice(&[x0, 1e6]);
        s.ws.residuals(&p);
        assert_eq!(s.ws.members_active(&p, &st), active, "{x0}");
    }
}

/// The sign of a bound's multiplier, on min x^2 + c x subject to x <= 1 at x = 1 with the
/// bound in the working set. With c = -2 + 1e-6 the multiplier is l = -1e-6 (stationarity:
/// 2 x 1 + c + l = 0), negative only as rounding is: |l| = 1e-6 is within 1e-6 of the
/// component's scale |c| + |G| |x| + |l| = 4, and the point is verified. With c = 0 the
/// multiplier is -2, half the scale: not verified.
#[test]
fn a_bounds_negative_multiplier_is_verified_only_within_rounding_of_its_scale() {
    for (c, verified) in [(-2.0 + 1e-6, true), (0.0, false)] {
        let p = Problem::new(mat![[2.0]].as_ref(), col![c].as_ref())
            .unwrap()
            .with_bounds(&[f64::NEG_INFINITY], &[1.0])
            .unwrap();
        let mut s = general();
        s.solve(&p).unwrap();
        s.ws.it.x[0] = 1.0;
        s.ws.out.working_set = vec![ConstraintId::Upper(0)];
        s.ws.out.mult_up[0] = -(2.0 + c);
        s.ws.it.p[0] = 0.0;
        s.ws.out.kkt.complementarity = 0.0;
        assert_eq!(s.ws.kkt_verified(&p), verified, "c = {c}");
    }
}
