//! One arc's integration, by the variational [`Propagator`].

use super::{Arc, ShootingError, Surface};
use crate::integrate::{Direction, Event, Observer, Options, Stats, Stop};
use crate::variational::{Propagator, SensitivityControl};

/// How the integration of one arc ended.
pub(crate) struct ArcOutcome {
    pub t: f64,
    pub event: bool,
    pub stats: Stats,
}

/// Integrates `y` and, when `k > 0`, the sensitivities `s` (`n x k`,
/// row-major: the shooting layout) from `t0` towards `t1`, stopping at the
/// event if one is given. `p` is the arc's parameter vector with its unknown
/// parameters already written. Columns of unknowns that are parameters of this
/// arc (`arc.param_unknowns`) get the forcing `dF/dp` as well as `A S`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn propagate(
    arc: &Arc<'_>,
    index: usize,
    p: &[f64],
    options: &Options,
    control_sensitivities: bool,
    t0: f64,
    t1: f64,
    event: Option<(Surface<'_>, Direction)>,
    y: &mut [f64],
    s: &mut [f64],
    k: usize,
    observer: &mut dyn Observer,
) -> Result<ArcOutcome, ShootingError> {
    let model = arc.model;
    let n = model.dim();
    let err = |source| ShootingError::Integration { arc: index, source };
    let no_inputs = |_t: f64, _p: &mut [f64]| {};
    let inputs = arc.inputs.unwrap_or(&no_inputs);
    let mut prop = Propagator::with_inputs(model, p, inputs, options.clone()).map_err(err)?;
    // Shooting keeps the state-only step control unless asked: a residual
    // evaluated alone (a line-search trial) must see the step sequence of the
    // same residual evaluated with its partials, or Newton's last steps see
    // the difference between two integrations as noise (the propagator's own
    // default, `Scaled`, would let the sensitivities move the steps).
    prop = prop.with_sensitivity_control(if control_sensitivities {
        SensitivityControl::Include {
            rtol: options.rtol.at(0),
            atol: options.atol.at(0),
        }
    } else {
        SensitivityControl::StateOnly
    });

    let mut p_event = p.to_vec();
    let g = move |t: f64, w: &[f64]| {
        inputs(t, &mut p_event);
        match event {
            Some((surface, _)) => surface.value(model, t, &w[..n], &p_event),
            None => 0.0,
        }
    };
    let mut events_buf = [Event::new(g).direction(event.map_or(Direction::Either, |e| e.1))];
    let events: &mut [Event<'_>] = if event.is_some() {
        &mut events_buf
    } else {
        &mut []
    };

    let out = if k == 0 {
        prop.propagate(t0, t1, y, events, observer).map_err(err)?
    } else {
        // Column order for the propagator: state directions, then this arc's
        // parameter unknowns (its layout puts parameter columns last).
        let order = column_order(arc, k);
        let param_cols: Vec<usize> = arc.param_unknowns.iter().map(|&(slot, _)| slot).collect();
        let mut cm = vec![0.0; n * k];
        for (c, &j) in order.iter().enumerate() {
            for r in 0..n {
                cm[c * n + r] = s[r * k + j];
            }
        }
        let out = prop
            .propagate_sensitivities(t0, t1, y, &mut cm, &param_cols, events, observer)
            .map_err(err)?;
        for (c, &j) in order.iter().enumerate() {
            for r in 0..n {
                s[r * k + j] = cm[c * n + r];
            }
        }
        out
    };
    Ok(ArcOutcome {
        t: out.t,
        event: matches!(out.stop, Stop::Event { .. }),
        stats: out.stats,
    })
}

/// Unknown indices in propagator column order.
fn column_order(arc: &Arc<'_>, k: usize) -> Vec<usize> {
    let is_param = |j: usize| arc.param_unknowns.iter().any(|&(_, u)| u == j);
    let mut order: Vec<usize> = (0..k).filter(|&j| !is_param(j)).collect();
    order.extend(arc.param_unknowns.iter().map(|&(_, u)| u));
    order
}

/// The arc's parameters at unknowns `z` (inputs are filled per evaluation).
pub(crate) fn params_at(arc: &Arc<'_>, z: &[f64]) -> Vec<f64> {
    let mut p = arc.params.clone();
    for &(slot, j) in &arc.param_unknowns {
        p[slot] = z[j];
    }
    p
}

/// The arc's right-hand side at one point (inputs evaluated at `t`).
pub(crate) fn rhs_at(arc: &Arc<'_>, t: f64, y: &[f64], p: &mut [f64], dy: &mut [f64]) {
    if let Some(inp) = arc.inputs {
        inp(t, p);
    }
    arc.model.rhs(t, y, p, dy);
}
