//! The primal active-set method of thesis appendix D, on the Cholesky-transformed problem.
//! The method in full is described in the crate docs (`lib.rs`, "Method").

use faer::ColRef;
use faer::dyn_stack::MemBuffer;

use crate::error::QpError;
use crate::kernels::{self, axpy, dot, givens, norm_inf, rotate, two_cols};
use crate::outcome::{Kkt, MultipliersRef, Outcome, Solution};
use crate::problem::{ConstraintId, Problem};
use crate::settings::Settings;

/// Which phase an iteration-limit outcome stopped in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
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
    /// ([`Kkt`] gives the scales).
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

/// The power of 4 that brings the largest diagonal entry of `G` (`n x n`, row-major) near 1,
/// or 1 if it is within [2^-40, 2^40] (the common case: nothing is scaled) or not positive
/// and finite (the Cholesky factorisation reports it). A power of 4 scales `L` and `J` by a
/// power of 2, so every product of the solve is scaled exactly.
fn objective_scale(g: &[f64], n: usize) -> f64 {
    let dmax = (0..n).map(|i| g[i * n + i]).fold(0.0_f64, f64::max);
    if !(dmax.is_finite() && dmax > 0.0) || (2f64.powi(-40)..=2f64.powi(40)).contains(&dmax) {
        return 1.0;
    }
    // s = 4^k with s dmax in [1, 4), k clamped so that s stays a normal number
    let k = (-dmax.log2() / 2.0).floor().clamp(-511.0, 511.0) as i32;
    2f64.powi(2 * k)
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
/// from scratch (rounding of `2e-16 * 1e3` stays below `CRASH_TINY`).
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

const NOT_IN: usize = usize::MAX;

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

/// faer's scratch memory for the large-n Cholesky (`MemBuffer` has no `Debug`).
struct Scratch(MemBuffer);

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
}

