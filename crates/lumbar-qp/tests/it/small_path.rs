//! Which problems the small path takes (crate docs, "The small path"): at most 8 variables,
//! inequality rows and bounds only, no fixed variable, `G`'s diagonal in `[2^-40, 2^40]`, at
//! most 112 rows. Each problem here is solved with the small path on and off and by quadprog;
//! `used_small_path` says which path answered.

use crate::common::{Dense, quadprog_solve, random_shape, rel_diff, thesis_shape};
use lumbar_qp::{ActiveSetSolver, Settings, Status};

/// `p` solved with the small path on and off (both optimal): whether the small path
/// answered, the distance between the two, and the small path's from quadprog's `x` (0 where
/// quadprog itself fails).
struct Both {
    small: bool,
    on_off: f64,
    on_quadprog: f64,
}

#[track_caller]
fn both(p: &Dense, label: &str) -> Both {
    let problem = p.problem();
    let mut xs = Vec::new();
    let mut small = false;
    for small_path in [true, false] {
        let mut s = ActiveSetSolver::new(Settings {
            small_path,
            ..Settings::default()
        })
        .unwrap();
        assert_eq!(s.solve(&problem).unwrap(), Status::Optimal, "{label}");
        if small_path {
            small = s.used_small_path();
        } else {
            assert!(!s.used_small_path(), "{label}: the small path is off");
        }
        xs.push(s.x().iter().copied().collect::<Vec<f64>>());
    }
    let from_quadprog = |x: &[f64]| quadprog_solve(p).map_or(0.0, |(xq, _)| rel_diff(x, &xq));
    Both {
        small,
        on_off: rel_diff(&xs[0], &xs[1]),
        on_quadprog: from_quadprog(&xs[0]),
    }
}

/// Both paths and quadprog agree on `p`; whether the small path answered.
#[track_caller]
fn answered_small(p: &Dense, label: &str) -> bool {
    let b = both(p, label);
    assert!(
        b.on_off <= 1e-9,
        "{label}: the paths differ by {:e}",
        b.on_off
    );
    assert!(
        b.on_quadprog <= 1e-8,
        "{label}: quadprog {:e}",
        b.on_quadprog
    );
    b.small
}

#[test]
fn the_thesis_shape_takes_the_small_path_and_other_shapes_do_not() {
    let base = thesis_shape(7, true, true);
    assert!(answered_small(&base, "thesis shape"));

    let mut with_equality = random_shape(11, 7, 1, 6, true);
    assert!(!answered_small(&with_equality, "an equality row"));
    with_equality.eq.clear();
    assert!(answered_small(&with_equality, "the same without it"));

    let mut fixed = base.clone();
    if let Some((l, u)) = fixed.bounds.as_mut() {
        l[3] = 0.0;
        u[3] = 0.0;
    }
    assert!(!answered_small(&fixed, "a fixed variable"));

    let nine = random_shape(12, 9, 0, 8, true);
    assert!(!answered_small(&nine, "nine variables"));
    let eight = random_shape(13, 8, 0, 8, true);
    assert!(answered_small(&eight, "eight variables"));
}

