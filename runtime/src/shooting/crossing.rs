//! The sensitivity algebra at arc boundaries (see the [module docs](super)):
//! fixed-time versus total derivatives, the end-time derivative of each kind
//! of arc end, and the chain rule through a junction. Matrices are `rows x k`,
//! row-major, `k` the number of unknowns.

use super::{Arc, End, Junction, ShootingError};

/// `S = Dy - F dt`: the fixed-time sensitivity at a boundary that moves by `dt`.
pub(crate) fn fixed_time(dy: &[f64], f: &[f64], dt: &[f64]) -> Vec<f64> {
    let k = dt.len();
    let mut s = dy.to_vec();
    for (r, fr) in f.iter().enumerate() {
        for c in 0..k {
            s[r * k + c] -= fr * dt[c];
        }
    }
    s
}

/// `Dy = S + F dt`: the total derivative of the state at a moving boundary.
pub(crate) fn total(s: &[f64], f: &[f64], dt: &[f64]) -> Vec<f64> {
    let k = dt.len();
    let mut dy = s.to_vec();
    for (r, fr) in f.iter().enumerate() {
        for c in 0..k {
            dy[r * k + c] += fr * dt[c];
        }
    }
    dy
}

/// `dt/dz` of the end of `arc`, reached at `(t, y)` with right-hand side `f`
/// and fixed-time sensitivity `s`: zero for a fixed end, a unit row for an
/// unknown end, `-(dg/dy S + dg/dp dp/dz) / g'` for an event.
#[allow(clippy::too_many_arguments)]
pub(crate) fn end_time(
    arc: &Arc<'_>,
    index: usize,
    t: f64,
    y: &[f64],
    p: &[f64],
    f: &[f64],
    s: &[f64],
    k: usize,
) -> Result<Vec<f64>, ShootingError> {
    let mut dt = vec![0.0; k];
    if k == 0 {
        return Ok(dt);
    }
    match arc.end {
        End::At(_) => {}
        End::Unknown(j) => dt[j] = 1.0,
        End::Event { surface, .. } => {
            let n = y.len();
            let mut grad = vec![0.0; n];
            let g_t = surface.gradient(arc.model, t, y, p, &mut grad);
            let g_dot = g_t + grad.iter().zip(f).map(|(g, fi)| g * fi).sum::<f64>();
            let scale = grad
                .iter()
                .zip(f)
                .map(|(g, fi)| (g * fi).abs())
                .sum::<f64>()
                + g_t.abs();
            if !g_dot.is_finite() || g_dot.abs() <= 1e-12 * scale {
                return Err(ShootingError::TangentialEvent {
                    arc: index,
                    t,
                    g_dot,
                });
            }
            for (c, d) in dt.iter_mut().enumerate() {
                let dg: f64 = (0..n).map(|r| grad[r] * s[r * k + c]).sum();
                *d = -dg / g_dot;
            }
            // An unknown parameter moves the surface itself: the exact `dg/dp`
            // when the surface provides it, else a central difference of `g`.
            let mut g_p = vec![0.0; p.len()];
            let exact = !arc.param_unknowns.is_empty()
                && surface.param_gradient(arc.model, t, y, p, &mut g_p);
            for &(slot, j) in &arc.param_unknowns {
                let dg_dp = if exact {
                    g_p[slot]
                } else {
                    let h = 1e-6 * p[slot].abs().max(1.0);
                    let mut q = p.to_vec();
                    q[slot] = p[slot] + h;
                    let gp = surface.value(arc.model, t, y, &q);
                    q[slot] = p[slot] - h;
                    let gm = surface.value(arc.model, t, y, &q);
                    (gp - gm) / (2.0 * h)
                };
                dt[j] -= dg_dp / g_dot;
            }
        }
    }
    Ok(dt)
}

/// `y+ = J(t, y-, z)` and, when `k > 0`, `Dy+ = J_y Dy- + J_t dt + J_z`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn through_junction(
    junction: &dyn Junction,
    index: usize,
    t: f64,
    y: &[f64],
    z: &[f64],
    dt: &[f64],
    dy: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), ShootingError> {
    let (n, k, kz) = (y.len(), dt.len(), z.len());
    let m = junction.output_dim(n);
    let mut y_next = vec![0.0; m];
    junction.apply(t, y, z, &mut y_next);
    check_finite(&y_next, index, "junction value")?;
    let mut dy_next = vec![0.0; m * k];
    if k > 0 {
        let mut jy = vec![0.0; m * n];
        let mut jt = vec![0.0; m];
        let mut jz = vec![0.0; m * kz];
        junction.jacobian(t, y, z, &mut jy, &mut jt, &mut jz);
        for r in 0..m {
            for c in 0..k {
                let mut v = jt[r] * dt[c] + jz[r * kz + c];
                for q in 0..n {
                    v += jy[r * n + q] * dy[q * k + c];
                }
                dy_next[r * k + c] = v;
            }
        }
        check_finite(&dy_next, index, "junction Jacobian")?;
    }
    Ok((y_next, dy_next))
}

pub(crate) fn check_finite(v: &[f64], arc: usize, what: &'static str) -> Result<(), ShootingError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ShootingError::NonFinite { arc, what })
    }
}
