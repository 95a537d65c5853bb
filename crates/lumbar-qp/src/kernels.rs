//! Small dense kernels over contiguous slices of column-major faer storage.
//!
//! At the thesis's size (7 variables) a faer kernel call costs 50-100 ns of fixed overhead
//! (measured: 7x7 Cholesky 216 ns vs 91 ns by hand, 7x7 mat-vec 75 ns vs 20 ns), more than the
//! arithmetic. These loops are the inner loops of the solver; for `n > FAER_MIN_DIM` the
//! cubic set-up (Cholesky and `L^-T`) goes to faer, where blocking and SIMD pay.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::{MatMut, MatRef, Par};

/// From this size on the cubic set-up uses faer's kernels instead of the loops below.
pub(crate) const FAER_MIN_DIM: usize = 24;

/// `a . b` with four accumulators (lets the compiler overlap the additions; IEEE order is
/// fixed, so results are reproducible run to run).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0_f64; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    // the tail unrolled: at n = 7 it is 3 of the 7 products, and a loop costs more than they do
    let (ra, rb) = (ca.remainder(), cb.remainder());
    let tail = match (ra, rb) {
        ([a0, a1, a2], [b0, b1, b2]) => a0 * b0 + a1 * b1 + a2 * b2,
        ([a0, a1], [b0, b1]) => a0 * b0 + a1 * b1,
        ([a0], [b0]) => a0 * b0,
        _ => 0.0,
    };
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// `y += alpha * x`.
#[inline]
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// `out = A v` for `A` stored column-major (`out.len()` rows): one axpy per column.
#[inline]
pub(crate) fn matvec_by_col(a: &[f64], v: &[f64], out: &mut [f64]) {
    let m = out.len();
    out.fill(0.0);
    if m == 0 {
        return;
    }
    for (col, &vj) in a.chunks_exact(m).zip(v) {
        if vj != 0.0 {
            axpy(vj, col, out);
        }
    }
}

/// `m.max(v)` for an `m` that is not NaN (a NaN `v` leaves `m`, as `f64::max` does), in one
/// compare and select: `f64::max` pays three more instructions for a NaN `m`.
#[inline]
pub(crate) fn max_of(m: f64, v: f64) -> f64 {
    if v > m { v } else { m }
}

/// Largest absolute entry (0 for an empty slice; NaN entries are passed over).
#[inline]
pub(crate) fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, v| max_of(m, v.abs()))
}

/// A Givens rotation `[c s; -s c]` that maps `(a, b)` to `(r, 0)`; returns `(c, s, r)`.
#[inline]
pub(crate) fn givens(a: f64, b: f64) -> (f64, f64, f64) {
    if b == 0.0 {
        return (1.0, 0.0, a);
    }
    // sqrt(a^2 + b^2) rather than libm's hypot, which took 6% of a solve: the entries here
    // (rotated normals and gradients of a problem that passed validation) are far from overflow.
    let r = (a * a + b * b).sqrt();
    (a / r, b / r, r)
}

/// Applies the rotation to two columns: `x <- c x + s y`, `y <- -s x + c y`.
#[inline]
pub(crate) fn rotate(c: f64, s: f64, x: &mut [f64], y: &mut [f64]) {
    for (xi, yi) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*xi, *yi);
        *xi = c * a + s * b;
        *yi = c * b - s * a;
    }
}

/// Two distinct columns `a < b` of a column-major buffer with leading dimension `ld`.
#[inline]
pub(crate) fn two_cols(buf: &mut [f64], ld: usize, a: usize, b: usize) -> (&mut [f64], &mut [f64]) {
    debug_assert!(a < b);
    let (lo, hi) = buf.split_at_mut(b * ld);
    (&mut lo[a * ld..a * ld + ld], &mut hi[..ld])
}

/// A failed Cholesky factorisation: the pivot and the value found there.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NotPositiveDefinite {
    pub(crate) pivot: usize,
    pub(crate) value: f64,
}

/// Scratch for the faer path of [`cholesky_inverse`], sized for dimension `n`.
pub(crate) fn cholesky_scratch(n: usize) -> StackReq {
    if n >= FAER_MIN_DIM {
        cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default())
    } else {
        StackReq::EMPTY
    }
}

