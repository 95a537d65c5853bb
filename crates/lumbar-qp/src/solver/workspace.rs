//! The solver's state between and during solves, in four groups: the factorisation
//! ([`Factor`]), the iterate and its vectors ([`Iterate`]), the constraints as this problem
//! has them ([`Constraints`]), what is kept for the next solve ([`Cache`]) and the results
//! ([`Report`]); and the internal numbering of the constraints.

use super::*;

/// faer's scratch memory for the large-n Cholesky (`MemBuffer` has no `Debug`).
pub(super) struct Scratch(pub(super) MemBuffer);

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
}

/// The internal numbering: constraint `k` of `m = me + mi + 2n + 1` is an equality row
/// (`k < me`), an inequality row, a lower bound, an upper bound, or the elastic bound of
/// phase 1 (`k = m - 1`), all in `a_k'x >= b_k` form.
#[derive(Debug, Default)]
pub(super) struct Workspace {
    /// Variables of the current problem.
    pub(super) n: usize,
    /// Equality rows.
    pub(super) me: usize,
    /// Inequality rows.
    pub(super) mi: usize,
    /// Internal constraints: me + mi + 2n, plus the elastic bound s >= 0.
    pub(super) m: usize,
    pub(super) fac: Factor,
    pub(super) it: Iterate,
    pub(super) cons: Constraints,
    pub(super) cache: Cache,
    pub(super) out: Report,
}

/// `J` (`nd x nd`, leading dimension `ld`: `n` in phase 2, `n + 1` in phase 1) and `R`
/// (`t x t` upper triangular) with `J'GJ = I` and `J'N = [R; 0]` for the normals `N` of the
/// working set `w` (crate docs, "Representation").
#[derive(Debug, Default)]
pub(super) struct Factor {
    pub(super) nd: usize,
    /// Members of the working set.
    pub(super) t: usize,
    pub(super) ld: usize,
    pub(super) j: Vec<f64>,
    pub(super) r: Vec<f64>,
    /// `L^-T` of the last Cholesky factorisation (`J` at an empty working set in phase 2).
    pub(super) linv_t: Vec<f64>,
    /// Scratch for the Cholesky factor.
    pub(super) chol: Vec<f64>,
    pub(super) mem: Option<Scratch>,
    pub(super) mem_dim: usize,
    /// The working set, internal indices in the order of `R`'s columns.
    pub(super) w: Vec<usize>,
    /// Phase 1's inequality-like members, handed to phase 2.
    pub(super) w_save: Vec<usize>,
    /// `pos[k]`: the column of constraint `k` in `R`, `None` off the working set.
    pub(super) pos: Vec<Option<usize>>,
    /// Householder scratch.
    pub(super) hh: Vec<f64>,
    /// `|d2|^2` of the last `independent` check.
    pub(super) tail2: f64,
    /// The objective's scale `s`, a power of 4: the solver factorises `sG` and works with
    /// `s (Gx + c)`, so that `J = (sL)^-T` stays far from overflow whatever the scale of G
    /// (1 unless G's largest diagonal entry is outside [2^-40, 2^40]). x is unchanged, the
    /// multipliers come out times `s`.
    pub(super) obj_scale: f64,
}

/// The iterate and the vectors computed from it.
#[derive(Debug, Default)]
pub(super) struct Iterate {
    /// `x` (with the elastic variable `s` at `x[n]` in phase 1).
    pub(super) x: Vec<f64>,
    /// `g = sigma (Gx + c)`.
    pub(super) g: Vec<f64>,
    /// `d = J'g`.
    pub(super) d: Vec<f64>,
    /// `J'a_k` of the constraint being added.
    pub(super) dk: Vec<f64>,
    /// The step.
    pub(super) p: Vec<f64>,
    /// Multipliers by working-set position.
    pub(super) lam: Vec<f64>,
    /// Residuals `a_k'x - b_k` by internal index.
    pub(super) res: Vec<f64>,
    /// `a_k'p` by internal index.
    pub(super) ap: Vec<f64>,
    /// The least violated point the crash saw (where phase 1 starts).
    pub(super) x_save: Vec<f64>,
    /// Constraints skipped by the ratio test for this step (dependent on the working set).
    pub(super) skip: Vec<bool>,
    /// The scale of `g` as `gradient` left it: `g = sigma (Gx + c)`, `sigma = obj_scale` but
    /// for a gradient that `obj_scale` would overflow. Multipliers from it are `sigma` times
    /// the true ones, and the full step of phase 2 is `obj_scale / sigma` times `-J2 J2'g`.
    pub(super) gsig: f64,
    /// `d` was formed from `g` without its entries at the working set's bounds (`jt_vec`).
    pub(super) masked: bool,
    /// `g`, `d` and `lam` are those of the current `x` and working set.
    pub(super) lam_current: bool,
}

