//! Typed failures of an integration: none of them is a panic.

use std::fmt;

/// Why an integration stopped before reaching its end point.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegrationError {
    /// A slice had the wrong length.
    DimensionMismatch { expected: usize, got: usize },
    /// A tolerance was negative, non-finite, too short, or rtol and atol were both zero.
    InvalidTolerance { which: &'static str },
    /// A step-size setting was out of range.
    InvalidOption,
    /// `t0`, `t1` or the initial state was not finite.
    NonFiniteInput,
    /// The right-hand side (or the state) became non-finite at `t` and smaller
    /// steps did not avoid it.
    NonFinite { t: f64 },
    /// The step limit was hit at `t`.
    MaxSteps { t: f64, steps: usize },
    /// The step size fell below the minimum at `t` (a singularity, or a
    /// tolerance too tight for double precision).
    StepTooSmall { t: f64, h: f64 },
    /// An event function returned a non-finite value at `t`.
    NonFiniteEvent { index: usize, t: f64 },
    /// The right-hand side at `t` is so large (`size`, its largest
    /// component) that the step-size control overflows: a parameter or an
    /// initial value is far out of scale.
    Overflow { t: f64, size: f64 },
    /// The selected method cannot do what the call asks (for example
    /// events with [`Method::Vern9`](super::Method::Vern9), which has no
    /// dense output).
    Unsupported { what: &'static str },
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrationError::DimensionMismatch { expected, got } => {
                write!(f, "dimension mismatch: expected {expected}, got {got}")
            }
            IntegrationError::InvalidTolerance { which } => write!(f, "invalid tolerance: {which}"),
            IntegrationError::InvalidOption => write!(f, "invalid step-size option"),
            IntegrationError::NonFiniteInput => {
                write!(f, "non-finite initial time, final time or state")
            }
            IntegrationError::NonFinite { t } => {
                write!(f, "right-hand side became non-finite at t = {t}")
            }
            IntegrationError::MaxSteps { t, steps } => {
                write!(f, "step limit {steps} reached at t = {t}")
            }
            IntegrationError::StepTooSmall { t, h } => {
                write!(f, "step size {h:e} too small at t = {t}")
            }
            IntegrationError::Overflow { t, size } => write!(
                f,
                "the right-hand side is too large to integrate at t = {t} (largest component {size:e}): a parameter or an initial value is out of scale"
            ),
            IntegrationError::Unsupported { what } => {
                write!(f, "not supported by the selected method: {what}")
            }
            IntegrationError::NonFiniteEvent { index, t } => {
                write!(
                    f,
                    "event function {index} returned a non-finite value at t = {t}"
                )
            }
        }
    }
}

impl std::error::Error for IntegrationError {}
