//! Shared helpers: oracles (brute force, quadprog) and KKT checks; the seeded random problems
//! come from lumbar-testkit.

use lumbar_qp::{ActiveSetSolver, Settings, Status};
pub(crate) use lumbar_testkit::qp::{Dense, dotv, random_shape, random_spd, rng, thesis_shape};

/// A default solver on the small path (`true`) or the general one (`false`).
pub(crate) fn solver_on(small_path: bool) -> ActiveSetSolver {
    ActiveSetSolver::new(Settings {
        small_path,
        ..Settings::default()
    })
    .unwrap()
}

/// The quadprog crate (Goldfarb-Idnani dual method) on the same problem: `(x, objective)`,
/// or `None` if it reports infeasible.
pub(crate) fn quadprog_solve(p: &Dense) -> Option<(Vec<f64>, f64)> {
    let n = p.n;
    let mut q = p.g.clone();
    let mut amat = Vec::new();
    let mut bvec = Vec::new();
    for (a, b) in &p.eq {
        amat.extend_from_slice(a);
        bvec.push(*b);
    }
    // quadprog's rows are A x <= b: ours a'x >= b become -a'x <= -b
    for (a, b) in p.all_ineq_rows() {
        amat.extend(a.iter().map(|v| -v));
        bvec.push(-b);
    }
    match quadprog::solve_qp(&mut q, &p.c, &amat, &bvec, p.eq.len(), false) {
        Ok(s) => {
            let f = p.objective(&s.sol);
            assert_eq!(s.sol.len(), n);
            Some((s.sol, f))
        }
        Err(quadprog::Error::Infeasible) => None,
        Err(e) => panic!("quadprog failed: {e}"),
    }
}

/// Solves with a fresh solver; returns status and x.
pub(crate) fn ours(p: &Dense) -> (Status, Vec<f64>, ActiveSetSolver) {
    let problem = p.problem();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&problem).unwrap();
    let x: Vec<f64> = (0..p.n).map(|i| s.x()[i]).collect();
    (status, x, s)
}

/// Solves `M z = rhs` by Gaussian elimination with partial pivoting; `None` if a pivot is
/// below `1e-10` times the largest entry (singular for our purposes).
pub(crate) fn gauss(mut m: Vec<f64>, mut rhs: Vec<f64>, k: usize) -> Option<Vec<f64>> {
    let scale = m.iter().fold(0.0_f64, |a, v| a.max(v.abs())).max(1e-300);
    for col in 0..k {
        let piv =
            (col..k).max_by(|&a, &b| m[a * k + col].abs().total_cmp(&m[b * k + col].abs()))?;
        if m[piv * k + col].abs() < 1e-10 * scale {
            return None;
        }
        if piv != col {
            for j in 0..k {
                m.swap(piv * k + j, col * k + j);
            }
            rhs.swap(piv, col);
        }
        for row in (col + 1)..k {
            let f = m[row * k + col] / m[col * k + col];
            if f != 0.0 {
                for j in col..k {
                    m[row * k + j] -= f * m[col * k + j];
                }
                rhs[row] -= f * rhs[col];
            }
        }
    }
    let mut z = vec![0.0; k];
    for i in (0..k).rev() {
        let s: f64 = ((i + 1)..k).map(|j| m[i * k + j] * z[j]).sum();
        z[i] = (rhs[i] - s) / m[i * k + i];
    }
    Some(z)
}

/// Brute force for small problems: the minimiser over every working set (equalities plus a
/// subset of at most `n - m_E` inequality-like rows) of the equality-constrained problem,
/// keeping the feasible ones; the best is the optimum (strict convexity). `None` if no
/// working set gives a feasible point.
pub(crate) fn brute_force(p: &Dense) -> Option<(Vec<f64>, f64)> {
    let n = p.n;
    let rows = p.all_ineq_rows();
    let m = rows.len();
    assert!(m <= 20, "brute force is for small problems");
    let mut best: Option<(Vec<f64>, f64)> = None;
    for mask in 0u32..(1u32 << m) {
        let active: Vec<&(Vec<f64>, f64)> =
            p.eq.iter()
                .chain((0..m).filter(|i| mask & (1 << i) != 0).map(|i| &rows[i]))
                .collect();
        let t = active.len();
        if t > n {
            continue;
        }
        // [G  -A'; A  0] [x; l] = [-c; b]
        let k = n + t;
        let mut mat = vec![0.0; k * k];
        let mut rhs = vec![0.0; k];
        for i in 0..n {
            for j in 0..n {
                mat[i * k + j] = p.g[i * n + j];
            }
            rhs[i] = -p.c[i];
        }
        for (r, (a, b)) in active.iter().enumerate() {
            for j in 0..n {
                mat[j * k + n + r] = -a[j];
                mat[(n + r) * k + j] = a[j];
            }
            rhs[n + r] = *b;
        }
        let Some(z) = gauss(mat, rhs, k) else {
            continue;
        };
        let x = &z[..n];
        let tol = 1e-9 * p.scale(x);
        if p.violation(x) <= tol {
            let f = p.objective(x);
            if best.as_ref().is_none_or(|(_, bf)| f < *bf) {
                best = Some((x.to_vec(), f));
            }
        }
    }
    best
}

/// Asserts the Kuhn-Tucker conditions at the solver's answer, relative to the problem's scale.
#[track_caller]
pub(crate) fn assert_kkt(p: &Dense, s: &ActiveSetSolver, rel: f64) {
    let x: Vec<f64> = (0..p.n).map(|i| s.x()[i]).collect();
    let k = s.kkt();
    let scale = p.scale(&x);
    let m = s.multipliers();
    let lmax = m
        .equalities
        .iter()
        .chain(m.inequalities)
        .chain(m.lower)
        .chain(m.upper)
        .fold(0.0_f64, |a, v| a.max(v.abs()));
    assert!(
        k.primal <= rel * scale,
        "primal residual {} > {rel} * {scale}",
        k.primal
    );
    assert!(k.dual <= rel * (1.0 + lmax), "dual residual {}", k.dual);
    assert!(
        k.stationarity <= rel * scale * (1.0 + lmax),
        "stationarity {} (scale {scale}, max multiplier {lmax})",
        k.stationarity
    );
    assert!(
        k.complementarity <= rel * scale * (1.0 + lmax),
        "complementarity {}",
        k.complementarity
    );
    // The solver's own residuals must agree with an independent evaluation.
    assert!(p.violation(&x) <= rel * scale);
    assert!(x.iter().all(|v| v.is_finite()));
}

/// `max |a - b| / max(1, |b|_inf)`.
pub(crate) fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let bmax = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / bmax
}
