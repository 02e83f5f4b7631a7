//! The arithmetic of one Vern9 step, over `f64` or four lanes.
//!
//! Each stage input `y + h sum_j a_sj k_j` is formed component by component
//! with the row's coefficients as compile-time constants (one function per
//! stage, its loop over the row unrolled and its zero entries dropped), so
//! the sum stays in a register and each component is written once; the
//! 9th-order solution and the error estimate share one pass over the stages.

use std::ops::Range;

use super::lane::{mul_add, Lane};
use super::vern9_tableau::{A_DENSE, B_DENSE, C, E_DENSE, STAGES};
use super::{Options, Tol};

/// The right-hand side as the kernels call it: a closure, or a wrapper
/// whose call is forced inline (so that, in the AVX copy of the step, the
/// model is compiled for AVX too).
pub(crate) trait Eval<T> {
    fn eval(&mut self, t: T, y: &[T], dy: &mut [T]);
}

impl<T, F: FnMut(T, &[T], &mut [T])> Eval<T> for F {
    #[inline(always)]
    fn eval(&mut self, t: T, y: &[T], dy: &mut [T]) {
        self(t, y, dy)
    }
}

/// `out = y + h sum_j A[S][j] k_j` (`k` holds stages `0..S`, `n` each).
///
/// The newest stage the row uses, `k_last`, is added last and outside the
/// sum, `(y + h sum_{j<last} a_j k_j) + (h a_last) k_last`: each stage waits
/// for the previous one's right-hand side, and written this way the older
/// terms are summed while that right-hand side is evaluated, and the chain
/// from `k_last` to the next evaluation is one multiplication and one
/// addition instead of two of each (Bryson-Ho, Vern9 at 1e-12: 3 % less
/// time, BENCHMARKS.md).
// Index loops: written with iterators over `out` the step took 4 % longer
// (the passes no longer compiled to the same code).
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn stage_input<T: Lane, const S: usize, const FUSED: bool>(
    out: &mut [T],
    y: &[T],
    h: T,
    k: &[T],
    n: usize,
) {
    let row = &A_DENSE[S];
    assert!(k.len() >= S * n && out.len() >= n && y.len() >= n);
    let last = (0..S).rev().find(|&j| row[j] != 0.0).unwrap_or(0);
    let h_last = h * row[last];
    let older = |i: usize| {
        let mut acc = T::splat(0.0);
        for (j, &a) in row.iter().enumerate().take(last) {
            if a != 0.0 {
                // SAFETY: j < S and i < n, and k holds S * n entries (asserted).
                let kj = unsafe { *k.get_unchecked(j * n + i) };
                acc = mul_add::<T, FUSED>(kj, T::splat(a), acc);
            }
        }
        mul_add::<T, FUSED>(h, acc, y[i])
    };
    // SAFETY: last < S and i < n (asserted above).
    let k_last = |i: usize| unsafe { *k.get_unchecked(last * n + i) };
    if T::LANES == 1 {
        // One trajectory: the older stages' sums run over the components in
        // vectors, but `k_last` was stored one component at a time by the
        // right-hand side just before, and a vector load of several such
        // stores waits until they are written to the cache (there is no
        // store forwarding from several stores to one load). It is added
        // in a second pass, one component at a time: 2.6 % less time for
        // Bryson-Ho at rtol 1e-12 (BENCHMARKS.md). Same operations, same
        // results.
        for i in 0..n {
            out[i] = older(i);
        }
        for i in 0..n {
            super::lane::scalar_barrier();
            out[i] = mul_add::<T, FUSED>(h_last, k_last(i), out[i]);
        }
    } else {
        for i in 0..n {
            T::per_component();
            out[i] = mul_add::<T, FUSED>(h_last, k_last(i), older(i));
        }
    }
}

/// Stages `1..16` (stage 0, `f(t, y)`, is in `k[..n]`); `eval(t, y, dy)`
/// is the right-hand side.
#[inline(always)]
pub(crate) fn stages<T: Lane, F: Eval<T> + ?Sized, const FUSED: bool>(
    k: &mut [T],
    y_tmp: &mut [T],
    y: &[T],
    t: T,
    h: T,
    n: usize,
    eval: &mut F,
) {
    // One call site for `eval`, so that the right-hand side is inlined
    // once (not fifteen times) into the step.
    for (s, &c) in C.iter().enumerate().skip(1) {
        let (done, rest) = k.split_at_mut(s * n);
        macro_rules! stage {
            ($($s:literal)*) => {
                match s {
                    $($s => stage_input::<T, $s, FUSED>(y_tmp, y, h, done, n),)*
                    _ => unreachable!("Vern9 has 16 stages"),
                }
            };
        }
        stage!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15);
        eval.eval(t + h * c, y_tmp, &mut rest[..n]);
    }
}

