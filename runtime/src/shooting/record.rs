//! Watching a shot step by step (for plots and tables of the trajectory).

use crate::integrate::{DenseOutput, Flow, Observer, StepView};

/// Sees every accepted step of every arc: `y_old`/`y` are the arc's state (the
/// sensitivity columns are cut off) and `dense` interpolates the full integrated
/// vector, whose first `y.len()` components are the state.
pub trait ArcObserver {
    fn wants_dense(&self) -> bool {
        false
    }
    /// Whether it keeps what it sees (an arc with a closed-form flow is then
    /// sampled for it; for `()` it is not).
    fn records(&self) -> bool {
        true
    }
    #[allow(clippy::too_many_arguments)]
    fn on_step(
        &mut self,
        arc: usize,
        t_old: f64,
        y_old: &[f64],
        t: f64,
        y: &[f64],
        dense: Option<&DenseOutput>,
    );
}

impl ArcObserver for () {
    fn records(&self) -> bool {
        false
    }
    fn on_step(&mut self, _: usize, _: f64, _: &[f64], _: f64, _: &[f64], _: Option<&DenseOutput>) {
    }
}

pub(crate) struct Adapter<'o> {
    pub arc: usize,
    pub n: usize,
    pub inner: &'o mut dyn ArcObserver,
}

impl Observer for Adapter<'_> {
    fn wants_dense(&self) -> bool {
        self.inner.wants_dense()
    }
    fn on_step(&mut self, step: &StepView<'_>) -> Flow {
        self.inner.on_step(
            self.arc,
            step.t_old,
            &step.y_old[..self.n],
            step.t,
            &step.y[..self.n],
            step.dense,
        );
        Flow::Continue
    }
}

/// One recorded point of a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub arc: usize,
    pub t: f64,
    pub y: Vec<f64>,
}

/// Records the start of the first step and then `per_step` evenly spaced
/// points in every accepted step (the last one at its end), from the dense output.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    pub per_step: usize,
    pub samples: Vec<Sample>,
}

impl Recorder {
    pub fn new(per_step: usize) -> Self {
        Recorder {
            per_step: per_step.max(1),
            samples: Vec::new(),
        }
    }
}

impl ArcObserver for Recorder {
    fn wants_dense(&self) -> bool {
        self.per_step > 1
    }

    fn on_step(
        &mut self,
        arc: usize,
        t_old: f64,
        y_old: &[f64],
        t: f64,
        y: &[f64],
        dense: Option<&DenseOutput>,
    ) {
        let n = y.len();
        if self.samples.last().is_none_or(|s| s.arc != arc) {
            self.samples.push(Sample {
                arc,
                t: t_old,
                y: y_old.to_vec(),
            });
        }
        if let Some(d) = dense {
            let mut buf = vec![0.0; d.len()];
            for j in 1..self.per_step {
                let ts = t_old + (t - t_old) * j as f64 / self.per_step as f64;
                d.eval(ts, &mut buf);
                self.samples.push(Sample {
                    arc,
                    t: ts,
                    y: buf[..n].to_vec(),
                });
            }
        }
        self.samples.push(Sample {
            arc,
            t,
            y: y.to_vec(),
        });
    }
}