/// The constraints as this problem has them.
#[derive(Debug, Default)]
pub(super) struct Constraints {
    /// `|a_k|` by internal index (1 for bounds).
    pub(super) anorm: Vec<f64>,
    /// The coefficient `e_k` of the elastic variable in phase 1's `a_k'x + e_k s >= b_k`:
    /// `|a_k|` for a row (1 for a zero row), 1 for a bound, so that `s` is a distance in
    /// x-space, whatever the scale of the rows. Set when phase 1 starts (`phase1`), from
    /// `anorm`; read only in phase 1.
    pub(super) elastic: Vec<f64>,
    /// Variables with `lower == upper`.
    pub(super) fixed: Vec<bool>,
    /// Finite, non-fixed lower bounds / upper bounds; fixed variables.
    pub(super) lo_idx: Vec<usize>,
    pub(super) up_idx: Vec<usize>,
    pub(super) fix_idx: Vec<usize>,
}

/// What a solve keeps for the next one (`prepare` decides what is still valid).
#[derive(Debug, Default)]
pub(super) struct Cache {
    /// `G`, the equality and the inequality normals of the last solve.
    pub(super) g: Vec<f64>,
    pub(super) eq: Vec<f64>,
    pub(super) ineq: Vec<f64>,
    /// `linv_t` is the factor of `g`.
    pub(super) chol_ok: bool,
    /// `J`, `R` and the working set are those of the last optimum.
    pub(super) factor_ok: bool,
}

/// The results of the last solve.
#[derive(Debug, Default)]
pub(super) struct Report {
    pub(super) status: Option<Status>,
    pub(super) iterations: usize,
    pub(super) objective: f64,
    pub(super) kkt: Kkt,
    pub(super) mult_eq: Vec<f64>,
    pub(super) mult_ineq: Vec<f64>,
    pub(super) mult_lo: Vec<f64>,
    pub(super) mult_up: Vec<f64>,
    pub(super) working_set: Vec<ConstraintId>,
    pub(super) conflicting: Vec<ConstraintId>,
    /// The working set a verification restart starts from.
    pub(super) restart: Vec<ConstraintId>,
    /// Whether `finish` reported multipliers (phase 2's factorisation was current).
    pub(super) multipliers_reported: bool,
    /// A dependency test of this solve overflowed.
    pub(super) overflow: bool,
    /// The small path answered the last solve.
    pub(super) small: bool,
}

/// What `prepare` found still valid from the last solve.
pub(super) struct Kept {
    /// `G` is the last solve's: `linv_t` is its factor.
    pub(super) hessian: bool,
    /// The rows, the fixed variables and the warm start are the last solve's, which ended
    /// optimal: `J`, `R` and the working set are kept.
    pub(super) factor: bool,
}

