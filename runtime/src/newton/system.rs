//! What Newton-Raphson iterates on.

/// A named unknown. `scale` is its typical magnitude: the iteration works in
/// `x / scale`, so that a switching time in seconds and a costate near one weigh alike.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    pub name: String,
    pub scale: f64,
}

impl Unknown {
    pub fn new(name: impl Into<String>, scale: f64) -> Self {
        Unknown {
            name: name.into(),
            scale,
        }
    }
}

/// A named residual. `scale` is the size of a residual that matters; the
/// convergence test and the line search use `R / scale`.
#[derive(Debug, Clone, PartialEq)]
pub struct Residual {
    pub name: String,
    pub scale: f64,
}

impl Residual {
    pub fn new(name: impl Into<String>, scale: f64) -> Self {
        Residual {
            name: name.into(),
            scale,
        }
    }
}

/// A square system of residuals in the unknowns.
pub trait System {
    /// Why an evaluation can fail (for shooting: an event never reached, a
    /// non-finite state, ...). The iteration reports it instead of panicking.
    type Error: std::fmt::Display + std::fmt::Debug;

    fn unknowns(&self) -> &[Unknown];
    fn residuals(&self) -> &[Residual];

    /// Write `R(x)` into `r` (unscaled). When `jacobian` is given, also write
    /// `dR/dx` into it, row-major (`residuals().len()` rows of
    /// `unknowns().len()` entries), unscaled. `r` must not depend on whether
    /// the Jacobian is asked for: [`solve`](super::solve) evaluates a trial
    /// point with or without it and compares the residuals alike.
    fn evaluate(
        &mut self,
        x: &[f64],
        r: &mut [f64],
        jacobian: Option<&mut [f64]>,
    ) -> Result<(), Self::Error>;
}
