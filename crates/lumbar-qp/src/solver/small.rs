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

use super::*;
use crate::fixed::{MAX_N, dot_n, hessian_times_plus, reflect};

/// The active set is a bit mask of the internal indices (rows, then lower, then upper bounds).
const MAX_ROWS: usize = 128 - 2 * MAX_N;

/// `objective_scale` leaves `G` as it is when its largest diagonal entry is within
/// `[1 / BAND, BAND]`; the small path asks every diagonal entry to be.
const BAND: f64 = (1u64 << 40) as f64;

/// Whether `pb` takes the small path (checked before any work).
pub(super) fn eligible(pb: &Problem) -> bool {
    let n = pb.n();
    (1..=MAX_N).contains(&n)
        && pb.n_equalities() == 0
        && pb.n_inequalities() <= MAX_ROWS
        && pb.rows_in_band
        && (0..n).all(|j| {
            let d = pb.hessian[j * n + j];
            pb.lower[j] < pb.upper[j] && (1.0 / BAND..=BAND).contains(&d)
        })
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
        // a bound in the working set holds exactly, as `finish` has it
        for id in &self.out.working_set {
            match *id {
                ConstraintId::Lower(j) => self.it.x[j] = pb.lower[j],
                ConstraintId::Upper(j) => self.it.x[j] = pb.upper[j],
                ConstraintId::Equality(_) | ConstraintId::Inequality(_) => {}
            }
        }
        self.residuals(pb);
        self.gradient_at_x(pb);
        self.objective_from_gradient(pb);
        self.out.multipliers_reported = true;
        self.kkt_residuals(pb);
        let members = self.out.working_set.iter().map(|&id| self.index_of(id));
        // (an objective beyond f64 is the general solver's breakdown to report)
        self.out.objective.is_finite()
            && (self.out.kkt.primal <= st.feasibility_tolerance || self.verified_feasible(pb, st))
            && self.active_at(pb, st, members)
            && self.kkt_verified(pb)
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
    mi: usize,
    /// `J = L^-T Q` by columns.
    j: [[f64; N]; N],
    /// `R` by columns (the upper triangle of the first `q`).
    r: [[f64; N]; N],
    /// The members, in `R`'s order, and their multipliers; `u[q]` is the multiplier of the
    /// constraint being added.
    act: [usize; N],
    u: [f64; MAX_N + 1],
    q: usize,
    mask: u128,
    x: [f64; N],
}

