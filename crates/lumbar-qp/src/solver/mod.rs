//! The primal active-set method of thesis appendix D, on the Cholesky-transformed problem.
//! The method in full is described in the crate docs (`lib.rs`, "Method"); the order of a
//! solve is `Workspace::run_inner` below, one file per stage:
//!
//! * `workspace`: the state ([`Workspace`] and its groups) and what a solve keeps (`prepare`);
//! * `factor`: `J = L^-T Q` and `R`, the working set's columns added and removed;
//! * `gradient`: `g`, `J'g`, the multipliers and the minimiser on the working set;
//! * `crash`, `phase1`, `phase2`: the three stages that move `x`;
//! * `report`: the results and the Kuhn-Tucker residuals; `verify`: every optimum checked;
//! * `scaling`: the exact power-of-2 scalings of `G` and of the rows;
//! * `small`: the small path for the model's shape (crate docs, "The small path"), tried
//!   first by [`ActiveSetSolver::solve_from`], verified by `verify`'s checks (`small/report`:
//!   the same checks in one pass of fixed size).

mod crash;
mod factor;
mod gradient;
mod phase1;
mod phase2;
mod report;
mod scaling;
mod small;
#[cfg(test)]
mod tests;
mod verify;
mod workspace;

use faer::ColRef;
use faer::dyn_stack::MemBuffer;

use crate::error::QpError;
use crate::kernels::{self, axpy, dot, givens, norm_inf, rotate, two_cols};
use crate::outcome::{Kkt, MultipliersRef, Outcome, Solution};
use crate::problem::{ConstraintId, Problem};
use crate::settings::Settings;
use scaling::objective_scale;
use workspace::{Factor, Iterate, Workspace};

/// Which phase an iteration-limit outcome stopped in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Phase {
    /// Phase 1: looking for a feasible point (the iterate is not feasible).
    FindFeasible,
    /// Phase 2: minimising from a feasible point (the iterate is feasible).
    Minimise,
}

/// The result of a solve, without data (read the data from the solver). `Copy`, no allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    /// `x` is optimal: feasible and Kuhn-Tucker conditions satisfied to tolerance. Every
    /// optimum is verified from fresh residuals before it is reported: feasible to
    /// `feasibility_tolerance` (row by row, rounding of `a'x` allowed for), and the
    /// multipliers' signs, stationarity and complementarity within 1e-6 of the data's scale
    /// ([`Kkt`] gives the scales), and the error those residuals allow on the working set's
    /// Kuhn-Tucker system within 5e-7 of `|x|_inf` (crate docs, "The order of a solve",
    /// step 7).
    Optimal,
    /// No point satisfies all constraints. [`ActiveSetSolver::conflicting`] names a set of
    /// constraints that cannot hold together; `violation` is the largest violation at the
    /// point where phase 1 stopped.
    Infeasible {
        /// The largest violation (in the units of the rows) at phase 1's optimum, the point
        /// with the least largest violation measured as a distance (`violation_i / |a_i|`).
        violation: f64,
    },
    /// `G` is not positive definite: the Cholesky pivot `pivot` was `value <= 0` (or too
    /// small relative to the largest diagonal entry).
    NotPositiveDefinite {
        /// The index of the failed pivot.
        pivot: usize,
        /// The value found there.
        value: f64,
    },
    /// `max_iterations` was reached; the solver holds the last iterate.
    IterationLimit {
        /// The phase the solver was in (in phase 1 the iterate is not feasible).
        phase: Phase,
    },
    /// Rounding produced a non-finite number, or an optimum that still failed its
    /// verification (see [`Status::Optimal`]) after iterative refinement and a restart from
    /// its working set (a hopelessly ill-conditioned or badly scaled problem); no iterate is
    /// reported.
    NumericalBreakdown,
}

