//! The small path's warm check: the minimiser on the warm start's working set from the
//! reduced system of its free variables.

use super::*;

impl<const N: usize> Small<'_, N> {
    /// The minimiser on the warm start's working set, from the reduced system of its free
    /// variables `F` (the members' bounds fix the others at `x_B`): with `G_FF = L L'`,
    /// `w = L^-1 (c_F + G_FB x_B)` and `V = L^-1 A_F'` for the member rows, the multipliers
    /// solve `V'V l = b - A_B x_B + V'w` and `x_F = L^-T (V l - w)`; a bound's multiplier is
    /// its entry of `Gx + c - A'l`. True, with the members and multipliers set, if that point
    /// is feasible (to rounding, as `most_violated` counts) and no multiplier is negative
    /// beyond `optimality_tolerance` (as phase 2 releases): then it is the optimum.
    pub(super) fn warm(&mut self, st: &Settings, warm: &[ConstraintId]) -> bool {
        let pb = self.pb;
        let mi = self.mi;
        let mut bound = [false; N];
        let mut xb = [0.0; N];
        let mut rows = [0usize; N];
        // for each member, its row's place in `rows` (rows) or its variable (bounds)
        let mut slot = [0usize; N];
        let mut nr = 0;
        self.q = 0;
        self.mask = 0;
        for &id in warm {
            let k = match id {
                ConstraintId::Inequality(i) => i,
                ConstraintId::Lower(j) if pb.lower[j].is_finite() => mi + j,
                ConstraintId::Upper(j) if pb.upper[j].is_finite() => mi + N + j,
                _ => continue, // an infinite bound is not a constraint of this problem
            };
            if self.mask >> k & 1 == 1 {
                continue;
            }
            if self.q == N {
                return false;
            }
            match self.con(k) {
                Con::Row(i) => {
                    rows[nr] = i;
                    slot[self.q] = nr;
                    nr += 1;
                }
                Con::Lo(j) | Con::Up(j) => {
                    if bound[j] {
                        return false;
                    }
                    bound[j] = true;
                    xb[j] = if k < mi + N {
                        self.lower[j]
                    } else {
                        self.upper[j]
                    };
                    slot[self.q] = j;
                }
            }
            self.act[self.q] = k;
            self.mask |= 1 << k;
            self.q += 1;
        }
        // the free variables and the held ones, as lists
        let (mut free, mut held) = ([0usize; N], [0usize; N]);
        let (mut nf, mut nb) = (0, 0);
        for j in 0..N {
            if bound[j] {
                held[nb] = j;
                nb += 1;
            } else {
                free[nf] = j;
                nf += 1;
            }
        }
        let held = &held[..nb];
        // the held variables not at 0, whose terms G_FB x_B and A_B x_B are not zero (the
        // model's bounds K >= 0 hold at 0)
        let mut moved = [0usize; N];
        let mut nm = 0;
        for &j in held {
            if xb[j] != 0.0 {
                moved[nm] = j;
                nm += 1;
            }
        }
        let moved = &moved[..nm];
        if nr > nf {
            return false;
        }
        let g = &pb.hessian[..N * N];
        let cols = &g.as_chunks::<N>().0[..N];
        // l[column][row]: G_FF, then its Cholesky factor; h = c_F + G_FB x_B
        let mut l = [[0.0; N]; N];
        let mut w = [0.0; N];
        for a in 0..nf {
            let fa = free[a];
            w[a] = self.linear[fa];
            for &j in moved {
                w[a] += cols[j][fa] * xb[j];
            }
            for b in 0..nf {
                l[b][a] = cols[free[b]][fa];
            }
        }
        if !cholesky_in_place(&mut l, nf, SMALL_PIVOT) {
            return false;
        }
        forward(&l, nf, &mut w);
        let mut v = [[0.0; N]; N];
        let mut lam = [0.0; N];
        for (rr, &i) in rows[..nr].iter().enumerate() {
            let a = self.row(i);
            let mut b = pb.ineq_lower[i];
            for &j in moved {
                b -= a[j] * xb[j];
            }
            for (vb, &fb) in v[rr].iter_mut().zip(&free[..nf]) {
                *vb = a[fb];
            }
            forward(&l, nf, &mut v[rr]);
            lam[rr] = b + dot(&v[rr][..nf], &w[..nf]);
        }
        // S = V'V (s[column][row]), factorised; a member row dependent on the others (in the
        // metric of G_FF) fails the dependency test
        let mut s = [[0.0; N]; N];
        for a in 0..nr {
            for b in 0..nr {
                s[b][a] = dot(&v[a][..nf], &v[b][..nf]);
            }
        }
        let tol = st.dependency_tolerance * st.dependency_tolerance;
        if !cholesky_in_place(&mut s, nr, tol) {
            return false;
        }
        forward(&s, nr, &mut lam);
        backward(&s, nr, &mut lam);
        // x_F = L^-T (V l - w)
        let mut y = [0.0; N];
        for b in 0..nf {
            y[b] = -w[b];
            for rr in 0..nr {
                y[b] += lam[rr] * v[rr][b];
            }
        }
        backward(&l, nf, &mut y);
        self.x = xb;
        for (b, &fb) in free[..nf].iter().enumerate() {
            self.x[fb] = y[b];
        }
        let mut grad = [0.0; N];
        hessian_times_plus::<N>(g, &self.x, self.linear, &mut grad);
        // (Gx + c at the final x: the report's gradient)
        self.grad = Some(grad);
        let gmax = norm_inf(&grad);
        for rr in 0..nr {
            let a = self.row(rows[rr]);
            for &j in held {
                grad[j] -= lam[rr] * a[j];
            }
        }
        for c in 0..self.q {
            let k = self.act[c];
            let (u, norm) = match self.con(k) {
                Con::Row(i) => (lam[slot[c]], pb.ineq_norms[i]),
                Con::Lo(_) => (grad[slot[c]], 1.0),
                Con::Up(_) => (-grad[slot[c]], 1.0),
            };
            if u < -st.optimality_tolerance * gmax / norm {
                return false;
            }
            self.u[c] = u;
        }
        if self.most_violated().is_some() {
            return false;
        }
        // the bounds of the working set's Kuhn-Tucker system on the free variables: the error
        // of x_F is L^-T ((I - V S^-1 V') L^-1 r_s + V S^-1 r_p), so `|L^-1|_F^2` bounds the
        // map of the stationarity residual and `|L^-1|_F |L_S^-1|_F` that of the rows'
        // (`|V S^-1|_2 = |L_S^-1|_2`)
        let null = super::report::lower_inverse_sq(&l, nf);
        let range = (null * super::report::lower_inverse_sq(&s, nr)).sqrt();
        let mut trace = 0.0;
        for &j in &free[..nf] {
            trace += cols[j][j];
        }
        self.cond = super::report::trusted(N, trace, null, null, range);
        true
    }
}

