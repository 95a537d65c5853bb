//! Warm starts along sweeps: the same answers as cold solves, and fewer iterations.

use crate::common::{rel_diff, thesis_shape};
use lumbar_qp::{ActiveSetSolver, ConstraintId, Settings, Status};

/// Default settings, with or without the small path.
fn settings(small_path: bool) -> Settings {
    Settings {
        small_path,
        ..Settings::default()
    }
}

/// A sweep: the linear term and the row bounds move slowly; each problem is warm-started from
/// the previous working set and compared with a cold solve of the other path (the general
/// solver's cold solve for the small path's warm one, and the other way round).
#[test]
fn warm_starts_along_a_sweep_match_cold_solves_with_fewer_iterations() {
    for small_path in [true, false] {
        warm_starts_along_a_sweep(small_path);
    }
}

fn warm_starts_along_a_sweep(small_path: bool) {
    let mut cold = ActiveSetSolver::new(settings(!small_path)).unwrap();
    let mut warm = ActiveSetSolver::new(settings(small_path)).unwrap();
    let (mut it_cold, mut it_warm, mut zero_iteration) = (0, 0, 0);
    for seed in 0..40u64 {
        let base = thesis_shape(seed, true, seed % 2 == 0);
        let mut problem = base.problem();
        let mut ws: Vec<ConstraintId> = Vec::new();
        for step in 0..50 {
            let t = step as f64 * 0.01;
            let c: Vec<f64> = base
                .c
                .iter()
                .enumerate()
                .map(|(i, v)| v * (1.0 + t) + 0.3 * t * (i as f64).sin())
                .collect();
            problem.set_linear(&c).unwrap();
            let b: Vec<f64> = base.ineq.iter().map(|r| r.1 - 0.2 * t).collect();
            problem.set_inequality_lower(&b).unwrap();
            assert_eq!(cold.solve(&problem).unwrap(), Status::Optimal);
            assert_eq!(warm.solve_from(&problem, &ws).unwrap(), Status::Optimal);
            let xc: Vec<f64> = cold.x().iter().copied().collect();
            let xw: Vec<f64> = warm.x().iter().copied().collect();
            assert!(
                rel_diff(&xw, &xc) <= 1e-9,
                "small path {small_path}, seed {seed} step {step}: {xw:?} vs {xc:?}"
            );
            it_cold += cold.iterations();
            it_warm += warm.iterations();
            if warm.iterations() == 0 {
                zero_iteration += 1;
            }
            ws.clear();
            ws.extend_from_slice(warm.working_set());
        }
    }
    assert!(
        it_warm * 2 < it_cold,
        "small path {small_path}: warm {it_warm} vs cold {it_cold} iterations"
    );
    assert!(
        zero_iteration > 1000,
        "small path {small_path}: the old working set was still optimal only {zero_iteration} \
         times of 2000"
    );
}

/// Any working set, even a bad one (infeasible, dependent, not optimal), gives the optimum,
/// on either path (compared with the other path's cold solve).
#[test]
fn a_wrong_warm_start_still_reaches_the_optimum() {
    for (seed, small_path) in (0..400u64).map(|k| (k / 2, k % 2 == 0)) {
        let mut cold = ActiveSetSolver::new(settings(!small_path)).unwrap();
        let mut warm = ActiveSetSolver::new(settings(small_path)).unwrap();
        let p = thesis_shape(seed, true, false).problem();
        assert_eq!(cold.solve(&p).unwrap(), Status::Optimal);
        let m = p.n_inequalities();
        let ws: Vec<ConstraintId> = (0..m)
            .filter(|i| (seed as usize + i).is_multiple_of(3))
            .map(ConstraintId::Inequality)
            .chain([ConstraintId::Inequality(0)])
            .collect();
        assert_eq!(
            warm.solve_from(&p, &ws).unwrap(),
            Status::Optimal,
            "seed {seed}"
        );
        let xc: Vec<f64> = cold.x().iter().copied().collect();
        let xw: Vec<f64> = warm.x().iter().copied().collect();
        assert!(
            rel_diff(&xw, &xc) <= 1e-9,
            "small path {small_path}, seed {seed}"
        );
    }
}

/// The solver keeps `L^-T` and the working-set factorisation between solves when `G` and the
/// rows are unchanged; any change in them must be noticed (a same-shape problem with one
/// entry of `G`, of a row, or a fixed variable changed gives the fresh solver's answer).
#[test]
fn kept_factorisations_are_dropped_when_the_matrices_change() {
    use crate::common::Dense;
    let mut kept = ActiveSetSolver::new(Settings::default()).unwrap();
    for seed in 0..100u64 {
        let base = thesis_shape(seed, true, true);
        let p0 = base.problem();
        assert_eq!(kept.solve(&p0).unwrap(), Status::Optimal);
        let ws = kept.working_set().to_vec();
        let mut variants: Vec<Dense> = Vec::new();
        let mut g = base.clone();
        g.g[0] *= 1.5;
        variants.push(g);
        let mut a = base.clone();
        let last = a.ineq.len() - 1;
        a.ineq[last].0[(seed % 7) as usize] += 0.5;
        variants.push(a);
        let mut f = base.clone();
        if let Some((l, u)) = f.bounds.as_mut() {
            u[(seed % 7) as usize] = l[(seed % 7) as usize]; // fix one activity at 0
        }
        variants.push(f);
        for v in &variants {
            let p = v.problem();
            let status = kept.solve_from(&p, &ws).unwrap();
            let (fresh_status, fresh, _) = crate::common::ours(v);
            assert_eq!(
                std::mem::discriminant(&status),
                std::mem::discriminant(&fresh_status),
                "seed {seed}"
            );
            if status != Status::Optimal {
                // fixing an activity at 0 can make the problem infeasible; so must both say
                assert!(matches!(status, Status::Infeasible { .. }));
                continue;
            }
            let x: Vec<f64> = kept.x().iter().copied().collect();
            assert!(rel_diff(&x, &fresh) <= 1e-9, "seed {seed}");
            // and back to the original problem, warm from the variant's working set
            let ws2 = kept.working_set().to_vec();
            assert_eq!(kept.solve_from(&p0, &ws2).unwrap(), Status::Optimal);
        }
    }
}

/// The iteration count is steps plus releases (`ActiveSetSolver::iterations`), counted by hand
/// on min (x0 + 1)^2 + (x1 + 1)^2 with x >= -5, warm-started by the general solver from both
/// bounds: at (-5, -5) both multipliers are -8, so one bound is released (1) and the step to
/// its minimiser x_j = -1 taken (2), then the other (3, 4). The optimum (-1, -1) has an empty
/// working set.
#[test]
fn a_warm_start_counts_each_release_and_each_step() {
    use lumbar_qp::Problem;
    use lumbar_qp::faer::{col, mat};
    let p = Problem::new(
        mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
        col![2.0, 2.0].as_ref(),
    )
    .unwrap()
    .with_bounds(&[-5.0, -5.0], &[f64::INFINITY, f64::INFINITY])
    .unwrap();
    let mut s = ActiveSetSolver::new(settings(false)).unwrap();
    let status = s
        .solve_from(&p, &[ConstraintId::Lower(0), ConstraintId::Lower(1)])
        .unwrap();
    assert_eq!(status, Status::Optimal);
    assert_eq!(s.iterations(), 4);
    assert!(s.working_set().is_empty(), "{:?}", s.working_set());
    for j in 0..2 {
        assert!((s.x()[j] + 1.0).abs() < 1e-12, "{:?}", s.x());
    }
}
