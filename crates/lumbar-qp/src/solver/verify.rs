//! Every optimum is verified from fresh residuals before it is reported (the crate docs,
//! "The order of a solve", step 7): the members well conditioned, feasibility row by row, the
//! members active, and the multipliers' signs, stationarity and complementarity within
//! `KKT_VERIFY` of the scale of the data and of the answer (no absolute floors); iterative
//! refinement and a least-squares refit of the multipliers when that fails.

use super::*;

impl Workspace {
    /// Whether the optimum just found passes its verification (members well conditioned,
    /// feasible row by row, members active, `kkt_verified`, the working set's error bound
    /// `error_bounded`), after up to two steps of iterative refinement on its working set and
    /// a least-squares refit of the multipliers if it does not (regression test
    /// `a_vertex_of_fixed_variables_on_a_nearly_singular_hessian_is_refined`). A working set
    /// whose members are ill-conditioned is not refined: refinement keeps it.
    pub(super) fn feasible_or_refined(&mut self, pb: &Problem, st: &Settings) -> bool {
        if !self.members_well_conditioned(pb, st) {
            return false;
        }
        let ok = |ws: &mut Self| {
            ws.verified_feasible(pb, st)
                && ws.members_active(pb, st)
                && ws.kkt_verified(pb)
                && ws.error_bounded(pb)
        };
        if ok(self) {
            return true;
        }
        for _ in 0..2 {
            self.refine(pb, st);
            if !self.it.x[..self.n].iter().all(|v| v.is_finite()) {
                return false;
            }
            self.out.working_set.clear();
            self.clear_multipliers();
            self.it.lam_current = false;
            self.finish(pb, true);
            if ok(self) {
                return true;
            }
            if self.least_squares_multipliers(pb) {
                self.out.working_set.clear();
                self.clear_multipliers();
                self.finish(pb, true);
                if ok(self) {
                    return true;
                }
            }
        }
        false
    }

    /// The multipliers that fit `Gx + c = N lam` best, in the least-squares sense, on the
    /// members' own normals `N` (faer's column-pivoted QR; allocates, but only an optimum
    /// that failed its verification comes here): `R^-1 J1'g` goes through `J = L^-T Q`, whose
    /// rounding grows with G's condition, and the fit does not. Leaves `g` and `lam`
    /// current for `finish`; false (nothing changed) if there is nothing to fit or the fit is
    /// not finite.
    pub(super) fn least_squares_multipliers(&mut self, pb: &Problem) -> bool {
        use faer::linalg::solvers::SolveLstsq;
        let (n, t) = (self.n, self.fac.t);
        if t == 0 || t > n {
            return false;
        }
        self.gradient(pb);
        let mut e = vec![0.0; n];
        let normals = faer::Mat::<f64>::from_fn(n, t, |i, c| {
            e.fill(0.0);
            e[i] = 1.0;
            self.normal_dot(pb, self.fac.w[c], &e)
        });
        let g = faer::Mat::<f64>::from_fn(n, 1, |i, _| self.it.g[i]);
        let lam = normals.col_piv_qr().solve_lstsq(&g);
        if !(0..t).all(|c| lam[(c, 0)].is_finite()) {
            self.it.lam_current = false;
            return false;
        }
        for c in 0..t {
            self.it.lam[c] = lam[(c, 0)];
        }
        self.it.lam_current = true;
        true
    }

    /// Whether every member of the working set is active at `x` (residuals fresh) to the
    /// tolerance of `verified_feasible`: cancellation along large iterates can leave a member
    /// off its row (regression test `a_member_left_off_its_row_by_cancellation_is_refined`).
    pub(super) fn members_active(&self, pb: &Problem, st: &Settings) -> bool {
        self.active_at(pb, st, self.fac.w[..self.fac.t].iter().copied())
    }

    /// The scale of `x` for the tolerances: `|x|_inf`, the answer's size.
    pub(super) fn x_scale(&self, _pb: &Problem) -> f64 {
        norm_inf(&self.it.x[..self.n])
    }

