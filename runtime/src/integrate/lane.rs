//! The scalar type of the Vern9 kernels: `f64` (one trajectory) or
//! [`F64x4`] (four trajectories in lanes). The kernels and the step-size
//! logic are written once over this trait, so a lane of the four-wide
//! integrator performs exactly the operations of the one-wide integrator
//! on that trajectory.

use std::ops::{Add, Div, Mul, Sub};

use crate::lanes::F64x4;

pub(crate) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<Output = Self>
{
    /// Trajectories carried (1 or 4).
    const LANES: usize;
    fn splat(v: f64) -> Self;
    fn lane(self, l: usize) -> f64;
    fn set_lane(&mut self, l: usize, v: f64);
    fn abs(self) -> Self;
    fn max(self, o: Self) -> Self;
    fn sqrt(self) -> Self;
    /// `self * a + b` with one rounding. Only for code compiled with the
    /// `fma` target feature (elsewhere it is a slow library call): see
    /// [`mul_add`].
    fn fused(self, a: Self, b: Self) -> Self;
    /// Called once per component in the kernels' loops over components.
    /// For four lanes it keeps LLVM's loop vectorizer from widening the
    /// loop across components (it would interleave two components' lanes
    /// and spend the step in shuffles); each component's four lanes are
    /// then one vector operation.
    #[inline(always)]
    fn per_component() {}
}

impl Lane for f64 {
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn lane(self, _l: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _l: usize, v: f64) {
        *self = v;
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn fused(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, b)
    }
}

impl Lane for F64x4 {
    const LANES: usize = 4;
    #[inline(always)]
    fn per_component() {
        scalar_barrier();
    }
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4::splat(v)
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.0[l]
    }
    #[inline(always)]
    fn set_lane(&mut self, l: usize, v: f64) {
        self.0[l] = v;
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x4::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F64x4::max(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4::sqrt(self)
    }
    #[inline(always)]
    fn fused(self, a: Self, b: Self) -> Self {
        F64x4(std::array::from_fn(|l| self.0[l].mul_add(a.0[l], b.0[l])))
    }
}

/// `a * b + c`: one fused multiply-add when `FUSED` (the step's copy
/// compiled for FMA), a multiplication and an addition otherwise.
#[inline(always)]
pub(crate) fn mul_add<T: Lane, const FUSED: bool>(a: T, b: T, c: T) -> T {
    if FUSED {
        a.fused(b, c)
    } else {
        a * b + c
    }
}

/// Keeps the loop it is called in from being vectorized (an empty `asm!`
/// statement cannot be widened); emits no instruction.
#[inline(always)]
pub(crate) fn scalar_barrier() {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    // SAFETY: an empty asm block has no effect.
    unsafe {
        std::arch::asm!("", options(nomem, nostack, preserves_flags));
    }
}
