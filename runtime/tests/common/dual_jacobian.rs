//! Exact Jacobians of a generic right-hand side by forward-mode dual numbers,
//! one column per evaluation, on stack arrays (no allocation), so that
//! fixtures need only write their equations once.

use costate_runtime::num_dual::{Dual64, DualNum};

/// Largest dimension the stack buffers hold.
pub const MAX: usize = 16;

/// A right-hand side written once for `f64` and dual numbers.
pub trait GenericRhs {
    fn rhs_generic<D: DualNum<Primitive = f64> + Copy>(&self, t: D, y: &[D], p: &[D], dy: &mut [D]);
}

/// `d rhs / d y`, row-major `n x n`.
pub fn jacobian<M: GenericRhs>(m: &M, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
    let n = y.len();
    let np = p.len();
    assert!(n <= MAX && np <= MAX);
    let mut yd = [Dual64::from_re(0.0); MAX];
    let mut pd = [Dual64::from_re(0.0); MAX];
    let mut dy = [Dual64::from_re(0.0); MAX];
    for (d, &v) in pd.iter_mut().zip(p) {
        *d = Dual64::from_re(v);
    }
    for j in 0..n {
        for (i, d) in yd[..n].iter_mut().enumerate() {
            *d = Dual64::new(y[i], if i == j { 1.0 } else { 0.0 });
        }
        m.rhs_generic(Dual64::from_re(t), &yd[..n], &pd[..np], &mut dy[..n]);
        for i in 0..n {
            jac[i * n + j] = dy[i].eps;
        }
    }
}

/// `d rhs / d p`, row-major `n x n_params`.
pub fn param_jacobian<M: GenericRhs>(m: &M, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
    let n = y.len();
    let np = p.len();
    assert!(n <= MAX && np <= MAX);
    let mut yd = [Dual64::from_re(0.0); MAX];
    let mut pd = [Dual64::from_re(0.0); MAX];
    let mut dy = [Dual64::from_re(0.0); MAX];
    for (d, &v) in yd.iter_mut().zip(y) {
        *d = Dual64::from_re(v);
    }
    for j in 0..np {
        for (i, d) in pd[..np].iter_mut().enumerate() {
            *d = Dual64::new(p[i], if i == j { 1.0 } else { 0.0 });
        }
        m.rhs_generic(Dual64::from_re(t), &yd[..n], &pd[..np], &mut dy[..n]);
        for i in 0..n {
            jac[i * np + j] = dy[i].eps;
        }
    }
}
