//! The small path's cold solve: the dual active-set method of Goldfarb and Idnani (1983) on
//! `J = L^-T Q` and `R` (`J'N = [R; 0]`), from the unconstrained minimiser.

use super::*;
use crate::fixed::reflect;

/// `J = L^-T Q` by columns and `R` by columns (the upper triangle of the first `q`).
pub(super) struct Factors<const N: usize> {
    j: [[f64; N]; N],
    r: [[f64; N]; N],
}

impl<const N: usize> Small<'_, N> {
    /// `J'a_k`.
    fn jt_normal(&self, f: &Factors<N>, k: usize) -> [f64; N] {
        let mut d = [0.0; N];
        match self.con(k) {
            Con::Row(i) => {
                let a = self.row(i);
                for (dc, col) in d.iter_mut().zip(&f.j) {
                    *dc = dot_n(col, a);
                }
            }
            Con::Lo(jv) => d.iter_mut().zip(&f.j).for_each(|(dc, col)| *dc = col[jv]),
            Con::Up(jv) => d.iter_mut().zip(&f.j).for_each(|(dc, col)| *dc = -col[jv]),
        }
        d
    }

    /// The dual method from the unconstrained minimiser; `Some(iterations)` at an optimum,
    /// `None` if `G` is not positive definite, the constraints conflict or the iteration cap
    /// (`4 (m + n) + 20`, or the settings' if smaller) is reached.
    pub(super) fn cold(&mut self, st: &Settings) -> Option<usize> {
        let pb = self.pb;
        let mut f = Factors {
            j: [[0.0; N]; N],
            r: [[0.0; N]; N],
        };
        kernels::cholesky_inverse_small(&pb.hessian, f.j.as_flattened_mut(), N, SMALL_PIVOT)
            .ok()?;
        // x = -J J'c
        let c = self.linear;
        let mut w = [0.0; N];
        for (wc, col) in w.iter_mut().zip(&f.j) {
            *wc = dot_n(col, c);
        }
        self.x = [0.0; N];
        for (wc, col) in w.iter().zip(&f.j) {
            for i in 0..N {
                self.x[i] -= wc * col[i];
            }
        }
        let cap = st.max_iterations.min(4 * (self.mi + 3 * N) + 20);
        let mut iterations = 0;
        while let Some(p) = self.most_violated() {
            self.u[self.q] = 0.0;
            loop {
                iterations += 1;
                if iterations > cap {
                    return None;
                }
                if self.step_towards(&mut f, p, st.dependency_tolerance)? {
                    break;
                }
            }
        }
        // the bounds of the final working set's Kuhn-Tucker system: `|J2|_F^2` (`J2'GJ2 = I`,
        // so `|Z (Z'GZ)^-1 Z'|_2 = |J2|_2^2`) and `|J1|_F |R^-1|_F` (the range map `J1 R^-T`)
        let (mut j1, mut j2) = (0.0, 0.0);
        for (c, col) in f.j.iter().enumerate() {
            let sq = dot_n(col, col);
            if c < self.q {
                j1 += sq;
            } else {
                j2 += sq;
            }
        }
        let trace: f64 = (0..N).map(|j| pb.hessian[j * N + j]).sum();
        let rinv = super::report::upper_inverse_sq(&f.r, self.q);
        self.cond = super::report::trusted(N, trace, j1 + j2, j2, (j1 * rinv).sqrt());
        Some(iterations)
    }

    /// One step towards making `p` active: `Some(true)` when `p` was added, `Some(false)`
    /// when a member was released on the way (its multiplier reached 0), `None` if `p` is
    /// dependent on the members and no member can be released (the constraints conflict).
    fn step_towards(
        &mut self,
        f: &mut Factors<N>,
        p: usize,
        dependency_tolerance: f64,
    ) -> Option<bool> {
        let q = self.q;
        let d = self.jt_normal(f, p);
        // dual direction r = R^-1 d1 (back substitution)
        let mut r = [0.0; N];
        for c in (0..q).rev() {
            let mut s = d[c];
            for k in c + 1..q {
                s -= f.r[k][c] * r[k];
            }
            r[c] = s / f.r[c][c];
        }
        // the partial step: the first member whose multiplier reaches 0
        let mut t1 = f64::INFINITY;
        let mut drop = None;
        for c in 0..q {
            if r[c] > 0.0 {
                let t = self.u[c] / r[c];
                if t < t1 {
                    (t1, drop) = (t, Some(c));
                }
            }
        }
        let d2sq: f64 = d[q..].iter().map(|v| v * v).sum();
        let dsq: f64 = d2sq + d[..q].iter().map(|v| v * v).sum::<f64>();
        let dependent = d2sq <= dependency_tolerance * dependency_tolerance * dsq;
        let t2 = if dependent {
            f64::INFINITY
        } else {
            -self.slack(p, &self.x) / d2sq
        };
        let t = t1.min(t2);
        if !t.is_finite() {
            return None;
        }
        // the primal direction z = J2 d2 (zero for a dependent p)
        let mut z = [0.0; N];
        if !dependent {
            for c in q..N {
                let dc = d[c];
                for i in 0..N {
                    z[i] += dc * f.j[c][i];
                }
            }
            for i in 0..N {
                self.x[i] += t * z[i];
            }
        }
        for c in 0..q {
            self.u[c] -= t * r[c];
        }
        self.u[q] += t;
        if t2 <= t1 {
            self.add(f, p, d, &z, d2sq);
            Some(true)
        } else {
            self.release(f, drop?);
            Some(false)
        }
    }

    /// Adds `p` (with `d = J'a_p`, `z = J2 d2`, `d2sq = |d2|^2`): one Householder reflection
    /// of `J`'s last `N - q` columns maps `d`'s tail `d2` onto `alpha e1` (as the general
    /// solver's `add_column`), which keeps `J'GJ = I` and `J'N = [R; 0]`.
    fn add(&mut self, f: &mut Factors<N>, p: usize, mut d: [f64; N], z: &[f64; N], d2sq: f64) {
        let q = self.q;
        if q + 1 < N {
            let sigma = d2sq.sqrt();
            let alpha = if d[q] >= 0.0 { -sigma } else { sigma };
            // the Householder vector is d's tail d2 with alpha taken from its first entry, in
            // place (v[q..]: no copy)
            let mut v = d;
            v[q] -= alpha;
            let vtv: f64 = v[q..].iter().map(|e| e * e).sum();
            if vtv > 0.0 {
                reflect::<N>(
                    f.j.as_flattened_mut(),
                    q,
                    &v[q..],
                    2.0 / vtv,
                    Some((z, alpha)),
                );
            }
            d[q] = alpha;
        }
        // (the whole column, a copy of fixed size: the entries below the diagonal are never
        // read, by the back substitutions or by the rotations of a release)
        f.r[q] = d;
        self.act[q] = p;
        self.mask |= 1 << p;
        self.q += 1;
    }

    /// Releases the member at position `l`: its column leaves `R` (and its multiplier the
    /// list, the candidate's `u[q]` moving down with the others), Givens rotations restore the
    /// triangle, and the same rotations of `J`'s columns keep `J'N = [R; 0]`.
    fn release(&mut self, f: &mut Factors<N>, l: usize) {
        let q = self.q;
        self.mask &= !(1 << self.act[l]);
        for c in l..q - 1 {
            self.act[c] = self.act[c + 1];
            f.r[c] = f.r[c + 1];
        }
        for c in l..q {
            self.u[c] = self.u[c + 1];
        }
        self.q = q - 1;
        for c in l..self.q {
            let (cs, sn, rr) = givens(f.r[c][c], f.r[c][c + 1]);
            if sn == 0.0 {
                continue;
            }
            f.r[c][c] = rr;
            f.r[c][c + 1] = 0.0;
            for col in &mut f.r[c + 1..self.q] {
                let (a, b) = (col[c], col[c + 1]);
                col[c] = cs * a + sn * b;
                col[c + 1] = cs * b - sn * a;
            }
            let (lo, hi) = f.j.split_at_mut(c + 1);
            rotate(cs, sn, &mut lo[c], &mut hi[0]);
        }
    }
}