/// `A = L L'` in place for the leading `n x n` block (`a[column][row]`, the lower triangle read
/// and written); false if a pivot is not above `tiny` times its diagonal entry (or not finite).
fn cholesky_in_place<const N: usize>(a: &mut [[f64; N]; N], n: usize, tiny: f64) -> bool {
    for k in 0..n {
        let diag = a[k][k];
        for p in 0..k {
            let lkp = a[p][k];
            for i in k..n {
                a[k][i] -= lkp * a[p][i];
            }
        }
        let d = a[k][k];
        if !(d.is_finite() && d > tiny * diag) {
            return false;
        }
        let s = d.sqrt();
        a[k][k] = s;
        for i in k + 1..n {
            a[k][i] /= s;
        }
    }
    true
}

/// `v = L^-1 v` for the factor of `cholesky_in_place`.
fn forward<const N: usize>(l: &[[f64; N]; N], n: usize, v: &mut [f64; N]) {
    for i in 0..n {
        let mut s = v[i];
        for p in 0..i {
            s -= l[p][i] * v[p];
        }
        v[i] = s / l[i][i];
    }
}

/// `v = L^-T v` for the factor of `cholesky_in_place`.
fn backward<const N: usize>(l: &[[f64; N]; N], n: usize, v: &mut [f64; N]) {
    for i in (0..n).rev() {
        let mut s = v[i];
        for p in i + 1..n {
            s -= l[i][p] * v[p];
        }
        v[i] = s / l[i][i];
    }
}
