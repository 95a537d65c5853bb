//! The small path: problems of at most [`MAX_N`] variables with inequality rows and bounds
//! only (no equalities, no fixed variables) whose `G` and rows need no scaling, which is the
//! shape of every problem the model makes (7 activities, `K >= 0`, 10 ligament rows). It works
//! on stack arrays whose size the compiler knows, and it solves in one of two ways:
//!
//! * **A warm start is checked directly.** The minimiser on the given working set comes from
//!   the reduced system of its free variables (the Cholesky factor of `G_FF`, then the
//!   `t x t` Schur complement of its rows). If that point is feasible and every multiplier is
//!   non-negative it is the optimum (0 iterations): the check of
//!   [`ActiveSetSolver::solve_from`], at the cost of a factor of the free block only.
//! * **Otherwise the dual active-set method of Goldfarb and Idnani (1983)** runs from the
//!   unconstrained minimiser `-G^-1 c`, on the same representation as the general solver
//!   (`J = L^-T Q`, `J'N = [R; 0]`, crate docs): add the most violated constraint, step in
//!   `x` along `J2 J2'a` and in the multipliers along `-R^-1 J1'a` until it is active or a
//!   member's multiplier reaches 0, and release that member. Every iterate is dual feasible,
//!   so no phase 1 is needed. A strictly convex problem has one optimum: this is the point
//!   appendix D's primal method reaches, from the other side.
//!
//! The answer is reported only after the verification every optimum passes (fresh residuals,
//! `feasible_or_refined`'s criteria without the refinement). Anything else (`G` not positive
//! definite, a conflict, the iteration cap, a failed check) leaves the problem to the general
//! solver, which reports it: the small path never decides an outcome other than an optimum.

use super::verify::{Cond, Residuals};
use super::*;
use crate::fixed::{MAX_N, dot_n, hessian_times_plus};

mod dual;
mod report;
mod warm;

/// The active set is a bit mask of the internal indices (rows, then lower, then upper bounds).
const MAX_ROWS: usize = 128 - 2 * MAX_N;

/// A pivot of `G`'s Cholesky factor (of `G_FF` in the warm check) below this times its
/// diagonal entry leaves the problem to the general solver: `G`'s condition then exceeds
/// about 1e10, where an answer verified by its residuals can still be far from the optimum
/// (regression test `releases_that_cycle_on_rounding_stop_before_the_iteration_limit`: a
/// pivot of 1.3e-13, where the dual method's verified answer was 2.7 times the optimum).
const SMALL_PIVOT: f64 = 1e-10;

/// `objective_scale` leaves `G` as it is when its largest diagonal entry is within
/// `[1 / BAND, BAND]`; the small path asks every diagonal entry to be.
const BAND: f64 = (1u64 << 40) as f64;

/// Whether `pb` has the small path's shape (checked before any work); `fits` then checks
/// its variables, on arrays of `N`.
pub(super) fn eligible(pb: &Problem) -> bool {
    (1..=MAX_N).contains(&pb.n())
        && pb.n_equalities() == 0
        && pb.n_inequalities() <= MAX_ROWS
        && pb.rows_in_band
}

/// Whether every variable has `l_j < u_j` and `G_jj` within `[1 / BAND, BAND]` (tested
/// without a branch for each).
fn fits<const N: usize>(pb: &Problem, lower: &[f64; N], upper: &[f64; N]) -> bool {
    let cols = &pb.hessian.as_chunks::<N>().0[..N];
    let mut ok = true;
    for j in 0..N {
        ok &= (lower[j] < upper[j]) & (1.0 / BAND..=BAND).contains(&cols[j][j]);
    }
    ok
}

/// `small::<N>(args)` for the problem's `N = n`.
macro_rules! with_small_n {
    ($n:expr, $f:ident($($arg:expr),*)) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            _ => None,
        }
    };
}

impl Workspace {
    /// Solves an [`eligible`] problem on the small path and fills the results; false (the
    /// results to be overwritten by the general solver) if it did not reach a verified
    /// optimum.
    pub(super) fn run_small(&mut self, pb: &Problem, st: &Settings, warm: &[ConstraintId]) -> bool {
        self.prepare_small(pb);
        let n = pb.n();
        let Some(iterations) = with_small_n!(n, solve_small(self, pb, st, warm)) else {
            return false;
        };
        self.out.iterations = iterations;
        self.out.multipliers_reported = true;
        true
    }
}

/// Internal index `k`: row `k < mi`, lower bound of `x_{k - mi}`, upper bound of
/// `x_{k - mi - N}` (as `-x_j >= -u_j`).
#[derive(Clone, Copy)]
enum Con {
    Row(usize),
    Lo(usize),
    Up(usize),
}

struct Small<'a, const N: usize> {
    pb: &'a Problem,
    /// The bounds and the linear term as arrays of `N`: indexed without a bounds check.
    lower: &'a [f64; N],
    upper: &'a [f64; N],
    linear: &'a [f64; N],
    /// The rows' normals, one array of `N` each (`mi` of them).
    rows: &'a [[f64; N]],
    /// `CRASH_TINY |l_j|` and `CRASH_TINY |u_j|`: the rounding of each bound, which
    /// `most_violated` passes over (infinite for an infinite bound, never violated).
    lower_tiny: [f64; N],
    upper_tiny: [f64; N],
    mi: usize,
    /// The members, in `R`'s order, and their multipliers; `u[q]` is the multiplier of the
    /// constraint being added.
    act: [usize; N],
    u: [f64; MAX_N + 1],
    q: usize,
    mask: u128,
    x: [f64; N],
    /// The bounds on the maps of the final working set's Kuhn-Tucker system, from the
    /// factorisation that solved it (`cold`, `warm`).
    cond: Cond,
    /// `Gx + c` at the final `x`, where the warm check computed it.
    grad: Option<[f64; N]>,
}