/// A pivot of `G`'s Cholesky factor below this times the largest diagonal entry means `G` is
/// not (numerically) positive definite: its condition number would exceed 1e14.
const PIVOT_TINY: f64 = 1e-14;
/// A step component `a'p` counts as moving towards a constraint only below
/// `-STEP_TINY * |a| * |p|`: below rounding of the product itself.
const STEP_TINY: f64 = 1e-12;
/// The projected gradient counts as zero below this times `|J'g|`.
const STATIONARY_TINY: f64 = 1e-14;
/// The crash adds a row violated by more than this times `1 + |b| + |a| |x|`: far above the
/// rounding of `a'x`, far below the feasibility tolerance, so that the point it hands over
/// is feasible to rounding, not just to tolerance (a row left violated by 1e-9 would move x by
/// ~1e-6 on an ill-conditioned degenerate vertex).
const CRASH_TINY: f64 = 1e-12;
/// A move `tau p` larger than this times `1 + |x|_inf` of the point it reaches has cancelled
/// more than three digits of `x`: the point and the residuals updated along it are recomputed
/// from scratch (rounding of `2e-16 * 1e3` stays below `CRASH_TINY`; fuzz seed
/// `stationarity-1e-6-of-multipliers`: a minimiser at |x| = 2.4e17 moved to |x| = 57).
const CANCELLATION: f64 = 1e3;
/// A normal's part outside the span of the working set, relative to `|J'a|`, below this is
/// rounding (about 50 ulps): the constraint is dependent whatever the dependency tolerance.
const DEPENDENT_ROUNDING: f64 = 1e-14;
/// An optimum's Kuhn-Tucker residuals (dual, stationarity, complementarity) are accepted up
/// to this relative to the data's scale (`kkt_verified`).
const KKT_VERIFY: f64 = 1e-6;
/// Zero-length steps in a row before the anti-cycling (Bland) rule takes over.
const DEGENERATE_RUN: usize = 3;
/// Stationary points in a row whose objective does not fall below the least seen by more
/// than `STALL_TINY (1 + |f|)` before phase 2 stops cycling (`phase2`).
const STALLS: usize = 8;
const STALL_TINY: f64 = 1e-14;
/// Residuals are recomputed from scratch (not updated) every this many iterations.
const REFRESH_EVERY: usize = 32;

/// A reusable dense active-set QP solver. Build it once (it sizes its workspace); solves of
/// problems no larger than the largest seen so far do not allocate.
///
/// ```
/// use lumbar_qp::{ActiveSetSolver, Problem, Settings, Status, faer::{mat, col}};
/// // min (x0 - 1)^2 + (x1 - 2)^2  s.t.  x0 + x1 <= 2
/// let p = Problem::new(mat![[2.0, 0.0], [0.0, 2.0]].as_ref(), col![-2.0, -4.0].as_ref())?
///     .with_inequalities(mat![[-1.0, -1.0]].as_ref(), col![-2.0].as_ref())?;
/// let mut solver = ActiveSetSolver::new(Settings::default())?;
/// assert_eq!(solver.solve(&p)?, Status::Optimal);
/// assert!((solver.x()[0] - 0.5).abs() < 1e-12 && (solver.x()[1] - 1.5).abs() < 1e-12);
/// // A nearby problem, warm-started from the previous working set:
/// let ws = solver.working_set().to_vec();
/// let p2 = p.clone().with_constant(1.0)?;
/// assert_eq!(solver.solve_from(&p2, &ws)?, Status::Optimal);
/// assert_eq!(solver.iterations(), 0); // the old working set was checked and is still optimal
/// # Ok::<(), lumbar_qp::QpError>(())
/// ```
#[derive(Debug)]
pub struct ActiveSetSolver {
    settings: Settings,
    ws: Workspace,
}

/// The internal kinds of constraint, by internal index.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Eq(usize),
    Ineq(usize),
    Lo(usize),
    Up(usize),
    Elastic,
}

fn resize<T: Clone>(v: &mut Vec<T>, len: usize, value: T) {
    if v.len() != len {
        v.clear();
        v.resize(len, value);
    }
}