    /// Whether the constraints `members` (internal indices) are active at `x`: `|a'x - b|`
    /// within `feasibility_tolerance (|b| + |a| X)` (`|a| = 1` for a bound, `X = x_scale`):
    /// `x` at the members' intersection carries rounding of the size of `X` in every
    /// component.
    pub(super) fn active_at(
        &self,
        pb: &Problem,
        st: &Settings,
        mut members: impl Iterator<Item = usize>,
    ) -> bool {
        let ftol = st.feasibility_tolerance;
        let xs = self.x_scale(pb);
        members.all(|k| {
            let r = self.it.res[k].abs();
            r <= ftol * self.rhs(pb, k).abs() + (ftol * xs) * self.cons.anorm[k] && r.is_finite()
        })
    }

    /// `sum_j |a_kj| s_j` for row `k`, with `s_j = |x_j|` where `x_j` sits exactly on one of
    /// its bounds (a bound of the working set, a fixed variable) and `s_j = X` (`x_scale`)
    /// elsewhere: the scale of the terms of `a'x`, of which its rounding and that of `x` are a
    /// fraction (an exact `x_j` carries no rounding of `|x|`). For a bound, `|x_j|`: its
    /// residual `x_j - l_j` is exact, and a large `|x|` elsewhere excuses nothing in it.
    pub(super) fn terms(&self, pb: &Problem, k: usize) -> f64 {
        let n = self.n;
        let x = &self.it.x[..n];
        let xs = self.x_scale(pb);
        let s = |j: usize| {
            if x[j] == pb.lower[j] || x[j] == pb.upper[j] {
                x[j].abs()
            } else {
                xs
            }
        };
        let row = |a: &[f64]| {
            a.iter()
                .enumerate()
                .map(|(j, a)| a.abs() * s(j))
                .sum::<f64>()
        };
        match self.kind(k) {
            Kind::Eq(i) => row(&pb.eq_normals[i * n..i * n + n]),
            Kind::Ineq(i) => row(&pb.ineq_normals[i * n..i * n + n]),
            // a bound's residual x_j - l_j is exact: measured at x_j's own size
            Kind::Lo(j) | Kind::Up(j) => x[j].abs(),
            Kind::Elastic => 0.0,
        }
    }

    /// Whether `violation` (of constraint `k`, in the units of its row) is within
    /// `feasibility_tolerance (|b| + terms)` (`terms`): relative to the scale of the data and
    /// of the answer, with no absolute floor, and an `x_j` held exactly on its bound counted
    /// at its own size, so that a large `|x|` excuses nothing in a row of such variables
    /// (regression tests `an_infeasible_bound_beside_x_of_1e12_is_not_optimal`: `x2` fixed,
    /// `x3 <= -4.7e-10` and a row asking `x3 >= -1.6e-10` beside `x0` of 1.3e12;
    /// `an_infeasible_problem_with_an_equality_of_1e148_is_not_optimal`).
    pub(super) fn within_tolerance(
        &self,
        pb: &Problem,
        st: &Settings,
        k: usize,
        violation: f64,
    ) -> bool {
        let ftol = st.feasibility_tolerance;
        let b = self.rhs(pb, k).abs();
        // a scale past f64's range certifies nothing: a residual that overflowed to -inf
        // would pass an infinite tolerance (regression test
        // `a_row_of_1e300_whose_value_overflows_at_the_answer_is_not_misreported`)
        let tol = ftol * (b + self.terms(pb, k));
        violation <= ftol * b || (tol.is_finite() && violation <= tol)
    }