/// Solves on the small path: `Some(iterations)` with `x`, the multipliers and the working set
/// written to `ws`, or `None`.
fn solve_small<const N: usize>(
    ws: &mut Workspace,
    pb: &Problem,
    st: &Settings,
    warm: &[ConstraintId],
) -> Option<usize> {
    let mut s = Small::<N> {
        pb,
        mi: pb.n_inequalities(),
        j: [[0.0; N]; N],
        r: [[0.0; N]; N],
        act: [0; N],
        u: [0.0; MAX_N + 1],
        q: 0,
        mask: 0,
        x: [0.0; N],
    };
    let iterations = if !warm.is_empty() && s.warm(st, warm) {
        0
    } else {
        s.q = 0;
        s.mask = 0;
        s.cold(st)?
    };
    if !s.x.iter().chain(&s.u[..s.q]).all(|v| v.is_finite()) {
        return None;
    }
    ws.it.x[..N].copy_from_slice(&s.x);
    for c in 0..s.q {
        let l = s.u[c];
        match s.con(s.act[c]) {
            Con::Row(i) => {
                ws.out.mult_ineq[i] = l;
                ws.out.working_set.push(ConstraintId::Inequality(i));
            }
            Con::Lo(j) => {
                ws.out.mult_lo[j] = l;
                ws.out.working_set.push(ConstraintId::Lower(j));
            }
            Con::Up(j) => {
                ws.out.mult_up[j] = l;
                ws.out.working_set.push(ConstraintId::Upper(j));
            }
        }
    }
    Some(iterations)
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
        &self.pb.ineq_normals.as_chunks::<N>().0[i]
    }

    /// `a_k'x - b_k` at `x`.
    fn slack(&self, k: usize, x: &[f64; N]) -> f64 {
        match self.con(k) {
            Con::Row(i) => dot_n(self.row(i), x) - self.pb.ineq_lower[i],
            Con::Lo(j) => x[j] - self.pb.lower[j],
            Con::Up(j) => self.pb.upper[j] - x[j],
        }
    }

    /// The most violated constraint off the active set, by violation over `|a_k|`, counting
    /// only violations above rounding (`CRASH_TINY (1 + |b| + |a| |x|)`, as the crash). An
    /// infinite bound is never violated (`l - x = -inf`).
    fn most_violated(&self) -> Option<usize> {
        let pb = self.pb;
        let mi = self.mi;
        let xs = norm_inf(&self.x);
        let mut best = None;
        let mut worst = 0.0;
        let rows = pb.ineq_normals.as_chunks::<N>().0;
        for (i, ((a, &b), &norm)) in rows
            .iter()
            .zip(&pb.ineq_lower)
            .zip(&pb.ineq_norms)
            .enumerate()
        {
            let v = b - dot_n(a, &self.x);
            if v > CRASH_TINY * (1.0 + b.abs() + norm * xs) && self.mask >> i & 1 == 0 {
                let scaled = if norm > 0.0 { v / norm } else { v };
                if scaled > worst {
                    (worst, best) = (scaled, Some(i));
                }
            }
        }
        for j in 0..N {
            let (lo, up, x) = (pb.lower[j], pb.upper[j], self.x[j]);
            let v = lo - x;
            if v > CRASH_TINY * (1.0 + lo.abs()) && v > worst && self.mask >> (mi + j) & 1 == 0 {
                (worst, best) = (v, Some(mi + j));
            }
            let v = x - up;
            if v > CRASH_TINY * (1.0 + up.abs()) && v > worst && self.mask >> (mi + N + j) & 1 == 0
            {
                (worst, best) = (v, Some(mi + N + j));
            }
        }
        best
    }

    /// `J'a_k`.
    fn jt_normal(&self, k: usize) -> [f64; N] {
        let mut d = [0.0; N];
        match self.con(k) {
            Con::Row(i) => {
                let a = self.row(i);
                for (dc, col) in d.iter_mut().zip(&self.j) {
                    *dc = dot_n(col, a);
                }
            }
            Con::Lo(jv) => d
                .iter_mut()
                .zip(&self.j)
                .for_each(|(dc, col)| *dc = col[jv]),
            Con::Up(jv) => d
                .iter_mut()
                .zip(&self.j)
                .for_each(|(dc, col)| *dc = -col[jv]),
        }
        d
    }

    /// The minimiser on the warm start's working set, from the reduced system of its free
    /// variables `F` (the members' bounds fix the others at `x_B`): with `G_FF = L L'`,
    /// `w = L^-1 (c_F + G_FB x_B)` and `V = L^-1 A_F'` for the member rows, the multipliers
    /// solve `V'V l = b - A_B x_B + V'w` and `x_F = L^-T (V l - w)`; a bound's multiplier is
    /// its entry of `Gx + c - A'l`. True, with the members and multipliers set, if that point
    /// is feasible (to rounding, as `most_violated` counts) and no multiplier is negative
    /// beyond `optimality_tolerance` (as phase 2 releases): then it is the optimum.
    fn warm(&mut self, st: &Settings, warm: &[ConstraintId]) -> bool {
        let pb = self.pb;
        let mi = self.mi;
        let mut bound = [false; N];
        let mut xb = [0.0; N];
        let mut rows = [0usize; N];
        // for each member, its row's place in `rows` (rows) or its variable (bounds)
        let mut slot = [0usize; N];
        let mut nr = 0;
        self.q = 0;
        self.mask = 0;
        for &id in warm {
            let k = match id {
                ConstraintId::Inequality(i) => i,
                ConstraintId::Lower(j) if pb.lower[j].is_finite() => mi + j,
                ConstraintId::Upper(j) if pb.upper[j].is_finite() => mi + N + j,
                _ => continue, // an infinite bound is not a constraint of this problem
            };
            if self.mask >> k & 1 == 1 {
                continue;
            }
            if self.q == N {
                return false;
            }
            match self.con(k) {
                Con::Row(i) => {
                    rows[nr] = i;
                    slot[self.q] = nr;
                    nr += 1;
                }
                Con::Lo(j) | Con::Up(j) => {
                    if bound[j] {
                        return false;
                    }
                    bound[j] = true;
                    xb[j] = if k < mi + N { pb.lower[j] } else { pb.upper[j] };
                    slot[self.q] = j;
                }
            }
            self.act[self.q] = k;
            self.mask |= 1 << k;
            self.q += 1;
        }
        let mut free = [0usize; N];
        let mut nf = 0;
        for j in (0..N).filter(|&j| !bound[j]) {
            free[nf] = j;
            nf += 1;
        }
        if nr > nf {
            return false;
        }
        let g = &pb.hessian;
        // l[column][row]: G_FF, then its Cholesky factor; h = c_F + G_FB x_B
        let mut l = [[0.0; N]; N];
        let mut w = [0.0; N];
        for a in 0..nf {
            let fa = free[a];
            w[a] = pb.linear[fa];
            for j in (0..N).filter(|&j| bound[j]) {
                w[a] += g[j * N + fa] * xb[j];
            }
            for b in 0..nf {
                l[b][a] = g[free[b] * N + fa];
            }
        }
        if !cholesky_in_place(&mut l, nf, PIVOT_TINY) {
            return false;
        }
        forward(&l, nf, &mut w);
        let mut v = [[0.0; N]; N];
        let mut lam = [0.0; N];
        for (rr, &i) in rows[..nr].iter().enumerate() {
            let a = self.row(i);
            let mut b = pb.ineq_lower[i];
            for j in (0..N).filter(|&j| bound[j]) {
                b -= a[j] * xb[j];
            }
            for (vb, &fb) in v[rr].iter_mut().zip(&free[..nf]) {
                *vb = a[fb];
            }
            forward(&l, nf, &mut v[rr]);
            lam[rr] = b + dot(&v[rr][..nf], &w[..nf]);
        }
        // S = V'V (s[column][row]), factorised; a member row dependent on the others (in the
        // metric of G_FF) fails the dependency test
        let mut s = [[0.0; N]; N];
        for a in 0..nr {
            for b in 0..nr {
                s[b][a] = dot(&v[a][..nf], &v[b][..nf]);
            }
        }
        let tol = st.dependency_tolerance * st.dependency_tolerance;
        if !cholesky_in_place(&mut s, nr, tol) {
            return false;
        }
        forward(&s, nr, &mut lam);
        backward(&s, nr, &mut lam);
        // x_F = L^-T (V l - w)
        let mut y = [0.0; N];
        for b in 0..nf {
            y[b] = -w[b];
            for rr in 0..nr {
                y[b] += lam[rr] * v[rr][b];
            }
        }
        backward(&l, nf, &mut y);
        self.x = xb;
        for (b, &fb) in free[..nf].iter().enumerate() {
            self.x[fb] = y[b];
        }
        let mut grad = [0.0; N];
        hessian_times_plus::<N>(g, &self.x, &pb.linear, &mut grad);
        let gmax = norm_inf(&grad).max(1.0);
        for rr in 0..nr {
            let a = self.row(rows[rr]);
            for j in (0..N).filter(|&j| bound[j]) {
                grad[j] -= lam[rr] * a[j];
            }
        }
        for c in 0..self.q {
            let k = self.act[c];
            let (u, norm) = match self.con(k) {
                Con::Row(i) => (lam[slot[c]], pb.ineq_norms[i]),
                Con::Lo(_) => (grad[slot[c]], 1.0),
                Con::Up(_) => (-grad[slot[c]], 1.0),
            };
            if u < -st.optimality_tolerance * gmax / norm {
                return false;
            }
            self.u[c] = u;
        }
        self.most_violated().is_none()
    }

    /// The dual method from the unconstrained minimiser; `Some(iterations)` at an optimum,
    /// `None` if `G` is not positive definite, the constraints conflict or the iteration cap
    /// (`4 (m + n) + 20`, or the settings' if smaller) is reached.
    fn cold(&mut self, st: &Settings) -> Option<usize> {
        let pb = self.pb;
        kernels::cholesky_inverse_small(&pb.hessian, self.j.as_flattened_mut(), N, PIVOT_TINY)
            .ok()?;
        // x = -J J'c
        let c: &[f64; N] = pb.linear[..N].try_into().ok()?;
        let mut w = [0.0; N];
        for (wc, col) in w.iter_mut().zip(&self.j) {
            *wc = dot_n(col, c);
        }
        self.x = [0.0; N];
        for (wc, col) in w.iter().zip(&self.j) {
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
                if self.step_towards(p, st.dependency_tolerance)? {
                    break;
                }
            }
        }
        Some(iterations)
    }

    /// One step towards making `p` active: `Some(true)` when `p` was added, `Some(false)`
    /// when a member was released on the way (its multiplier reached 0), `None` if `p` is
    /// dependent on the members and no member can be released (the constraints conflict).
    fn step_towards(&mut self, p: usize, dependency_tolerance: f64) -> Option<bool> {
        let q = self.q;
        let d = self.jt_normal(p);
        // dual direction r = R^-1 d1 (back substitution)
        let mut r = [0.0; N];
        for c in (0..q).rev() {
            let mut s = d[c];
            for k in c + 1..q {
                s -= self.r[k][c] * r[k];
            }
            r[c] = s / self.r[c][c];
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
                let f = d[c];
                for i in 0..N {
                    z[i] += f * self.j[c][i];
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
            self.add(p, d, &z, d2sq);
            Some(true)
        } else {
            self.release(drop?);
            Some(false)
        }
    }

    /// Adds `p` (with `d = J'a_p`, `z = J2 d2`, `d2sq = |d2|^2`): one Householder reflection
    /// of `J`'s last `N - q` columns maps `d`'s tail `d2` onto `alpha e1` (as the general
    /// solver's `add_column`), which keeps `J'GJ = I` and `J'N = [R; 0]`.
    fn add(&mut self, p: usize, mut d: [f64; N], z: &[f64; N], d2sq: f64) {
        let q = self.q;
        if q + 1 < N {
            let sigma = d2sq.sqrt();
            let alpha = if d[q] >= 0.0 { -sigma } else { sigma };
            let mut v = [0.0; N];
            v[..N - q].copy_from_slice(&d[q..]);
            v[0] -= alpha;
            let vtv: f64 = v.iter().map(|e| e * e).sum();
            if vtv > 0.0 {
                reflect::<N>(
                    self.j.as_flattened_mut(),
                    q,
                    &v[..N - q],
                    2.0 / vtv,
                    Some((z, alpha)),
                );
            }
            d[q] = alpha;
        }
        self.r[q][..=q].copy_from_slice(&d[..=q]);
        self.act[q] = p;
        self.mask |= 1 << p;
        self.q += 1;
    }

    /// Releases the member at position `l`: its column leaves `R` (and its multiplier the
    /// list, the candidate's `u[q]` moving down with the others), Givens rotations restore the
    /// triangle, and the same rotations of `J`'s columns keep `J'N = [R; 0]`.
    fn release(&mut self, l: usize) {
        let q = self.q;
        self.mask &= !(1 << self.act[l]);
        for c in l..q - 1 {
            self.act[c] = self.act[c + 1];
            self.r[c] = self.r[c + 1];
        }
        for c in l..q {
            self.u[c] = self.u[c + 1];
        }
        self.q = q - 1;
        for c in l..self.q {
            let (cs, sn, rr) = givens(self.r[c][c], self.r[c][c + 1]);
            if sn == 0.0 {
                continue;
            }
            self.r[c][c] = rr;
            self.r[c][c + 1] = 0.0;
            for col in &mut self.r[c + 1..self.q] {
                let (a, b) = (col[c], col[c + 1]);
                col[c] = cs * a + sn * b;
                col[c + 1] = cs * b - sn * a;
            }
            let (lo, hi) = self.j.split_at_mut(c + 1);
            rotate(cs, sn, &mut lo[c], &mut hi[0]);
        }
    }
}