impl ActiveSetSolver {
    /// A solver with these settings and an empty workspace (sized at the first solve).
    ///
    /// # Errors
    /// [`QpError::Settings`] if the settings do not validate.
    pub fn new(settings: Settings) -> Result<Self, QpError> {
        settings.validate()?;
        Ok(Self {
            settings,
            ws: Workspace {
                fac: Factor {
                    obj_scale: 1.0,
                    ..Factor::default()
                },
                it: Iterate {
                    gsig: 1.0,
                    ..Iterate::default()
                },
                ..Workspace::default()
            },
        })
    }

    /// A solver whose workspace is already sized for `problem` (and anything smaller), so
    /// that not even the first solve allocates.
    ///
    /// # Errors
    /// [`QpError::Settings`] if the settings do not validate.
    pub fn for_problem(problem: &Problem, settings: Settings) -> Result<Self, QpError> {
        let mut s = Self::new(settings)?;
        s.ws.size_for(problem);
        Ok(s)
    }

    /// The settings in use.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Solves from a cold start: the equality-constrained minimiser, then phase 1 if it is not
    /// feasible, then phase 2.
    ///
    /// # Errors
    /// None for a validated [`Problem`] today; the `Result` is kept for input checks.
    pub fn solve(&mut self, problem: &Problem) -> Result<Status, QpError> {
        self.solve_from(problem, &[])
    }

    /// Solves warm-started from a previous working set (e.g. [`ActiveSetSolver::working_set`]
    /// of the previous problem of a sweep). The solver first factorises that working set and
    /// computes its equality-constrained minimiser and multipliers: if that point is feasible
    /// and every multiplier is non-negative it is optimal and the solve ends after this one
    /// check (0 iterations). Otherwise phase 2 (or phase 1, if the point is infeasible) goes on
    /// from there. Ids that are dependent on the others, and bounds that are infinite in this
    /// problem, are skipped: a warm start is a hint, any working set gives the optimum.
    ///
    /// # Errors
    /// [`QpError::UnknownConstraint`] if an id is out of range for `problem` (a row index past
    /// the last row, a variable index past `n`).
    pub fn solve_from(
        &mut self,
        problem: &Problem,
        working_set: &[ConstraintId],
    ) -> Result<Status, QpError> {
        for &id in working_set {
            let in_range = match id {
                ConstraintId::Equality(i) => i < problem.n_equalities(),
                ConstraintId::Inequality(i) => i < problem.n_inequalities(),
                ConstraintId::Lower(j) | ConstraintId::Upper(j) => j < problem.n(),
            };
            if !in_range {
                return Err(QpError::UnknownConstraint { id });
            }
        }
        // (a small-path problem's rows are in band: nothing to equilibrate)
        self.ws.out.small = self.settings.small_path
            && small::eligible(problem)
            && self.ws.run_small(problem, &self.settings, working_set);
        let status = if self.ws.out.small {
            Status::Optimal
        } else {
            match problem.rows_equilibrated() {
                None => self.ws.run(problem, &self.settings, working_set),
                Some((scaled, eq, ineq)) => {
                    let status = self.ws.run(&scaled, &self.settings, working_set);
                    self.ws.rows_unscaled(&scaled, problem, &eq, &ineq, status)
                }
            }
        };
        self.ws.out.status = Some(status);
        Ok(status)
    }

    /// Whether the small path answered the last solve ([`Settings::small_path`]); false if
    /// the general solver did (the problem's shape, or an answer the small path could not
    /// verify).
    pub fn used_small_path(&self) -> bool {
        self.ws.out.small
    }

