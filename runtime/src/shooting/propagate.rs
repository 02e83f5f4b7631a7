//! One arc's integration: the state, and on request its sensitivity columns.

use super::{Arc, ShootingError, Surface};
use crate::integrate::{Direction, Dop853, Event, Observer, Stats, Stop};

/// How the integration of one arc ended.
pub(crate) struct ArcOutcome {
    pub t: f64,
    pub event: bool,
    pub stats: Stats,
}

/// Integrates `w = [y; S]` (`S` is `n x k` row-major, `k = 0` for the state
/// only) from `t0` towards `t1` on `arc`, stopping at the event if one is given.
///
/// The augmented right-hand side is `[F; A S]` with `A = dF/dy` from the
/// model's closed-loop Jacobian. Its buffers are allocated once per arc, never
/// per step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn propagate(
    integrator: &mut Dop853,
    arc: &Arc<'_>,
    index: usize,
    t0: f64,
    t1: f64,
    event: Option<(Surface<'_>, Direction)>,
    w: &mut [f64],
    k: usize,
    observer: &mut dyn Observer,
) -> Result<ArcOutcome, ShootingError> {
    let model = arc.model;
    let n = model.dim();
    let first_input = arc.first_input();
    let mut p = arc.params.clone();
    let mut p_event = arc.params.clone();
    let mut a = vec![0.0; if k > 0 { n * n } else { 0 }];
    let inputs = arc.inputs;

    let mut sys = |t: f64, w: &[f64], dw: &mut [f64]| {
        if let Some(inp) = inputs {
            inp(t, &mut p[first_input..]);
        }
        let (y, s) = w.split_at(n);
        let (dy, ds) = dw.split_at_mut(n);
        if k == 0 {
            model.rhs(t, y, &p, dy);
            return;
        }
        model.rhs_and_jacobian(t, y, &p, dy, &mut a);
        for i in 0..n {
            let row = &a[i * n..(i + 1) * n];
            let out = &mut ds[i * k..(i + 1) * k];
            out.fill(0.0);
            for (j, &aij) in row.iter().enumerate() {
                if aij != 0.0 {
                    let sj = &s[j * k..(j + 1) * k];
                    for (o, &v) in out.iter_mut().zip(sj) {
                        *o += aij * v;
                    }
                }
            }
        }
    };

    let result = match event {
        None => integrator.integrate(&mut sys, t0, t1, w, &mut [], observer),
        Some((surface, direction)) => {
            let g = move |t: f64, w: &[f64]| {
                if let Some(inp) = inputs {
                    inp(t, &mut p_event[first_input..]);
                }
                surface.value(model, t, &w[..n], &p_event)
            };
            let mut events = [Event::new(g).direction(direction)];
            integrator.integrate(&mut sys, t0, t1, w, &mut events, observer)
        }
    };
    let out = result.map_err(|source| ShootingError::Integration { arc: index, source })?;
    Ok(ArcOutcome {
        t: out.t,
        event: matches!(out.stop, Stop::Event { .. }),
        stats: out.stats,
    })
}

/// The arc's right-hand side at one point (inputs evaluated at `t`).
pub(crate) fn rhs_at(arc: &Arc<'_>, t: f64, y: &[f64], p: &mut [f64], dy: &mut [f64]) {
    if let Some(inp) = arc.inputs {
        let first = arc.first_input();
        inp(t, &mut p[first..]);
    }
    arc.model.rhs(t, y, p, dy);
}