#[derive(Debug, Default)]
struct Workspace {
    // sizes of the current problem
    n: usize,
    me: usize,
    mi: usize,
    /// number of internal constraints: me + mi + 2n, plus the elastic bound s >= 0
    m: usize,
    // factorisation
    nd: usize,
    t: usize,
    ld: usize,
    j: Vec<f64>,
    r: Vec<f64>,
    linv_t: Vec<f64>,
    chol: Vec<f64>,
    mem: Option<Scratch>,
    mem_dim: usize,
    w: Vec<usize>,
    w_save: Vec<usize>,
    pos: Vec<usize>,
    fixed: Vec<bool>,
    // vectors
    x: Vec<f64>,
    g: Vec<f64>,
    d: Vec<f64>,
    dk: Vec<f64>,
    p: Vec<f64>,
    lam: Vec<f64>,
    res: Vec<f64>,
    ap: Vec<f64>,
    anorm: Vec<f64>,
    /// The coefficient `e_k` of the elastic variable in phase 1's `a_k'x + e_k s >= b_k`:
    /// `|a_k|` for a row (1 for a zero row), 1 for a bound, so that `s` is a distance in
    /// x-space, whatever the scale of the rows.
    elastic: Vec<f64>,
    skip: Vec<bool>,
    /// finite, non-fixed lower bounds / upper bounds; fixed variables
    lo_idx: Vec<usize>,
    up_idx: Vec<usize>,
    fix_idx: Vec<usize>,
    x_save: Vec<f64>,
    /// Householder scratch
    hh: Vec<f64>,
    /// `|d2|^2` of the last `independent` check
    tail2: f64,
    /// a dependency test of this solve overflowed
    overflow: bool,
    /// `d` was formed from `g` without its entries at the working set's bounds (`jt_vec`)
    masked: bool,
    /// The objective's scale `s`, a power of 4: the solver factorises `sG` and works with
    /// `s (Gx + c)`, so that `J = (sL)^-T` stays far from overflow whatever the scale of G
    /// (1 unless G's largest diagonal entry is outside [2^-40, 2^40]). x is unchanged, the
    /// multipliers come out times `s`.
    obj_scale: f64,
    /// The scale of `g` as `gradient` left it: `g = sigma (Gx + c)`, `sigma = obj_scale` but
    /// for a gradient that `obj_scale` would overflow. Multipliers from it are `sigma` times
    /// the true ones, and the full step of phase 2 is `obj_scale / sigma` times `-J2 J2'g`.
    gsig: f64,
    // kept between solves (see `run`)
    cache_g: Vec<f64>,
    cache_eq: Vec<f64>,
    cache_ineq: Vec<f64>,
    chol_ok: bool,
    factor_ok: bool,
    /// `g`, `d` and `lam` are those of the current `x` and working set
    lam_current: bool,
    /// Whether `finish` reported multipliers (phase 2's factorisation was current).
    multipliers_reported: bool,
    // results
    status: Option<Status>,
    iterations: usize,
    objective: f64,
    kkt: Kkt,
    mult_eq: Vec<f64>,
    mult_ineq: Vec<f64>,
    mult_lo: Vec<f64>,
    mult_up: Vec<f64>,
    working_set: Vec<ConstraintId>,
    conflicting: Vec<ConstraintId>,
    /// the working set a verification restart starts from
    restart: Vec<ConstraintId>,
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
                obj_scale: 1.0,
                gsig: 1.0,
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
        let status = match problem.rows_equilibrated() {
            None => self.ws.run(problem, &self.settings, working_set),
            Some((scaled, eq, ineq)) => {
                let status = self.ws.run(&scaled, &self.settings, working_set);
                self.ws.rows_unscaled(&scaled, problem, &eq, &ineq, status)
            }
        };
        self.ws.status = Some(status);
        Ok(status)
    }

    /// The status of the last solve (`None` before the first).
    pub fn status(&self) -> Option<Status> {
        self.ws.status
    }
    /// The last iterate (`n` entries; zeros after a non-convex or broken-down solve).
    pub fn x(&self) -> ColRef<'_, f64> {
        ColRef::from_slice(&self.ws.x[..self.ws.n])
    }
    /// The objective at [`ActiveSetSolver::x`], constant included.
    pub fn objective(&self) -> f64 {
        self.ws.objective
    }
    /// Iterations of the last solve (steps plus releases, phase 1 and 2).
    pub fn iterations(&self) -> usize {
        self.ws.iterations
    }
    /// The Kuhn-Tucker multipliers at [`ActiveSetSolver::x`], zero off the working set.
    pub fn multipliers(&self) -> MultipliersRef<'_> {
        MultipliersRef {
            equalities: &self.ws.mult_eq,
            inequalities: &self.ws.mult_ineq,
            lower: &self.ws.mult_lo,
            upper: &self.ws.mult_up,
        }
    }
    /// The final working set: equalities first, then the active inequalities and bounds in
    /// the order they were added. Pass it to [`ActiveSetSolver::solve_from`] to warm-start.
    pub fn working_set(&self) -> &[ConstraintId] {
        &self.ws.working_set
    }
    /// After [`Status::Infeasible`]: constraints that cannot all be satisfied together.
    pub fn conflicting(&self) -> &[ConstraintId] {
        &self.ws.conflicting
    }
    /// Kuhn-Tucker residuals at [`ActiveSetSolver::x`] (absolute; see [`Kkt`]).
    pub fn kkt(&self) -> Kkt {
        self.ws.kkt
    }

    /// The last solve as an owned [`Outcome`] (this allocates; the accessors above do not).
    /// `None` before the first solve.
    pub fn outcome(&self) -> Option<Outcome> {
        let status = self.ws.status?;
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
    fn size_for(&mut self, pb: &Problem) {
        let (n, me, mi) = (pb.n(), pb.n_equalities(), pb.n_inequalities());
        let m = me + mi + 2 * n + 1;
        let n1 = n + 1;
        if (n, me, mi) != (self.n, self.me, self.mi) {
            self.chol_ok = false;
            self.factor_ok = false;
        }
        self.n = n;
        self.me = me;
        self.mi = mi;
        self.m = m;
        resize(&mut self.j, n1 * n1, 0.0);
        resize(&mut self.r, n1 * n1, 0.0);
        resize(&mut self.linv_t, n * n, 0.0);
        resize(&mut self.chol, n * n, 0.0);
        if self.mem.is_none() || n > self.mem_dim {
            let mut mem = MemBuffer::new(kernels::cholesky_scratch(n));
            if n >= kernels::FAER_MIN_DIM {
                // faer's matrix products allocate a thread-local packing buffer (4 MiB) on
                // first use: run the set-up once on the identity so that solves never do.
                self.chol.fill(0.0);
                for i in 0..n {
                    self.chol[i * n + i] = 1.0;
                }
                let _identity_is_definite = kernels::cholesky_inverse(
                    &mut self.chol,
                    &mut self.linv_t,
                    n,
                    PIVOT_TINY,
                    &mut mem,
                );
            }
            self.mem = Some(Scratch(mem));
            self.mem_dim = n;
        }
        if self.w.capacity() < n1 {
            self.w = Vec::with_capacity(n1);
            self.w_save = Vec::with_capacity(n1);
        }
        resize(&mut self.pos, m, NOT_IN);
        resize(&mut self.fixed, n, false);
        for v in [
            &mut self.x,
            &mut self.x_save,
            &mut self.hh,
            &mut self.g,
            &mut self.d,
            &mut self.dk,
            &mut self.p,
            &mut self.lam,
        ] {
            resize(v, n1, 0.0);
        }
        for v in [
            &mut self.res,
            &mut self.ap,
            &mut self.anorm,
            &mut self.elastic,
        ] {
            resize(v, m, 0.0);
        }
        resize(&mut self.skip, m, false);
        for v in [&mut self.lo_idx, &mut self.up_idx, &mut self.fix_idx] {
            if v.capacity() < n {
                *v = Vec::with_capacity(n);
            }
        }
        if self.cache_g.capacity() < n * n {
            self.cache_g = Vec::with_capacity(n * n);
        }
        if self.cache_eq.capacity() < n * me {
            self.cache_eq = Vec::with_capacity(n * me);
        }
        if self.cache_ineq.capacity() < n * mi {
            self.cache_ineq = Vec::with_capacity(n * mi);
        }
        resize(&mut self.mult_eq, me, 0.0);
        resize(&mut self.mult_ineq, mi, 0.0);
        resize(&mut self.mult_lo, n, 0.0);
        resize(&mut self.mult_up, n, 0.0);
        if self.working_set.capacity() < n1 {
            self.working_set = Vec::with_capacity(n1);
        }
        if self.conflicting.capacity() < n1 + me {
            self.conflicting = Vec::with_capacity(n1 + me);
        }
        if self.restart.capacity() < n1 {
            self.restart = Vec::with_capacity(n1);
        }
    }

    #[inline]
    fn kind(&self, k: usize) -> Kind {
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

    fn id(&self, k: usize) -> ConstraintId {
        match self.kind(k) {
            Kind::Eq(i) => ConstraintId::Equality(i),
            Kind::Ineq(i) => ConstraintId::Inequality(i),
            Kind::Lo(j) => ConstraintId::Lower(j),
            Kind::Up(j) => ConstraintId::Upper(j),
            // The elastic bound of phase 1 never leaves the solver; callers skip it.
            Kind::Elastic => ConstraintId::Upper(usize::MAX),
        }
    }

    fn index_of(&self, id: ConstraintId) -> usize {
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
    fn is_equality(&self, k: usize) -> bool {
        match self.kind(k) {
            Kind::Eq(_) => true,
            Kind::Lo(j) => self.fixed[j],
            _ => false,
        }
    }

    /// Right-hand side of constraint `k` in `a'x >= b` form.
    #[inline]
    fn rhs(&self, pb: &Problem, k: usize) -> f64 {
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
    fn normal_dot(&self, pb: &Problem, k: usize, v: &[f64]) -> f64 {
        match self.kind(k) {
            Kind::Eq(i) => dot(&pb.eq_normals[i * self.n..i * self.n + self.n], v),
            Kind::Ineq(i) => dot(&pb.ineq_normals[i * self.n..i * self.n + self.n], v),
            Kind::Lo(j) => v[j],
            Kind::Up(j) => -v[j],
            Kind::Elastic => 0.0,
        }
    }

    /// `dk = J' a_k` in the current dimension `nd` (phase 1 adds the elastic component 1 for
    /// inequality-like constraints, and `a = e_s` for the elastic bound).
    fn jt_normal(&mut self, pb: &Problem, k: usize, phase1: bool) {
        let (nd, ld, n) = (self.nd, self.ld, self.n);
        let kind = self.kind(k);
        let e = if matches!(kind, Kind::Elastic) {
            1.0
        } else if phase1 && !self.is_equality(k) {
            self.elastic[k]
        } else {
            0.0
        };
        let (row, sign, var) = match kind {
            Kind::Eq(i) => (Some(&pb.eq_normals[i * n..i * n + n]), 0.0, 0),
            Kind::Ineq(i) if pb.ineq_unit[i].0 != usize::MAX => {
                (None, pb.ineq_unit[i].1, pb.ineq_unit[i].0)
            }
            Kind::Ineq(i) => (Some(&pb.ineq_normals[i * n..i * n + n]), 0.0, 0),
            Kind::Lo(j) => (None, 1.0, j),
            Kind::Up(j) => (None, -1.0, j),
            Kind::Elastic => (None, 0.0, 0),
        };
        let j = &self.j;
        let dk = &mut self.dk[..nd];
        match row {
            Some(a) if phase1 => {
                for (c, out) in dk.iter_mut().enumerate() {
                    let col = &j[c * ld..c * ld + nd];
                    *out = dot(a, &col[..n]) + e * col[n];
                }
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
    fn independent(&mut self, tol: f64) -> bool {
        let nd = self.nd;
        let tail: f64 = self.dk[self.t..nd].iter().map(|v| v * v).sum();
        let head: f64 = self.dk[..self.t].iter().map(|v| v * v).sum();
        self.tail2 = tail;
        if !(tail + head).is_finite() {
            // |J'a|^2 overflows (rows beyond 1e154 in the metric of G): no decision taken
            // from here on can be trusted, and `run` reports a breakdown.
            self.overflow = true;
            return false;
        }
        tail > tol * tol * (tail + head) && tail > 0.0
    }

    /// `independent` for a constraint that blocks a step (`a'p < 0` beyond rounding): one whose
    /// part outside the span is below the dependency tolerance but above rounding is still
    /// added. Skipping it would let the step cross it: with `G` badly scaled (pivots 1e-11 of
    /// each other) the metric of `G` shrinks an independent row's part to 5e-12 of `|J'a|`, and
    /// the step it blocked went on to violate it by 2e6.
    fn blocking_independent(&mut self, tol: f64) -> bool {
        if self.independent(tol) {
            return true;
        }
        let tail = self.tail2;
        let head: f64 = self.dk[..self.t].iter().map(|v| v * v).sum();
        tail > DEPENDENT_ROUNDING * DEPENDENT_ROUNDING * (tail + head)
    }

    /// Adds constraint `k` with `dk = J'a_k` already computed and checked independent.
    fn add_column(&mut self, k: usize) {
        self.add_column_with(k, false);
    }

    /// As `add_column`; `z_in_p`: `p` holds `z = J2 J2'a_k` (the crash's move).
    fn add_column_with(&mut self, k: usize, z_in_p: bool) {
        let (nd, ld, t) = (self.nd, self.ld, self.t);
        if nd > t + 1 {
            // One Householder reflection H = I - beta v v' on columns t..nd of J maps the tail
            // d2 of J'a_k to alpha e1: 4 nd (nd - t) flops and one square root, where the
            // nd - t - 1 Givens rotations of the same job cost 6 nd (nd - t) flops and as many
            // square roots (at n = 7 the two measured the same within noise; the reflection
            // is kept for larger n). J diag(I, H) still has J'GJ = I.
            let d2 = &mut self.dk[t..nd];
            let sigma = self.tail2.sqrt(); // |d2|, from `independent`, which every add follows
            let alpha = if d2[0] >= 0.0 { -sigma } else { sigma };
            d2[0] -= alpha;
            let vtv = dot(d2, d2);
            if vtv > 0.0 {
                let beta = 2.0 / vtv;
                let w = &mut self.hh[..nd];
                if z_in_p {
                    // w = J2 v = J2 d2 - alpha J[:, t] = z - alpha J[:, t]: the crash already
                    // has z = J2 d2 in p, which saves (nd - t) axpys
                    w.copy_from_slice(&self.p[..nd]);
                    axpy(-alpha, &self.j[t * ld..t * ld + nd], w);
                } else {
                    w.fill(0.0);
                    for (c, &vc) in d2.iter().enumerate() {
                        let col = &self.j[(t + c) * ld..(t + c) * ld + nd];
                        axpy(vc, col, w);
                    }
                }
                for (c, &vc) in d2.iter().enumerate() {
                    let col = &mut self.j[(t + c) * ld..(t + c) * ld + nd];
                    axpy(-beta * vc, w, col);
                }
            }
            d2.fill(0.0);
            d2[0] = alpha;
        }
        self.r[t * ld..t * ld + t + 1].copy_from_slice(&self.dk[..=t]);
        self.w.push(k);
        self.pos[k] = t;
        self.t = t + 1;
    }

    /// Computes `J'a_k`, checks independence and adds; `false` (nothing changed) if dependent.
    fn try_add(&mut self, pb: &Problem, k: usize, phase1: bool, tol: f64) -> bool {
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
    fn release(&mut self, pb: &Problem, q: usize) {
        let k = self.w[q];
        self.drop_at(q);
        let n = self.n;
        self.res[k] = self.normal_dot(pb, k, &self.x[..n]) - self.rhs(pb, k);
    }

    /// Releases the working-set entry at position `q`.
    fn drop_at(&mut self, q: usize) {
        let (nd, ld, t) = (self.nd, self.ld, self.t);
        let k = self.w.remove(q);
        self.pos[k] = NOT_IN;
        for (i, &kk) in self.w.iter().enumerate().skip(q) {
            self.pos[kk] = i;
        }
        // shift columns q+1..t of R left by one
        for c in q..t - 1 {
            let (dst, src) = two_cols(&mut self.r, ld, c, c + 1);
            dst[..=c + 1].copy_from_slice(&src[..=c + 1]);
        }
        // restore the triangle: zero R[i+1][i] for i = q..t-2
        for i in q..t.saturating_sub(1) {
            let (a, b) = (self.r[i * ld + i], self.r[i * ld + i + 1]);
            let (cs, sn, rr) = givens(a, b);
            self.r[i * ld + i] = rr;
            self.r[i * ld + i + 1] = 0.0;
            for c in (i + 1)..(t - 1) {
                let (x, y) = (self.r[c * ld + i], self.r[c * ld + i + 1]);
                self.r[c * ld + i] = cs * x + sn * y;
                self.r[c * ld + i + 1] = cs * y - sn * x;
            }
            if sn != 0.0 {
                let (a, b) = two_cols(&mut self.j, ld, i, i + 1);
                rotate(cs, sn, &mut a[..nd], &mut b[..nd]);
            }
        }
        self.t = t - 1;
    }

    /// Resets the factorisation to `J = L^-T` (phase 2, dimension `n`) with an empty working set.
    fn reset_phase2(&mut self) {
        let n = self.n;
        self.nd = n;
        self.ld = n;
        self.t = 0;
        for &k in &self.w {
            self.pos[k] = NOT_IN;
        }
        self.w.clear();
        self.j[..n * n].copy_from_slice(&self.linv_t);
    }

    /// Resets to `J = I` in dimension `n + 1` (phase 1) with an empty working set.
    fn reset_phase1(&mut self) {
        let n1 = self.n + 1;
        self.nd = n1;
        self.ld = n1;
        self.t = 0;
        for &k in &self.w {
            self.pos[k] = NOT_IN;
        }
        self.w.clear();
        self.j[..n1 * n1].fill(0.0);
        for i in 0..n1 {
            self.j[i * n1 + i] = 1.0;
        }
    }

    /// `d = J' v` over the first `nd` entries of `v`.
    ///
    /// The entries of `g` at the variables whose bounds are in the working set are left out
    /// (`masked`), and `multipliers_from_d` adds them back exactly: `g_j e_j` is `+-g_j` times
    /// the bound's own normal, so its multiplier takes `+-g_j` and no other multiplier and no
    /// step changes. Through `J` they would be mixed in with rounding `1e-16 |g_j| |J|`, which
    /// for a fixed variable with `g_j = 2.9e76` swamped the rest (the step came out at 1.8e59,
    /// the other multipliers at -9e58).
    fn jt_vec(&mut self, use_g: bool) {
        let (nd, ld, t) = (self.nd, self.ld, self.t);
        let v = if use_g { &self.g } else { &self.p };
        let (lo, n) = (self.me + self.mi, self.n);
        // Only when the largest entry of v is at a bound of the working set can leaving the
        // bounds' entries out matter (otherwise their rounding is below that of the rest).
        let mut gb = 0.0_f64;
        for &k in &self.w[..t] {
            // bounds are the internal indices lo..lo + 2n (lower, then upper)
            let j = k.wrapping_sub(lo);
            if j < 2 * n {
                gb = gb.max(v[if j < n { j } else { j - n }].abs());
            }
        }
        let masked = gb > 0.0 && gb >= norm_inf(&v[..n]);
        if masked {
            self.hh[..nd].copy_from_slice(&v[..nd]);
            for &k in &self.w[..t] {
                let j = k.wrapping_sub(lo);
                if j < 2 * n {
                    self.hh[if j < n { j } else { j - n }] = 0.0;
                }
            }
        }
        self.masked = masked;
        let v = if masked { &self.hh } else { v };
        for c in 0..nd {
            self.d[c] = dot(&self.j[c * ld..c * ld + nd], &v[..nd]);
        }
    }

    /// `|g|_inf` for the release tolerance, without the entries `jt_vec` left out: a bound's
    /// multiplier of 1e300 must not make a row's -1e7 look like rounding.
    fn gradient_scale(&self) -> f64 {
        let n = self.n;
        if self.masked {
            norm_inf(&self.hh[..n])
        } else {
            norm_inf(&self.g[..n])
        }
    }

    /// `lam = R^-1 d[..t]` (thesis D.33, back substitution).
    fn multipliers_from_d(&mut self) {
        let (t, ld) = (self.t, self.ld);
        for i in (0..t).rev() {
            let mut s = self.d[i];
            for c in (i + 1)..t {
                s -= self.r[c * ld + i] * self.lam[c];
            }
            self.lam[i] = s / self.r[i * ld + i];
        }
        if self.masked {
            // the bounds' own entries of g, left out of d by `jt_vec`
            let (lo, n) = (self.me + self.mi, self.n);
            for i in 0..t {
                let j = self.w[i].wrapping_sub(lo);
                if j < n {
                    self.lam[i] += self.g[j];
                } else if j < 2 * n {
                    self.lam[i] -= self.g[j - n];
                }
            }
        }
    }

    /// `g = G x + c` (phase 2).
    fn gradient(&mut self, pb: &Problem) {
        let n = self.n;
        for i in 0..n {
            self.g[i] = dot(&pb.hessian[i * n..i * n + n], &self.x[..n]) + pb.linear[i];
        }
        self.gsig = self.obj_scale;
        if self.obj_scale != 1.0 {
            // s (Gx + c), unless that would leave [2^-900, 2^900] (a tiny G scaled up and a
            // large c): then (Gx + c) scaled to about 1, and phase 2 scales its step back.
            let big = norm_inf(&self.g[..n]);
            let sg = self.obj_scale * big;
            if big > 0.0 && big.is_finite() && !(2f64.powi(-900)..=2f64.powi(900)).contains(&sg) {
                let e = big.log2().floor().clamp(-1022.0, 1022.0) as i32;
                self.gsig = 2f64.powi(-e);
            }
            let s = self.gsig;
            self.g[..n].iter_mut().for_each(|v| *v *= s);
        }
    }

    /// `g` (`gradient`) and `d = J'g`, with `g` scaled down by a power of 2 (and `gsig` with
    /// it) if `J'g` would overflow: `|J'g|_inf`, or `None` if even that overflows.
    fn gradient_in_j(&mut self, pb: &Problem) -> Option<f64> {
        let n = self.n;
        self.gradient(pb);
        self.jt_vec(true);
        let dn = norm_inf(&self.d[..n]);
        if dn <= 2f64.powi(1000) {
            return Some(dn);
        }
        let big = norm_inf(&self.g[..n]);
        if !(big.is_finite() && big > 0.0) {
            return None;
        }
        let f = 2f64.powi(-(big.log2().floor().clamp(-1022.0, 1022.0) as i32));
        self.g[..n].iter_mut().for_each(|v| *v *= f);
        self.gsig *= f;
        self.jt_vec(true);
        let dn = norm_inf(&self.d[..n]);
        dn.is_finite().then_some(dn)
    }

    /// Residuals `a_k'x - b_k` of every existing constraint, from scratch (by family: rows
    /// are contiguous slices, bounds are single entries).
    fn residuals(&mut self, pb: &Problem) {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let x = &self.x[..n];
        for (i, a) in pb.eq_normals.chunks_exact(n).enumerate() {
            self.res[i] = dot(a, x) - pb.eq_rhs[i];
        }
        let rows = &mut self.res[me..me + mi];
        kernels::matvec_by_col(&pb.ineq_by_var, x, rows);
        for (r, b) in rows.iter_mut().zip(&pb.ineq_lower) {
            *r -= b;
        }
        for &j in &self.lo_idx {
            self.res[me + mi + j] = x[j] - pb.lower[j];
        }
        for &j in &self.up_idx {
            self.res[me + mi + n + j] = pb.upper[j] - x[j];
        }
        for &j in &self.fix_idx {
            self.res[me + mi + j] = x[j] - pb.lower[j];
        }
    }

    /// A solve (`run_inner`), with its optimum verified: if the final point violates a
    /// constraint beyond the feasibility tolerance (from fresh residuals; rounding of `a'x`
    /// allowed for), the solve restarts once from the final working set, whose minimiser is
    /// computed from scratch, and a second failure is a breakdown. Iterates of size 1e283 on
    /// the way to an optimum of size 1e5 (a linear term of 1e300) lose the optimum to
    /// cancellation; the restart starts near it. Reported as a breakdown too if a dependency
    /// test overflowed: an optimum or an infeasibility certificate decided on it would not be
    /// one.
    fn run(&mut self, pb: &Problem, st: &Settings, warm: &[ConstraintId]) -> Status {
        self.overflow = false;
        let mut status = self.run_inner(pb, st, warm);
        if status == Status::Optimal && !self.feasible_or_refined(pb, st) {
            let iterations = self.iterations;
            let mut restart = std::mem::take(&mut self.restart);
            restart.clear();
            restart.extend_from_slice(&self.working_set);
            status = self.run_inner(pb, st, &restart);
            self.restart = restart;
            self.iterations += iterations;
            if status == Status::Optimal && !self.feasible_or_refined(pb, st) {
                self.overflow = true; // reported as a breakdown below
            }
        }
        if self.overflow && matches!(status, Status::Optimal | Status::Infeasible { .. }) {
            return self.broke_down(pb);
        }
        status
    }

    /// A numerical breakdown: no point, no multipliers, the factorisation not reused.
    fn broke_down(&mut self, pb: &Problem) -> Status {
        self.factor_ok = false;
        self.x.fill(0.0);
        self.objective = pb.constant;
        self.kkt = Kkt::default();
        self.working_set.clear();
        self.conflicting.clear();
        self.clear_multipliers();
        Status::NumericalBreakdown
    }

    /// Every multiplier to zero.
    fn clear_multipliers(&mut self) {
        for v in [
            &mut self.mult_eq,
            &mut self.mult_ineq,
            &mut self.mult_lo,
            &mut self.mult_up,
        ] {
            v.fill(0.0);
        }
    }

    /// Whether the optimum just found is feasible (`verified_feasible`), after up to two steps
    /// of iterative refinement on its working set if it is not: an ill-conditioned `J` (G's
    /// pivots 1e-7 of each other) computes even a vertex of fixed variables to 1e-7 only.
    /// `primal` is the largest absolute violation: at most the tolerance passes at once (the
    /// common case), anything above is checked row by row against its own scale.
    fn feasible_or_refined(&mut self, pb: &Problem, st: &Settings) -> bool {
        let ok = |ws: &Self| {
            (ws.kkt.primal <= st.feasibility_tolerance || ws.verified_feasible(pb, st))
                && ws.members_active(pb, st)
                && ws.kkt_verified(pb)
        };
        if ok(self) {
            return true;
        }
        for _ in 0..2 {
            self.refine(pb, st);
            if !self.x[..self.n].iter().all(|v| v.is_finite()) {
                return false;
            }
            self.working_set.clear();
            self.clear_multipliers();
            self.lam_current = false;
            self.finish(pb, true);
            if ok(self) {
                return true;
            }
            if self.least_squares_multipliers(pb) {
                self.working_set.clear();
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
    /// that failed its verification comes here): `R^-1 J1'g` goes through `J = L^-T Q`,
    /// whose rounding grows with G's condition (G's pivots 3e-13 of its diagonal left a
    /// stationarity residual of 5e-5 that no refinement of `x` removed). Leaves `g` and
    /// `lam` current for `finish`; false (nothing changed) if there is nothing to fit or the
    /// fit is not finite.
    fn least_squares_multipliers(&mut self, pb: &Problem) -> bool {
        use faer::linalg::solvers::SolveLstsq;
        let (n, t) = (self.n, self.t);
        if t == 0 || t > n {
            return false;
        }
        self.gradient(pb);
        let mut e = vec![0.0; n];
        let normals = faer::Mat::<f64>::from_fn(n, t, |i, c| {
            e.fill(0.0);
            e[i] = 1.0;
            self.normal_dot(pb, self.w[c], &e)
        });
        let g = faer::Mat::<f64>::from_fn(n, 1, |i, _| self.g[i]);
        let lam = normals.col_piv_qr().solve_lstsq(&g);
        if !(0..t).all(|c| lam[(c, 0)].is_finite()) {
            self.lam_current = false;
            return false;
        }
        for c in 0..t {
            self.lam[c] = lam[(c, 0)];
        }
        self.lam_current = true;
        true
    }

    /// Whether every member of the working set is active at `x` (residuals fresh) to the
    /// tolerance of `verified_feasible`: iterates of size 4e11 (nearly parallel rows) on the
    /// way to an optimum of size 1 leave a member's residual at 4e-5 by cancellation.
    fn members_active(&self, pb: &Problem, st: &Settings) -> bool {
        let ftol = st.feasibility_tolerance;
        let members = || self.w[..self.t].iter().map(|&k| (k, self.res[k].abs()));
        if members().all(|(_, r)| r <= ftol) {
            return true;
        }
        let xs = norm_inf(&self.x[..self.n]);
        let rows = self.me + self.mi;
        members().all(|(k, r)| {
            let round = if k < rows {
                (ftol * xs) * self.anorm[k]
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
    fn kkt_verified(&self, pb: &Problem) -> bool {
        let k = &self.kkt;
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
        let lmax = [&self.mult_eq, &self.mult_ineq, &self.mult_lo, &self.mult_up]
            .iter()
            .fold(0.0_f64, |a, v| a.max(norm_inf(v)));
        let xmax = norm_inf(&self.x[..self.n]);
        let scale = 1.0 + (gmax + amax) * xmax + bmax + cmax + xmax;
        k.dual <= KKT_VERIFY * (1.0 + lmax)
            && k.stationarity <= KKT_VERIFY * (scale + amax.max(1.0) * lmax)
            && k.complementarity <= KKT_VERIFY * scale * (1.0 + lmax)
    }

    /// One step of iterative refinement of `x` on the working set (phase 2's factorisation):
    /// `x += J1 R^-T (b_W - N'x)`, the least G-norm correction that makes the members active,
    /// then `x -= J2 J2' (Gx + c)`, the Newton step to the minimiser on their intersection
    /// (it leaves `N'x` as it is): a point 1e-13 from a vertex of a G of norm 1e12 is a
    /// stationarity residual of 1e-2. The Newton step is cut where it would cross a
    /// constraint off the working set (phase 2's ratio test): on a nearly singular reduced
    /// Hessian a residual of 3e-5 asked for a step of 2e5, past a bound.
    fn refine(&mut self, pb: &Problem, st: &Settings) {
        let (n, t, ld) = (self.n, self.t, self.ld);
        for i in 0..t {
            let k = self.w[i];
            let r = self.rhs(pb, k) - self.normal_dot(pb, k, &self.x[..n]);
            let s = dot(&self.r[i * ld..i * ld + i], &self.lam[..i]);
            self.lam[i] = (r - s) / self.r[i * ld + i];
        }
        for c in 0..t {
            let coef = self.lam[c];
            axpy(coef, &self.j[c * ld..c * ld + n], &mut self.x[..n]);
        }
        if self.gradient_in_j(pb).is_none() {
            return;
        }
        // d = J'g in units of sigma (Gx + c): the full step is obj_scale / sigma of -J2 d
        let full = self.obj_scale / self.gsig;
        self.p[..n].fill(0.0);
        for c in t..n {
            let coef = -self.d[c];
            axpy(coef, &self.j[c * ld..c * ld + n], &mut self.p[..n]);
        }
        self.residuals(pb);
        self.clear_skips();
        let (alpha_max, _) = self.ratio_test(pb, false, false, full, st.feasibility_tolerance);
        let alpha = alpha_max.min(full);
        axpy(alpha, &self.p[..n], &mut self.x[..n]);
    }

    /// Whether the current `x` (residuals fresh, as `finish` leaves them) satisfies every
    /// constraint to `feasibility_tolerance * (1 + |b| + |a| |x|_inf)` (a bound to
    /// `feasibility_tolerance * (1 + |b|)`): the tolerance of the settings plus the rounding of
    /// `a'x`.
    fn verified_feasible(&self, pb: &Problem, st: &Settings) -> bool {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let ftol = st.feasibility_tolerance;
        let xs = norm_inf(&self.x[..n]);
        let eq_ok = (0..me).all(|k| {
            self.res[k].abs() <= (ftol * (1.0 + pb.eq_rhs[k].abs()) + (ftol * xs) * self.anorm[k])
        });
        let rows_ok = (me..me + mi).all(|k| {
            -self.res[k] <= ftol * (1.0 + pb.ineq_lower[k - me].abs()) + (ftol * xs) * self.anorm[k]
        });
        // A bound's residual x_j - l_j has no rounding to allow for (and |x| must not excuse
        // an x_j that is off by 5.6e41 because x0 is off by 1.8e59).
        let fixed_ok = self
            .fix_idx
            .iter()
            .all(|&j| self.res[me + mi + j].abs() <= ftol * (1.0 + pb.lower[j].abs()));
        let lo_ok = self
            .lo_idx
            .iter()
            .all(|&j| -self.res[me + mi + j] <= ftol * (1.0 + pb.lower[j].abs()));
        let up_ok = self
            .up_idx
            .iter()
            .all(|&j| -self.res[me + mi + n + j] <= ftol * (1.0 + pb.upper[j].abs()));
        eq_ok && rows_ok && fixed_ok && lo_ok && up_ok
    }

    fn run_inner(&mut self, pb: &Problem, st: &Settings, warm: &[ConstraintId]) -> Status {
        let (n, me, mi) = (pb.n(), pb.n_equalities(), pb.n_inequalities());
        // What can be kept from the last solve: L^-T if G is the same (compared entry by entry,
        // ~n^2 comparisons against ~n^3/2 flops of set-up), and the whole factorisation of the
        // working set if the rows and the fixed variables are the same too and the warm start
        // is the last working set: the common case along a sweep of c and b.
        let same_shape =
            self.n == n && self.me == me && self.mi == mi && self.pos.len() == me + mi + 2 * n + 1;
        let same_g = same_shape && self.chol_ok && self.cache_g == pb.hessian;
        let same_rows =
            same_g && self.cache_eq == pb.eq_normals && self.cache_ineq == pb.ineq_normals;
        let same_fixed =
            same_shape && (0..n).all(|j| self.fixed[j] == (pb.lower[j] == pb.upper[j]));
        let keep_factor = same_rows
            && same_fixed
            && self.factor_ok
            && self.ld == n
            && warm == self.working_set.as_slice();
        self.factor_ok = false;
        self.lam_current = false;
        if !keep_factor {
            for &k in &self.w {
                if let Some(p) = self.pos.get_mut(k) {
                    *p = NOT_IN;
                }
            }
            self.w.clear();
            self.t = 0;
        }
        self.size_for(pb);
        self.iterations = 0;
        self.working_set.clear();
        self.conflicting.clear();
        self.mult_eq.fill(0.0);
        self.mult_ineq.fill(0.0);
        self.mult_lo.fill(0.0);
        self.mult_up.fill(0.0);
        self.x.fill(0.0);
        self.objective = pb.constant;
        self.kkt = Kkt::default();
        self.lo_idx.clear();
        self.up_idx.clear();
        self.fix_idx.clear();
        for j in 0..n {
            let fixed = pb.lower[j] == pb.upper[j];
            self.fixed[j] = fixed;
            if fixed {
                self.fix_idx.push(j);
            } else {
                if pb.lower[j].is_finite() {
                    self.lo_idx.push(j);
                }
                if pb.upper[j].is_finite() {
                    self.up_idx.push(j);
                }
            }
        }
        if !same_rows {
            self.anorm[..me].copy_from_slice(&pb.eq_norms);
            self.anorm[me..me + mi].copy_from_slice(&pb.ineq_norms);
            self.anorm[me + mi..].fill(1.0);
            for k in 0..self.m {
                let an = self.anorm[k];
                self.elastic[k] = if an > 0.0 && an.is_finite() { an } else { 1.0 };
            }
            resize(&mut self.cache_eq, pb.eq_normals.len(), 0.0);
            self.cache_eq.copy_from_slice(&pb.eq_normals);
            resize(&mut self.cache_ineq, pb.ineq_normals.len(), 0.0);
            self.cache_ineq.copy_from_slice(&pb.ineq_normals);
        }

        // Thesis figure D.1, step 1: is G positive definite?
        if !same_g {
            self.chol_ok = false;
            self.obj_scale = objective_scale(&pb.hessian, n);
            let scaled = self.obj_scale != 1.0;
            if scaled || n > 8 {
                self.chol[..n * n].copy_from_slice(&pb.hessian);
                if scaled {
                    self.chol[..n * n]
                        .iter_mut()
                        .for_each(|v| *v *= self.obj_scale);
                }
            }
            let res = if n <= 8 {
                let g = if scaled { &self.chol } else { &pb.hessian };
                kernels::cholesky_inverse_small(g, &mut self.linv_t, n, PIVOT_TINY)
            } else {
                let Some(mem) = self.mem.as_mut() else {
                    return Status::NumericalBreakdown;
                };
                kernels::cholesky_inverse(
                    &mut self.chol,
                    &mut self.linv_t,
                    n,
                    PIVOT_TINY,
                    &mut mem.0,
                )
            };
            if let Err(e) = res {
                return Status::NotPositiveDefinite {
                    pivot: e.pivot,
                    value: e.value / self.obj_scale,
                };
            }
            resize(&mut self.cache_g, n * n, 0.0);
            self.cache_g.copy_from_slice(&pb.hessian);
            self.chol_ok = true;
        }

        let dep = st.dependency_tolerance;
        if !keep_factor {
            // Working set: equalities, then the warm start.
            self.reset_phase2();
            for k in 0..me {
                let _dependent = !self.try_add(pb, k, false, dep);
            }
            for idx in 0..self.fix_idx.len() {
                let k = me + mi + self.fix_idx[idx];
                let _dependent = !self.try_add(pb, k, false, dep);
            }
            for &id in warm {
                let mut k = self.index_of(id);
                if let ConstraintId::Upper(j) = id
                    && self.fixed[j]
                {
                    k = self.index_of(ConstraintId::Lower(j));
                }
                // a bound that is infinite in this problem is no constraint: skip it
                let exists = match id {
                    ConstraintId::Lower(j) => pb.lower[j].is_finite(),
                    ConstraintId::Upper(j) => pb.upper[j].is_finite(),
                    _ => true,
                };
                if exists && self.pos[k] == NOT_IN {
                    let _dependent = !self.try_add(pb, k, false, dep);
                }
            }
        }

        // The minimiser on the working set: x = -J2 J2'c + J1 R^-T b_W.
        self.eqp_point(pb, true);
        // If it overflows (c / G beyond f64, while the constraints may keep the optimum
        // small), start from the working set's point of least G-norm, J1 R^-T b_W, without
        // the crash (whose moves need a minimiser), and let phase 1 and phase 2 find the way.
        let minimiser = self.x[..n].iter().all(|v| v.is_finite());
        if !minimiser {
            self.eqp_point(pb, false);
            if !self.x[..n].iter().all(|v| v.is_finite()) {
                self.x.fill(0.0);
                return Status::NumericalBreakdown;
            }
        }
        self.residuals(pb);

        // Equalities (and fixed variables) that were dependent must still hold.
        let mut bad_eq = None;
        let eq_like = (0..me).chain(self.fix_idx.iter().map(|&j| me + mi + j));
        for k in eq_like {
            if self.pos[k] == NOT_IN {
                let tol = st.feasibility_tolerance * (1.0 + self.rhs(pb, k).abs());
                if self.res[k].abs() > tol {
                    bad_eq = Some(k);
                    break;
                }
            }
        }
        if let Some(k) = bad_eq {
            // A dependent, inconsistent equality: it and the equalities it depends on.
            let viol = self.res[k].abs();
            self.conflicting.push(self.id(k));
            for &kk in &self.w {
                if self.is_equality(kk) {
                    self.conflicting.push(self.id(kk));
                }
            }
            self.finish(pb, false);
            return Status::Infeasible { violation: viol };
        }

        let ftol = st.feasibility_tolerance;
        let xs = norm_inf(&self.x[..n]);
        let (mut worst, mut worst_k) = self.most_violated(pb, CRASH_TINY, xs);
        // Crash (not in appendix D): while the minimiser on the working set violates a row,
        // add the most violated one and move to the new minimiser, as long as the rows stay
        // independent and fewer than n. Along the way x is not feasible, so this is a guess of
        // the active set, not a primal step; it usually ends at a feasible point close to the
        // optimum, where phase 2 only releases the rows with negative multipliers. If it does
        // not, phase 1 starts from where it stopped.
        let dep = st.dependency_tolerance;
        // the point with the least largest violation seen, where phase 1 starts if needed
        let mut best = worst;
        self.x_save[..n].copy_from_slice(&self.x[..n]);
        let mut rounds = 0;
        while minimiser
            && worst_k != NOT_IN
            && rounds < 3 * n
            && self.iterations < st.max_iterations
        {
            rounds += 1;
            let k = worst_k;
            let stuck = self.t == n || {
                self.jt_normal(pb, k, false);
                !self.independent(dep)
            };
            if stuck && self.most_violated(pb, ftol, 0.0).1 == NOT_IN {
                // only violations within the feasibility tolerance are left: x is feasible
                worst_k = NOT_IN;
                break;
            }
            if stuck {
                // No room for the violated row: release the member with the most negative
                // multiplier (it is not in the optimal working set) and move to the minimiser
                // on the rest. If every multiplier is non-negative, give up: phase 1.
                if self.gradient_in_j(pb).is_none() {
                    self.x.fill(0.0);
                    return Status::NumericalBreakdown;
                }
                self.multipliers_from_d();
                let gscale = self.gradient_scale();
                let Some(q) = self.pick_release(false, gscale, st) else {
                    break;
                };
                self.release(pb, q);
                self.iterations += 1;
                let Some(found) = self.crash_recompute(pb) else {
                    return Status::NumericalBreakdown;
                };
                (worst, worst_k) = found;
                if worst_k != NOT_IN && worst < best {
                    best = worst;
                    self.x_save[..n].copy_from_slice(&self.x[..n]);
                }
                continue;
            }
            // The new minimiser is x + tau z with z = J2 J2'a_k (G-conjugate to the working
            // set, so the rows already in it stay active) and tau = -r_k / |J2'a_k|^2: the
            // primal half of a Goldfarb-Idnani step, O(n^2 + m n) instead of a fresh solve.
            let (t, ld) = (self.t, self.ld);
            self.p[..n].fill(0.0);
            let az = self.tail2; // a_k'z = |J2'a_k|^2
            for c in t..n {
                let coef = self.dk[c];
                axpy(coef, &self.j[c * ld..c * ld + n], &mut self.p[..n]);
            }
            let tau = -self.res[k] / az;
            if !tau.is_finite() {
                break;
            }
            self.add_column_with(k, true);
            self.iterations += 1;
            (worst, worst_k) = self.crash_move(pb, CRASH_TINY, tau);
            if tau.abs() * norm_inf(&self.p[..n]) > CANCELLATION * (1.0 + norm_inf(&self.x[..n])) {
                // The move cancelled most of x (a nearly singular or tiny G puts the previous
                // minimiser far away): x + tau z and the residuals updated by tau a'z carry
                // rounding of the size of the move, not of x. Recompute both from scratch.
                let Some(found) = self.crash_recompute(pb) else {
                    return Status::NumericalBreakdown;
                };
                (worst, worst_k) = found;
            }
            if worst_k != NOT_IN && worst < best {
                best = worst;
                self.x_save[..n].copy_from_slice(&self.x[..n]);
            }
        }
        if worst_k != NOT_IN && self.most_violated(pb, ftol, 0.0).1 == NOT_IN {
            worst_k = NOT_IN; // what is left is within the feasibility tolerance
        }
        let mut stationary = minimiser;
        if worst_k != NOT_IN {
            // the crash failed: phase 1 from the least violated point it saw
            self.x[..n].copy_from_slice(&self.x_save[..n]);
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
        if !self.x[..n].iter().all(|v| v.is_finite()) || !self.objective.is_finite() {
            self.x.fill(0.0);
            self.objective = pb.constant;
            self.working_set.clear();
            return Status::NumericalBreakdown;
        }
        self.factor_ok = status == Status::Optimal && self.ld == n;
        status
    }

    /// The crash's minimiser on the working set and its residuals computed from scratch, and
    /// the most violated constraint there; `None` (x zeroed) if the minimiser overflows.
    fn crash_recompute(&mut self, pb: &Problem) -> Option<(f64, usize)> {
        let n = self.n;
        self.eqp_point(pb, true);
        if !self.x[..n].iter().all(|v| v.is_finite()) {
            self.x.fill(0.0);
            return None;
        }
        self.residuals(pb);
        let xs = norm_inf(&self.x[..n]);
        Some(self.most_violated(pb, CRASH_TINY, xs))
    }

    /// The most violated inequality-like row off the working set, beyond the feasibility
    /// tolerance: `(violation, k)`, `k = NOT_IN` if none.
    fn most_violated(&self, pb: &Problem, rel: f64, xs: f64) -> (f64, usize) {
        // Used in the crash only, where every residual is current and the members' are 0 to
        // rounding: no branch on membership (as in `crash_move`).
        let (n, me, mi) = (self.n, self.me, self.mi);
        let mut worst = 0.0_f64;
        let mut worst_k = NOT_IN;
        let mut check = |k: usize, r: f64, b: f64, an: f64| {
            // (rel xs) an, not rel (xs an): |x| 1e8 times a row of 1e300 overflows
            let score = if r < -(rel * (1.0 + b.abs()) + (rel * xs) * an) {
                -r
            } else {
                0.0
            };
            if score > worst {
                worst = score;
                worst_k = k;
            }
        };
        let rows = self.res[me..me + mi]
            .iter()
            .zip(&pb.ineq_lower)
            .zip(&self.anorm[me..me + mi]);
        for (i, ((&r, &b), &an)) in rows.enumerate() {
            check(me + i, r, b, an);
        }
        for &j in &self.lo_idx {
            // a bound's residual has no rounding to allow for: no |x| term (an = 0)
            check(me + mi + j, self.res[me + mi + j], pb.lower[j], 0.0);
        }
        for &j in &self.up_idx {
            check(me + mi + n + j, self.res[me + mi + n + j], pb.upper[j], 0.0);
        }
        (worst, worst_k)
    }

    /// One pass for a crash move: `x += tau p`, each residual off the working set updated
    /// by `tau a_i'p`, and the most violated row found (`step`, `ratio_test` and
    /// `most_violated` fused: the crash needs no ratio test).
    fn crash_move(&mut self, pb: &Problem, rel: f64, tau: f64) -> (f64, usize) {
        let (n, me, mi) = (self.n, self.me, self.mi);
        for i in 0..n {
            self.x[i] += tau * self.p[i];
        }
        let xs = norm_inf(&self.x[..n]);
        let p = &self.p[..n];
        let mut worst = 0.0_f64;
        let mut worst_k = NOT_IN;
        kernels::matvec_by_col(&pb.ineq_by_var, p, &mut self.ap[me..me + mi]);
        // Every row is updated, members of the working set too (their a_i'z is 0 to
        // rounding, so their residual stays 0 to rounding and never scores as violated):
        // no branch on membership, zipped slices without bounds checks.
        let rows = self.res[me..me + mi]
            .iter_mut()
            .zip(&self.ap[me..me + mi])
            .zip(&pb.ineq_lower)
            .zip(&self.anorm[me..me + mi]);
        for (i, (((r, &az), &b), &an)) in rows.enumerate() {
            let v = *r + tau * az;
            *r = v;
            let score = if v < -(rel * (1.0 + b.abs()) + (rel * xs) * an) {
                -v
            } else {
                0.0
            };
            if score > worst {
                worst = score;
                worst_k = me + i;
            }
        }
        // Bound residuals straight from x (exact, and again no branch on membership). Exact,
        // so no |x| term in the threshold: a bound of 1.3e-8 beside |x| = 3e7 is still seen
        // (members are snapped onto their bound first, so that x + tau z's rounding in x_j
        // does not count as a violation).
        for &j in &self.lo_idx {
            if self.pos[me + mi + j] != NOT_IN {
                self.x[j] = pb.lower[j];
            }
        }
        for &j in &self.up_idx {
            if self.pos[me + mi + n + j] != NOT_IN {
                self.x[j] = pb.upper[j];
            }
        }
        let x = &self.x[..n];
        let mut check = |k: usize, r: f64, b: f64| {
            let score = if r < -rel * (1.0 + b.abs()) { -r } else { 0.0 };
            if score > worst {
                worst = score;
                worst_k = k;
            }
        };
        for &j in &self.lo_idx {
            let r = x[j] - pb.lower[j];
            self.res[me + mi + j] = r;
            check(me + mi + j, r, pb.lower[j]);
        }
        for &j in &self.up_idx {
            let r = pb.upper[j] - x[j];
            self.res[me + mi + n + j] = r;
            check(me + mi + n + j, r, pb.upper[j]);
        }
        (worst, worst_k)
    }

    /// `x = -J2 J2'c + J1 R^-T b_W`, the minimiser on the working set; without the first term
    /// (`with_c = false`), the point of least G-norm on it.
    fn eqp_point(&mut self, pb: &Problem, with_c: bool) {
        let (n, t, ld) = (self.n, self.t, self.ld);
        self.x[..n].fill(0.0);
        if with_c {
            self.g[..n].copy_from_slice(&pb.linear);
            if self.obj_scale != 1.0 {
                let s = self.obj_scale;
                self.g[..n].iter_mut().for_each(|v| *v *= s);
            }
            self.jt_vec(true);
            for c in t..n {
                let coef = -self.d[c];
                axpy(coef, &self.j[c * ld..c * ld + n], &mut self.x[..n]);
            }
        }
        // w = R^-T b_W by forward substitution (column i of R is contiguous); reuse lam.
        for i in 0..t {
            let b = self.rhs(pb, self.w[i]);
            let s = dot(&self.r[i * ld..i * ld + i], &self.lam[..i]);
            self.lam[i] = (b - s) / self.r[i * ld + i];
        }
        for c in 0..t {
            let coef = self.lam[c];
            axpy(coef, &self.j[c * ld..c * ld + n], &mut self.x[..n]);
        }
    }

    /// Ratio test (thesis D.18-D.23) over the inequality-like constraints off the working set.
    /// `p` holds the step (with `p[n]` the elastic component in phase 1). Fills `ap` with
    /// `a_k'p` (x part only). Returns `(alpha_max, k)` (`k = NOT_IN` if nothing blocks).
    ///
    /// A constraint whose rate `-a'p / |a|` is at rounding level (`STEP_TINY |p|`) does not
    /// block, unless a step of `reach` (phase 2's full step; 0 in phase 1) would leave it
    /// violated beyond `ftol (1 + |b|)`: beside components of 1e12, a bound's `p_j = -1.07`
    /// is below `1e-12 |p|` and real (found by the `qp_solve` fuzz target).
    fn ratio_test(
        &mut self,
        pb: &Problem,
        phase1: bool,
        bland: bool,
        reach: f64,
        ftol: f64,
    ) -> (f64, usize) {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let pnorm = norm_inf(&self.p[..self.nd]);
        let thr = STEP_TINY * pnorm;
        let ps = if phase1 { self.p[n] } else { 0.0 };
        let s = if phase1 { self.x[n] } else { 0.0 };
        let mut best = f64::INFINITY;
        let mut best_k = NOT_IN;
        let mut best_rate = 0.0;
        // `ap` and `res` include the elastic part in phase 1: `e_k p_s` and `e_k s`
        let mut consider = |k: usize, ap: f64, res: f64, anorm: f64, b: f64, skip: bool| {
            if ap < 0.0 && !skip {
                let rate = -ap / anorm;
                if rate > thr || res + reach * ap < -ftol * (1.0 + b.abs()) {
                    let alpha = res.max(0.0) / -ap;
                    let better = alpha < best
                        || (alpha == best && if bland { k < best_k } else { rate > best_rate });
                    if better {
                        best = alpha;
                        best_k = k;
                        best_rate = rate;
                    }
                }
            }
        };
        let p = &self.p[..n];
        kernels::matvec_by_col(&pb.ineq_by_var, p, &mut self.ap[me..me + mi]);
        if phase1 {
            for k in me..me + mi {
                if self.pos[k] != NOT_IN {
                    continue;
                }
                let e = self.elastic[k];
                consider(
                    k,
                    self.ap[k] + ps * e,
                    self.res[k] + s * e,
                    self.anorm[k],
                    pb.ineq_lower[k - me],
                    self.skip[k],
                );
            }
        } else {
            for k in me..me + mi {
                if self.pos[k] != NOT_IN {
                    continue;
                }
                let b = pb.ineq_lower[k - me];
                consider(k, self.ap[k], self.res[k], self.anorm[k], b, self.skip[k]);
            }
        }
        for &j in &self.lo_idx {
            let k = me + mi + j;
            if self.pos[k] != NOT_IN {
                continue;
            }
            self.ap[k] = p[j];
            consider(
                k,
                p[j] + ps,
                self.res[k] + s,
                1.0,
                pb.lower[j],
                self.skip[k],
            );
        }
        for &j in &self.up_idx {
            let k = me + mi + n + j;
            if self.pos[k] != NOT_IN {
                continue;
            }
            self.ap[k] = -p[j];
            consider(
                k,
                ps - p[j],
                self.res[k] + s,
                1.0,
                pb.upper[j],
                self.skip[k],
            );
        }
        if phase1 {
            let k = self.m - 1; // the elastic bound s >= 0
            if self.pos[k] == NOT_IN && ps < 0.0 {
                let alpha = s.max(0.0) / -ps;
                if alpha <= best {
                    best = alpha;
                    best_k = k;
                }
            }
        }
        (best, best_k)
    }

    /// Moves `x` by `alpha p` and updates the residuals off the working set.
    fn step(&mut self, alpha: f64) {
        let (n, nd, me, mi) = (self.n, self.nd, self.me, self.mi);
        for i in 0..nd {
            self.x[i] += alpha * self.p[i];
        }
        for k in me..me + mi {
            if self.pos[k] == NOT_IN {
                self.res[k] += alpha * self.ap[k];
            }
        }
        for &j in &self.lo_idx {
            let k = me + mi + j;
            if self.pos[k] == NOT_IN {
                self.res[k] += alpha * self.ap[k];
            }
        }
        for &j in &self.up_idx {
            let k = me + mi + n + j;
            if self.pos[k] == NOT_IN {
                self.res[k] += alpha * self.ap[k];
            }
        }
    }

    fn clear_skips(&mut self) {
        self.skip.fill(false);
    }

    /// The largest scaled violation `-res_k / e_k` of an inequality-like constraint (rows and
    /// non-fixed bounds) and its index: the elastic variable at which phase 1 starts.
    fn largest_scaled_violation(&self) -> (f64, usize) {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let mut worst = 0.0_f64;
        let mut worst_k = NOT_IN;
        let ks = (me..me + mi)
            .chain(self.lo_idx.iter().map(|&j| me + mi + j))
            .chain(self.up_idx.iter().map(|&j| me + mi + n + j));
        for k in ks {
            let v = -self.res[k] / self.elastic[k];
            if v > worst {
                worst = v;
                worst_k = k;
            }
        }
        (worst, worst_k)
    }

    /// Phase 1: minimise the elastic variable `s` over `a_k'x + e_k s >= b_k` (equalities
    /// held) from the current `x` (residuals current) and the least `s` that makes it feasible.
    fn phase1(&mut self, pb: &Problem, st: &Settings) -> Result<(), Status> {
        let n = self.n;
        let dep = st.dependency_tolerance;
        let (s0, first) = self.largest_scaled_violation();
        if first == NOT_IN {
            return Ok(());
        }
        self.reset_phase1();
        self.x[n] = s0;
        for k in 0..self.m - 1 {
            if self.is_equality(k) {
                let _dependent = !self.try_add(pb, k, true, dep);
            }
        }
        let _added = self.try_add(pb, first, true, dep);
        let mut degenerate = 0usize;
        self.clear_skips();
        loop {
            if self.iterations >= st.max_iterations {
                return Err(Status::IterationLimit {
                    phase: Phase::FindFeasible,
                });
            }
            if self.iterations % REFRESH_EVERY == REFRESH_EVERY - 1 {
                self.residuals(pb);
            }
            let (nd, ld, t) = (self.nd, self.ld, self.t);
            // d = J' e_s: row n of J.
            self.masked = false;
            for c in 0..nd {
                self.d[c] = self.j[c * ld + n];
            }
            let dn = norm_inf(&self.d[..nd]);
            let yn = norm_inf(&self.d[t..nd]);
            let bland = degenerate >= DEGENERATE_RUN;
            if yn <= STATIONARY_TINY * dn.max(f64::MIN_POSITIVE) {
                self.multipliers_from_d();
                let q = self.pick_release(bland, 0.0, st);
                if let Some(q) = q {
                    self.release(pb, q);
                    self.iterations += 1;
                    self.clear_skips();
                    continue;
                }
                // LP optimum with s > 0: infeasible unless every violation left (in the units
                // of the rows, from fresh residuals) is within the feasibility tolerance.
                self.residuals(pb);
                let (violation, _) = self.most_violated(pb, 0.0, 0.0);
                if self.most_violated(pb, st.feasibility_tolerance, 0.0).1 == NOT_IN {
                    self.x[n] = 0.0;
                    break;
                }
                // Multipliers compared as those of normalised rows (lambda_k |a_k|): a row of
                // norm 1e105 has a multiplier 1e-105 times that of a bound of the same weight.
                let scaled = |i: usize| self.lam[i] * self.anorm[self.w[i]];
                let lmax = (0..t).map(|i| scaled(i).abs()).fold(0.0, f64::max);
                for i in 0..t {
                    let k = self.w[i];
                    if matches!(self.kind(k), Kind::Elastic) {
                        continue;
                    }
                    let keep = if self.is_equality(k) {
                        scaled(i).abs() > 1e-12 * lmax
                    } else {
                        scaled(i) > 1e-12 * lmax
                    };
                    if keep {
                        let id = self.id(k);
                        self.conflicting.push(id);
                    }
                }
                self.conflicting.sort_unstable();
                self.x[n] = 0.0;
                return Err(Status::Infeasible { violation });
            }
            // p = -J2 J2' e_s
            self.p[..nd].fill(0.0);
            for c in t..nd {
                let coef = -self.d[c];
                let (jc, p) = (&self.j[c * ld..c * ld + nd], &mut self.p[..nd]);
                axpy(coef, jc, p);
            }
            if !self.p[..nd].iter().all(|v| v.is_finite()) {
                return Err(Status::NumericalBreakdown);
            }
            let (alpha, k) = self.ratio_test(pb, true, bland, 0.0, st.feasibility_tolerance);
            if k == NOT_IN || !alpha.is_finite() {
                return Err(Status::NumericalBreakdown);
            }
            let elastic = k == self.m - 1;
            if !elastic {
                self.jt_normal(pb, k, true);
                if !self.blocking_independent(dep) {
                    self.skip[k] = true;
                    continue;
                }
            }
            self.step(alpha);
            self.iterations += 1;
            degenerate = if alpha == 0.0 { degenerate + 1 } else { 0 };
            self.clear_skips();
            if elastic || self.x[n] <= 0.0 {
                self.x[n] = 0.0;
                break;
            }
            self.add_column(k);
        }
        // Phase 2 starts from the phase-1 working set (its inequality-like members are active).
        self.w_save.clear();
        for &k in &self.w {
            if !self.is_equality(k) && !matches!(self.kind(k), Kind::Elastic) {
                self.w_save.push(k);
            }
        }
        self.reset_phase2();
        for k in 0..self.m - 1 {
            if self.is_equality(k) {
                let _dependent = !self.try_add(pb, k, false, dep);
            }
        }
        for i in 0..self.w_save.len() {
            let k = self.w_save[i];
            let _dependent = !self.try_add(pb, k, false, dep);
        }
        self.residuals(pb);
        Ok(())
    }

    /// The working-set position to release: the most negative scaled multiplier of an
    /// inequality-like member (thesis D.4 step 1 ii), or under Bland's rule the one with the
    /// smallest index. `gscale` scales the tolerance (|g|_inf in phase 2, 0 in phase 1).
    fn pick_release(&self, bland: bool, gscale: f64, st: &Settings) -> Option<usize> {
        let tol = st.optimality_tolerance * gscale.max(1.0);
        let mut best: Option<(usize, f64)> = None;
        for i in 0..self.t {
            let k = self.w[i];
            if self.is_equality(k) {
                continue;
            }
            let v = self.lam[i] * self.anorm.get(k).copied().unwrap_or(1.0);
            if v < -tol {
                let better = match best {
                    None => true,
                    Some((bi, bv)) => {
                        if bland {
                            k < self.w[bi]
                        } else {
                            v < bv
                        }
                    }
                };
                if better {
                    best = Some((i, v));
                }
            }
        }
        best.map(|(i, _)| i)
    }

    fn phase2(&mut self, pb: &Problem, st: &Settings, mut stationary: bool) -> Status {
        let n = self.n;
        let dep = st.dependency_tolerance;
        let mut degenerate = 0usize;
        // the least objective at a stationary point so far, and how many stationary points in
        // a row (each about to release a constraint) have not gone below it
        let mut least = f64::INFINITY;
        let mut stalls = 0usize;
        self.clear_skips();
        loop {
            if self.iterations >= st.max_iterations {
                return Status::IterationLimit {
                    phase: Phase::Minimise,
                };
            }
            if self.iterations % REFRESH_EVERY == REFRESH_EVERY - 1 {
                self.residuals(pb);
            }
            let (ld, t) = (self.ld, self.t);
            let Some(dn) = self.gradient_in_j(pb) else {
                return Status::NumericalBreakdown;
            };
            if !stationary {
                let yn = norm_inf(&self.d[t..n]);
                if yn <= STATIONARY_TINY * dn.max(f64::MIN_POSITIVE) {
                    stationary = true;
                }
            }
            let bland = degenerate >= DEGENERATE_RUN;
            if stationary {
                self.multipliers_from_d();
                let gscale = self.gradient_scale();
                match self.pick_release(bland, gscale, st) {
                    None => {
                        // g, d = J'g and lambda are those of the final x: finish reuses them
                        self.lam_current = true;
                        return Status::Optimal;
                    }
                    Some(q) => {
                        // In exact arithmetic the objective falls from one stationary point to
                        // the next (appendix D); when rounding decides the multipliers' signs
                        // (G's pivots 1e-13 of its diagonal) it need not, and the releases
                        // cycle (5,000 iterations between two vertices and a point at 4e12).
                        // After STALLS such points (zero-length steps aside) the current one is handed to the
                        // verification, which accepts it only if its negative multiplier is
                        // rounding (`kkt_verified`).
                        let n = self.n;
                        let f = 0.5
                            * (dot(&self.x[..n], &self.g[..n]) / self.gsig
                                + dot(&self.x[..n], &pb.linear));
                        if f < least - STALL_TINY * (1.0 + f.abs()) {
                            least = f;
                            stalls = 0;
                        } else if degenerate == 0 {
                            // (a zero-length step leaves f as it was by construction: the
                            // degenerate run and Bland's rule deal with those)
                            stalls += 1;
                            if stalls >= STALLS {
                                self.lam_current = true;
                                return Status::Optimal;
                            }
                        }
                        self.release(pb, q);
                        self.iterations += 1;
                        self.clear_skips();
                        stationary = false;
                        continue;
                    }
                }
            }
            // p = -J2 J2' g (thesis D.16-D.17 with Z = J2 and Z'GZ = I)
            self.p[..n].fill(0.0);
            for c in t..n {
                let coef = -self.d[c];
                let (jc, p) = (&self.j[c * ld..c * ld + n], &mut self.p[..n]);
                axpy(coef, jc, p);
            }
            if !self.p[..n].iter().all(|v| v.is_finite()) {
                return Status::NumericalBreakdown;
            }
            // the full step, in units of p (1 unless the gradient was rescaled)
            let full = if self.gsig == self.obj_scale {
                1.0
            } else {
                self.obj_scale / self.gsig
            };
            let (alpha_max, k) = self.ratio_test(pb, false, bland, full, st.feasibility_tolerance);
            let blocked = k != NOT_IN && alpha_max < full;
            if blocked {
                self.jt_normal(pb, k, false);
                if !self.blocking_independent(dep) {
                    self.skip[k] = true;
                    continue;
                }
            }
            let alpha = if blocked { alpha_max } else { full };
            self.step(alpha);
            self.iterations += 1;
            degenerate = if alpha == 0.0 { degenerate + 1 } else { 0 };
            self.clear_skips();
            if blocked {
                self.add_column(k);
                stationary = false;
            } else {
                stationary = true;
            }
        }
    }

    /// Fills the results: objective, multipliers by family, working set, KKT residuals.
    fn finish(&mut self, pb: &Problem, with_multipliers: bool) {
        let n = self.n;
        if self.nd != n {
            // ended in phase 1: report x only
            self.nd = n;
        }
        // A fixed variable is its bound, exactly (x = J1 R^-T b can be an ulp off, which for
        // a bound of 5e25 is a violation of 2.6e10).
        for &j in &self.fix_idx {
            self.x[j] = pb.lower[j];
        }
        // So is a bound in phase 2's working set (x_j = J1 R^-T b is rounding of |x|: an
        // activity of 1e-22 for K_j >= 0, or 1e58 off a bound of 0.2 beside |x| = 1e74); the
        // gradient follows x at the same scale, the multipliers differ by rounding.
        let mut snapped = false;
        if with_multipliers && self.ld == n {
            for i in 0..self.t {
                let (j, b) = match self.kind(self.w[i]) {
                    Kind::Lo(j) => (j, pb.lower[j]),
                    Kind::Up(j) => (j, pb.upper[j]),
                    _ => continue,
                };
                snapped |= self.x[j] != b;
                self.x[j] = b;
            }
        }
        self.residuals(pb);
        if !self.lam_current {
            self.gradient(pb);
        } else if snapped {
            let s = self.gsig;
            for i in 0..n {
                self.g[i] = s * (dot(&pb.hessian[i * n..i * n + n], &self.x[..n]) + pb.linear[i]);
            }
        }
        let with_multipliers = with_multipliers && self.ld == n;
        if with_multipliers && !self.lam_current {
            // (an overflow left here shows in the multipliers and the residuals, and `run`
            // reports the non-finite result as a breakdown)
            let _finite = self.gradient_in_j(pb);
            self.multipliers_from_d();
        }
        // back to the problem's units: g = Gx + c, multipliers over sigma (exact: a power of 2)
        let inv = 1.0 / self.gsig;
        if self.gsig != 1.0 {
            self.g[..n].iter_mut().for_each(|v| *v *= inv);
        }
        self.objective = 0.5 * dot(&self.x[..n], &self.g[..n])
            + 0.5 * dot(&self.x[..n], &pb.linear)
            + pb.constant;
        if with_multipliers {
            for i in 0..self.t {
                let k = self.w[i];
                let l = self.lam[i] * inv;
                match self.kind(k) {
                    Kind::Eq(e) => self.mult_eq[e] = l,
                    Kind::Ineq(e) => self.mult_ineq[e] = l,
                    Kind::Lo(j) => {
                        if self.fixed[j] && l < 0.0 {
                            self.mult_up[j] = -l;
                        } else {
                            self.mult_lo[j] = l;
                        }
                    }
                    Kind::Up(j) => self.mult_up[j] = l,
                    Kind::Elastic => {}
                }
                let id = if let Kind::Lo(j) = self.kind(k) {
                    if self.fixed[j] && l < 0.0 {
                        ConstraintId::Upper(j)
                    } else {
                        ConstraintId::Lower(j)
                    }
                } else {
                    self.id(k)
                };
                self.working_set.push(id);
            }
        }
        self.multipliers_reported = with_multipliers;
        self.kkt_residuals(pb);
    }

    /// Back to the rows as given (`pb`) after a solve of `rows_equilibrated`'s problem
    /// (`scaled`; `eq`, `ineq` its factors): `unscale`, and an infeasible answer's violation
    /// measured in `pb`'s units at the same point. `x`, the objective and the working set are
    /// the same. An optimum is verified again in `pb`'s units (`kkt_verified`: the scale of
    /// the multipliers changed), with the multipliers refitted if it fails (on the scaled
    /// rows: a column's scale does not change a least-squares fit), and is a breakdown if
    /// that fails too.
    fn rows_unscaled(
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
                violation: self.kkt.primal,
            },
            Status::Optimal if !self.kkt_verified(pb) => {
                if self.least_squares_multipliers(scaled) {
                    self.working_set.clear();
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
    fn unscale(&mut self, pb: &Problem, eq: &[f64], ineq: &[f64]) {
        let me = self.me;
        for (l, f) in self.mult_eq.iter_mut().zip(eq) {
            *l *= f;
        }
        for (l, f) in self.mult_ineq.iter_mut().zip(ineq) {
            *l *= f;
        }
        for (r, f) in self.res[..me].iter_mut().zip(eq) {
            *r /= f;
        }
        for (r, f) in self.res[me..].iter_mut().zip(ineq) {
            *r /= f;
        }
        self.kkt_residuals(pb);
    }

    /// `kkt` from the residuals `res`, the multipliers by family and `g = Gx + c` (in the
    /// problem's units), as `finish` leaves them.
    fn kkt_residuals(&mut self, pb: &Problem) {
        let n = self.n;
        let with_multipliers = self.multipliers_reported;
        // KKT residuals, by family
        let (me, mi) = (self.me, self.mi);
        let mut primal = 0.0_f64;
        let mut dual = 0.0_f64;
        let mut comp = 0.0_f64;
        for k in 0..me {
            primal = primal.max(self.res[k].abs());
        }
        let mut ineq = |r: f64, lam: f64| {
            primal = primal.max((-r).max(0.0));
            dual = dual.max((-lam).max(0.0));
            comp = comp.max((lam * r).abs());
        };
        for i in 0..mi {
            ineq(self.res[me + i], self.mult_ineq[i]);
        }
        for &j in &self.lo_idx {
            ineq(self.res[me + mi + j], self.mult_lo[j]);
        }
        for &j in &self.up_idx {
            ineq(self.res[me + mi + n + j], self.mult_up[j]);
        }
        for &j in &self.fix_idx {
            let r = self.res[me + mi + j];
            ineq(r, self.mult_lo[j]);
            ineq(-r, self.mult_up[j]);
        }
        // stationarity: g - A_E'l_E - A_I'l_I - l_lo + l_up (multipliers are zero off the
        // working set, so only its members contribute)
        self.p[..n].copy_from_slice(&self.g[..n]);
        if with_multipliers {
            for i in 0..self.t {
                match self.kind(self.w[i]) {
                    Kind::Eq(e) => axpy(
                        -self.mult_eq[e],
                        &pb.eq_normals[e * n..e * n + n],
                        &mut self.p[..n],
                    ),
                    Kind::Ineq(e) => axpy(
                        -self.mult_ineq[e],
                        &pb.ineq_normals[e * n..e * n + n],
                        &mut self.p[..n],
                    ),
                    Kind::Lo(j) | Kind::Up(j) => self.p[j] += self.mult_up[j] - self.mult_lo[j],
                    Kind::Elastic => {}
                }
            }
        }
        let stat = norm_inf(&self.p[..n]);
        self.kkt = Kkt {
            primal,
            dual,
            complementarity: comp,
            stationarity: stat,
        };
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use faer::{col, mat};

    fn solver() -> ActiveSetSolver {
        ActiveSetSolver::new(Settings::default()).unwrap()
    }

    /// min (x - 3)^2 on [0, 1]: the upper bound is active with multiplier 2 (3 - 1) = 4.
    #[test]
    fn one_variable_against_its_upper_bound() {
        let p = Problem::new(mat![[2.0]].as_ref(), col![-6.0].as_ref())
            .unwrap()
            .with_bounds(&[0.0], &[1.0])
            .unwrap();
        let mut s = solver();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert_eq!(s.x()[0], 1.0);
        assert_eq!(s.working_set(), &[ConstraintId::Upper(0)]);
        assert!((s.multipliers().upper[0] - 4.0).abs() < 1e-15);
        assert!((s.objective() + 5.0).abs() < 1e-15);
    }

    /// min x0^2 + x1^2 s.t. x0 + x1 = 2: x = (1, 1), multiplier 2.
    #[test]
    fn an_equality_only() {
        let p = Problem::new(
            mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
            col![0.0, 0.0].as_ref(),
        )
        .unwrap()
        .with_equalities(mat![[1.0, 1.0]].as_ref(), col![2.0].as_ref())
        .unwrap();
        let mut s = solver();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert!((s.x()[0] - 1.0).abs() < 1e-15 && (s.x()[1] - 1.0).abs() < 1e-15);
        assert!((s.multipliers().equalities[0] - 2.0).abs() < 1e-15);
        assert_eq!(s.iterations(), 0);
    }

    /// A vertex where three rows meet in the plane (one of them redundant there), reached
    /// from an infeasible start: min (x0 + 1)^2 + (x1 + 1)^2 s.t. x0 >= 1, x1 >= 1,
    /// x0 + x1 >= 2. Optimum (1, 1); the redundant row gets multiplier 0 or is left out.
    #[test]
    fn a_degenerate_vertex_from_an_infeasible_start() {
        let p = Problem::new(
            mat![[2.0, 0.0], [0.0, 2.0]].as_ref(),
            col![2.0, 2.0].as_ref(),
        )
        .unwrap()
        .with_inequalities(
            mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]].as_ref(),
            col![1.0, 1.0, 2.0].as_ref(),
        )
        .unwrap();
        let mut s = solver();
        assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
        assert!((s.x()[0] - 1.0).abs() < 1e-14 && (s.x()[1] - 1.0).abs() < 1e-14);
        let k = s.kkt();
        assert!(
            k.primal < 1e-14 && k.dual == 0.0 && k.stationarity < 1e-13,
            "{k:?}"
        );
        // 4 = l0 + l2 = l1 + l2, all >= 0
        let l = s.multipliers().inequalities;
        assert!((l[0] + l[2] - 4.0).abs() < 1e-12 && (l[1] + l[2] - 4.0).abs() < 1e-12);
    }

    /// The warm start check: the previous working set is reused and is still optimal.
    #[test]
    fn a_warm_start_from_the_optimal_working_set_takes_no_iteration() {
        let p = Problem::new(mat![[2.0]].as_ref(), col![-6.0].as_ref())
            .unwrap()
            .with_bounds(&[0.0], &[1.0])
            .unwrap();
        let mut s = solver();
        s.solve(&p).unwrap();
        let ws = s.working_set().to_vec();
        let mut p2 = p.clone();
        p2.set_linear(&[-8.0]).unwrap();
        assert_eq!(s.solve_from(&p2, &ws).unwrap(), Status::Optimal);
        assert_eq!(s.iterations(), 0);
        assert!((s.multipliers().upper[0] - 6.0).abs() < 1e-15);
    }
}
