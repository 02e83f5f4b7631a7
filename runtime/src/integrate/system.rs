//! The right-hand side of a first-order system `y' = f(t, y)`.

/// A first-order system `y' = f(t, y)` of a fixed length known to the caller.
///
/// `rhs` writes every entry of `dy` and should allocate nothing: it is called a
/// dozen times per integration step. It takes `&mut self` so that a system can
/// keep scratch buffers (for example the parameter vector a [`Model`] needs,
/// whose input slots are refreshed before each evaluation).
///
/// Any `FnMut(f64, &[f64], &mut [f64])` closure is a system.
///
/// [`Model`]: crate::Model
pub trait OdeSystem {
    /// Writes `f(t, y)` into `dy` (`dy.len() == y.len()`).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

impl<F> OdeSystem for F
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self(t, y, dy)
    }
}

/// A system evaluated at four points at once, one per lane of
/// [`F64x4`](crate::lanes::F64x4) (four trajectories, each at its own time):
/// the right-hand side of [`Vern9x4`](super::Vern9x4).
///
/// Any `FnMut(F64x4, &[F64x4], &mut [F64x4])` closure is one.
pub trait OdeSystemX4 {
    /// Writes `f(t_l, y_l)` into lane `l` of `dy`, for the four lanes.
    fn rhs(
        &mut self,
        t: crate::lanes::F64x4,
        y: &[crate::lanes::F64x4],
        dy: &mut [crate::lanes::F64x4],
    );
}

impl<F> OdeSystemX4 for F
where
    F: FnMut(crate::lanes::F64x4, &[crate::lanes::F64x4], &mut [crate::lanes::F64x4]),
{
    #[inline(always)]
    fn rhs(
        &mut self,
        t: crate::lanes::F64x4,
        y: &[crate::lanes::F64x4],
        dy: &mut [crate::lanes::F64x4],
    ) {
        self(t, y, dy)
    }
}