/// The stages with a nonzero weight in [`B_DENSE`] and in [`E_DENSE`]
/// (checked against the tableau by a test): the loops of [`solution`]
/// are written out over them.
const B_STAGES: [usize; 9] = [0, 7, 8, 9, 10, 11, 12, 13, 14];
const E_STAGES: [usize; 10] = [0, 7, 8, 9, 10, 11, 12, 13, 14, 15];

/// The 9th-order solution `y_new = y + h sum b_j k_j` and the local error
/// estimate `err = h sum (b_j - bhat_j) k_j`, in one pass.
#[inline(always)]
pub(crate) fn solution<T: Lane, const FUSED: bool>(
    y_new: &mut [T],
    err: &mut [T],
    y: &[T],
    h: T,
    k: &[T],
    n: usize,
) {
    assert!(k.len() >= STAGES * n && y_new.len() >= n && err.len() >= n && y.len() >= n);
    // SAFETY: every stage index is below STAGES and i < n; k holds
    // STAGES * n entries (asserted).
    let at = |j: usize, i: usize| unsafe { *k.get_unchecked(j * n + i) };
    for i in 0..n {
        T::per_component();
        let mut b = T::splat(0.0);
        for j in B_STAGES {
            b = mul_add::<T, FUSED>(at(j, i), T::splat(B_DENSE[j]), b);
        }
        let mut e = T::splat(0.0);
        for j in E_STAGES {
            e = mul_add::<T, FUSED>(at(j, i), T::splat(E_DENSE[j]), e);
        }
        y_new[i] = mul_add::<T, FUSED>(h, b, y[i]);
        err[i] = h * e;
    }
}

/// Root-mean-square of `err_i / (atol_i + rtol_i max(|y_i|, |y_new_i|))`
/// over the controlled components; with [`Options::norm_split`] the larger
/// of the two blocks' norms.
pub(crate) fn error_norm<T: Lane>(
    err: &[T],
    y: &[T],
    y_new: &[T],
    options: &Options,
    controlled: usize,
) -> T {
    match options.norm_split {
        Some(k) if k > 0 && k < controlled => block_norm(err, y, y_new, options, 0..k)
            .max(block_norm(err, y, y_new, options, k..controlled)),
        _ => block_norm(err, y, y_new, options, 0..controlled),
    }
}

#[inline]
fn block_norm<T: Lane>(
    err: &[T],
    y: &[T],
    y_new: &[T],
    options: &Options,
    range: Range<usize>,
) -> T {
    let m = range.len();
    if m == 0 {
        return T::splat(0.0);
    }
    let (err, y, y_new) = (
        &err[range.clone()],
        &y[range.clone()],
        &y_new[range.clone()],
    );
    let mut acc = T::splat(0.0);
    match (&options.rtol, &options.atol) {
        (Tol::Scalar(rtol), Tol::Scalar(atol)) => {
            for ((e, a), b) in err.iter().zip(y).zip(y_new) {
                T::per_component();
                let q = *e / (T::splat(*atol) + a.abs().max(b.abs()) * *rtol);
                acc = acc + q * q;
            }
        }
        (rtol, atol) => {
            for (i, ((e, a), b)) in err.iter().zip(y).zip(y_new).enumerate() {
                let (r, at) = (rtol.at(range.start + i), atol.at(range.start + i));
                let q = *e / (T::splat(at) + a.abs().max(b.abs()) * r);
                acc = acc + q * q;
            }
        }
    }
    (acc * (1.0 / m as f64)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_written_out_stages_are_the_nonzero_weights() {
        let nonzero =
            |w: &[f64; STAGES]| -> Vec<usize> { (0..STAGES).filter(|&j| w[j] != 0.0).collect() };
        assert_eq!(nonzero(&B_DENSE), B_STAGES);
        assert_eq!(nonzero(&E_DENSE), E_STAGES);
    }
}