    /// Whether the multipliers' signs, stationarity and complementarity (`finish`'s `kkt`,
    /// from fresh residuals; `kkt_residuals` leaves the gradient of the Lagrangian in `p`,
    /// and it is recomputed here from `G`, `c` and the multipliers in the problem's units)
    /// are within `KKT_VERIFY` of the scale of the data and of the answer, component by
    /// component and with no absolute floor (a problem scaled by 1e-12 is verified as the
    /// same problem at 1; regression test `a_hessian_beyond_the_band_goes_to_the_general_solver`):
    ///
    /// * component `j` of the Lagrangian's gradient has the scale
    ///   `s_j = |c_j| + sum_k |G_jk| s_k + sum_i |l_i a_ij|` (`s_k` as in `terms`: `|x_k|` on
    ///   a bound, `X = x_scale` elsewhere; the members' terms), and its
    ///   residual must be within `KKT_VERIFY s_j`, so that a large `c_j` held by its own row
    ///   excuses nothing in the other components (regression test
    ///   `a_linear_term_of_1e300_held_by_a_row_is_not_a_wrong_optimum`);
    /// * a negative multiplier of an inequality or bound: `-l_i |a_ij|` within `KKT_VERIFY s_j`
    ///   for every `j` (releasing it would change the gradient by rounding only);
    /// * complementarity: `|l_i (a_i'x - b_i)|` within `KKT_VERIFY max_i |l_i| (|b_i| + |a_i| X)`
    ///   (`X = x_scale`).
    pub(super) fn kkt_verified(&mut self, pb: &Problem) -> bool {
        let n = self.n;
        let xmax = self.x_scale(pb);
        // s_j in hh: |c_j| + sum_k |G_jk x_k| (G symmetric: column j), then the members' terms
        // (x_k at its own size where it sits exactly on a bound, X elsewhere, as `terms`)
        let x = &self.it.x[..n];
        let size = |k: usize| {
            if x[k] == pb.lower[k] || x[k] == pb.upper[k] {
                x[k].abs()
            } else {
                xmax
            }
        };
        // the gradient of the Lagrangian afresh in dk, in the problem's units (a gradient
        // scaled with G by a power of 4 and back can lose a subnormal component)
        for j in 0..n {
            let col = &pb.hessian[j * n..j * n + n];
            let gx: f64 = col.iter().enumerate().map(|(k, g)| g.abs() * size(k)).sum();
            self.fac.hh[j] = pb.linear[j].abs() + gx;
            self.it.dk[j] = pb.linear[j] + dot(col, x);
        }
        let mut cscale = 0.0_f64;
        for &id in &self.out.working_set {
            let (l, row, b, anorm) = self.member(pb, id);
            let signed = l;
            let l = l.abs();
            match row {
                Some(a) => {
                    for (s, a) in self.fac.hh[..n].iter_mut().zip(a) {
                        *s += l * a.abs();
                    }
                    axpy(-signed, a, &mut self.it.dk[..n]);
                }
                None => {
                    let j = bound_variable(id);
                    self.fac.hh[j] += l;
                    // a lower bound's normal is e_j, an upper bound's -e_j
                    match id {
                        ConstraintId::Upper(_) => self.it.dk[j] += signed,
                        _ => self.it.dk[j] -= signed,
                    }
                }
            }
            cscale = cscale.max(l * (b.abs() + anorm * xmax));
        }
        let scale = &self.fac.hh[..n];
        // (an infinite scale, as in `within_tolerance`, certifies nothing)
        let stationary = (0..n).all(|j| {
            let s = KKT_VERIFY * scale[j];
            s.is_finite() && self.it.p[j].abs() <= s && self.it.dk[j].abs() <= s
        });
        let signs = self.out.working_set.iter().all(|&id| {
            let (l, row, _, _) = self.member(pb, id);
            if l >= 0.0 || matches!(id, ConstraintId::Equality(_)) {
                return true;
            }
            match row {
                Some(a) => a
                    .iter()
                    .zip(scale)
                    .all(|(a, s)| -l * a.abs() <= KKT_VERIFY * s),
                None => -l <= KKT_VERIFY * scale[bound_variable(id)],
            }
        });
        stationary && signs && self.out.kkt.complementarity <= KKT_VERIFY * cscale
    }

