//! The factorisation `J = L^-T Q`, `J'N = [R; 0]` (the crate docs, "Representation"): the
//! Cholesky set-up, the working set's columns added by a Householder reflection and removed by
//! Givens rotations, and the products with `J` every stage uses.

use super::*;
use crate::fixed::with_n;

impl Workspace {
    /// Thesis figure D.1, step 1: `G = L L'` (of `sG`, `s = obj_scale`) and `J = L^-T`, kept
    /// in `linv_t` with `G` in the cache; `Err` if `G` is not positive definite.
    pub(super) fn factorise_hessian(&mut self, pb: &Problem) -> Result<(), Status> {
        let n = self.n;
        self.cache.chol_ok = false;
        self.fac.obj_scale = objective_scale(&pb.hessian, n);
        let scaled = self.fac.obj_scale != 1.0;
        if scaled || n > 8 {
            self.fac.chol[..n * n].copy_from_slice(&pb.hessian);
            if scaled {
                self.fac.chol[..n * n]
                    .iter_mut()
                    .for_each(|v| *v *= self.fac.obj_scale);
            }
        }
        let res = if n <= 8 {
            let g = if scaled { &self.fac.chol } else { &pb.hessian };
            kernels::cholesky_inverse_small(g, &mut self.fac.linv_t, n, PIVOT_TINY)
        } else {
            let Some(mem) = self.fac.mem.as_mut() else {
                return Err(Status::NumericalBreakdown);
            };
            kernels::cholesky_inverse(
                &mut self.fac.chol,
                &mut self.fac.linv_t,
                n,
                PIVOT_TINY,
                &mut mem.0,
            )
        };
        if let Err(e) = res {
            return Err(Status::NotPositiveDefinite {
                pivot: e.pivot,
                value: e.value / self.fac.obj_scale,
            });
        }
        resize(&mut self.cache.g, n * n, 0.0);
        self.cache.g.copy_from_slice(&pb.hessian);
        self.cache.chol_ok = true;
        Ok(())
    }

    /// The starting working set at `J = L^-T`: the equalities, the fixed variables, then the
    /// warm start (dependent ids, ids already in, and bounds that are infinite in this
    /// problem skipped).
    pub(super) fn initial_working_set(
        &mut self,
        pb: &Problem,
        st: &Settings,
        warm: &[ConstraintId],
    ) {
        let (me, mi) = (self.me, self.mi);
        let dep = st.dependency_tolerance;
        self.reset_phase2();
        for k in 0..me {
            let _dependent = !self.try_add(pb, k, false, dep);
        }
        for idx in 0..self.cons.fix_idx.len() {
            let k = me + mi + self.cons.fix_idx[idx];
            let _dependent = !self.try_add(pb, k, false, dep);
        }
        for &id in warm {
            let mut k = self.index_of(id);
            if let ConstraintId::Upper(j) = id
                && self.cons.fixed[j]
            {
                k = self.index_of(ConstraintId::Lower(j));
            }
            // a bound that is infinite in this problem is no constraint: skip it
            let exists = match id {
                ConstraintId::Lower(j) => pb.lower[j].is_finite(),
                ConstraintId::Upper(j) => pb.upper[j].is_finite(),
                _ => true,
            };
            if exists && self.fac.pos[k].is_none() {
                let _dependent = !self.try_add(pb, k, false, dep);
            }
        }
    }

    /// `dk = J' a_k` in the current dimension `nd` (phase 1 adds the elastic component 1 for
    /// inequality-like constraints, and `a = e_s` for the elastic bound).
    pub(super) fn jt_normal(&mut self, pb: &Problem, k: usize, phase1: bool) {
        let (nd, ld, n) = (self.fac.nd, self.fac.ld, self.n);
        let kind = self.kind(k);
        let e = if matches!(kind, Kind::Elastic) {
            1.0
        } else if phase1 && !self.is_equality(k) {
            self.cons.elastic[k]
        } else {
            0.0
        };
        let (row, sign, var) = match kind {
            Kind::Eq(i) => (Some(&pb.eq_normals[i * n..i * n + n]), 0.0, 0),
            Kind::Ineq(i) => match pb.ineq_unit[i] {
                Some((var, a)) => (None, a, var),
                None => (Some(&pb.ineq_normals[i * n..i * n + n]), 0.0, 0),
            },
            Kind::Lo(j) => (None, 1.0, j),
            Kind::Up(j) => (None, -1.0, j),
            Kind::Elastic => (None, 0.0, 0),
        };
        let j = &self.fac.j;
        let dk = &mut self.it.dk[..nd];
        match row {
            Some(a) if phase1 => {
                for (c, out) in dk.iter_mut().enumerate() {
                    let col = &j[c * ld..c * ld + nd];
                    *out = dot(a, &col[..n]) + e * col[n];
                }
            }
            Some(a) if ld == n && nd == n => {
                with_n!(n, jt_times(j, a, dk), else {
                    for (c, out) in dk.iter_mut().enumerate() {
                        *out = dot(a, &j[c * ld..c * ld + n]);
                    }
                });
            }
            Some(a) => {
                for (c, out) in dk.iter_mut().enumerate() {
                    *out = dot(a, &j[c * ld..c * ld + n]);
                }
            }
            None if phase1 => {
                for (c, out) in dk.iter_mut().enumerate() {
                    *out = sign * j[c * ld + var] + e * j[c * ld + n];
                }
            }
            None => {
                for (c, out) in dk.iter_mut().enumerate() {
                    *out = sign * j[c * ld + var];
                }
            }
        }
    }