/// `A = L L'` in place for the leading `n x n` block (`a[column][row]`, the lower triangle read
/// and written); false if a pivot is not above `tiny` times its diagonal entry (or not finite).
fn cholesky_in_place<const N: usize>(a: &mut [[f64; N]; N], n: usize, tiny: f64) -> bool {
    for k in 0..n {
        let diag = a[k][k];
        for p in 0..k {
            let lkp = a[p][k];
            for i in k..n {
                a[k][i] -= lkp * a[p][i];
            }
        }
        let d = a[k][k];
        if !(d.is_finite() && d > tiny * diag) {
            return false;
        }
        let s = d.sqrt();
        a[k][k] = s;
        for i in k + 1..n {
            a[k][i] /= s;
        }
    }
    true
}

/// `v = L^-1 v` for the factor of `cholesky_in_place`.
fn forward<const N: usize>(l: &[[f64; N]; N], n: usize, v: &mut [f64; N]) {
    for i in 0..n {
        let mut s = v[i];
        for p in 0..i {
            s -= l[p][i] * v[p];
        }
        v[i] = s / l[i][i];
    }
}

/// `v = L^-T v` for the factor of `cholesky_in_place`.
fn backward<const N: usize>(l: &[[f64; N]; N], n: usize, v: &mut [f64; N]) {
    for i in (0..n).rev() {
        let mut s = v[i];
        for p in i + 1..n {
            s -= l[i][p] * v[p];
        }
        v[i] = s / l[i][i];
    }
}