/// Factorises `G = L L'` and writes `J = L^-T` (upper triangular) into `j` (column-major,
/// `n x n`). `l` is scratch of `n * n` entries holding `G` on entry (only the lower triangle is
/// read). A pivot below `tiny * max_i G_ii` (or not finite) means `G` is not (numerically)
/// positive definite. On return `l` holds `L` on the generic paths and is unspecified on the
/// fixed-size one (callers use `J` only).
pub(crate) fn cholesky_inverse(
    l: &mut [f64],
    j: &mut [f64],
    n: usize,
    tiny: f64,
    stack: &mut MemBuffer,
) -> Result<(), NotPositiveDefinite> {
    let max_diag = (0..n).fold(0.0_f64, |m, i| max_of(m, l[i * n + i]));
    let threshold = tiny * max_diag;
    if n >= FAER_MIN_DIM {
        let mut lm = MatMut::from_column_major_slice_mut(&mut l[..n * n], n, n);
        let res = cholesky_in_place(
            lm.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(stack),
            Default::default(),
        );
        if let Err(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }) = res
        {
            return Err(NotPositiveDefinite {
                pivot: index,
                value: l[index * n + index],
            });
        }
        for i in 0..n {
            let d = l[i * n + i];
            if !(d.is_finite() && d * d > threshold) {
                return Err(NotPositiveDefinite {
                    pivot: i,
                    value: d * d,
                });
            }
        }
        j[..n * n].fill(0.0);
        for i in 0..n {
            j[i * n + i] = 1.0;
        }
        let lref = MatRef::from_column_major_slice(&l[..n * n], n, n);
        let jm = MatMut::from_column_major_slice_mut(&mut j[..n * n], n, n);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            lref.transpose(),
            jm,
            Par::Seq,
        );
        return Ok(());
    }
    if n <= 8 {
        return cholesky_inverse_small(l, j, n, tiny);
    }
    // Left-looking Cholesky by columns: column k of L is contiguous.
    for k in 0..n {
        for p in 0..k {
            let lkp = l[p * n + k];
            if lkp != 0.0 {
                let (src, dst) = two_cols(l, n, p, k);
                for i in k..n {
                    dst[i] -= lkp * src[i];
                }
            }
        }
        let d = l[k * n + k];
        if !(d.is_finite() && d > threshold) {
            return Err(NotPositiveDefinite { pivot: k, value: d });
        }
        let s = d.sqrt();
        let inv = 1.0 / s;
        let col = &mut l[k * n..k * n + n];
        col[k] = s;
        for v in &mut col[k + 1..] {
            *v *= inv;
        }
    }
    // J = L^-T: column k solves L' j = e_k by back substitution; row i of L' is column i of L.
    j[..n * n].fill(0.0);
    for k in 0..n {
        let jc = &mut j[k * n..k * n + n];
        for i in (0..=k).rev() {
            let li = &l[i * n..i * n + n];
            let rhs = if i == k { 1.0 } else { 0.0 };
            let s = dot(&li[i + 1..=k], &jc[i + 1..=k]);
            jc[i] = (rhs - s) / li[i];
        }
    }
    Ok(())
}

/// As [`cholesky_inverse`] for `n <= 8`, reading `G` (column-major `n x n`) without
/// changing it: no scratch copy of `G` is needed.
pub(crate) fn cholesky_inverse_small(
    g: &[f64],
    j: &mut [f64],
    n: usize,
    tiny: f64,
) -> Result<(), NotPositiveDefinite> {
    let max_diag = (0..n).fold(0.0_f64, |m, i| max_of(m, g[i * n + i]));
    let threshold = tiny * max_diag;
    match n {
        1 => cholesky_inverse_fixed::<1>(g, j, threshold),
        2 => cholesky_inverse_fixed::<2>(g, j, threshold),
        3 => cholesky_inverse_fixed::<3>(g, j, threshold),
        4 => cholesky_inverse_fixed::<4>(g, j, threshold),
        5 => cholesky_inverse_fixed::<5>(g, j, threshold),
        6 => cholesky_inverse_fixed::<6>(g, j, threshold),
        7 => cholesky_inverse_fixed::<7>(g, j, threshold),
        _ => cholesky_inverse_fixed::<8>(g, j, threshold),
    }
}

/// The same two steps on fixed-size arrays for `n = N <= 8`, bit for bit: one column at a
/// time, each a function of its constant index `K`, so that every loop has a trip count the
/// compiler knows and is unrolled whole (no bounds checks, no loop control). The thesis's
/// 7x7 set-up is the one cubic step of a cold solve.
fn cholesky_inverse_fixed<const N: usize>(
    g: &[f64],
    j: &mut [f64],
    threshold: f64,
) -> Result<(), NotPositiveDefinite> {
    let g = &g.as_chunks::<N>().0[..N];
    let mut a = [[0.0_f64; N]; N]; // a[column][row], lower triangular
    let out = &mut j.as_chunks_mut::<N>().0[..N];
    macro_rules! columns {
        ($($k:literal)*) => {
            $(factor_column::<N, $k>(g, &mut a, threshold)?;)*
            $(inverse_column::<N, $k>(&a, out);)*
        };
    }
    columns!(0 1 2 3 4 5 6 7);
    Ok(())
}