    /// The status of the last solve (`None` before the first).
    pub fn status(&self) -> Option<Status> {
        self.ws.out.status
    }
    /// The last iterate (`n` entries; zeros after a non-convex or broken-down solve).
    pub fn x(&self) -> ColRef<'_, f64> {
        ColRef::from_slice(&self.ws.it.x[..self.ws.n])
    }
    /// The objective at [`ActiveSetSolver::x`], constant included.
    pub fn objective(&self) -> f64 {
        self.ws.out.objective
    }
    /// Iterations of the last solve: steps plus releases (the general solver's phase 1 and 2,
    /// or the small path's additions and releases; 0 when a warm start was still optimal).
    pub fn iterations(&self) -> usize {
        self.ws.out.iterations
    }
    /// The Kuhn-Tucker multipliers at [`ActiveSetSolver::x`], zero off the working set.
    pub fn multipliers(&self) -> MultipliersRef<'_> {
        MultipliersRef {
            equalities: &self.ws.out.mult_eq,
            inequalities: &self.ws.out.mult_ineq,
            lower: &self.ws.out.mult_lo,
            upper: &self.ws.out.mult_up,
        }
    }
    /// The final working set: equalities first, then the active inequalities and bounds in
    /// the order they were added. Pass it to [`ActiveSetSolver::solve_from`] to warm-start.
    pub fn working_set(&self) -> &[ConstraintId] {
        &self.ws.out.working_set
    }
    /// After [`Status::Infeasible`]: constraints that cannot all be satisfied together.
    pub fn conflicting(&self) -> &[ConstraintId] {
        &self.ws.out.conflicting
    }
    /// Kuhn-Tucker residuals at [`ActiveSetSolver::x`] (absolute; see [`Kkt`]).
    pub fn kkt(&self) -> Kkt {
        self.ws.out.kkt
    }

    /// The last solve as an owned [`Outcome`] (this allocates; the accessors above do not).
    /// `None` before the first solve.
    pub fn outcome(&self) -> Option<Outcome> {
        let status = self.ws.out.status?;
        let solution = || Solution {
            x: self.x().to_owned(),
            objective: self.objective(),
            multipliers: self.multipliers().to_owned(),
            working_set: self.working_set().to_vec(),
            iterations: self.iterations(),
            kkt: self.kkt(),
        };
        Some(match status {
            Status::Optimal => Outcome::Optimal(solution()),
            Status::Infeasible { violation } => Outcome::Infeasible {
                conflicting: self.conflicting().to_vec(),
                violation,
                iterations: self.iterations(),
            },
            Status::NotPositiveDefinite { pivot, value } => {
                Outcome::NotPositiveDefinite { pivot, value }
            }
            Status::IterationLimit { phase } => Outcome::IterationLimit {
                iterations: self.iterations(),
                last: (phase == Phase::Minimise).then(solution),
            },
            Status::NumericalBreakdown => Outcome::NumericalBreakdown,
        })
    }
}

/// Solves `problem` cold with default settings and returns the owned outcome: the one-call
/// entry point for callers that do not reuse a workspace.
///
/// # Errors
/// See [`ActiveSetSolver::solve`].
pub fn solve(problem: &Problem) -> Result<Outcome, QpError> {
    let mut solver = ActiveSetSolver::for_problem(problem, Settings::default())?;
    solver.solve(problem)?;
    solver.outcome().ok_or(QpError::Empty)
}

impl Workspace {
    /// A solve (`run_inner`), with its optimum verified: if the final point violates a
    /// constraint beyond the feasibility tolerance (from fresh residuals; rounding of `a'x`
    /// allowed for), the solve restarts once from the final working set, whose minimiser is
    /// computed from scratch, and a second failure is a breakdown (regression test
    /// `a_linear_term_of_1e300_does_not_lose_the_optimum_to_cancellation`). Reported as a
    /// breakdown too if a dependency test overflowed: an optimum or an infeasibility
    /// certificate decided on it would not be one.
    fn run(&mut self, pb: &Problem, st: &Settings, warm: &[ConstraintId]) -> Status {
        self.out.overflow = false;
        let mut status = self.run_inner(pb, st, warm);
        if status == Status::Optimal && !self.feasible_or_refined(pb, st) {
            let iterations = self.out.iterations;
            let mut restart = std::mem::take(&mut self.out.restart);
            restart.clear();
            restart.extend_from_slice(&self.out.working_set);
            status = self.run_inner(pb, st, &restart);
            self.out.restart = restart;
            self.out.iterations += iterations;
            if status == Status::Optimal && !self.feasible_or_refined(pb, st) {
                self.out.overflow = true; // reported as a breakdown below
            }
        }
        if self.out.overflow && matches!(status, Status::Optimal | Status::Infeasible { .. }) {
            return self.broke_down(pb);
        }
        status
    }

