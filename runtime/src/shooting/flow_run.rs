//! One arc by its closed-form [`Flow`]: the end point, the fixed-time
//! sensitivity `Phi S`, and samples for an observer.

use super::{ArcObserver, Flow, ShootingError};

/// Points an observer sees on a flow arc (the map is cheap; a plotted coast
/// needs enough of them to look like an orbit).
const SAMPLES: usize = 64;

/// Maps `y` (and, when `k > 0`, the fixed-time sensitivity `s`, `n x k`
/// row-major) from `t0` to `t1` in place.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    flow: &dyn Flow,
    index: usize,
    p: &[f64],
    t0: f64,
    t1: f64,
    y: &mut [f64],
    s: &mut [f64],
    k: usize,
    observer: &mut dyn ArcObserver,
) -> Result<(), ShootingError> {
    let n = y.len();
    let err = |message| ShootingError::Flow {
        arc: index,
        message,
    };
    let y0 = y.to_vec();
    if observer.records() {
        let mut prev = y0.clone();
        let mut t_prev = t0;
        let mut cur = vec![0.0; n];
        for j in 1..SAMPLES {
            let t = t0 + (t1 - t0) * j as f64 / SAMPLES as f64;
            flow.map(t0, &y0, t, p, &mut cur, None).map_err(err)?;
            observer.on_step(index, t_prev, &prev, t, &cur, None);
            std::mem::swap(&mut prev, &mut cur);
            t_prev = t;
        }
        let mut end = vec![0.0; n];
        flow.map(t0, &y0, t1, p, &mut end, None).map_err(err)?;
        observer.on_step(index, t_prev, &prev, t1, &end, None);
    }
    if k == 0 {
        return flow.map(t0, &y0, t1, p, y, None).map_err(err);
    }
    let mut jac = vec![0.0; n * n];
    flow.map(t0, &y0, t1, p, y, Some(&mut jac)).map_err(err)?;
    let s0 = s.to_vec();
    for r in 0..n {
        for c in 0..k {
            s[r * k + c] = (0..n).map(|m| jac[r * n + m] * s0[m * k + c]).sum();
        }
    }
    Ok(())
}