    /// Whether `dk` has a part outside the span of the working set.
    /// Also keeps `|d2|^2` (the part outside the span) for the add and the crash step.
    pub(super) fn independent(&mut self, tol: f64) -> bool {
        let nd = self.fac.nd;
        let tail: f64 = self.it.dk[self.fac.t..nd].iter().map(|v| v * v).sum();
        let head: f64 = self.it.dk[..self.fac.t].iter().map(|v| v * v).sum();
        self.fac.tail2 = tail;
        if !(tail + head).is_finite() {
            // |J'a|^2 overflows: no decision taken from here on can be trusted, and `run`
            // reports a breakdown, or solves again on rows scaled by powers of 2 (regression
            // test `a_row_of_1e300_beside_a_hessian_of_condition_1e11_is_solved`).
            self.out.overflow = true;
            return false;
        }
        tail > tol * tol * (tail + head) && tail > 0.0
    }

    /// `independent` for a constraint that blocks a step (`a'p < 0` beyond rounding): one whose
    /// part outside the span is below the dependency tolerance but above rounding
    /// (`DEPENDENT_ROUNDING`) is still added, so that a step never crosses the row that
    /// blocked it (regression test
    /// `a_blocking_row_that_looks_dependent_in_the_metric_of_g_is_not_crossed`).
    pub(super) fn blocking_independent(&mut self, tol: f64) -> bool {
        if self.independent(tol) {
            return true;
        }
        let tail = self.fac.tail2;
        let head: f64 = self.it.dk[..self.fac.t].iter().map(|v| v * v).sum();
        tail > DEPENDENT_ROUNDING * DEPENDENT_ROUNDING * (tail + head)
    }

    /// Adds constraint `k` with `dk = J'a_k` already computed and checked independent.
    pub(super) fn add_column(&mut self, k: usize) {
        self.add_column_with(k, false);
    }

    /// As `add_column`; `z_in_p`: `p` holds `z = J2 J2'a_k` (the crash's move).
    pub(super) fn add_column_with(&mut self, k: usize, z_in_p: bool) {
        let (nd, ld, t) = (self.fac.nd, self.fac.ld, self.fac.t);
        if nd > t + 1 {
            // One Householder reflection H = I - beta v v' on columns t..nd of J maps the tail
            // d2 of J'a_k to alpha e1: 4 nd (nd - t) flops and one square root, where the
            // nd - t - 1 Givens rotations of the same job cost 6 nd (nd - t) flops and as many
            // square roots (at n = 7 the two measured the same within noise; the reflection
            // is kept for larger n). J diag(I, H) still has J'GJ = I.
            let d2 = &mut self.it.dk[t..nd];
            let sigma = self.fac.tail2.sqrt(); // |d2|, from `independent`, which every add follows
            let alpha = if d2[0] >= 0.0 { -sigma } else { sigma };
            d2[0] -= alpha;
            let vtv = dot(d2, d2);
            if vtv > 0.0 && ld == nd && nd <= crate::fixed::MAX_N {
                let beta = 2.0 / vtv;
                let z = z_in_p.then_some((&self.it.p[..nd], alpha));
                let j = &mut self.fac.j;
                // (1 <= nd <= MAX_N: the dispatch always has a kernel)
                with_n!(nd, reflect(j, t, d2, beta, z), else {});
            } else if vtv > 0.0 {
                let beta = 2.0 / vtv;
                let w = &mut self.fac.hh[..nd];
                if z_in_p {
                    // w = J2 v = J2 d2 - alpha J[:, t] = z - alpha J[:, t]: the crash already
                    // has z = J2 d2 in p, which saves (nd - t) axpys
                    w.copy_from_slice(&self.it.p[..nd]);
                    axpy(-alpha, &self.fac.j[t * ld..t * ld + nd], w);
                } else {
                    w.fill(0.0);
                    for (c, &vc) in d2.iter().enumerate() {
                        let col = &self.fac.j[(t + c) * ld..(t + c) * ld + nd];
                        axpy(vc, col, w);
                    }
                }
                for (c, &vc) in d2.iter().enumerate() {
                    let col = &mut self.fac.j[(t + c) * ld..(t + c) * ld + nd];
                    axpy(-beta * vc, w, col);
                }
            }
            d2.fill(0.0);
            d2[0] = alpha;
        }
        self.fac.r[t * ld..t * ld + t + 1].copy_from_slice(&self.it.dk[..=t]);
        self.fac.w.push(k);
        self.fac.pos[k] = Some(t);
        self.fac.t = t + 1;
    }

