//! Callbacks on accepted steps and located events.

use super::DenseOutput;

/// Whether the integration goes on after a callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    Stop,
}

/// One accepted step, as seen by an [`Observer`].
#[derive(Debug)]
pub struct StepView<'a> {
    /// Start of the step.
    pub t_old: f64,
    /// End of the step (the event time when a terminal event cut it short).
    pub t: f64,
    /// State at `t_old`.
    pub y_old: &'a [f64],
    /// State at `t`.
    pub y: &'a [f64],
    /// Interpolant over the step, present when the observer asked for it
    /// with [`Observer::wants_dense`] or an event was located in the step.
    pub dense: Option<&'a DenseOutput>,
}

/// Watches an integration: every accepted step, then every located event.
///
/// `()` is the observer that watches nothing.
pub trait Observer {
    /// Whether [`StepView::dense`] should be filled on every step (costs
    /// three extra right-hand-side evaluations per step).
    fn wants_dense(&self) -> bool {
        false
    }
    /// Called after each accepted step (after the step's events).
    fn on_step(&mut self, _step: &StepView<'_>) -> Flow {
        Flow::Continue
    }
    /// Called for each located event, terminal or not, in time order, with
    /// the state there.
    fn on_event(&mut self, _index: usize, _t: f64, _y: &[f64]) -> Flow {
        Flow::Continue
    }
}

impl Observer for () {}

/// Samples the solution at given times (in the direction of integration)
/// from the dense output; fills `values` row by row (`times.len() * dim`).
/// Allocated once by the caller, so sampling allocates nothing.
#[derive(Debug)]
pub struct Sampler<'a> {
    times: &'a [f64],
    values: &'a mut [f64],
    next: usize,
}

impl<'a> Sampler<'a> {
    /// `values.len()` must be `times.len() * dim`.
    pub fn new(times: &'a [f64], values: &'a mut [f64]) -> Self {
        Sampler {
            times,
            values,
            next: 0,
        }
    }

    /// Number of samples written so far.
    pub fn filled(&self) -> usize {
        self.next
    }
}

impl Observer for Sampler<'_> {
    fn wants_dense(&self) -> bool {
        true
    }

    fn on_step(&mut self, step: &StepView<'_>) -> Flow {
        let Some(dense) = step.dense else {
            return Flow::Continue;
        };
        let n = step.y.len();
        let forward = step.t >= step.t_old;
        while self.next < self.times.len() {
            let ts = self.times[self.next];
            let inside = if forward {
                ts >= step.t_old && ts <= step.t
            } else {
                ts <= step.t_old && ts >= step.t
            };
            if !inside {
                break;
            }
            let row = &mut self.values[self.next * n..(self.next + 1) * n];
            if ts == step.t {
                row.copy_from_slice(step.y);
            } else {
                dense.eval(ts, row);
            }
            self.next += 1;
        }
        Flow::Continue
    }
}
