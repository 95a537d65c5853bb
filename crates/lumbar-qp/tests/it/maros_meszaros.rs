//! The Maros-Meszaros problems in `shared/data/qp/maros-meszaros` (read at run time, never
//! copied): bounds and two-sided rows converted to the solver's form, objective matched to
//! 1e-6 in |f - f*| / max(1, |f*|) against the published optimum.

use lumbar_qp::faer::{ColRef, Mat};
use lumbar_qp::{ActiveSetSolver, Problem, Settings, Status};
use serde_json::Value;

const MM_DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/qp/maros-meszaros"
);
const NAMES: [&str; 10] = [
    "HS21", "HS35", "HS35MOD", "HS76", "HS118", "QPTEST", "DUAL2", "DUAL4", "DUALC5", "KSIP",
];

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// Converts `l <= A x <= u`, `lb <= x <= ub` into `A_E x = b_E`, `A_I x >= b_I` and bounds:
/// `l == u` is an equality, a finite `l` a `>=` row, a finite `u` a negated `>=` row (so a
/// ranged row becomes two rows). Returns the problem and the reference objective.
pub(crate) fn load(text: &str) -> (Problem, f64, usize) {
    let v: Value = serde_json::from_str(text).unwrap();
    let n = v["n"].as_u64().unwrap() as usize;
    let p = matrix(&v["P"]);
    let q: Vec<f64> = v["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let r = v["r"].as_f64().unwrap();
    let a = matrix(&v["A"]);
    let l: Vec<Option<f64>> = v["l"].as_array().unwrap().iter().map(num).collect();
    let u: Vec<Option<f64>> = v["u"].as_array().unwrap().iter().map(num).collect();
    let lb: Vec<f64> = v["lb"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| num(x).unwrap_or(f64::NEG_INFINITY))
        .collect();
    let ub: Vec<f64> = v["ub"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| num(x).unwrap_or(f64::INFINITY))
        .collect();
    let (mut eq, mut eq_b, mut ineq, mut ineq_b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..a.len() {
        match (l[i], u[i]) {
            (Some(lo), Some(hi)) if lo == hi => {
                eq.push(a[i].clone());
                eq_b.push(lo);
            }
            (lo, hi) => {
                if let Some(lo) = lo {
                    ineq.push(a[i].clone());
                    ineq_b.push(lo);
                }
                if let Some(hi) = hi {
                    ineq.push(a[i].iter().map(|x| -x).collect());
                    ineq_b.push(-hi);
                }
            }
        }
    }
    let g = Mat::from_fn(n, n, |i, j| p[i][j]);
    let mut pb = Problem::new(g.as_ref(), ColRef::from_slice(&q))
        .unwrap()
        .with_constant(r)
        .unwrap();
    if !eq.is_empty() {
        let m = Mat::from_fn(eq.len(), n, |i, j| eq[i][j]);
        pb = pb
            .with_equalities(m.as_ref(), ColRef::from_slice(&eq_b))
            .unwrap();
    }
    if !ineq.is_empty() {
        let m = Mat::from_fn(ineq.len(), n, |i, j| ineq[i][j]);
        pb = pb
            .with_inequalities(m.as_ref(), ColRef::from_slice(&ineq_b))
            .unwrap();
    }
    pb = pb.with_bounds(&lb, &ub).unwrap();
    (
        pb,
        v["reference_objective"].as_f64().unwrap(),
        v["m"].as_u64().unwrap() as usize,
    )
}

#[test]
fn maros_meszaros_objectives_match_the_published_optima() {
    let dir = std::path::Path::new(MM_DIR);
    if !dir.is_dir() {
        eprintln!(
            "SKIPPED maros_meszaros: {} is absent (shared/ is not beside the workspace)",
            dir.display()
        );
        return;
    }
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    for name in NAMES {
        let text = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
        let (problem, reference, m) = load(&text);
        assert!(
            problem.n_inequalities() + problem.n_equalities() >= m,
            "{name}: every row converted"
        );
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
            "{name}: f = {f:.10e} (published {reference:.8e}), {} iterations",
            solver.iterations()
        );
    }
}