/// `G` and `c` scaled by `s` have the optimum of the unscaled problem (the oracle here: at
/// G of 1e-12 or 1e12 quadprog's own answers are off). With every diagonal entry of `G` within
/// `[2^-40, 2^40]` the small path answers, and finds it; with one beyond, the general solver
/// answers (it scales `G` by a power of 4), and finds it too.
#[test]
fn a_hessian_beyond_the_band_goes_to_the_general_solver() {
    let base = thesis_shape(21, true, true);
    let x_base = {
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        assert_eq!(s.solve(&base.problem()).unwrap(), Status::Optimal);
        let x: Vec<f64> = s.x().iter().copied().collect();
        let (xq, _) = quadprog_solve(&base).expect("feasible");
        assert!(rel_diff(&x, &xq) <= 1e-8);
        x
    };
    let solve = |s: f64, small_path: bool| {
        let mut p = base.clone();
        p.g.iter_mut().for_each(|v| *v *= s);
        p.c.iter_mut().for_each(|v| *v *= s);
        let mut solver = ActiveSetSolver::new(Settings {
            small_path,
            ..Settings::default()
        })
        .unwrap();
        assert_eq!(solver.solve(&p.problem()).unwrap(), Status::Optimal);
        let x: Vec<f64> = solver.x().iter().copied().collect();
        (solver.used_small_path(), rel_diff(&x, &x_base))
    };
    let diag = |f: fn(f64, f64) -> f64, init| (0..7).map(|i| base.g[i * 7 + i]).fold(init, f);
    let (dmin, dmax) = (diag(f64::min, f64::INFINITY), diag(f64::max, 0.0));
    let band = 2f64.powi(40);
    let mut measured = Vec::new();
    for (label, s, small) in [
        ("just above 2^-40", 1.001 / band / dmin, true),
        ("1e-3", 1e-3 / dmax, true),
        ("just below 2^40", 0.999 * band / dmax, true),
        ("one below 2^-40", 0.999 / band / dmin, false),
        ("one above 2^40", 1.001 * band / dmax, false),
    ] {
        let (on_small, on) = solve(s, true);
        let (_, off) = solve(s, false);
        assert_eq!(on_small, small, "diagonal {label}");
        measured.push((label, on, off));
    }
    // The general solver finds the same optimum on every scale (its release threshold and
    // verification are relative to the gradient's scale: no absolute floor stops it early
    // when G and c are 1e-12).
    for (label, on, off) in &measured {
        assert!(
            *on <= 1e-8 && *off <= 1e-8,
            "diagonal {label}: {on:e}, {off:e}"
        );
    }
}

/// 112 rows beside 8 bounded variables fill the small path's mask (2 x 8 bounds + 112 rows =
/// 128 bits); one row more goes to the general solver.
#[test]
fn one_hundred_and_twelve_rows_fit_the_small_path_and_113_do_not() {
    for (rows, small) in [(112, true), (113, false)] {
        let mut p = random_shape(31, 8, 0, rows, true);
        if let Some((l, u)) = p.bounds.as_mut() {
            l.iter_mut().for_each(|v| *v = -10.0);
            u.iter_mut().for_each(|v| *v = 10.0);
        }
        let label = format!("{rows} rows");
        assert_eq!(answered_small(&p, &label), small, "{label}");
    }
}

/// A Hessian whose Cholesky pivot is below the small path's threshold (1e-10 of its diagonal)
/// but above the general solver's (1e-14) goes to the general solver, which answers it.
/// Eight variables, G the identity but for two blocks [[1, 1 - d], [1 - d, 1]] (eigenvalues
/// d and 2 - d; the diagonal in the small path's band; second pivot 2d - d^2) on (x0, x1)
/// and (x2, x3), c = (-10, -10, 0, ...) and the box [-1, 1]: the optimum is x0 = x1 = 1 (the
/// upper bounds, multipliers 10 - (2 - d) > 0) and 0 elsewhere. At d = 2^-42 the pivot is
/// 4.5e-13; at d = 1/2 it is 0.75 and the small path answers.
#[test]
fn a_hessian_below_the_small_paths_pivot_threshold_goes_to_the_general_solver() {
    use lumbar_qp::Problem;
    use lumbar_qp::faer::Mat;
    for (d, small) in [(2f64.powi(-42), false), (0.5, true)] {
        let g = Mat::from_fn(8, 8, |i, j| match (i, j) {
            _ if i == j => 1.0,
            (0, 1) | (1, 0) | (2, 3) | (3, 2) => 1.0 - d,
            _ => 0.0,
        });
        let c = Mat::from_fn(8, 1, |i, _| if i < 2 { -10.0 } else { 0.0 });
        let p = Problem::new(g.as_ref(), c.col(0))
            .unwrap()
            .with_bounds(&[-1.0; 8], &[1.0; 8])
            .unwrap();
        let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal, "{d}");
        assert_eq!(s.used_small_path(), small, "{d}");
        let x: Vec<f64> = s.x().iter().copied().collect();
        let want = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(rel_diff(&x, &want) < 1e-12, "{d}: {x:?}");
    }
}