impl Workspace {
    /// Sizes every buffer for `pb`'s shape; a solve of a problem no larger than the largest
    /// seen allocates nothing.
    pub(super) fn size_for(&mut self, pb: &Problem) {
        let (n, me, mi) = (pb.n(), pb.n_equalities(), pb.n_inequalities());
        let m = me + mi + 2 * n + 1;
        let n1 = n + 1;
        if (n, me, mi) == (self.n, self.me, self.mi) && self.fac.pos.len() == m {
            // every size below is a function of (n, me, mi), set by the last call
            return;
        }
        self.cache.chol_ok = false;
        self.cache.factor_ok = false;
        self.n = n;
        self.me = me;
        self.mi = mi;
        self.m = m;
        resize(&mut self.fac.j, n1 * n1, 0.0);
        resize(&mut self.fac.r, n1 * n1, 0.0);
        resize(&mut self.fac.linv_t, n * n, 0.0);
        resize(&mut self.fac.chol, n * n, 0.0);
        if self.fac.mem.is_none() || n > self.fac.mem_dim {
            let mut mem = MemBuffer::new(kernels::cholesky_scratch(n));
            if n >= kernels::FAER_MIN_DIM {
                // faer's matrix products allocate a thread-local packing buffer (4 MiB) on
                // first use: run the set-up once on the identity so that solves never do.
                self.fac.chol.fill(0.0);
                for i in 0..n {
                    self.fac.chol[i * n + i] = 1.0;
                }
                let _identity_is_definite = kernels::cholesky_inverse(
                    &mut self.fac.chol,
                    &mut self.fac.linv_t,
                    n,
                    PIVOT_TINY,
                    &mut mem,
                );
            }
            self.fac.mem = Some(Scratch(mem));
            self.fac.mem_dim = n;
        }
        if self.fac.w.capacity() < n1 {
            self.fac.w = Vec::with_capacity(n1);
            self.fac.w_save = Vec::with_capacity(n1);
        }
        resize(&mut self.fac.pos, m, None);
        resize(&mut self.cons.fixed, n, false);
        for v in [
            &mut self.it.x,
            &mut self.it.x_save,
            &mut self.fac.hh,
            &mut self.it.g,
            &mut self.it.d,
            &mut self.it.dk,
            &mut self.it.p,
            &mut self.it.lam,
        ] {
            resize(v, n1, 0.0);
        }
        for v in [
            &mut self.it.res,
            &mut self.it.ap,
            &mut self.cons.anorm,
            &mut self.cons.elastic,
        ] {
            resize(v, m, 0.0);
        }
        resize(&mut self.it.skip, m, false);
        for v in [
            &mut self.cons.lo_idx,
            &mut self.cons.up_idx,
            &mut self.cons.fix_idx,
        ] {
            if v.capacity() < n {
                *v = Vec::with_capacity(n);
            }
        }
        if self.cache.g.capacity() < n * n {
            self.cache.g = Vec::with_capacity(n * n);
        }
        if self.cache.eq.capacity() < n * me {
            self.cache.eq = Vec::with_capacity(n * me);
        }
        if self.cache.ineq.capacity() < n * mi {
            self.cache.ineq = Vec::with_capacity(n * mi);
        }
        resize(&mut self.out.mult_eq, me, 0.0);
        resize(&mut self.out.mult_ineq, mi, 0.0);
        resize(&mut self.out.mult_lo, n, 0.0);
        resize(&mut self.out.mult_up, n, 0.0);
        if self.out.working_set.capacity() < n1 {
            self.out.working_set = Vec::with_capacity(n1);
        }
        if self.out.conflicting.capacity() < n1 + me {
            self.out.conflicting = Vec::with_capacity(n1 + me);
        }
        if self.out.restart.capacity() < n1 {
            self.out.restart = Vec::with_capacity(n1);
        }
    }

