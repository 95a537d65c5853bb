//! The small path's answer written to the workspace and verified: the general solver's checks
//! (`verify`: feasibility row by row, the members active, the multipliers' signs,
//! stationarity and complementarity relative to the scale of the data and of the answer,
//! and the error bound of the working set's Kuhn-Tucker system) on arrays of compile-time
//! size, in one pass over `G` for the scales and one for the gradient.

use super::*;
use crate::kernels::max_of;

impl<const N: usize> Small<'_, N> {
    /// Writes `x`, the residuals, the multipliers, the working set, the objective and `kkt`
    /// to `ws` (as `finish` has them) and says whether they pass the verification. `p = Gx +
    /// c - N'l` is computed once: on the small path `G` and the rows are not scaled, so the
    /// Lagrangian's gradient of the report is the one `kkt_verified` recomputes.
    pub(super) fn report(&self, ws: &mut Workspace, st: &Settings) -> bool {
        let pb = self.pb;
        let (mi, q) = (self.mi, self.q);
        let x = &self.x;
        let xs = norm_inf(x);
        let ftol = st.feasibility_tolerance;
        ws.it.x[..N].copy_from_slice(x);
        // the residuals, as `Workspace::residuals` computes them, and the largest violation
        let mut primal = 0.0_f64;
        for (i, (a, b)) in self.rows.iter().zip(&pb.ineq_lower).enumerate() {
            let r = dot_n(a, x) - b;
            ws.it.res[i] = r;
            primal = max_of(primal, -r);
        }
        // (an infinite bound is no constraint: no residual)
        for j in 0..N {
            if self.lower[j].is_finite() {
                let r = x[j] - self.lower[j];
                ws.it.res[mi + j] = r;
                primal = max_of(primal, -r);
            }
            if self.upper[j].is_finite() {
                let r = self.upper[j] - x[j];
                ws.it.res[mi + N + j] = r;
                primal = max_of(primal, -r);
            }
        }
        // (a point that violates nothing needs no scale: the common case)
        let feasible = primal <= 0.0 || {
            ws.constraint_lists_small(pb);
            ws.verified_feasible(pb, st)
        };

        let g = self.grad.unwrap_or_else(|| {
            let mut g = [0.0; N];
            hessian_times_plus::<N>(&pb.hessian, x, self.linear, &mut g);
            g
        });
        ws.it.g[..N].copy_from_slice(&g);
        // (`objective_from_gradient` on arrays of N: the same sums, bit for bit)
        ws.out.objective = 0.5 * dot_n(x, &g) + 0.5 * dot_n(x, self.linear) + pb.constant;
        // s_k = |x_k| where x_k sits exactly on a bound, X elsewhere (`Workspace::terms`), and
        // the scale h_j = |c_j| + sum_k |G_jk| s_k, summed over k in order; `G` is symmetric
        // exactly (`Problem::new`), so row j is column j, read contiguously
        let mut size = [xs; N];
        let mut xa = [0.0; N];
        for j in 0..N {
            if x[j] == self.lower[j] || x[j] == self.upper[j] {
                size[j] = x[j].abs();
            }
            xa[j] = x[j].abs();
        }
        // (and h2 with |x_k| itself: the scale of the rounding of p, for the error bound).
        // Each h_j is summed over k in order; the entries j and j + 1 side by side in pairs
        // (column k holds G_kj = G_jk), so that the pairs are the machine's vector registers
        let (mut acc, mut acc2) = ([[0.0_f64; 2]; MAX_N / 2], [[0.0_f64; 2]; MAX_N / 2]);
        for (k, col) in pb.hessian[..N * N].as_chunks::<N>().0.iter().enumerate() {
            let (sk, xk) = (size[k], xa[k]);
            for (pair, (a, a2)) in acc.iter_mut().zip(&mut acc2).enumerate() {
                let j = 2 * pair;
                if j < N {
                    let g0 = col[j].abs();
                    let g1 = if j + 1 < N { col[j + 1].abs() } else { 0.0 };
                    a[0] += g0 * sk;
                    a[1] += g1 * sk;
                    a2[0] += g0 * xk;
                    a2[1] += g1 * xk;
                }
            }
        }
        let (mut h, mut h2) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            h[j] = self.linear[j].abs() + acc[j / 2][j % 2];
            h2[j] = self.linear[j].abs() + acc2[j / 2][j % 2];
        }
        // the members: p = g - N'l, their terms of h, the scale of complementarity, and
        // whether each is active (`active_at`)
        let mut p = g;
        let (mut dual, mut comp, mut cscale) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut active = true;
        let mut held = [false; N];
        let (mut member_residual, mut member_scale, mut member_rows) = (0.0_f64, 0.0_f64, 0);
        for c in 0..q {
            let (k, l) = (self.act[c], self.u[c]);
            let r = ws.it.res[k];
            dual = max_of(dual, -l);
            comp = max_of(comp, (l * r).abs());
            let la = l.abs();
            match self.con(k) {
                Con::Row(i) => {
                    let a = self.row(i);
                    let mut terms = 0.0;
                    for j in 0..N {
                        p[j] += -l * a[j];
                        h[j] += la * a[j].abs();
                        h2[j] += la * a[j].abs();
                        terms += (a[j] * x[j]).abs();
                    }
                    let (b, norm) = (pb.ineq_lower[i], pb.ineq_norms[i]);
                    cscale = cscale.max(la * (b.abs() + norm * xs));
                    active &= r.abs() <= ftol * b.abs() + (ftol * xs) * norm && r.is_finite();
                    member_residual = member_residual.max(r.abs());
                    member_scale = member_scale.max(b.abs() + terms);
                    member_rows += 1;
                    ws.out.mult_ineq[i] = l;
                    ws.out.working_set.push(ConstraintId::Inequality(i));
                }
                Con::Lo(j) => {
                    p[j] += 0.0 - l;
                    h[j] += la;
                    cscale = cscale.max(la * (self.lower[j].abs() + xs));
                    held[j] = true;
                    ws.out.mult_lo[j] = l;
                    ws.out.working_set.push(ConstraintId::Lower(j));
                }
                Con::Up(j) => {
                    p[j] += l - 0.0;
                    h[j] += la;
                    cscale = cscale.max(la * (self.upper[j].abs() + xs));
                    held[j] = true;
                    ws.out.mult_up[j] = l;
                    ws.out.working_set.push(ConstraintId::Upper(j));
                }
            }
        }
        ws.out.kkt = Kkt {
            primal,
            dual,
            complementarity: comp,
            stationarity: norm_inf(&p),
        };
        // (an infinite scale certifies nothing: `Workspace::within_tolerance`)
        let stationary = (0..N).all(|j| p[j].abs() <= KKT_VERIFY * h[j] && h[j] < f64::INFINITY);
        // a negative multiplier only as rounding: -l |a_j| within KKT_VERIFY h_j for every j
        let signs = (0..q).all(|c| {
            let l = self.u[c];
            l >= 0.0
                || match self.con(self.act[c]) {
                    Con::Row(i) => {
                        (self.row(i).iter().zip(&h)).all(|(a, s)| -l * a.abs() <= KKT_VERIFY * s)
                    }
                    Con::Lo(j) | Con::Up(j) => -l <= KKT_VERIFY * h[j],
                }
        });
        let (mut stationarity_free, mut scale_free, mut free) = (0.0_f64, 0.0_f64, 0);
        for j in (0..N).filter(|&j| !held[j]) {
            stationarity_free = max_of(stationarity_free, p[j].abs());
            scale_free = max_of(scale_free, h2[j]);
            free += 1;
        }
        let residuals = Residuals {
            terms: N + q + 2,
            free,
            stationarity: stationarity_free,
            stationarity_scale: scale_free,
            rows: member_rows,
            members: member_residual,
            member_scale,
        };
        // (an objective beyond f64 is the general solver's breakdown to report)
        ws.out.objective.is_finite()
            && feasible
            && active
            && stationary
            && signs
            && comp <= KKT_VERIFY * cscale
            && (free == 0 || residuals.certifies(self.cond, xs))
    }
}

