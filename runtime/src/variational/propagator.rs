//! Propagation of a model's state with its sensitivities.

use super::system::VariationalSystem;
use super::{Inputs, NoInputs};
use crate::integrate::{Dop853, Event, IntegrationError, Observer, Options, Outcome, Tol};
use crate::Model;

/// Whether the sensitivities enter the step-size control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensitivityControl {
    /// Only `y` is error-controlled; the sensitivities ride on the steps `y`
    /// chooses. They are then the exact derivatives of the Runge-Kutta map
    /// with that step sequence held fixed, accurate to about the tolerance.
    StateOnly,
    /// The sensitivity entries are error-controlled too, with these scalar
    /// tolerances (`rtol`, `atol`).
    Include { rtol: f64, atol: f64 },
    /// The sensitivity entries are error-controlled with `factor` times the
    /// state's tolerances (for per-component state tolerances, their largest
    /// entries): the sensitivities follow the tolerance the caller chose for
    /// `y`, `factor` looser. The states and the sensitivities are measured by
    /// separate norms ([`Options::norm_split`]), and a step must satisfy
    /// both, so the states are as accurate as with `StateOnly`.
    ///
    /// [`Options::norm_split`]: crate::integrate::Options::norm_split
    Scaled { factor: f64 },
}

impl Default for SensitivityControl {
    /// `Scaled { factor: 100.0 }`, the propagator's default: on the
    /// max-radius transfer at rtol = atol = 1e-12 it takes 1.11x the steps of
    /// a propagation whose sensitivities are not controlled and 1.3x its
    /// time, and its state transition matrix is 6x more accurate (9.9e-11
    /// against 6.3e-10; see BENCHMARKS.md, "Side by side with the peers").
    fn default() -> Self {
        SensitivityControl::Scaled { factor: 100.0 }
    }
}

/// A model bundled with its parameters, input hook, tolerances and an
/// integrator workspace: propagates `y` alone, `y` with its state transition
/// matrix, or `y` with any `dim x k` sensitivity matrix (seeded directions
/// and parameter columns).
///
/// Matrices are stored column by column (nalgebra's layout:
/// `DMatrix::from_column_slice(dim, k, s)`), column `c` at `s[c*dim..(c+1)*dim]`.
///
/// Buffers are allocated on first use at a given shape and reused; a
/// propagation without events allocates nothing after the first.
pub struct Propagator<'m, M: Model + ?Sized, I: Inputs = NoInputs> {
    model: &'m M,
    inputs: I,
    p: Vec<f64>,
    integrator: Dop853,
    /// Whether the sensitivities enter the error norm.
    pub sensitivity_control: SensitivityControl,
    state_tol: (Tol, Tol),
    extended_tol: (Tol, Tol),
    z: Vec<f64>,
    jac: Vec<f64>,
    pjac: Vec<f64>,
    fd_run: Vec<f64>,
    fd_acc: Vec<f64>,
}

impl<'m, M: Model + ?Sized> Propagator<'m, M, NoInputs> {
    /// A propagator for a model without time-dependent inputs.
    pub fn new(model: &'m M, params: &[f64], options: Options) -> Result<Self, IntegrationError> {
        Propagator::with_inputs(model, params, NoInputs, options)
    }
}

impl<'m, M: Model + ?Sized, I: Inputs> Propagator<'m, M, I> {
    /// A propagator whose input slots of `p` are written by `inputs` before
    /// each model evaluation. `params` is the whole `p` (`n_params` long;
    /// the input slots' values there are overwritten). `options` hold the
    /// tolerances of `y` (vector tolerances have `dim` entries).
    pub fn with_inputs(
        model: &'m M,
        params: &[f64],
        inputs: I,
        options: Options,
    ) -> Result<Self, IntegrationError> {
        if params.len() != model.n_params() {
            return Err(IntegrationError::DimensionMismatch {
                expected: model.n_params(),
                got: params.len(),
            });
        }
        let dim = model.dim();
        options.clone().with_controlled(dim).validate(dim)?;
        let state_tol = (options.rtol.clone(), options.atol.clone());
        Ok(Propagator {
            model,
            inputs,
            p: params.to_vec(),
            integrator: Dop853::new(options.with_controlled(dim)),
            sensitivity_control: SensitivityControl::default(),
            state_tol,
            extended_tol: (Tol::Vector(Vec::new()), Tol::Vector(Vec::new())),
            z: Vec::new(),
            jac: vec![0.0; dim * dim],
            pjac: vec![0.0; dim * model.n_params()],
            fd_run: vec![0.0; dim],
            fd_acc: vec![0.0; dim],
        })
    }

