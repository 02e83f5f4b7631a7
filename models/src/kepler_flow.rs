//! The coast of `polar_veubeke` without integration: a closed-form
//! [`Flow`] (`kepler_polar`) for arcs with the throttle off (`xi = 0`).
//!
//! **States.** Over a duration `tau` the point moves on the orbit whose
//! constants `z`, `A`, `B` ((1.1), (1.3)) it starts with; only the polar angle
//! changes (de Veubeke 1966, section 3). The new angle comes from Kepler's
//! equation written in differences of eccentric anomaly,
//! `n tau = dE - (1 - r/a) sin dE + (r u_r / sqrt(a)) (1 - cos dE)` (GM = 1),
//! which, unlike the anomalies themselves, is regular on a circular orbit; the
//! Lagrange coefficients `f`, `g` give the angle swept, and the polar
//! variables at the new angle are the transfer of variables (4.6), (3.13):
//! `u_theta = z + A cos theta + B sin theta`, `r = 1/(z u_theta)`,
//! `u_r = A sin theta - B cos theta`.
//!
//! **Costates.** On a coast `H = lambda . F(x)` with `F` the Kepler field, so
//! `lambda(t1) = Phi^-T lambda(t0)` with `Phi` the state map's Jacobian, for any
//! value of `H`. The constants of section 3 (`lam_z`, `lam_A`, `lam_B`
//! constant) hold only for `H = 0` (open time, (1.10)); during a Newton
//! iteration `H` is not zero, and the shooting's partials must be those of the
//! exact flow, so the adjoint form is the one used. At `H = 0` both agree
//! (`models/tests/veubeke_transfer.rs` compares them with [`crate::coast`]).
//! `Phi^-1` is the Jacobian of the backward map at the end point.
//!
//! **Jacobian.** Exact, by dual numbers through the closed form: first
//! derivatives of the state map with `Dual64`, and the derivative of
//! `Phi^-T lambda` with respect to the start (second derivatives of the map)
//! with nested duals `Dual<Dual64>`. Kepler's equation is solved in `f64` and
//! then refined by two Newton steps in the dual type, which makes the first
//! and second derivatives of its root exact.
//!
//! **Range.** Bound orbits (`1/a > 0`, `e < 1`). The Lagrange coefficients
//! give the angle swept modulo `2 pi`; the whole revolutions are counted from
//! the true anomalies of the two ends in `f64` (from `dE` itself on a nearly
//! circular orbit, where `|f - E| <= 2e` is far below `pi`), and they carry no
//! derivative.

use std::f64::consts::PI;

use costate_runtime::shooting::Flow;
use costate_runtime::Model;
use num_dual::{Dual, Dual64, DualNum};

/// The `kepler_polar` flow.
pub struct KeplerPolar;

/// The shipped instance.
pub static KEPLER_POLAR: KeplerPolar = KeplerPolar;