    /// Whether the error of `x` that the residuals of the working set's Kuhn-Tucker system
    /// allow is within `KKT_VERIFY / 2` of `|x|_inf` (`Residuals::certifies`), from phase
    /// 2's factorisation (`kkt_verified` first: it leaves the scales in `hh` and the
    /// Lagrangian's gradient afresh in `dk`). With `sG = L L'` (`s = obj_scale`), `J = L^-T Q`
    /// and `J'N = [R; 0]`, the error is `J1 R^-T r_p + s J2 J2' r_s` for the members'
    /// residuals `r_p` and the stationarity residual `r_s` on the free variables. `J` is
    /// trusted only while `n eps |sG|_1 |J|_F^2`, a bound on `|J'(sG)J - I|`, is below 0.1
    /// (a `G` of condition 1e13 or more fails it; regression test
    /// `a_hessian_with_a_pivot_of_3e_13_is_declined`); with every variable held by a
    /// member bound the answer is exact and needs no `J`.
    pub(super) fn error_bounded(&mut self, pb: &Problem) -> bool {
        let (n, t, ld) = (self.n, self.fac.t, self.fac.ld);
        if t > n || ld != n {
            return false;
        }
        // the free variables: those no member bound (or fixed variable) holds; a held
        // variable's entries of the stationarity residual and its scale (`dk`, `hh`: scratch
        // of `kkt_verified`) go to that bound's multiplier and leave x as it is
        let (mut rp, mut tp, mut rows, mut free) = (0.0_f64, 0.0_f64, 0, n);
        for i in 0..t {
            let k = self.fac.w[i];
            match self.kind(k) {
                Kind::Lo(j) | Kind::Up(j) => {
                    self.it.dk[j] = 0.0;
                    self.fac.hh[j] = 0.0;
                    free -= 1;
                }
                Kind::Eq(_) | Kind::Ineq(_) => {
                    rp = rp.max(self.it.res[k].abs());
                    tp = tp.max(self.rhs(pb, k).abs() + self.terms(pb, k));
                    rows += 1;
                }
                Kind::Elastic => return false,
            }
        }
        if free == 0 {
            return true; // every variable on its bound, exactly
        }
        let s = self.fac.obj_scale;
        let (mut j1, mut j2) = (0.0, 0.0);
        for c in 0..n {
            let col = &self.fac.j[c * ld..c * ld + n];
            let sq = dot(col, col);
            if c < t { j1 += sq } else { j2 += sq }
        }
        // |sG|_1 >= |sG|_2 (G is symmetric)
        let g1 = (0..n)
            .map(|c| {
                pb.hessian[c * n..c * n + n]
                    .iter()
                    .map(|v| v.abs())
                    .sum::<f64>()
            })
            .fold(0.0_f64, f64::max);
        let trusted = (n as f64) * f64::EPSILON * (s * g1) * (j1 + j2) <= 0.1;
        if !trusted {
            return false; // (NaN too)
        }
        // |R^-1|_F^2, column k of R^-1 from R y = e_k (scratch: `chol`, unread after the set-up)
        let mut rinv = 0.0;
        {
            let (r, y) = (&self.fac.r, &mut self.fac.chol[..t]);
            for k in 0..t {
                y[k] = 1.0 / r[k * ld + k];
                let mut sum = y[k] * y[k];
                for i in (0..k).rev() {
                    let mut acc = 0.0;
                    for jj in i + 1..=k {
                        acc += r[jj * ld + i] * y[jj];
                    }
                    y[i] = -acc / r[i * ld + i];
                    sum += y[i] * y[i];
                }
                rinv += sum;
            }
        }
        // the stationarity residual's scale on the free variables, with |x_k| itself:
        // |c_j| + sum_k |G_jk x_k| + sum_i |l_i a_ij|
        let mut scale = 0.0_f64;
        for j in (0..n).filter(|&j| self.it.dk[j] != 0.0 || self.fac.hh[j] != 0.0) {
            let col = &pb.hessian[j * n..j * n + n];
            let mut h = pb.linear[j].abs()
                + col
                    .iter()
                    .zip(&self.it.x[..n])
                    .map(|(g, x)| (g * x).abs())
                    .sum::<f64>();
            for &id in &self.out.working_set {
                if let (l, Some(a), _, _) = self.member(pb, id) {
                    h += (l * a[j]).abs();
                }
            }
            scale = scale.max(h);
        }
        let residuals = Residuals {
            terms: n + t + 2,
            free,
            stationarity: norm_inf(&self.it.dk[..n]),
            stationarity_scale: scale,
            rows,
            members: rp,
            member_scale: tp,
        };
        let cond = Cond {
            null: s * j2,
            range: (j1 * rinv).sqrt(),
        };
        residuals.certifies(cond, norm_inf(&self.it.x[..n]))
    }