    /// Sets whether the sensitivities are error-controlled.
    pub fn with_sensitivity_control(mut self, control: SensitivityControl) -> Self {
        self.sensitivity_control = control;
        self
    }

    /// The model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// Length of `y`.
    pub fn dim(&self) -> usize {
        self.model.dim()
    }

    /// The parameter vector (constants, then input slots as last written).
    pub fn params(&self) -> &[f64] {
        &self.p
    }

    /// Mutable parameters, to change constants between propagations.
    pub fn params_mut(&mut self) -> &mut [f64] {
        &mut self.p
    }

    /// The input hook.
    pub fn inputs_mut(&mut self) -> &mut I {
        &mut self.inputs
    }

    /// Integrator settings other than tolerances (step limits); tolerances
    /// are fixed at construction.
    pub fn options_mut(&mut self) -> &mut Options {
        &mut self.integrator.options
    }

    /// Right-hand side at `(t, y)` with inputs filled, into `dy` (for
    /// switching-time jumps, which need `y'` on both sides of a junction).
    pub fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.inputs.fill(t, &mut self.p);
        self.model.rhs(t, y, &self.p, dy);
    }

    /// Propagates `y` alone from `t0` towards `t1`; `y` is updated in place.
    /// Events and observer see `y`.
    pub fn propagate<O: Observer + ?Sized>(
        &mut self,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        events: &mut [Event<'_>],
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError> {
        let dim = self.dim();
        if y.len() != dim {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim,
                got: y.len(),
            });
        }
        self.integrator.options.controlled = Some(dim);
        let mut sys = VariationalSystem {
            model: self.model,
            inputs: &mut self.inputs,
            p: &mut self.p,
            jac: &mut self.jac,
            pjac: &mut self.pjac,
            dim,
            cols: 0,
            param_cols: &[],
        };
        self.integrator
            .integrate(&mut sys, t0, t1, y, events, observer)
    }

    /// Propagates `y` with the full state transition matrix
    /// `phi = dy(t)/dy(t0)` (`dim x dim`, column-major), started at the
    /// identity. Returns where it stopped; `y` and `phi` hold the values there.
    pub fn propagate_stm(
        &mut self,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        phi: &mut [f64],
        events: &mut [Event<'_>],
    ) -> Result<Outcome, IntegrationError> {
        let dim = self.dim();
        if phi.len() != dim * dim {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim * dim,
                got: phi.len(),
            });
        }
        phi.fill(0.0);
        for i in 0..dim {
            phi[i * dim + i] = 1.0;
        }
        self.propagate_sensitivities(t0, t1, y, phi, &[], events, &mut ())
    }

    /// Propagates `y` with a sensitivity matrix `s` (`dim x k`,
    /// column-major, given at `t0` and updated in place). The first
    /// `k - param_cols.len()` columns are state directions, `S' = J S`; the
    /// last `param_cols.len()` columns are derivatives with respect to the
    /// parameters `p[param_cols[..]]`, `S' = J S + dF/dp` (start them at zero
    /// for `dy(t)/dp` with `y(t0)` fixed). Events and observer see
    /// `z = [y, s]`.
    #[allow(clippy::too_many_arguments)]
    pub fn propagate_sensitivities<O: Observer + ?Sized>(
        &mut self,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        s: &mut [f64],
        param_cols: &[usize],
        events: &mut [Event<'_>],
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError> {
        let dim = self.dim();
        if y.len() != dim {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim,
                got: y.len(),
            });
        }
        if dim == 0 || !s.len().is_multiple_of(dim) {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim,
                got: s.len(),
            });
        }
        let cols = s.len() / dim;
        if param_cols.len() > cols {
            return Err(IntegrationError::DimensionMismatch {
                expected: cols,
                got: param_cols.len(),
            });
        }
        if let Some(&bad) = param_cols.iter().find(|&&j| j >= self.p.len()) {
            return Err(IntegrationError::DimensionMismatch {
                expected: self.p.len(),
                got: bad + 1,
            });
        }
        let total = dim * (1 + cols);
        self.z.resize(total, 0.0);
        self.z[..dim].copy_from_slice(y);
        self.z[dim..].copy_from_slice(s);

        let extended = match self.sensitivity_control {
            SensitivityControl::StateOnly => {
                self.integrator.options.controlled = Some(dim);
                false
            }
            control @ (SensitivityControl::Include { .. } | SensitivityControl::Scaled { .. }) => {
                let (rtol, atol) = match control {
                    SensitivityControl::Include { rtol, atol } => (rtol, atol),
                    SensitivityControl::Scaled { factor } => {
                        let largest = |t: &Tol| (0..dim).fold(0.0f64, |a, i| a.max(t.at(i)));
                        (
                            factor * largest(&self.state_tol.0),
                            factor * largest(&self.state_tol.1),
                        )
                    }
                    SensitivityControl::StateOnly => unreachable!(),
                };
                self.fill_extended_tolerances(total, rtol, atol);
                if matches!(control, SensitivityControl::Scaled { .. }) {
                    self.integrator.options.norm_split = Some(dim);
                }
                std::mem::swap(&mut self.integrator.options.rtol, &mut self.extended_tol.0);
                std::mem::swap(&mut self.integrator.options.atol, &mut self.extended_tol.1);
                self.integrator.options.controlled = Some(total);
                true
            }
        };
        let mut sys = VariationalSystem {
            model: self.model,
            inputs: &mut self.inputs,
            p: &mut self.p,
            jac: &mut self.jac,
            pjac: &mut self.pjac,
            dim,
            cols,
            param_cols,
        };
        let result = self
            .integrator
            .integrate(&mut sys, t0, t1, &mut self.z, events, observer);
        self.integrator.options.norm_split = None;
        if extended {
            std::mem::swap(&mut self.integrator.options.rtol, &mut self.extended_tol.0);
            std::mem::swap(&mut self.integrator.options.atol, &mut self.extended_tol.1);
        }
        y.copy_from_slice(&self.z[..dim]);
        s.copy_from_slice(&self.z[dim..]);
        result
    }

    fn fill_extended_tolerances(&mut self, total: usize, rtol: f64, atol: f64) {
        let dim = self.dim();
        let pairs = [
            (&self.state_tol.0, &mut self.extended_tol.0, rtol),
            (&self.state_tol.1, &mut self.extended_tol.1, atol),
        ];
        for (state, ext, sens) in pairs {
            if let Tol::Vector(v) = ext {
                v.resize(total, 0.0);
                for (i, x) in v.iter_mut().enumerate() {
                    *x = if i < dim { state.at(i) } else { sens };
                }
            }
        }
    }

    /// The same partials as [`Propagator::propagate_sensitivities`] (with
    /// `s` started at `directions` and parameter columns at zero) by central
    /// differences of whole propagations: with [`Differences::central`],
    /// column `c` is `(y(t1; y0 + h d_c) - y(t1; y0 - h d_c)) / (2 h)`; a
    /// parameter column perturbs `p_j` by `h = delta * max(1, |p_j|)`.
    ///
    /// `directions` is `dim x k` column-major, or `None` for the identity
    /// (the full STM). Each run uses `events` afresh, so an event-ended
    /// propagation differentiates the state at the (moving) event time.
    /// Writes `s_out` (`dim x (k + param_cols.len())`) and returns `y(t1)`
    /// of the unperturbed run in `y_out`. Parameter columns should be
    /// constants: an input slot is overwritten by the input hook.
    #[allow(clippy::too_many_arguments)]
    pub fn finite_differences(
        &mut self,
        t0: f64,
        t1: f64,
        y0: &[f64],
        directions: Option<&[f64]>,
        param_cols: &[usize],
        differences: Differences,
        events: &mut [Event<'_>],
        y_out: &mut [f64],
        s_out: &mut [f64],
    ) -> Result<(), IntegrationError> {
        let dim = self.dim();
        let k = match directions {
            Some(d) if d.len().is_multiple_of(dim) => d.len() / dim,
            Some(d) => {
                return Err(IntegrationError::DimensionMismatch {
                    expected: dim,
                    got: d.len(),
                })
            }
            None => dim,
        };
        let cols = k + param_cols.len();
        if y0.len() != dim || y_out.len() != dim || s_out.len() != dim * cols {
            return Err(IntegrationError::DimensionMismatch {
                expected: dim * cols,
                got: s_out.len(),
            });
        }
        let delta = differences.delta;
        if !(delta.is_finite() && delta > 0.0) {
            return Err(IntegrationError::InvalidOption);
        }
        if let Some(&bad) = param_cols.iter().find(|&&j| j >= self.p.len()) {
            return Err(IntegrationError::DimensionMismatch {
                expected: self.p.len(),
                got: bad + 1,
            });
        }
        y_out.copy_from_slice(y0);
        self.propagate(t0, t1, y_out, events, &mut ())?;
        // (multiple of h, weight) pairs of the difference formula, over 12 h
        // for the fourth-order one.
        let stencil: &[(f64, f64)] = match differences.order {
            DifferenceOrder::Second => &[(1.0, 0.5), (-1.0, -0.5)],
            DifferenceOrder::Fourth => &[
                (1.0, 8.0 / 12.0),
                (-1.0, -8.0 / 12.0),
                (2.0, -1.0 / 12.0),
                (-2.0, 1.0 / 12.0),
            ],
        };
        let mut run = std::mem::take(&mut self.fd_run);
        let mut acc = std::mem::take(&mut self.fd_acc);
        let result = (|| {
            for c in 0..cols {
                let h = if c < k {
                    delta
                } else {
                    delta * self.p[param_cols[c - k]].abs().max(1.0)
                };
                acc.fill(0.0);
                for &(multiple, weight) in stencil {
                    let shift = multiple * h;
                    if c < k {
                        for i in 0..dim {
                            let d = match directions {
                                Some(dirs) => dirs[c * dim + i],
                                None => f64::from(u8::from(i == c)),
                            };
                            run[i] = y0[i] + shift * d;
                        }
                        self.propagate(t0, t1, &mut run, events, &mut ())?;
                    } else {
                        let j = param_cols[c - k];
                        let saved = self.p[j];
                        run.copy_from_slice(y0);
                        self.p[j] = saved + shift;
                        let r = self.propagate(t0, t1, &mut run, events, &mut ());
                        self.p[j] = saved;
                        r?;
                    }
                    for (a, r) in acc.iter_mut().zip(&run) {
                        *a += weight * r;
                    }
                }
                for i in 0..dim {
                    s_out[c * dim + i] = acc[i] / h;
                }
            }
            Ok(())
        })();
        self.fd_run = run;
        self.fd_acc = acc;
        result
    }
}

/// Order of the central-difference formula of [`Propagator::finite_differences`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DifferenceOrder {
    /// `(f(x+h) - f(x-h)) / 2h`: two propagations per column, error `O(h^2)`.
    Second,
    /// `(8 (f(x+h) - f(x-h)) - (f(x+2h) - f(x-2h))) / 12h`: four
    /// propagations per column, error `O(h^4)` (for tight comparisons).
    Fourth,
}

/// Step and formula of a finite-difference approximation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differences {
    /// Perturbation size (relative to `max(1, |p_j|)` for parameters).
    pub delta: f64,
    /// Formula.
    pub order: DifferenceOrder,
}

impl Differences {
    /// Second-order central differences with step `delta`.
    pub fn central(delta: f64) -> Self {
        Differences {
            delta,
            order: DifferenceOrder::Second,
        }
    }

    /// Fourth-order central differences with step `delta`.
    pub fn central4(delta: f64) -> Self {
        Differences {
            delta,
            order: DifferenceOrder::Fourth,
        }
    }
}