    /// Computes `J'a_k`, checks independence and adds; `false` (nothing changed) if dependent.
    pub(super) fn try_add(&mut self, pb: &Problem, k: usize, phase1: bool, tol: f64) -> bool {
        self.jt_normal(pb, k, phase1);
        if self.independent(tol) {
            self.add_column(k);
            true
        } else {
            false
        }
    }

    /// Releases working-set position `q` and refreshes the released row's residual (in
    /// phase 1 a member's residual `a'x - b = -s` moves with `s` while it is not tracked).
    pub(super) fn release(&mut self, pb: &Problem, q: usize) {
        let k = self.fac.w[q];
        self.drop_at(q);
        let n = self.n;
        self.it.res[k] = self.normal_dot(pb, k, &self.it.x[..n]) - self.rhs(pb, k);
    }

    /// Releases the working-set entry at position `q`.
    pub(super) fn drop_at(&mut self, q: usize) {
        let (nd, ld, t) = (self.fac.nd, self.fac.ld, self.fac.t);
        let k = self.fac.w.remove(q);
        self.fac.pos[k] = None;
        for (i, &kk) in self.fac.w.iter().enumerate().skip(q) {
            self.fac.pos[kk] = Some(i);
        }
        // shift columns q+1..t of R left by one
        for c in q..t - 1 {
            let (dst, src) = two_cols(&mut self.fac.r, ld, c, c + 1);
            dst[..=c + 1].copy_from_slice(&src[..=c + 1]);
        }
        // restore the triangle: zero R[i+1][i] for i = q..t-2
        for i in q..t.saturating_sub(1) {
            let (a, b) = (self.fac.r[i * ld + i], self.fac.r[i * ld + i + 1]);
            let (cs, sn, rr) = givens(a, b);
            self.fac.r[i * ld + i] = rr;
            self.fac.r[i * ld + i + 1] = 0.0;
            for c in (i + 1)..(t - 1) {
                let (x, y) = (self.fac.r[c * ld + i], self.fac.r[c * ld + i + 1]);
                self.fac.r[c * ld + i] = cs * x + sn * y;
                self.fac.r[c * ld + i + 1] = cs * y - sn * x;
            }
            if sn != 0.0 {
                let (a, b) = two_cols(&mut self.fac.j, ld, i, i + 1);
                rotate(cs, sn, &mut a[..nd], &mut b[..nd]);
            }
        }
        self.fac.t = t - 1;
    }

    /// Resets the factorisation to `J = L^-T` (phase 2, dimension `n`) with an empty working set.
    pub(super) fn reset_phase2(&mut self) {
        let n = self.n;
        self.fac.nd = n;
        self.fac.ld = n;
        self.fac.t = 0;
        for &k in &self.fac.w {
            self.fac.pos[k] = None;
        }
        self.fac.w.clear();
        self.fac.j[..n * n].copy_from_slice(&self.fac.linv_t);
    }

    /// Resets to `J = I` in dimension `n + 1` (phase 1) with an empty working set.
    pub(super) fn reset_phase1(&mut self) {
        let n1 = self.n + 1;
        self.fac.nd = n1;
        self.fac.ld = n1;
        self.fac.t = 0;
        for &k in &self.fac.w {
            self.fac.pos[k] = None;
        }
        self.fac.w.clear();
        self.fac.j[..n1 * n1].fill(0.0);
        for i in 0..n1 {
            self.fac.j[i * n1 + i] = 1.0;
        }
    }
}
