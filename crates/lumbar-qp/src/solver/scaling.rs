//! Exact scaling by powers of 2: `G` by a power of 4 when its diagonal is far from 1, and the
//! answer of a solve on rows scaled by `Problem::rows_equilibrated` taken back to the rows as
//! given.

use super::*;

/// The power of 4 that brings the largest diagonal entry of `G` (`n x n`, row-major) near 1,
/// or 1 if it is within [2^-40, 2^40] (the common case: nothing is scaled) or not positive
/// and finite (the Cholesky factorisation reports it). A power of 4 scales `L` and `J` by a
/// power of 2, so every product of the solve is scaled exactly.
pub(super) fn objective_scale(g: &[f64], n: usize) -> f64 {
    let dmax = (0..n).map(|i| g[i * n + i]).fold(0.0_f64, f64::max);
    if !(dmax.is_finite() && dmax > 0.0) || (2f64.powi(-40)..=2f64.powi(40)).contains(&dmax) {
        return 1.0;
    }
    // s = 4^k with s dmax in [1, 4), k clamped so that s stays a normal number
    let k = (-dmax.log2() / 2.0).floor().clamp(-511.0, 511.0) as i32;
    2f64.powi(2 * k)
}

impl Workspace {
    /// Back to the rows as given (`pb`) after a solve of `rows_equilibrated`'s problem
    /// (`scaled`; `eq`, `ineq` its factors): `unscale`, and an infeasible answer's violation
    /// measured in `pb`'s units at the same point. `x`, the objective and the working set are
    /// the same. An optimum is verified again in `pb`'s units (`kkt_verified`: the scale of
    /// the multipliers changed), with the multipliers refitted if it fails (on the scaled
    /// rows: a column's scale does not change a least-squares fit), and is a breakdown if
    /// that fails too.
    pub(super) fn rows_unscaled(
        &mut self,
        scaled: &Problem,
        pb: &Problem,
        eq: &[f64],
        ineq: &[f64],
        status: Status,
    ) -> Status {
        match status {
            Status::NotPositiveDefinite { .. } | Status::NumericalBreakdown => return status,
            Status::Optimal | Status::Infeasible { .. } | Status::IterationLimit { .. } => {}
        }
        self.unscale(pb, eq, ineq);
        match status {
            Status::Infeasible { .. } => Status::Infeasible {
                violation: self.out.kkt.primal,
            },
            Status::Optimal if !self.kkt_verified(pb) => {
                if self.least_squares_multipliers(scaled) {
                    self.out.working_set.clear();
                    self.clear_multipliers();
                    self.finish(scaled, true);
                    self.unscale(pb, eq, ineq);
                }
                if self.kkt_verified(pb) {
                    Status::Optimal
                } else {
                    self.broke_down(pb)
                }
            }
            other => other,
        }
    }

    /// The multipliers of the scaled rows times their factors, their residuals (fresh, as
    /// `finish` left them on the scaled rows) over the factors, and `kkt` from them on `pb`:
    /// a residual recomputed from `pb`'s rows of 1e300 at |x| = 1e8 would overflow.
    pub(super) fn unscale(&mut self, pb: &Problem, eq: &[f64], ineq: &[f64]) {
        let me = self.me;
        for (l, f) in self.out.mult_eq.iter_mut().zip(eq) {
            *l *= f;
        }
        for (l, f) in self.out.mult_ineq.iter_mut().zip(ineq) {
            *l *= f;
        }
        for (r, f) in self.it.res[..me].iter_mut().zip(eq) {
            *r /= f;
        }
        for (r, f) in self.it.res[me..].iter_mut().zip(ineq) {
            *r /= f;
        }
        self.kkt_residuals(pb);
    }
}