/// Solves on the small path: `Some(iterations)` with `x`, the multipliers, the working set and
/// the residuals at `x`, from scratch, written to `ws`, or `None`.
fn solve_small<const N: usize>(
    ws: &mut Workspace,
    pb: &Problem,
    st: &Settings,
    warm: &[ConstraintId],
) -> Option<usize> {
    let (Some(lower), Some(upper), Some(linear)) = (
        pb.lower.first_chunk::<N>(),
        pb.upper.first_chunk::<N>(),
        pb.linear.first_chunk::<N>(),
    ) else {
        return None;
    };
    if !fits(pb, lower, upper) {
        return None;
    }
    let mut s = Small::<N> {
        pb,
        lower,
        upper,
        linear,
        rows: &pb.ineq_normals.as_chunks::<N>().0[..pb.n_inequalities()],
        lower_tiny: lower.map(|l| CRASH_TINY * l.abs()),
        upper_tiny: upper.map(|u| CRASH_TINY * u.abs()),
        mi: pb.n_inequalities(),
        act: [0; N],
        u: [0.0; MAX_N + 1],
        q: 0,
        mask: 0,
        x: [0.0; N],
        cond: Cond {
            null: f64::INFINITY,
            range: f64::INFINITY,
        },
        grad: None,
    };
    let iterations = if !warm.is_empty() && s.warm(st, warm) {
        0
    } else {
        s.q = 0;
        s.mask = 0;
        s.grad = None;
        s.cold(st)?
    };
    // (every entry tested, without a branch for each)
    let mut finite = true;
    for v in &s.x {
        finite &= v.is_finite();
    }
    for v in &s.u[..s.q] {
        finite &= v.is_finite();
    }
    if !finite {
        return None;
    }
    // a bound in the working set holds exactly, as `finish` has it (a warm start's already do,
    // and its gradient stays that of x)
    for &k in &s.act[..s.q] {
        let (j, b) = match s.con(k) {
            Con::Lo(j) => (j, s.lower[j]),
            Con::Up(j) => (j, s.upper[j]),
            Con::Row(_) => continue,
        };
        if s.x[j] != b {
            s.x[j] = b;
            s.grad = None;
        }
    }
    s.report(ws, st).then_some(iterations)
}

impl<const N: usize> Small<'_, N> {
    fn con(&self, k: usize) -> Con {
        if k < self.mi {
            Con::Row(k)
        } else if k < self.mi + N {
            Con::Lo(k - self.mi)
        } else {
            Con::Up(k - self.mi - N)
        }
    }

    fn row(&self, i: usize) -> &[f64; N] {
        &self.rows[i]
    }

    /// `a_k'x - b_k` at `x`.
    fn slack(&self, k: usize, x: &[f64; N]) -> f64 {
        match self.con(k) {
            Con::Row(i) => dot_n(self.row(i), x) - self.pb.ineq_lower[i],
            Con::Lo(j) => x[j] - self.lower[j],
            Con::Up(j) => self.upper[j] - x[j],
        }
    }

    /// The most violated constraint off the active set, by violation over `|a_k|`, counting
    /// only violations above rounding (`CRASH_TINY (1 + |b| + |a| |x|)` for a row, as the crash;
    /// `CRASH_TINY |b|` for a bound, whose residual is exact). An
    /// infinite bound is never violated (`l - x = -inf`).
    fn most_violated(&self) -> Option<usize> {
        let pb = self.pb;
        let mi = self.mi;
        // (|x|'s largest entry only where a row is violated: rarely)
        let mut xs = None;
        let mut best = None;
        let mut worst = 0.0;
        for (i, ((a, &b), &norm)) in self
            .rows
            .iter()
            .zip(&pb.ineq_lower)
            .zip(&pb.ineq_norms)
            .enumerate()
        {
            let v = b - dot_n(a, &self.x);
            // (a row that holds needs no threshold: the common case)
            if v > 0.0
                && v > CRASH_TINY
                    * (1.0 + b.abs() + norm * *xs.get_or_insert_with(|| norm_inf(&self.x)))
                && self.mask >> i & 1 == 0
            {
                let scaled = if norm > 0.0 { v / norm } else { v };
                if scaled > worst {
                    (worst, best) = (scaled, Some(i));
                }
            }
        }
        for j in 0..N {
            let (lo, up, x) = (self.lower[j], self.upper[j], self.x[j]);
            // (a bound's residual is exact: any violation beyond rounding of the bound counts)
            let v = lo - x;
            if v > self.lower_tiny[j] && v > worst && self.mask >> (mi + j) & 1 == 0 {
                (worst, best) = (v, Some(mi + j));
            }
            let v = x - up;
            if v > self.upper_tiny[j] && v > worst && self.mask >> (mi + N + j) & 1 == 0 {
                (worst, best) = (v, Some(mi + N + j));
            }
        }
        best
    }
}
