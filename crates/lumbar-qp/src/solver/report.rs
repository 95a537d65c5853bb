//! The results of a solve: the point, the objective, the multipliers by family, the working
//! set and the Kuhn-Tucker residuals.

use super::*;
use crate::fixed::with_n;
use crate::kernels::max_of;

impl Workspace {
    /// Fills the results: objective, multipliers by family, working set, KKT residuals.
    pub(super) fn finish(&mut self, pb: &Problem, with_multipliers: bool) {
        let n = self.n;
        if self.fac.nd != n {
            // ended in phase 1: report x only
            self.fac.nd = n;
        }
        // A fixed variable is its bound, exactly (regression test
        // `variables_fixed_at_5e25_are_reported_at_their_bounds_exactly`).
        for &j in &self.cons.fix_idx {
            self.it.x[j] = pb.lower[j];
        }
        // So is a bound in phase 2's working set (`x_j = J1 R^-T b` carries rounding of `|x|`;
        // regression test `a_bound_in_the_working_set_holds_exactly_beside_x_of_1e74`); the
        // gradient follows x at the same scale, the multipliers differ by rounding.
        let mut snapped = false;
        if with_multipliers && self.fac.ld == n {
            for i in 0..self.fac.t {
                let (j, b) = match self.kind(self.fac.w[i]) {
                    Kind::Lo(j) => (j, pb.lower[j]),
                    Kind::Up(j) => (j, pb.upper[j]),
                    _ => continue,
                };
                snapped |= self.it.x[j] != b;
                self.it.x[j] = b;
            }
        }
        self.residuals(pb);
        if !self.it.lam_current {
            self.gradient(pb);
        } else if snapped {
            let s = self.it.gsig;
            self.gradient_at_x(pb);
            self.it.g[..n].iter_mut().for_each(|v| *v *= s);
        }
        let with_multipliers = with_multipliers && self.fac.ld == n;
        if with_multipliers && !self.it.lam_current {
            // (an overflow left here shows in the multipliers and the residuals, and `run`
            // reports the non-finite result as a breakdown)
            let _finite = self.gradient_in_j(pb);
            self.multipliers_from_d();
        }
        // back to the problem's units: g = Gx + c, multipliers over sigma (exact: a power of 2)
        let inv = 1.0 / self.it.gsig;
        if self.it.gsig != 1.0 {
            self.it.g[..n].iter_mut().for_each(|v| *v *= inv);
        }
        self.objective_from_gradient(pb);
        if with_multipliers {
            for i in 0..self.fac.t {
                let k = self.fac.w[i];
                let l = self.it.lam[i] * inv;
                match self.kind(k) {
                    Kind::Eq(e) => self.out.mult_eq[e] = l,
                    Kind::Ineq(e) => self.out.mult_ineq[e] = l,
                    Kind::Lo(j) => {
                        if self.cons.fixed[j] && l < 0.0 {
                            self.out.mult_up[j] = -l;
                        } else {
                            self.out.mult_lo[j] = l;
                        }
                    }
                    Kind::Up(j) => self.out.mult_up[j] = l,
                    Kind::Elastic => {}
                }
                let id = if let Kind::Lo(j) = self.kind(k) {
                    Some(if self.cons.fixed[j] && l < 0.0 {
                        ConstraintId::Upper(j)
                    } else {
                        ConstraintId::Lower(j)
                    })
                } else {
                    self.id(k)
                };
                self.out.working_set.extend(id);
            }
        }
        self.out.multipliers_reported = with_multipliers;
        self.kkt_residuals(pb);
    }

    /// `g = Gx + c` (unscaled) at the current `x`.
    pub(super) fn gradient_at_x(&mut self, pb: &Problem) {
        let n = self.n;
        let (g, x) = (&mut self.it.g, &self.it.x);
        with_n!(n, hessian_times_plus(&pb.hessian, x, &pb.linear, g), else {
            for i in 0..n {
                g[i] = dot(&pb.hessian[i * n..i * n + n], &x[..n]) + pb.linear[i];
            }
        });
    }

    /// The objective `1/2 x'(Gx + c) + 1/2 c'x + a` from `g = Gx + c` in the problem's units.
    pub(super) fn objective_from_gradient(&mut self, pb: &Problem) {
        let n = self.n;
        self.out.objective = 0.5 * dot(&self.it.x[..n], &self.it.g[..n])
            + 0.5 * dot(&self.it.x[..n], &pb.linear)
            + pb.constant;
    }

    /// `kkt` from the residuals `res`, the multipliers by family and `g = Gx + c` (in the
    /// problem's units), as `finish` leaves them.
    pub(super) fn kkt_residuals(&mut self, pb: &Problem) {
        let n = self.n;
        let with_multipliers = self.out.multipliers_reported;
        // KKT residuals, by family
        let (me, mi) = (self.me, self.mi);
        let mut primal = 0.0_f64;
        let mut dual = 0.0_f64;
        let mut comp = 0.0_f64;
        for k in 0..me {
            primal = max_of(primal, self.it.res[k].abs());
        }
        let mut ineq = |r: f64, lam: f64| {
            // (max_of(m, -r) for m >= 0 is m.max((-r).max(0.0)))
            primal = max_of(primal, -r);
            dual = max_of(dual, -lam);
            comp = max_of(comp, (lam * r).abs());
        };
        for i in 0..mi {
            ineq(self.it.res[me + i], self.out.mult_ineq[i]);
        }
        for &j in &self.cons.lo_idx {
            ineq(self.it.res[me + mi + j], self.out.mult_lo[j]);
        }
        for &j in &self.cons.up_idx {
            ineq(self.it.res[me + mi + n + j], self.out.mult_up[j]);
        }
        for &j in &self.cons.fix_idx {
            let r = self.it.res[me + mi + j];
            ineq(r, self.out.mult_lo[j]);
            ineq(-r, self.out.mult_up[j]);
        }
        // stationarity: g - A_E'l_E - A_I'l_I - l_lo + l_up (multipliers are zero off the
        // working set, so only its members contribute, in the order of `R`'s columns)
        self.it.p[..n].copy_from_slice(&self.it.g[..n]);
        if with_multipliers {
            for id in &self.out.working_set {
                match *id {
                    ConstraintId::Equality(e) => axpy(
                        -self.out.mult_eq[e],
                        &pb.eq_normals[e * n..e * n + n],
                        &mut self.it.p[..n],
                    ),
                    ConstraintId::Inequality(e) => axpy(
                        -self.out.mult_ineq[e],
                        &pb.ineq_normals[e * n..e * n + n],
                        &mut self.it.p[..n],
                    ),
                    ConstraintId::Lower(j) | ConstraintId::Upper(j) => {
                        self.it.p[j] += self.out.mult_up[j] - self.out.mult_lo[j]
                    }
                }
            }
        }
        let stat = norm_inf(&self.it.p[..n]);
        self.out.kkt = Kkt {
            primal,
            dual,
            complementarity: comp,
            stationarity: stat,
        };
    }
}