/// Column `K` of the left-looking factor (`a[column][row]`, columns before `K` done).
#[inline(always)]
fn factor_column<const N: usize, const K: usize>(
    g: &[[f64; N]],
    a: &mut [[f64; N]; N],
    threshold: f64,
) -> Result<(), NotPositiveDefinite> {
    if K >= N {
        return Ok(());
    }
    let mut col = g[K];
    for p in 0..K {
        let lkp = a[p][K];
        for i in K..N {
            col[i] -= lkp * a[p][i];
        }
    }
    let d = col[K];
    if !(d.is_finite() && d > threshold) {
        return Err(NotPositiveDefinite { pivot: K, value: d });
    }
    let s = d.sqrt();
    let inv = 1.0 / s;
    col[..K].fill(0.0);
    col[K] = s;
    for v in &mut col[K + 1..] {
        *v *= inv;
    }
    a[K] = col;
    Ok(())
}

/// Column `K` of `J = L^-T`: `L' j = e_K` by back substitution (row `i` of `L'` is column `i`
/// of `L`), `j_i = (e_K - sum_{i < m <= K} L_mi j_m) / L_ii`.
#[inline(always)]
fn inverse_column<const N: usize, const K: usize>(a: &[[f64; N]; N], out: &mut [[f64; N]]) {
    if K >= N {
        return;
    }
    let mut col = [0.0_f64; N];
    col[K] = 1.0 / a[K][K];
    for i in (0..K).rev() {
        let mut s = 0.0;
        // (a loop of constant length whose test the unrolling folds: i is a constant in
        // each copy of the loop around it)
        for m in 0..N {
            if m > i && m <= K {
                s -= a[i][m] * col[m];
            }
        }
        col[i] = s / a[i][i];
    }
    out[K] = col;
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn dot_matches_naive_sum_for_every_tail_length() {
        for n in 0..11 {
            let a: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let b: Vec<f64> = (0..n).map(|i| 2.0 - i as f64).collect();
            let naive: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - naive).abs() <= 1e-12 * (1.0 + naive.abs()));
        }
    }

    #[test]
    fn givens_zeroes_the_second_entry() {
        let (c, s, r) = givens(3.0, 4.0);
        assert!((r - 5.0).abs() < 1e-15);
        let (mut x, mut y) = ([3.0], [4.0]);
        rotate(c, s, &mut x, &mut y);
        assert!((x[0] - 5.0).abs() < 1e-15 && y[0].abs() < 1e-15);
    }

    fn check_inverse(n: usize) {
        // G = B'B + I with a fixed B: J'GJ must be the identity.
        let g: Vec<f64> = {
            let b = |i: usize, j: usize| ((i * 7 + j * 3) % 5) as f64 - 2.0;
            (0..n * n)
                .map(|idx| {
                    let (i, j) = (idx % n, idx / n);
                    (0..n).map(|k| b(k, i) * b(k, j)).sum::<f64>() + if i == j { 1.0 } else { 0.0 }
                })
                .collect()
        };
        let mut l = g.clone();
        let mut j = vec![0.0; n * n];
        let mut mem = MemBuffer::new(cholesky_scratch(n));
        cholesky_inverse(&mut l, &mut j, n, 1e-14, &mut mem).unwrap();
        for a in 0..n {
            for b in 0..n {
                let mut s = 0.0;
                for p in 0..n {
                    for q in 0..n {
                        s += j[a * n + p] * g[q * n + p] * j[b * n + q];
                    }
                }
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-9, "n = {n}: (J'GJ)[{a}][{b}] = {s}");
            }
        }
    }

    #[test]
    fn inverse_factor_whitens_the_hessian_by_hand_and_by_faer() {
        for n in [1, 2, 7, 8, 9, 13] {
            check_inverse(n); // fixed-size kernels up to 8, the generic loops above
        }
        check_inverse(FAER_MIN_DIM + 3);
    }

    #[test]
    fn a_large_scale_hessian_is_not_mistaken_for_indefinite() {
        let g = [1e16, 0.0, 0.0, 4e16];
        let mut j = vec![0.0; 4];
        cholesky_inverse_small(&g, &mut j, 2, 1e-14).unwrap();
        assert!((j[0] - 1e-8).abs() < 1e-22 && (j[3] - 0.5e-8).abs() < 1e-22);
    }

    #[test]
    fn indefinite_matrix_is_reported_with_its_pivot() {
        // [[1, 2], [2, 1]] has eigenvalues 3 and -1: the second pivot is 1 - 4 = -3.
        let mut l = vec![1.0, 2.0, 2.0, 1.0];
        let mut j = vec![0.0; 4];
        let mut mem = MemBuffer::new(cholesky_scratch(2));
        let err = cholesky_inverse(&mut l, &mut j, 2, 1e-14, &mut mem).unwrap_err();
        assert_eq!(err.pivot, 1);
        assert!((err.value + 3.0).abs() < 1e-12);
    }
}
