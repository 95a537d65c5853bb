//! Fixed-size kernels for `n <= 8` (the thesis's 7 variables): the products with `J` and `G`
//! and the Householder update of an addition, on columns of type `[f64; N]`, so that every
//! inner loop has a length the compiler knows (unrolled, vectorised, no bounds checks).
//! [`with_n!`] picks `N` from a runtime dimension; the callers keep the generic loops of
//! `kernels` for larger dimensions and for `J` in a leading dimension other than its own.
//!
//! Every kernel here computes what its generic counterpart computes, operation for operation
//! in the same order: the same bits (the tests below compare them exactly).

/// The largest dimension with a fixed-size kernel.
pub(crate) const MAX_N: usize = 8;

/// `$f::<N>(args)` for `N = $n` when `1 <= $n <= MAX_N`, else `$generic`.
macro_rules! with_n {
    ($n:expr, $f:ident($($arg:expr),* $(,)?), else $generic:expr) => {
        match $n {
            1 => $crate::fixed::$f::<1>($($arg),*),
            2 => $crate::fixed::$f::<2>($($arg),*),
            3 => $crate::fixed::$f::<3>($($arg),*),
            4 => $crate::fixed::$f::<4>($($arg),*),
            5 => $crate::fixed::$f::<5>($($arg),*),
            6 => $crate::fixed::$f::<6>($($arg),*),
            7 => $crate::fixed::$f::<7>($($arg),*),
            8 => $crate::fixed::$f::<8>($($arg),*),
            _ => $generic,
        }
    };
}
pub(crate) use with_n;

/// The first `N` columns of a column-major buffer with leading dimension `N`.
#[inline(always)]
fn cols<const N: usize>(buf: &[f64]) -> &[[f64; N]] {
    &buf.as_chunks::<N>().0[..N]
}

#[inline(always)]
fn cols_mut<const N: usize>(buf: &mut [f64]) -> &mut [[f64; N]] {
    &mut buf.as_chunks_mut::<N>().0[..N]
}

#[inline(always)]
fn vec_n<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut out = [0.0; N];
    out.copy_from_slice(&v[..N]);
    out
}

/// `a . b` summed in the order of `kernels::dot` (four accumulators over the chunks of four,
/// the tail from the left), so that both give the same bits.
#[inline(always)]
pub(crate) fn dot_n<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut acc = [0.0_f64; 4];
    let chunks = N / 4;
    for c in 0..chunks {
        for k in 0..4 {
            acc[k] += a[4 * c + k] * b[4 * c + k];
        }
    }
    let r = 4 * chunks;
    let tail = match N - r {
        3 => a[r] * b[r] + a[r + 1] * b[r + 1] + a[r + 2] * b[r + 2],
        2 => a[r] * b[r] + a[r + 1] * b[r + 1],
        1 => a[r] * b[r],
        _ => 0.0,
    };
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// `out[c] = J[:, c] . v` for the `N` columns of `J` (`N x N`): `J'v`.
#[inline]
pub(crate) fn jt_times<const N: usize>(j: &[f64], v: &[f64], out: &mut [f64]) {
    let (j, v) = (cols::<N>(j), vec_n::<N>(v));
    for (o, col) in out[..N].iter_mut().zip(j) {
        *o = dot_n(col, &v);
    }
}

/// `out = G x + c` for a symmetric `N x N` `G` (column-major): `out_i = G[:, i] . x + c_i`.
#[inline]
pub(crate) fn hessian_times_plus<const N: usize>(g: &[f64], x: &[f64], c: &[f64], out: &mut [f64]) {
    let (g, x) = (cols::<N>(g), vec_n::<N>(x));
    for ((o, col), &ci) in out[..N].iter_mut().zip(g).zip(c) {
        *o = dot_n(col, &x) + ci;
    }
}

/// `out += scale * sum_{c >= from} coef[c] J[:, c]` (`J` is `N x N`): `J2` times a vector.
#[inline]
pub(crate) fn add_j_times<const N: usize>(
    j: &[f64],
    coef: &[f64],
    from: usize,
    scale: f64,
    out: &mut [f64],
) {
    add_cols_times::<N>(j, coef, from..N, scale, out);
}