    /// A member's multiplier, its row (`None` for a bound), right-hand side and the norm of
    /// its normal, all of `pb` (after a solve on scaled rows, `cons.anorm` holds the scaled
    /// rows' norms, not `pb`'s).
    fn member<'a>(&self, pb: &'a Problem, id: ConstraintId) -> (f64, Option<&'a [f64]>, f64, f64) {
        let n = self.n;
        match id {
            ConstraintId::Equality(e) => (
                self.out.mult_eq[e],
                Some(&pb.eq_normals[e * n..e * n + n]),
                pb.eq_rhs[e],
                pb.eq_norms[e],
            ),
            ConstraintId::Inequality(i) => (
                self.out.mult_ineq[i],
                Some(&pb.ineq_normals[i * n..i * n + n]),
                pb.ineq_lower[i],
                pb.ineq_norms[i],
            ),
            ConstraintId::Lower(j) => (self.out.mult_lo[j], None, pb.lower[j], 1.0),
            ConstraintId::Upper(j) => (self.out.mult_up[j], None, pb.upper[j], 1.0),
        }
    }

    /// Whether the members' normals, each scaled to unit length, are well enough conditioned
    /// for their intersection to be computed in f64: `|R^-1|_1 <= 1 / dependency_tolerance`
    /// for the triangular factor `R` of their QR factorisation (Householder, in x-space; at
    /// most `n x n`, on the Cholesky scratch `chol`, which nothing reads after the set-up).
    /// `|R^-1|_1` bounds the condition of the normals from below within a factor `sqrt(t)`,
    /// and the point where they meet carries rounding amplified by it: past `1e11` the
    /// answer's error is not below the verification's tolerance, and the optimum cannot be
    /// certified (regression tests
    /// `an_infeasible_problem_with_nearly_parallel_equalities_is_not_optimal`: two equalities
    /// parallel to 1e-7 and a bound exactly in their span; `a_row_parallel_to_an_equality_to_5e_13_is_not_certified`).
    pub(super) fn members_well_conditioned(&mut self, pb: &Problem, st: &Settings) -> bool {
        let (n, t) = (self.n, self.fac.t);
        if t == 0 {
            return true;
        }
        if t > n || self.fac.ld != n {
            return false;
        }
        let mut chol = std::mem::take(&mut self.fac.chol);
        let ok = self.conditioned_on(pb, st, &mut chol[..n * t]);
        self.fac.chol = chol;
        ok
    }

    /// `members_well_conditioned` with the scratch `a` (`n x t`) handed over.
    fn conditioned_on(&mut self, pb: &Problem, st: &Settings, a: &mut [f64]) -> bool {
        let (n, t) = (self.n, self.fac.t);
        for c in 0..t {
            let col = &mut a[c * n..c * n + n];
            col.fill(0.0);
            match self.kind(self.fac.w[c]) {
                Kind::Eq(i) => col.copy_from_slice(&pb.eq_normals[i * n..i * n + n]),
                Kind::Ineq(i) => col.copy_from_slice(&pb.ineq_normals[i * n..i * n + n]),
                Kind::Lo(j) => col[j] = 1.0,
                Kind::Up(j) => col[j] = -1.0,
                Kind::Elastic => return false,
            }
            let big = norm_inf(col);
            if !(big > 0.0 && big.is_finite()) {
                return false;
            }
            col.iter_mut().for_each(|v| *v /= big);
            let norm = dot(col, col).sqrt();
            col.iter_mut().for_each(|v| *v /= norm);
        }
        // Householder QR in place: R's column c in a[c n..c n + c + 1]
        for c in 0..t {
            let (done, rest) = a.split_at_mut((c + 1) * n);
            let v = &mut done[c * n + c..c * n + n];
            let sigma = dot(v, v).sqrt();
            if sigma.is_nan() || sigma <= 0.0 {
                return false;
            }
            let alpha = if v[0] >= 0.0 { -sigma } else { sigma };
            v[0] -= alpha;
            let vtv = dot(v, v);
            if vtv > 0.0 {
                let beta = 2.0 / vtv;
                for later in rest.chunks_exact_mut(n) {
                    let tail = &mut later[c..];
                    let f = beta * dot(v, tail);
                    axpy(-f, v, tail);
                }
            }
            v[0] = alpha;
        }
        // |R^-1|_1: the largest column sum of |R^-1|, column k from R y = e_k
        let y = &mut self.it.dk[..t];
        let mut worst = 0.0_f64;
        for k in 0..t {
            y[k] = 1.0 / a[k * n + k];
            let mut sum = y[k].abs();
            for i in (0..k).rev() {
                let mut s = 0.0;
                for j in i + 1..=k {
                    s += a[j * n + i] * y[j];
                }
                y[i] = -s / a[i * n + i];
                sum += y[i].abs();
            }
            worst = worst.max(sum);
        }
        worst.is_finite() && worst * st.dependency_tolerance <= 1.0
    }

    /// One step of iterative refinement of `x` on the working set (phase 2's factorisation):
    /// `x += J1 R^-T (b_W - N'x)`, the least G-norm correction that makes the members active,
    /// then `x -= J2 J2' (Gx + c)`, the Newton step to the minimiser on their intersection (it
    /// leaves `N'x` as it is), cut where it would cross a constraint off the working set
    /// (phase 2's ratio test), so that refinement never leaves a feasible point infeasible
    /// (regression test `a_vertex_of_fixed_variables_on_a_nearly_singular_hessian_is_refined`).
    pub(super) fn refine(&mut self, pb: &Problem, st: &Settings) {
        let (n, t, ld) = (self.n, self.fac.t, self.fac.ld);
        for i in 0..t {
            let k = self.fac.w[i];
            let r = self.rhs(pb, k) - self.normal_dot(pb, k, &self.it.x[..n]);
            let s = dot(&self.fac.r[i * ld..i * ld + i], &self.it.lam[..i]);
            self.it.lam[i] = (r - s) / self.fac.r[i * ld + i];
        }
        for c in 0..t {
            let coef = self.it.lam[c];
            axpy(coef, &self.fac.j[c * ld..c * ld + n], &mut self.it.x[..n]);
        }
        if self.gradient_in_j(pb).is_none() {
            return;
        }
        // d = J'g in units of sigma (Gx + c): the full step is obj_scale / sigma of -J2 d
        let full = self.fac.obj_scale / self.it.gsig;
        self.it.p[..n].fill(0.0);
        self.add_j2_times_d(-1.0, false);
        self.residuals(pb);
        self.clear_skips();
        let (alpha_max, _) = self.ratio_test(pb, false, false, full, st.feasibility_tolerance);
        let alpha = alpha_max.min(full);
        axpy(alpha, &self.it.p[..n], &mut self.it.x[..n]);
    }

    /// Whether the current `x` (residuals fresh, as `finish` leaves them) satisfies every
    /// constraint to `feasibility_tolerance (|b| + sum_j |a_j| s_j)` (`within_tolerance`):
    /// relative to the scale of the data and of the answer, with no absolute floor.
    pub(super) fn verified_feasible(&self, pb: &Problem, st: &Settings) -> bool {
        let (n, me, mi) = (self.n, self.me, self.mi);
        // (a constraint that holds needs no scale: the common case costs one comparison)
        let ok = |k: usize, violation: f64| {
            violation <= 0.0 || self.within_tolerance(pb, st, k, violation)
        };
        (0..me).all(|k| ok(k, self.it.res[k].abs()))
            && (me..me + mi).all(|k| ok(k, -self.it.res[k]))
            && self.cons.fix_idx.iter().all(|&j| {
                let k = me + mi + j;
                ok(k, self.it.res[k].abs())
            })
            && self
                .cons
                .lo_idx
                .iter()
                .all(|&j| ok(me + mi + j, -self.it.res[me + mi + j]))
            && self
                .cons
                .up_idx
                .iter()
                .all(|&j| ok(me + mi + n + j, -self.it.res[me + mi + n + j]))
    }

    /// A numerical breakdown: no point, no multipliers, the factorisation not reused.
    pub(super) fn broke_down(&mut self, pb: &Problem) -> Status {
        self.cache.factor_ok = false;
        self.it.x.fill(0.0);
        self.out.objective = pb.constant;
        self.out.kkt = Kkt::default();
        self.out.working_set.clear();
        self.out.conflicting.clear();
        self.clear_multipliers();
        Status::NumericalBreakdown
    }

    /// Every multiplier to zero.
    pub(super) fn clear_multipliers(&mut self) {
        for v in [
            &mut self.out.mult_eq,
            &mut self.out.mult_ineq,
            &mut self.out.mult_lo,
            &mut self.out.mult_up,
        ] {
            v.fill(0.0);
        }
    }
}

