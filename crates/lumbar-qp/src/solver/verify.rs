//! Every optimum is verified from fresh residuals before it is reported (the crate docs,
//! "The order of a solve", step 7): feasibility row by row, the members active, and the
//! multipliers' signs, stationarity and complementarity within `KKT_VERIFY` of the data's
//! scale; iterative refinement and a least-squares refit of the multipliers when that fails.

use super::*;

impl Workspace {
    /// Whether the optimum just found passes its verification (feasible row by row, members
    /// active, `kkt_verified`), after up to two steps of iterative refinement on its working set
    /// and a least-squares refit of the multipliers if it does not (regression tests
    /// `a_vertex_of_fixed_variables_on_a_nearly_singular_hessian_is_refined`,
    /// `a_hessian_with_a_pivot_of_3e_13_gives_a_stationary_optimum`). `primal` is the largest
    /// absolute violation: at most the tolerance passes at once (the common case), anything
    /// above is checked row by row against its own scale.
    pub(super) fn feasible_or_refined(&mut self, pb: &Problem, st: &Settings) -> bool {
        let ok = |ws: &Self| {
            (ws.out.kkt.primal <= st.feasibility_tolerance || ws.verified_feasible(pb, st))
                && ws.members_active(pb, st)
                && ws.kkt_verified(pb)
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
    /// rounding grows with G's condition, and the fit does not (regression test
    /// `a_hessian_with_a_pivot_of_3e_13_gives_a_stationary_optimum`). Leaves `g` and `lam`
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

    /// Whether the constraints `members` (internal indices) are active at `x`, to the
    /// tolerance of `members_active`.
    pub(super) fn active_at(
        &self,
        pb: &Problem,
        st: &Settings,
        members: impl Iterator<Item = usize> + Clone,
    ) -> bool {
        let ftol = st.feasibility_tolerance;
        let members = || members.clone().map(|k| (k, self.it.res[k].abs()));
        if members().all(|(_, r)| r <= ftol) {
            return true;
        }
        let xs = norm_inf(&self.it.x[..self.n]);
        let rows = self.me + self.mi;
        members().all(|(k, r)| {
            let round = if k < rows {
                (ftol * xs) * self.cons.anorm[k]
            } else {
                0.0
            };
            r <= ftol * (1.0 + self.rhs(pb, k).abs()) + round
        })
    }

    /// Whether the multipliers' signs, stationarity and complementarity (`finish`'s `kkt`,
    /// from fresh residuals) are within `KKT_VERIFY` of the data's scale: dual against
    /// `1 + |l|`, stationarity against `1 + |c| + |b| + (1 + |G| + |A|) |x| + max(1, |A|) |l|`,
    /// complementarity against `(1 + |c| + |b| + (1 + |G| + |A|) |x|) (1 + |l|)` (largest
    /// magnitudes; `b` includes finite bounds). A point that passes with `|c|` for the whole
    /// scale (the common case) is not scanned further.
    pub(super) fn kkt_verified(&self, pb: &Problem) -> bool {
        let k = &self.out.kkt;
        let cmax = norm_inf(&pb.linear);
        if k.dual <= KKT_VERIFY
            && k.stationarity <= KKT_VERIFY * (1.0 + cmax)
            && k.complementarity <= KKT_VERIFY * (1.0 + cmax)
        {
            return true;
        }
        let finite = |v: &[f64]| {
            v.iter()
                .filter(|b| b.is_finite())
                .fold(0.0_f64, |a, b| a.max(b.abs()))
        };
        let gmax = norm_inf(&pb.hessian);
        let amax = norm_inf(&pb.eq_normals).max(norm_inf(&pb.ineq_normals));
        let bmax = norm_inf(&pb.eq_rhs)
            .max(norm_inf(&pb.ineq_lower))
            .max(finite(&pb.lower))
            .max(finite(&pb.upper));
        let lmax = [
            &self.out.mult_eq,
            &self.out.mult_ineq,
            &self.out.mult_lo,
            &self.out.mult_up,
        ]
        .iter()
        .fold(0.0_f64, |a, v| a.max(norm_inf(v)));
        let xmax = norm_inf(&self.it.x[..self.n]);
        let scale = 1.0 + (gmax + amax) * xmax + bmax + cmax + xmax;
        k.dual <= KKT_VERIFY * (1.0 + lmax)
            && k.stationarity <= KKT_VERIFY * (scale + amax.max(1.0) * lmax)
            && k.complementarity <= KKT_VERIFY * scale * (1.0 + lmax)
    }

    /// One step of iterative refinement of `x` on the working set (phase 2's factorisation):
    /// `x += J1 R^-T (b_W - N'x)`, the least G-norm correction that makes the members active,
    /// then `x -= J2 J2' (Gx + c)`, the Newton step to the minimiser on their intersection (it
    /// leaves `N'x` as it is), cut where it would cross a constraint off the working set
    /// (phase 2's ratio test), so that refinement never leaves a feasible point infeasible
    /// (regression test `an_optimum_1e_13_off_a_vertex_of_a_hessian_of_1e12_is_refined`).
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
    /// constraint to `feasibility_tolerance * (1 + |b| + |a| |x|_inf)` (a bound to
    /// `feasibility_tolerance * (1 + |b|)`): the tolerance of the settings plus the rounding of
    /// `a'x`.
    pub(super) fn verified_feasible(&self, pb: &Problem, st: &Settings) -> bool {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let ftol = st.feasibility_tolerance;
        let xs = norm_inf(&self.it.x[..n]);
        let eq_ok = (0..me).all(|k| {
            self.it.res[k].abs()
                <= (ftol * (1.0 + pb.eq_rhs[k].abs()) + (ftol * xs) * self.cons.anorm[k])
        });
        let rows_ok = (me..me + mi).all(|k| {
            -self.it.res[k]
                <= ftol * (1.0 + pb.ineq_lower[k - me].abs()) + (ftol * xs) * self.cons.anorm[k]
        });
        // A bound's residual x_j - l_j has no rounding to allow for, so |x| excuses nothing
        // (regression test
        // `a_fixed_variable_with_a_gradient_of_3e76_does_not_leak_into_the_others`).
        let fixed_ok = self
            .cons
            .fix_idx
            .iter()
            .all(|&j| self.it.res[me + mi + j].abs() <= ftol * (1.0 + pb.lower[j].abs()));
        let lo_ok = self
            .cons
            .lo_idx
            .iter()
            .all(|&j| -self.it.res[me + mi + j] <= ftol * (1.0 + pb.lower[j].abs()));
        let up_ok = self
            .cons
            .up_idx
            .iter()
            .all(|&j| -self.it.res[me + mi + n + j] <= ftol * (1.0 + pb.upper[j].abs()));
        eq_ok && rows_ok && fixed_ok && lo_ok && up_ok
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