/// Kepler's state map over `tau` of `[r, theta, u_r, u_theta]` (GM = 1).
pub fn kepler_state<D: DualNum<Primitive = f64> + Copy>(
    x: &[D; 4],
    tau: f64,
) -> Result<[D; 4], String> {
    let [r, th, ur, ut] = *x;
    if !(r.re() > 0.0 && ut.re() > 0.0) {
        return Err(format!(
            "coast from r = {}, u_theta = {}: z = 1/(r u_theta) (1.1) needs both positive",
            r.re(),
            ut.re()
        ));
    }
    let one = D::one();
    let z = (r * ut).recip();
    let (s, c) = th.sin_cos();
    let w = ut - z;
    let a_o = ur * s + w * c; // (1.3)
    let b_o = -ur * c + w * s;
    let inv_a = r.recip() * 2.0 - (ur * ur + ut * ut);
    let e = (a_o.re().hypot(b_o.re())) / z.re();
    if !(inv_a.re() > 0.0 && e < 1.0) {
        return Err(format!(
            "coast on an orbit with 1/a = {}, e = {e}: the closed-form coast covers ellipses only",
            inv_a.re()
        ));
    }
    let sqrt_inv_a = inv_a.sqrt();
    let n = inv_a * sqrt_inv_a;
    // e cos E0 and e sin E0 at the start.
    let q = one - r * inv_a;
    let p = r * ur * sqrt_inv_a;
    let m = n * tau;
    let de0 = solve_kepler(q.re(), p.re(), m.re())?;
    let mut de = D::from(de0);
    for _ in 0..2 {
        let (sn, cs) = de.sin_cos();
        let fv = de - q * sn + p * (one - cs) - m;
        let fd = one - q * cs + p * sn;
        de -= fv / fd;
    }
    let (sn, cs) = de.sin_cos();
    let a = inv_a.recip();
    let f = one - a / r * (one - cs);
    let g = D::from(tau) - (de - sn) / n;
    // The end point in the radial-transverse frame of the start.
    let dth_mod = (g * ut).atan2(f * r + g * ur);
    let k = ((swept(q.re(), p.re(), de0) - dth_mod.re()) / (2.0 * PI)).round();
    let th2 = th + dth_mod + 2.0 * PI * k;
    let (s2, c2) = th2.sin_cos();
    let ut2 = z + a_o * c2 + b_o * s2; // (4.6), (3.13)
    let r2 = (z * ut2).recip();
    let ur2 = a_o * s2 - b_o * c2;
    Ok([r2, th2, ur2, ut2])
}

/// The true anomaly swept while the eccentric anomaly moves by `de` from
/// `E0` (`e cos E0 = q`, `e sin E0 = p`), continuous across revolutions.
fn swept(q: f64, p: f64, de: f64) -> f64 {
    let e = q.hypot(p);
    if e < 1e-3 {
        return de;
    }
    let e0 = p.atan2(q);
    let true_anomaly = |big_e: f64| {
        let k = ((big_e + PI) / (2.0 * PI)).floor();
        let r = big_e - 2.0 * PI * k;
        2.0 * ((1.0 + e).sqrt() * (r / 2.0).sin()).atan2((1.0 - e).sqrt() * (r / 2.0).cos())
            + 2.0 * PI * k
    };
    true_anomaly(e0 + de) - true_anomaly(e0)
}

/// The root `dE` of `dE - q sin dE + p (1 - cos dE) = m` (`q^2 + p^2 = e^2 < 1`):
/// Newton, kept inside the bracket `[m - 2, m + 2]` by bisection.
fn solve_kepler(q: f64, p: f64, m: f64) -> Result<f64, String> {
    let fun = |x: f64| x - q * x.sin() + p * (1.0 - x.cos()) - m;
    let (mut lo, mut hi) = (m - 2.0, m + 2.0);
    let mut x = m;
    for _ in 0..200 {
        let fv = fun(x);
        if fv == 0.0 {
            return Ok(x);
        }
        if fv < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let fd = 1.0 - q * x.cos() + p * x.sin();
        let mut next = x - fv / fd;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 4.0 * f64::EPSILON * (1.0 + x.abs()) {
            return Ok(next);
        }
        x = next;
    }
    Err(format!("Kepler's equation did not converge (m = {m})"))
}

/// `dK/dx` (4 x 4, row-major) and `K` at `x`.
fn state_jacobian(x: &[f64; 4], tau: f64) -> Result<([f64; 4], [f64; 16]), String> {
    let mut jac = [0.0; 16];
    let mut value = [0.0; 4];
    for j in 0..4 {
        let xd: [Dual64; 4] =
            std::array::from_fn(|i| Dual64::new(x[i], if i == j { 1.0 } else { 0.0 }));
        let out = kepler_state(&xd, tau)?;
        for i in 0..4 {
            jac[i * 4 + j] = out[i].eps;
            value[i] = out[i].re;
        }
    }
    Ok((value, jac))
}

