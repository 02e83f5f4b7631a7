//! A [`Model`] with its variational equations as a plain [`OdeSystem`].

use super::Inputs;
use crate::integrate::OdeSystem;
use crate::Model;

/// `z = [y, S]` with `S` a `dim x cols` matrix stored column by column:
/// `y' = F(t, y, p)`, `S_c' = J(t, y, p) S_c` for the first
/// `cols - param_cols.len()` columns and `S_c' = J S_c + dF/dp_j` for the
/// columns that follow, `j = param_cols[c - n_dir]`.
pub(crate) struct VariationalSystem<'a, M: Model + ?Sized, I: Inputs + ?Sized> {
    pub model: &'a M,
    pub inputs: &'a mut I,
    pub p: &'a mut [f64],
    /// `dim * dim`, row-major (the model's layout).
    pub jac: &'a mut [f64],
    /// `dim * n_params`, row-major.
    pub pjac: &'a mut [f64],
    pub dim: usize,
    pub cols: usize,
    pub param_cols: &'a [usize],
}

impl<M: Model + ?Sized, I: Inputs + ?Sized> OdeSystem for VariationalSystem<'_, M, I> {
    // Forced inline so that the model's methods are called from the
    // integrator's step itself: a small generated right-hand side is then
    // inlined there too and compiled into the step's AVX copy.
    #[inline(always)]
    fn rhs(&mut self, t: f64, z: &[f64], dz: &mut [f64]) {
        let dim = self.dim;
        self.inputs.fill(t, self.p);
        let (y, s) = z.split_at(dim);
        let (dy, ds) = dz.split_at_mut(dim);
        if self.cols == 0 {
            self.model.rhs(t, y, self.p, dy);
            return;
        }
        self.model
            .jacobian_times(t, y, self.p, s, self.cols, dy, ds, self.jac);
        let n_dir = self.cols - self.param_cols.len();
        if self.param_cols.is_empty() {
            return;
        }
        self.model.param_jacobian(t, y, self.p, self.pjac);
        let np = self.p.len();
        for c in n_dir..self.cols {
            let dsc = &mut ds[c * dim..(c + 1) * dim];
            let j = self.param_cols[c - n_dir];
            for (i, d) in dsc.iter_mut().enumerate() {
                *d += self.pjac[i * np + j];
            }
        }
    }
}
