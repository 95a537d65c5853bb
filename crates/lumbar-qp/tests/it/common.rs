//! Shared helpers: seeded random problems, oracles (brute force, quadprog), KKT checks.

use lumbar_qp::faer::{ColRef, Mat};
use lumbar_qp::{ActiveSetSolver, Problem, Settings, Status};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// A problem in plain row-major form, so that every oracle sees exactly the same numbers.
#[derive(Clone, Debug)]
pub(crate) struct Dense {
    pub(crate) n: usize,
    /// row-major n x n
    pub(crate) g: Vec<f64>,
    pub(crate) c: Vec<f64>,
    /// equality rows `a'x = b`
    pub(crate) eq: Vec<(Vec<f64>, f64)>,
    /// inequality rows `a'x >= b`
    pub(crate) ineq: Vec<(Vec<f64>, f64)>,
    /// bounds (use +-inf for none); `None` = no bounds section
    pub(crate) bounds: Option<(Vec<f64>, Vec<f64>)>,
}

impl Dense {
    pub(crate) fn problem(&self) -> Problem {
        let n = self.n;
        let g = Mat::from_fn(n, n, |i, j| self.g[i * n + j]);
        let mut p = Problem::new(g.as_ref(), ColRef::from_slice(&self.c)).unwrap();
        if !self.eq.is_empty() {
            let a = Mat::from_fn(self.eq.len(), n, |i, j| self.eq[i].0[j]);
            let b: Vec<f64> = self.eq.iter().map(|r| r.1).collect();
            p = p
                .with_equalities(a.as_ref(), ColRef::from_slice(&b))
                .unwrap();
        }
        if !self.ineq.is_empty() {
            let a = Mat::from_fn(self.ineq.len(), n, |i, j| self.ineq[i].0[j]);
            let b: Vec<f64> = self.ineq.iter().map(|r| r.1).collect();
            p = p
                .with_inequalities(a.as_ref(), ColRef::from_slice(&b))
                .unwrap();
        }
        if let Some((l, u)) = &self.bounds {
            p = p.with_bounds(l, u).unwrap();
        }
        p
    }

    /// All inequality-like rows `a'x >= b`, bounds expanded into rows.
    pub(crate) fn all_ineq_rows(&self) -> Vec<(Vec<f64>, f64)> {
        let n = self.n;
        let mut rows = self.ineq.clone();
        if let Some((l, u)) = &self.bounds {
            for j in 0..n {
                let mut e = vec![0.0; n];
                if l[j].is_finite() {
                    e[j] = 1.0;
                    rows.push((e.clone(), l[j]));
                }
                if u[j].is_finite() {
                    e[j] = -1.0;
                    rows.push((e, -u[j]));
                }
            }
        }
        rows
    }

    pub(crate) fn objective(&self, x: &[f64]) -> f64 {
        let n = self.n;
        let mut f = 0.0;
        for i in 0..n {
            let gx: f64 = (0..n).map(|j| self.g[i * n + j] * x[j]).sum();
            f += x[i] * (0.5 * gx + self.c[i]);
        }
        f
    }

    /// Largest violation of any constraint at `x`.
    pub(crate) fn violation(&self, x: &[f64]) -> f64 {
        let mut v = 0.0_f64;
        for (a, b) in &self.eq {
            v = v.max((dotv(a, x) - b).abs());
        }
        for (a, b) in self.all_ineq_rows() {
            v = v.max(b - dotv(&a, x));
        }
        v
    }

    /// A scale for relative KKT checks: the size of the terms that cancel in them.
    pub(crate) fn scale(&self, x: &[f64]) -> f64 {
        let xmax = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let gmax = self.g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let cmax = self.c.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut amax = 1.0_f64;
        let mut bmax = 0.0_f64;
        for (a, b) in self.eq.iter().chain(self.ineq.iter()) {
            amax = a.iter().fold(amax, |m, v| m.max(v.abs()));
            bmax = bmax.max(b.abs());
        }
        1.0 + self.n as f64 * (gmax + amax) * xmax + cmax + bmax
    }
}

pub(crate) fn dotv(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

fn unif(r: &mut StdRng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * r.random::<f64>()
}

/// `G = 2 B'B + diag(d)` with `B` random `rows x n` entries in [-1, 1] and `d` in [dlo, 1].
pub(crate) fn random_spd(r: &mut StdRng, n: usize, rows: usize, dlo: f64) -> Vec<f64> {
    let b: Vec<f64> = (0..rows * n).map(|_| unif(r, -1.0, 1.0)).collect();
    let mut g = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..rows).map(|k| b[k * n + i] * b[k * n + j]).sum();
            g[i * n + j] = 2.0 * s;
            g[j * n + i] = 2.0 * s;
        }
        g[i * n + i] += unif(r, dlo, 1.0);
    }
    g
}

