//! Four `f64` lanes evaluated together: the scalar type of
//! [`Model::rhs_and_jacobian_sparse_x4`](crate::Model::rhs_and_jacobian_sparse_x4),
//! which evaluates a model at four points in one call (four trajectories of
//! an ensemble, four Newton starts, ...).
//!
//! Every operation acts lane by lane; the arithmetic is written as loops over
//! the four lanes, which the compiler turns into vector instructions (two
//! 2-wide SSE2 operations on the baseline x86-64 target, one AVX operation
//! with `-C target-cpu` set to a machine that has it). Divisions and square
//! roots, which dominate the cost of the generated Jacobians, vectorize too;
//! transcendental functions are four scalar calls.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Four `f64` values, one per lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; 4]);

impl F64x4 {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F64x4([f(self.0[0]), f(self.0[1]), f(self.0[2]), f(self.0[3])])
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        F64x4([
            f(self.0[0], o.0[0]),
            f(self.0[1], o.0[1]),
            f(self.0[2], o.0[2]),
            f(self.0[3], o.0[3]),
        ])
    }

    /// `x^n` by multiplications (binary exponentiation; `1 / x^-n` for
    /// negative `n`), the same products in every lane.
    #[inline(always)]
    pub fn powi(self, n: i32) -> Self {
        let mut base = self;
        let mut e = n.unsigned_abs();
        let mut acc = F64x4::splat(1.0);
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base;
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
        }
        if n < 0 {
            F64x4::splat(1.0) / acc
        } else {
            acc
        }
    }

    /// `x^c` for a constant `c`.
    #[inline(always)]
    pub fn powf(self, c: f64) -> Self {
        self.map(|x| x.powf(c))
    }

    /// Square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// Absolute value.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// The larger of the two values, lane by lane (`f64::max`: a NaN lane
    /// yields the other operand).
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }
}

macro_rules! scalar_calls {
    ($($name:ident),*) => {
        impl F64x4 {
            $(
                #[doc = concat!("`f64::", stringify!($name), "` in every lane.")]
                #[inline(always)]
                pub fn $name(self) -> Self {
                    self.map(f64::$name)
                }
            )*
        }
    };
}
scalar_calls!(exp, ln, sin, cos, tan, asin, acos, atan, sinh, cosh, tanh);

impl From<f64> for F64x4 {
    #[inline(always)]
    fn from(v: f64) -> Self {
        F64x4::splat(v)
    }
}

macro_rules! binary {
    ($tr:ident, $m:ident, $op:tt) => {
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $m(self, o: F64x4) -> F64x4 {
                self.zip(o, |a, b| a $op b)
            }
        }
        impl $tr<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $m(self, o: f64) -> F64x4 {
                self.map(|a| a $op o)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        self.map(|a| -a)
    }
}

#[cfg(test)]
mod tests {
    use super::F64x4;

    #[test]
    fn operations_act_lane_by_lane() {
        let x = F64x4([1.0, -2.0, 0.5, 4.0]);
        let y = F64x4([3.0, 5.0, -1.0, 0.25]);
        assert_eq!((x + y).0, [4.0, 3.0, -0.5, 4.25]);
        assert_eq!((x - y * 2.0).0, [-5.0, -12.0, 2.5, 3.5]);
        assert_eq!((x / y).0, [1.0 / 3.0, -0.4, -0.5, 16.0]);
        assert_eq!((-x).0, [-1.0, 2.0, -0.5, -4.0]);
        assert_eq!(x.powi(3).0, [1.0, -8.0, 0.125, 64.0]);
        assert_eq!(x.powi(-2).0, [1.0, 0.25, 4.0, 0.0625]);
        assert_eq!(x.powi(0).0, [1.0; 4]);
        assert_eq!(x.abs().sqrt().0, [1.0, 2f64.sqrt(), 0.5f64.sqrt(), 2.0]);
        assert_eq!(y.sin().0[1], 5f64.sin());
    }
}
