//! Maps between consecutive arcs: `y+ = J(t, y-, z)`.
//!
//! A junction re-maps the state vector when the next arc's model orders it
//! differently, applies costate jumps (which may depend on multipliers that are
//! Newton unknowns), and adds or drops states: TN D-5117 adds the attitude `f` and
//! its adjoint `sigma` at the start of phase 2 and drops them after phase 3.
//! Each junction supplies its Jacobians so that sensitivities cross it exactly.

/// A map between arcs with its Jacobians.
pub trait Junction {
    /// Length of `y+` for a `y-` of length `input_dim`.
    fn output_dim(&self, input_dim: usize) -> usize;
    /// Writes `y+ = J(t, y-, z)` into `out`.
    fn apply(&self, t: f64, y: &[f64], z: &[f64], out: &mut [f64]);
    /// Writes `J_y` (`out x in`, row-major), `J_t` (`out`) and `J_z` (`out x k`,
    /// row-major); every entry is written.
    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        z: &[f64],
        jy: &mut [f64],
        jt: &mut [f64],
        jz: &mut [f64],
    );
}

/// A borrowed junction is a junction (so that a problem can borrow the maps it
/// crosses from whoever compiled them).
impl<J: Junction + ?Sized> Junction for &J {
    fn output_dim(&self, input_dim: usize) -> usize {
        (**self).output_dim(input_dim)
    }
    fn apply(&self, t: f64, y: &[f64], z: &[f64], out: &mut [f64]) {
        (**self).apply(t, y, z, out)
    }
    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        z: &[f64],
        jy: &mut [f64],
        jt: &mut [f64],
        jz: &mut [f64],
    ) {
        (**self).jacobian(t, y, z, jy, jt, jz)
    }
}

/// Where one slot of `y+` comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// Slot `i` of `y-`.
    Slot(usize),
    /// A fixed value (a state added with a known initial value).
    Value(f64),
    /// Newton unknown `z[j]` (a state or costate added with an unknown value).
    Unknown(usize),
}

/// Re-map, add and drop slots: `y+[i]` comes from `sources[i]`. The identity is
/// `Select::identity(n)`; continuing into a model with the same layout needs
/// nothing else.
#[derive(Debug, Clone, PartialEq)]
pub struct Select {
    pub sources: Vec<Source>,
}

impl Select {
    pub fn identity(n: usize) -> Self {
        Select {
            sources: (0..n).map(Source::Slot).collect(),
        }
    }
}

impl Junction for Select {
    fn output_dim(&self, _input_dim: usize) -> usize {
        self.sources.len()
    }

    fn apply(&self, _t: f64, y: &[f64], z: &[f64], out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.sources) {
            *o = match *s {
                Source::Slot(i) => y[i],
                Source::Value(v) => v,
                Source::Unknown(j) => z[j],
            };
        }
    }

    fn jacobian(
        &self,
        _t: f64,
        y: &[f64],
        z: &[f64],
        jy: &mut [f64],
        jt: &mut [f64],
        jz: &mut [f64],
    ) {
        let (n, k) = (y.len(), z.len());
        jy.fill(0.0);
        jt.fill(0.0);
        jz.fill(0.0);
        for (row, s) in self.sources.iter().enumerate() {
            match *s {
                Source::Slot(i) => jy[row * n + i] = 1.0,
                Source::Value(_) => {}
                Source::Unknown(j) => jz[row * k + j] = 1.0,
            }
        }
    }
}

/// Value function of a [`Map`].
pub type MapFn<'a> = Box<dyn Fn(f64, &[f64], &[f64], &mut [f64]) + Send + Sync + 'a>;
/// Jacobian function of a [`Map`], with the argument order of [`Junction::jacobian`].
pub type MapJacobianFn<'a> =
    Box<dyn Fn(f64, &[f64], &[f64], &mut [f64], &mut [f64], &mut [f64]) + Send + Sync + 'a>;

/// A junction given by closures: any nonlinear map (costate jumps such as
/// TM X-67886 (B9g)-(B9h), a change of formulation, ...).
pub struct Map<'a> {
    pub output_dim: usize,
    pub value: MapFn<'a>,
    pub jacobian: MapJacobianFn<'a>,
}

impl Junction for Map<'_> {
    fn output_dim(&self, _input_dim: usize) -> usize {
        self.output_dim
    }

    fn apply(&self, t: f64, y: &[f64], z: &[f64], out: &mut [f64]) {
        (self.value)(t, y, z, out)
    }

    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        z: &[f64],
        jy: &mut [f64],
        jt: &mut [f64],
        jz: &mut [f64],
    ) {
        jy.fill(0.0);
        jt.fill(0.0);
        jz.fill(0.0);
        (self.jacobian)(t, y, z, jy, jt, jz)
    }
}