    /// Sizes the workspace for `pb`, decides what the last solve left that is still valid
    /// (`Kept`), and clears the results and the constraint lists for this solve.
    pub(super) fn prepare(&mut self, pb: &Problem, warm: &[ConstraintId]) -> Kept {
        let (n, me, mi) = (pb.n(), pb.n_equalities(), pb.n_inequalities());
        // What can be kept from the last solve: L^-T if G is the same (compared entry by entry,
        // ~n^2 comparisons against ~n^3/2 flops of set-up), and the whole factorisation of the
        // working set if the rows and the fixed variables are the same too and the warm start
        // is the last working set: the common case along a sweep of c and b.
        let same_shape = self.n == n
            && self.me == me
            && self.mi == mi
            && self.fac.pos.len() == me + mi + 2 * n + 1;
        let same_g = same_shape && self.cache.chol_ok && self.cache.g == pb.hessian;
        let same_rows =
            same_g && self.cache.eq == pb.eq_normals && self.cache.ineq == pb.ineq_normals;
        let same_fixed =
            same_shape && (0..n).all(|j| self.cons.fixed[j] == (pb.lower[j] == pb.upper[j]));
        let keep_factor = same_rows
            && same_fixed
            && self.cache.factor_ok
            && self.fac.ld == n
            && warm == self.out.working_set.as_slice();
        self.cache.factor_ok = false;
        self.it.lam_current = false;
        if !keep_factor {
            for &k in &self.fac.w {
                if let Some(p) = self.fac.pos.get_mut(k) {
                    *p = None;
                }
            }
            self.fac.w.clear();
            self.fac.t = 0;
        }
        self.size_for(pb);
        self.out.iterations = 0;
        self.out.working_set.clear();
        self.out.conflicting.clear();
        self.out.mult_eq.fill(0.0);
        self.out.mult_ineq.fill(0.0);
        self.out.mult_lo.fill(0.0);
        self.out.mult_up.fill(0.0);
        self.it.x.fill(0.0);
        self.out.objective = pb.constant;
        self.out.kkt = Kkt::default();
        self.cons.lo_idx.clear();
        self.cons.up_idx.clear();
        self.cons.fix_idx.clear();
        for j in 0..n {
            let fixed = pb.lower[j] == pb.upper[j];
            self.cons.fixed[j] = fixed;
            if fixed {
                self.cons.fix_idx.push(j);
            } else {
                if pb.lower[j].is_finite() {
                    self.cons.lo_idx.push(j);
                }
                if pb.upper[j].is_finite() {
                    self.cons.up_idx.push(j);
                }
            }
        }
        if !same_rows {
            self.cons.anorm[..me].copy_from_slice(&pb.eq_norms);
            self.cons.anorm[me..me + mi].copy_from_slice(&pb.ineq_norms);
            self.cons.anorm[me + mi..].fill(1.0);
            resize(&mut self.cache.eq, pb.eq_normals.len(), 0.0);
            self.cache.eq.copy_from_slice(&pb.eq_normals);
            resize(&mut self.cache.ineq, pb.ineq_normals.len(), 0.0);
            self.cache.ineq.copy_from_slice(&pb.ineq_normals);
        }
        Kept {
            hessian: same_g,
            factor: keep_factor,
        }
    }

    /// `prepare` for the small path, which keeps nothing from the last solve and leaves the
    /// factorisation alone: sizes and the results cleared. The constraint lists are left as
    /// they are (the small path reads the bounds from the problem) until
    /// [`Workspace::constraint_lists_small`] sets them for the checks that read them; `chol_ok`
    /// false makes the general solver's next `prepare` set them and the row norms afresh.
    pub(super) fn prepare_small(&mut self, pb: &Problem) {
        self.size_for(pb);
        self.cache.chol_ok = false;
        self.cache.factor_ok = false;
        self.it.lam_current = false;
        self.out.iterations = 0;
        self.out.working_set.clear();
        self.out.conflicting.clear();
        self.out.mult_ineq.fill(0.0);
        self.out.mult_lo.fill(0.0);
        self.out.mult_up.fill(0.0);
        self.out.kkt = Kkt::default();
    }

    /// The constraint lists and row norms of a small-path problem (no fixed variable), as
    /// `prepare` sets them: for `verified_feasible`, the one check of the small path that reads
    /// them.
    pub(super) fn constraint_lists_small(&mut self, pb: &Problem) {
        let (n, mi) = (pb.n(), pb.n_inequalities());
        self.cons.lo_idx.clear();
        self.cons.up_idx.clear();
        self.cons.fix_idx.clear();
        for j in 0..n {
            self.cons.fixed[j] = false;
            if pb.lower[j].is_finite() {
                self.cons.lo_idx.push(j);
            }
            if pb.upper[j].is_finite() {
                self.cons.up_idx.push(j);
            }
        }
        self.cons.anorm[..mi].copy_from_slice(&pb.ineq_norms);
        self.cons.anorm[mi..].fill(1.0);
    }