impl KeplerPolar {
    /// The map of a polar point `y` (the `polar_veubeke` layout `[r, theta,
    /// u_r, u_theta, mu, lam_r, lam_theta, lam_ur, lam_utheta, lam_mu]`) over
    /// `tau`, with its Jacobian (10 x 10, row-major) when asked.
    pub fn map_polar(
        &self,
        y: &[f64],
        tau: f64,
        out: &mut [f64],
        jac: Option<&mut [f64]>,
    ) -> Result<(), String> {
        if y.len() != 10 || out.len() != 10 {
            return Err(format!(
                "the kepler_polar flow maps 10 values, got {}",
                y.len()
            ));
        }
        let x1 = [y[0], y[1], y[2], y[3]];
        let l1 = [y[5], y[6], y[7], y[8]];
        let (x2, phi) = state_jacobian(&x1, tau)?;
        // Phi^-1 (the backward map's Jacobian at x2) and, along each column of
        // Phi, its derivative: nested duals, inner direction j, outer Phi e_k.
        let mut binv = [0.0; 16];
        let mut dbinv = [[0.0; 16]; 4];
        for j in 0..4 {
            for kk in 0..4 {
                let xd: [Dual<Dual64>; 4] = std::array::from_fn(|i| {
                    Dual::new(
                        Dual64::new(x2[i], if i == j { 1.0 } else { 0.0 }),
                        Dual64::new(phi[i * 4 + kk], 0.0),
                    )
                });
                let back = kepler_state(&xd, -tau)?;
                for i in 0..4 {
                    binv[i * 4 + j] = back[i].re.eps;
                    dbinv[kk][i * 4 + j] = back[i].eps.eps;
                }
            }
        }
        out[..4].copy_from_slice(&x2);
        out[4] = y[4];
        for j in 0..4 {
            out[5 + j] = (0..4).map(|i| binv[i * 4 + j] * l1[i]).sum();
        }
        out[9] = y[9];
        if let Some(jac) = jac {
            if jac.len() != 100 {
                return Err("the kepler_polar Jacobian is 10 x 10".into());
            }
            jac.fill(0.0);
            for i in 0..4 {
                for kk in 0..4 {
                    jac[i * 10 + kk] = phi[i * 4 + kk];
                }
            }
            jac[4 * 10 + 4] = 1.0;
            jac[9 * 10 + 9] = 1.0;
            for j in 0..4 {
                for i in 0..4 {
                    jac[(5 + j) * 10 + 5 + i] = binv[i * 4 + j];
                }
                for kk in 0..4 {
                    jac[(5 + j) * 10 + kk] =
                        (0..4).map(|i| dbinv[kk][i * 4 + j] * l1[i]).sum::<f64>();
                }
            }
        }
        Ok(())
    }
}

impl Flow for KeplerPolar {
    fn name(&self) -> &str {
        "kepler_polar"
    }

    fn check(&self, model: &dyn Model, p: &[f64]) -> Result<(), String> {
        if model.name() != "polar_veubeke" {
            return Err(format!(
                "the kepler_polar flow is the coast of polar_veubeke, not of {}",
                model.name()
            ));
        }
        let xi = model
            .parameters()
            .iter()
            .position(|q| q.name == "xi")
            .and_then(|i| p.get(i));
        match xi {
            Some(0.0) => Ok(()),
            Some(&v) => Err(format!(
                "the kepler_polar flow is a coast: it needs xi = 0, not {v}"
            )),
            None => Err("polar_veubeke has no parameter xi".into()),
        }
    }

    fn map(
        &self,
        t0: f64,
        y0: &[f64],
        t1: f64,
        _p: &[f64],
        y1: &mut [f64],
        jac: Option<&mut [f64]>,
    ) -> Result<(), String> {
        self.map_polar(y0, t1 - t0, y1, jac)
    }
}