/// `out += scale * sum_{c in cols} coef[c] J[:, c]` (`J` is `N x N`), one column after
/// another (`scale * coef[c]` first, then added entry by entry, as `kernels::axpy` does).
#[inline]
pub(crate) fn add_cols_times<const N: usize>(
    j: &[f64],
    coef: &[f64],
    range: std::ops::Range<usize>,
    scale: f64,
    out: &mut [f64],
) {
    let j = cols::<N>(j);
    let mut acc = vec_n::<N>(out);
    for c in range {
        let f = scale * coef[c];
        let col = &j[c];
        for i in 0..N {
            acc[i] += f * col[i];
        }
    }
    out[..N].copy_from_slice(&acc);
}

/// The Householder update `J[:, t..] -= beta (J[:, t..] v) v'` of an addition (`J` is
/// `N x N`, `v` has `N - t` entries). `z`: `Some((z, alpha))` when `J[:, t..] v` is known to be
/// `z - alpha J[:, t]` (the crash's move), which saves its `N - t` column products.
#[inline]
pub(crate) fn reflect<const N: usize>(
    j: &mut [f64],
    t: usize,
    v: &[f64],
    beta: f64,
    z: Option<(&[f64], f64)>,
) {
    let j = cols_mut::<N>(j);
    let mut w = [0.0; N];
    match z {
        Some((z, alpha)) => {
            let (z, jt) = (vec_n::<N>(z), &j[t]);
            for i in 0..N {
                w[i] = z[i] - alpha * jt[i];
            }
        }
        None => {
            for (col, &vc) in j[t..].iter().zip(v) {
                for i in 0..N {
                    w[i] += vc * col[i];
                }
            }
        }
    }
    for (col, &vc) in j[t..].iter_mut().zip(v) {
        let f = -beta * vc;
        for i in 0..N {
            col[i] += f * w[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{axpy, dot};

    fn data(n: usize, seed: f64) -> Vec<f64> {
        (0..n).map(|i| ((i as f64 + seed) * 0.7).sin()).collect()
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    #[test]
    fn the_fixed_kernels_compute_what_the_generic_loops_compute() {
        for n in 1..=MAX_N {
            let j = data(n * n, 1.0);
            let g: Vec<f64> = (0..n * n).map(|k| j[(k % n) * n + k / n] + j[k]).collect();
            let (v, c) = (data(n, 2.0), data(n, 3.0));
            let mut got = vec![0.0; n];
            with_n!(n, jt_times(&j, &v, &mut got), else unreachable!());
            let want: Vec<f64> = (0..n).map(|c| dot(&j[c * n..c * n + n], &v)).collect();
            assert!(same_bits(&got, &want), "jt_times, n = {n}");

            with_n!(n, hessian_times_plus(&g, &v, &c, &mut got), else unreachable!());
            let want: Vec<f64> = (0..n)
                .map(|i| dot(&g[i * n..i * n + n], &v) + c[i])
                .collect();
            assert!(same_bits(&got, &want), "hessian_times_plus, n = {n}");

            for from in 0..n {
                let mut got = c.clone();
                with_n!(n, add_j_times(&j, &v, from, -2.0, &mut got), else unreachable!());
                let mut want = c.clone();
                for col in from..n {
                    axpy(-2.0 * v[col], &j[col * n..col * n + n], &mut want);
                }
                assert!(
                    same_bits(&got, &want),
                    "add_j_times, n = {n}, from = {from}"
                );

                // J[:, from..] - 0.5 (w v') column by column through axpy, the generic update
                let reflected = |w: &[f64]| {
                    let mut want = j.clone();
                    for (col, &vc) in v[..n - from].iter().enumerate() {
                        let dst = &mut want[(from + col) * n..(from + col) * n + n];
                        axpy(-0.5 * vc, w, dst);
                    }
                    want
                };
                let mut w = vec![0.0; n];
                for (col, &vc) in v[..n - from].iter().enumerate() {
                    axpy(vc, &j[(from + col) * n..(from + col) * n + n], &mut w);
                }
                let want = reflected(&w);
                let mut got = j.clone();
                with_n!(n, reflect(&mut got, from, &v[..n - from], 0.5, None), else unreachable!());
                assert!(same_bits(&got, &want), "reflect, n = {n}, t = {from}");
                // the same through w = z - alpha J[:, t] (z: any vector)
                let z = data(n, 4.0);
                let mut w = z.clone();
                axpy(-1.5, &j[from * n..from * n + n], &mut w);
                let want = reflected(&w);
                let mut got = j.clone();
                with_n!(
                    n,
                    reflect(&mut got, from, &v[..n - from], 0.5, Some((&z, 1.5))),
                    else unreachable!()
                );
                assert!(
                    same_bits(&got, &want),
                    "reflect from z, n = {n}, t = {from}"
                );
            }
        }
    }
}