/// A problem of the thesis's shape: 7 activities `K >= 0`, 5 affine rows `T = H K + h` with
/// `0 <= T` (12 rows) and, if `upper`, `T <= T_LIM` (17 rows); `G = 2 D'D + diag` from a
/// random 15 x 7 `D`; `c = 2 D'e`. It is feasible by construction, and `x = 0` is often not.
/// `as_bounds` gives `K >= 0` as bounds instead of rows.
pub(crate) fn thesis_shape(seed: u64, upper: bool, as_bounds: bool) -> Dense {
    let mut r = rng(seed);
    let n = 7;
    let d: Vec<f64> = (0..15 * n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
    let mut g = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            g[i * n + j] = 2.0 * (0..15).map(|k| d[k * n + i] * d[k * n + j]).sum::<f64>();
        }
        g[i * n + i] += unif(&mut r, 0.01, 1.0);
    }
    let e: Vec<f64> = (0..15).map(|_| unif(&mut r, -2.0, 2.0)).collect();
    let c: Vec<f64> = (0..n)
        .map(|j| 2.0 * (0..15).map(|k| d[k * n + j] * e[k]).sum::<f64>())
        .collect();
    let k_star: Vec<f64> = (0..n)
        .map(|_| {
            if r.random::<f64>() < 0.4 {
                0.0
            } else {
                unif(&mut r, 0.0, 1.0)
            }
        })
        .collect();
    let mut ineq = Vec::new();
    let mut bounds = None;
    if as_bounds {
        bounds = Some((vec![0.0; n], vec![f64::INFINITY; n]));
    } else {
        for j in 0..n {
            let mut a = vec![0.0; n];
            a[j] = 1.0;
            ineq.push((a, 0.0));
        }
    }
    let mut upper_rows = Vec::new();
    for _ in 0..5 {
        let h_row: Vec<f64> = (0..n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
        let tlim = unif(&mut r, 0.5, 2.0);
        let t_star = unif(&mut r, 0.0, tlim);
        let h = t_star - dotv(&h_row, &k_star);
        // T = H K + h >= 0  <=>  H K >= -h
        ineq.push((h_row.clone(), -h));
        // T <= T_LIM  <=>  -H K >= h - T_LIM
        upper_rows.push((h_row.iter().map(|v| -v).collect::<Vec<f64>>(), h - tlim));
    }
    if upper {
        ineq.extend(upper_rows);
    }
    Dense {
        n,
        g,
        c,
        eq: Vec::new(),
        ineq,
        bounds,
    }
}

/// A random strictly convex problem of any shape: `n` variables, `me` equalities, `mi`
/// inequalities, optional box bounds. Feasible by construction around a random point `x0`
/// (at distance from the origin, so `x = 0` is usually infeasible).
pub(crate) fn random_shape(seed: u64, n: usize, me: usize, mi: usize, with_bounds: bool) -> Dense {
    let mut r = rng(seed);
    let g = random_spd(&mut r, n, n.max(2), 0.1);
    let c: Vec<f64> = (0..n).map(|_| unif(&mut r, -5.0, 5.0)).collect();
    let x0: Vec<f64> = (0..n).map(|_| unif(&mut r, -3.0, 3.0)).collect();
    let eq = (0..me)
        .map(|_| {
            let a: Vec<f64> = (0..n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
            let b = dotv(&a, &x0);
            (a, b)
        })
        .collect();
    let ineq = (0..mi)
        .map(|_| {
            let a: Vec<f64> = (0..n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
            let b = dotv(&a, &x0) - unif(&mut r, 0.0, 1.0);
            (a, b)
        })
        .collect();
    let bounds = with_bounds.then(|| {
        let l: Vec<f64> = x0
            .iter()
            .map(|v| {
                if r.random::<f64>() < 0.7 {
                    v - unif(&mut r, 0.0, 2.0)
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect();
        let u: Vec<f64> = x0
            .iter()
            .map(|v| {
                if r.random::<f64>() < 0.7 {
                    v + unif(&mut r, 0.0, 2.0)
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        (l, u)
    });
    Dense {
        n,
        g,
        c,
        eq,
        ineq,
        bounds,
    }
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
