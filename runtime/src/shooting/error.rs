//! Why a shot failed. Every failure is a value; Newton reports it.

use std::fmt;

use crate::integrate::IntegrationError;

#[derive(Debug, Clone, PartialEq)]
pub enum ShootingError {
    /// Inconsistent problem: lengths, indices, missing junctions.
    Setup(String),
    /// The integrator failed on arc `arc`.
    Integration {
        arc: usize,
        source: IntegrationError,
    },
    /// The event that ends arc `arc` did not occur before `t_max`.
    EventNotReached { arc: usize, t_max: f64 },
    /// Arc `arc` would end before it starts.
    NegativeDuration {
        arc: usize,
        t_start: f64,
        t_end: f64,
    },
    /// The trajectory grazes the event surface of arc `arc` (`g' = 0`), so the
    /// event time does not depend smoothly on the unknowns.
    TangentialEvent { arc: usize, t: f64, g_dot: f64 },
    /// The closed-form flow of arc `arc` does not cover the point.
    Flow { arc: usize, message: String },
    /// A state, sensitivity or junction value became non-finite.
    NonFinite { arc: usize, what: &'static str },
}

impl fmt::Display for ShootingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShootingError::Setup(m) => write!(f, "bad shooting problem: {m}"),
            ShootingError::Integration { arc, source } => write!(f, "arc {arc}: {source}"),
            ShootingError::EventNotReached { arc, t_max } => {
                write!(f, "arc {arc}: event never reached before t = {t_max}")
            }
            ShootingError::NegativeDuration {
                arc,
                t_start,
                t_end,
            } => write!(f, "arc {arc} ends at {t_end} before it starts at {t_start}"),
            ShootingError::TangentialEvent { arc, t, g_dot } => write!(
                f,
                "arc {arc}: trajectory grazes the event surface at t = {t} (g' = {g_dot:e})"
            ),
            ShootingError::Flow { arc, message } => write!(f, "arc {arc}: {message}"),
            ShootingError::NonFinite { arc, what } => write!(f, "arc {arc}: non-finite {what}"),
        }
    }
}

impl std::error::Error for ShootingError {}