    #[inline]
    pub(super) fn kind(&self, k: usize) -> Kind {
        let (me, mi, n) = (self.me, self.mi, self.n);
        if k < me {
            Kind::Eq(k)
        } else if k < me + mi {
            Kind::Ineq(k - me)
        } else if k < me + mi + n {
            Kind::Lo(k - me - mi)
        } else if k < me + mi + 2 * n {
            Kind::Up(k - me - mi - n)
        } else {
            Kind::Elastic
        }
    }

    /// The problem's name for internal constraint `k`; `None` for the elastic bound of
    /// phase 1, which never leaves the solver.
    pub(super) fn id(&self, k: usize) -> Option<ConstraintId> {
        match self.kind(k) {
            Kind::Eq(i) => Some(ConstraintId::Equality(i)),
            Kind::Ineq(i) => Some(ConstraintId::Inequality(i)),
            Kind::Lo(j) => Some(ConstraintId::Lower(j)),
            Kind::Up(j) => Some(ConstraintId::Upper(j)),
            Kind::Elastic => None,
        }
    }

    pub(super) fn index_of(&self, id: ConstraintId) -> usize {
        let (me, mi, n) = (self.me, self.mi, self.n);
        match id {
            ConstraintId::Equality(i) => i,
            ConstraintId::Inequality(i) => me + i,
            ConstraintId::Lower(j) => me + mi + j,
            ConstraintId::Upper(j) => me + mi + n + j,
        }
    }

    /// Equality-like: never released, sign-free multiplier.
    #[inline]
    pub(super) fn is_equality(&self, k: usize) -> bool {
        match self.kind(k) {
            Kind::Eq(_) => true,
            Kind::Lo(j) => self.cons.fixed[j],
            _ => false,
        }
    }

    /// Right-hand side of constraint `k` in `a'x >= b` form.
    #[inline]
    pub(super) fn rhs(&self, pb: &Problem, k: usize) -> f64 {
        match self.kind(k) {
            Kind::Eq(i) => pb.eq_rhs[i],
            Kind::Ineq(i) => pb.ineq_lower[i],
            Kind::Lo(j) => pb.lower[j],
            Kind::Up(j) => -pb.upper[j],
            Kind::Elastic => 0.0,
        }
    }

    /// `a_k . v` for an `n`-vector `v` (the elastic component is not included).
    #[inline]
    pub(super) fn normal_dot(&self, pb: &Problem, k: usize, v: &[f64]) -> f64 {
        match self.kind(k) {
            Kind::Eq(i) => dot(&pb.eq_normals[i * self.n..i * self.n + self.n], v),
            Kind::Ineq(i) => dot(&pb.ineq_normals[i * self.n..i * self.n + self.n], v),
            Kind::Lo(j) => v[j],
            Kind::Up(j) => -v[j],
            Kind::Elastic => 0.0,
        }
    }

    /// Residuals `a_k'x - b_k` of every existing constraint, from scratch (by family: rows
    /// are contiguous slices, bounds are single entries).
    pub(super) fn residuals(&mut self, pb: &Problem) {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let x = &self.it.x[..n];
        for (i, a) in pb.eq_normals.chunks_exact(n).enumerate() {
            self.it.res[i] = dot(a, x) - pb.eq_rhs[i];
        }
        let rows = &mut self.it.res[me..me + mi];
        kernels::matvec_by_col(&pb.ineq_by_var, x, rows);
        for (r, b) in rows.iter_mut().zip(&pb.ineq_lower) {
            *r -= b;
        }
        for &j in &self.cons.lo_idx {
            self.it.res[me + mi + j] = x[j] - pb.lower[j];
        }
        for &j in &self.cons.up_idx {
            self.it.res[me + mi + n + j] = pb.upper[j] - x[j];
        }
        for &j in &self.cons.fix_idx {
            self.it.res[me + mi + j] = x[j] - pb.lower[j];
        }
    }
}