/// Bounds on the two maps of a working set's Kuhn-Tucker system that take its residuals to
/// the error of `x`, from the factorisation that solved it: `null` on
/// `|Z (Z'GZ)^-1 Z'|_2` (`Z` an orthonormal basis of the members' null space, on the free
/// variables), which takes the stationarity residual there; `range` on the map that takes the
/// members' own residuals.
#[derive(Clone, Copy, Debug)]
pub(super) struct Cond {
    pub(super) null: f64,
    pub(super) range: f64,
}

/// The residuals of an answer on its working set, by their largest entries: the stationarity
/// residual on the `free` variables (those no member bound holds) and its scale there (`|c_j|
/// + sum_k |G_jk| |x_k| + sum_i |l_i a_ij|`, or a bound on it), the residuals of the member
/// `rows` and their scales (`|b| + sum_j |a_j| |x_j|`, or a bound on it), and the number of
/// `terms` of each (at most `n + t`).
pub(super) struct Residuals {
    pub(super) terms: usize,
    pub(super) free: usize,
    pub(super) stationarity: f64,
    pub(super) stationarity_scale: f64,
    pub(super) rows: usize,
    pub(super) members: f64,
    pub(super) member_scale: f64,
}

impl Residuals {
    /// Whether the answer at `|x|_inf = xs` is certified: the error that its residuals
    /// allow, `null |r_s|_2 + range |r_p|_2` (with `|v|_2 <= sqrt(len) |v|_inf`), within
    /// `KKT_VERIFY / 2` of `xs`. Residuals within the verification's tolerances can still
    /// leave `x` far from the minimiser on its working set when that system is ill
    /// conditioned: normals within 6e-10 of dependence beside a reduced Hessian of condition
    /// 2e3 left an answer 3.6e-4 of `|x|` from the optimum with a stationarity residual of
    /// 1.4e-7 of its scale (regression test
    /// `a_row_6e_10_from_the_span_of_two_bounds_beside_a_nearly_singular_block_is_not_misreported`).
    /// Each residual is taken with its own rounding, `terms` times half f64's epsilon of its
    /// scale (the sum of its terms' magnitudes) plus as many spacings of the subnormal grid,
    /// unless its scale is 0 (all its terms exactly 0, so that it is exact): residuals
    /// computed as exactly 0 at |x| = 4.5e-17 beside an exact optimum at 0 allow no
    /// certificate (regression test `an_optimum_at_0_computed_as_4e_17_is_not_certified`),
    /// nor does an answer of 1e-321, with no relative accuracy of 1e-6 (regression test
    /// `a_subnormal_optimum_is_not_certified_below_f64s_grid`).
    pub(super) fn certifies(&self, cond: Cond, xs: f64) -> bool {
        let grid = self.terms as f64 * f64::from_bits(1);
        let unit = self.terms as f64 * (0.5 * f64::EPSILON);
        let term = |map: f64, len: usize, r: f64, scale: f64| {
            let r = if scale > 0.0 {
                r + unit * scale + grid
            } else {
                r
            };
            // (a zero residual allows no error, whatever the bound on its map)
            if r == 0.0 {
                0.0
            } else {
                map * (len as f64).sqrt() * r
            }
        };
        let bound = term(
            cond.null,
            self.free,
            self.stationarity,
            self.stationarity_scale,
        ) + term(cond.range, self.rows, self.members, self.member_scale);
        bound <= 0.5 * KKT_VERIFY * xs
    }
}

/// The variable of a bound's id.
fn bound_variable(id: ConstraintId) -> usize {
    match id {
        ConstraintId::Lower(j) | ConstraintId::Upper(j) => j,
        ConstraintId::Equality(i) | ConstraintId::Inequality(i) => i,
    }
}