/// `|L^-1|_F^2` for the lower triangular factor of `cholesky_in_place` (`l[column][row]`,
/// the leading `n x n` block), column `k` of `L^-1` from `L y = e_k`.
pub(super) fn lower_inverse_sq<const N: usize>(l: &[[f64; N]; N], n: usize) -> f64 {
    let mut y = [0.0; N];
    let mut total = 0.0;
    for k in 0..n {
        y[k] = 1.0 / l[k][k];
        let mut sum = y[k] * y[k];
        for i in k + 1..n {
            let mut s = 0.0;
            for p in k..i {
                s += l[p][i] * y[p];
            }
            y[i] = -s / l[i][i];
            sum += y[i] * y[i];
        }
        total += sum;
    }
    total
}

/// `|R^-1|_F^2` for the upper triangular `R` of the leading `q` columns (`r[column][row]`),
/// column `k` of `R^-1` from `R y = e_k`.
pub(super) fn upper_inverse_sq<const N: usize>(r: &[[f64; N]; N], q: usize) -> f64 {
    let mut y = [0.0; N];
    let mut total = 0.0;
    for k in 0..q {
        y[k] = 1.0 / r[k][k];
        let mut sum = y[k] * y[k];
        for i in (0..k).rev() {
            let mut s = 0.0;
            for jj in i + 1..=k {
                s += r[jj][i] * y[jj];
            }
            y[i] = -s / r[i][i];
            sum += y[i] * y[i];
        }
        total += sum;
    }
    total
}

/// `Cond` from `|Z (Z'GZ)^-1 Z'|`'s bound `null` and the range map's `range`, or infinite
/// (nothing certified but an answer with every variable on a bound) when the factor that
/// gave them is not trusted: `n eps trace(G) null_all > 0.1` (`error_bounded`, with
/// `null_all` the squared Frobenius norm of the whole inverse factor).
pub(super) fn trusted(n: usize, trace: f64, all: f64, null: f64, range: f64) -> Cond {
    if (n as f64) * f64::EPSILON * trace * all <= 0.1 {
        Cond { null, range }
    } else {
        Cond {
            null: f64::INFINITY,
            range: f64::INFINITY,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `L = [[2, 0], [1, 1]]` has `L^-1 = [[1/2, 0], [-1/2, 1]]` and `R = L'` has
    /// `R^-1 = [[1/2, -1/2], [0, 1]]`: both of squared Frobenius norm 1/4 + 1/4 + 1 = 3/2
    /// (worked by hand); a leading block of one column is `[[2]]`, of norm 1/4.
    #[test]
    fn the_inverse_factors_norms_are_those_worked_by_hand() {
        let l = [[2.0, 1.0], [0.0, 1.0]]; // l[column][row]
        let r = [[2.0, 0.0], [1.0, 1.0]]; // r[column][row]
        assert_eq!(lower_inverse_sq(&l, 2), 1.5);
        assert_eq!(upper_inverse_sq(&r, 2), 1.5);
        assert_eq!(lower_inverse_sq(&l, 1), 0.25);
        assert_eq!(upper_inverse_sq(&r, 1), 0.25);
    }
}