    /// One solve, stage by stage: set-up (`prepare`, the Cholesky factorisation of `G`, the
    /// starting working set), the minimiser on it, the crash, phase 1 if the crash did not
    /// reach a feasible point, phase 2, and the results (`finish`).
    fn run_inner(&mut self, pb: &Problem, st: &Settings, warm: &[ConstraintId]) -> Status {
        let (n, me, mi) = (pb.n(), pb.n_equalities(), pb.n_inequalities());
        let kept = self.prepare(pb, warm);
        // Thesis figure D.1, step 1: is G positive definite?
        if !kept.hessian
            && let Err(status) = self.factorise_hessian(pb)
        {
            return status;
        }
        if !kept.factor {
            self.initial_working_set(pb, st, warm);
        }

        // The minimiser on the working set: x = -J2 J2'c + J1 R^-T b_W.
        self.eqp_point(pb, true);
        // If it overflows (c / G beyond f64, while the constraints may keep the optimum
        // small), start from the working set's point of least G-norm, J1 R^-T b_W, without
        // the crash (whose moves need a minimiser), and let phase 1 and phase 2 find the way.
        let minimiser = self.it.x[..n].iter().all(|v| v.is_finite());
        if !minimiser {
            self.eqp_point(pb, false);
            if !self.it.x[..n].iter().all(|v| v.is_finite()) {
                self.it.x.fill(0.0);
                return Status::NumericalBreakdown;
            }
        }
        self.residuals(pb);

        // Equalities (and fixed variables) that were dependent must still hold.
        let mut bad_eq = None;
        let eq_like = (0..me).chain(self.cons.fix_idx.iter().map(|&j| me + mi + j));
        let xs = norm_inf(&self.it.x[..n]);
        for k in eq_like {
            if self.fac.pos[k].is_none() {
                let ftol = st.feasibility_tolerance;
                let tol = ftol * self.rhs(pb, k).abs() + (ftol * xs) * self.cons.anorm[k];
                if self.it.res[k].abs() > tol {
                    bad_eq = Some(k);
                    break;
                }
            }
        }
        if let Some(k) = bad_eq {
            // A dependent, inconsistent equality: it and the equalities it depends on.
            let viol = self.it.res[k].abs();
            self.out.conflicting.extend(self.id(k));
            for &kk in &self.fac.w {
                if self.is_equality(kk) {
                    self.out.conflicting.extend(self.id(kk));
                }
            }
            self.finish(pb, false);
            return Status::Infeasible { violation: viol };
        }

        let violated = match self.crash(pb, st, minimiser) {
            Ok(violated) => violated,
            Err(status) => return status,
        };
        let mut stationary = minimiser;
        if violated.is_some() {
            // the crash failed: phase 1 from the least violated point it saw
            self.it.x[..n].copy_from_slice(&self.it.x_save[..n]);
            self.residuals(pb);
            match self.phase1(pb, st) {
                Ok(()) => stationary = false,
                Err(status) => {
                    self.finish(pb, false);
                    return status;
                }
            }
        }
        let status = self.phase2(pb, st, stationary);
        self.finish(
            pb,
            status == Status::Optimal || matches!(status, Status::IterationLimit { .. }),
        );
        if !self.it.x[..n].iter().all(|v| v.is_finite()) || !self.out.objective.is_finite() {
            self.it.x.fill(0.0);
            self.out.objective = pb.constant;
            self.out.working_set.clear();
            return Status::NumericalBreakdown;
        }
        self.cache.factor_ok = status == Status::Optimal && self.fac.ld == n;
        status
    }
}
