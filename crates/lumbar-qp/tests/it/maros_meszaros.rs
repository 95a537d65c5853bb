//! The Maros-Meszaros problems in `shared/data/qp/maros-meszaros` (read at run time, never
//! copied, by lumbar-testkit): bounds and two-sided rows converted to the solver's form,
//! objective matched to 1e-6 in |f - f*| / max(1, |f*|) against the published optimum, with
//! the small path on (the default) and off.

use lumbar_qp::{ActiveSetSolver, Settings, Status};
use lumbar_testkit::maros_meszaros::{self, MarosMeszaros};

#[test]
fn maros_meszaros_objectives_match_the_published_optima() {
    for small_path in [true, false] {
        objectives_match(small_path);
    }
}

fn objectives_match(small_path: bool) {
    let mut solver = ActiveSetSolver::new(Settings {
        small_path,
        ..Settings::default()
    })
    .unwrap();
    let mut answered_small = Vec::new();
    for mm in maros_meszaros::all() {
        let MarosMeszaros {
            name,
            problem,
            reference_objective: reference,
            rows: m,
        } = mm;
        assert!(
            problem.n_inequalities() + problem.n_equalities() >= m,
            "{name}: every row converted"
        );
        // the small path's shape (crate docs, "The small path"); these data need no scaling
        let small_shape = problem.n() <= 8
            && problem.n_equalities() == 0
            && problem.n_inequalities() <= 112
            && (0..problem.n()).all(|j| problem.lower_bounds()[j] < problem.upper_bounds()[j]);
        let status = solver.solve(&problem).unwrap();
        assert_eq!(status, Status::Optimal, "{name}");
        let f = solver.objective();
        let rel = (f - reference).abs() / reference.abs().max(1.0);
        assert!(
            rel <= 1e-6,
            "{name}: f = {f}, published {reference}, rel {rel:e}"
        );
        let k = solver.kkt();
        assert!(k.primal <= 1e-8 && k.dual <= 1e-8, "{name}: {k:?}");
        eprintln!(
            "{name}: f = {f:.10e} (published {reference:.8e}), {} iterations, small path {}",
            solver.iterations(),
            solver.used_small_path()
        );
        if solver.used_small_path() {
            answered_small.push(name);
        }
        if small_path {
            assert_eq!(solver.used_small_path(), small_shape, "{name}");
        }
    }
    if !small_path {
        assert!(answered_small.is_empty(), "{answered_small:?}");
    }
}
