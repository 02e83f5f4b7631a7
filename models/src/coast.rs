//! Coasts without integration: de Veubeke's orbital transfer of variables
//! (B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, section 3) for `polar_veubeke`
//! points.
//!
//! On a coast (`xi = 0`) with open time (`lambda_t = -H = 0`), the orbital
//! parameters `z`, `A`, `B` (1.1), (1.3), their multipliers `lam_z`, `lam_A`,
//! `lam_B` (1.4)-(1.7), `mu`, `lam_mu` and the polar `lam_theta` are constants:
//! `H0 = -z u_theta^2 L` (1.10) vanishes with `H`, so `L = 0` and the Kepler
//! Hamiltonian in these variables moves only `theta` (section 3, text above
//! (3.8)). [`coast_to`] carries a polar point to another polar angle with those
//! constants, rebuilding the polar variables with (4.6), (4.7) and the inverse of
//! (1.4)-(1.7), and the time with Kepler's equation (the paper leaves the time
//! open; it is computed here so that the result is a complete polar point).
//! [`relight_angle`] is the relight test (3.8)-(3.17). The mission layer's
//! mapped coast (`crate::kepler_flow`) is exact also off `H = 0` and agrees
//! with [`coast_to`] at `H = 0`.
//!
//! # Deviations from the paper
//!
//! - **(3.10)** gives the symmetric relight as `theta_r = 2 pi - theta_c + 2 theta_0`,
//!   which is `theta_c + 2 pi - 2 f_c`: for a cutoff before the pericenter
//!   (`f_c < 0`) that is one revolution after the first symmetric point. Here
//!   the relight is the first one, `theta_r = theta_c + ((2 pi - 2 f_c) mod 2 pi)`.
//! - (3.12) is used in the form with `A / lam_A` or `B / lam_B`, whichever
//!   denominator is larger; they are equal because `A lam_B - B lam_A = 0` at a
//!   cutoff (4.17).

use std::f64::consts::PI;

/// Polar layout of `polar_veubeke`: `[r, theta, u_r, u_theta, mu, lam_r,
/// lam_theta, lam_ur, lam_utheta, lam_mu]`.
pub type Polar = [f64; 10];

/// The orbital constants of a coast.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub z: f64,
    pub a: f64,
    pub b: f64,
    pub lam_z: f64,
    pub lam_a: f64,
    pub lam_b: f64,
    /// The polar `lam_theta` (constant: theta is ignorable).
    pub lam_theta: f64,
    pub mu: f64,
    pub lam_mu: f64,
}

impl Orbit {
    /// (1.1), (1.3) and (1.4)-(1.7) solved for `lam_z, lam_A, lam_B`.
    pub fn of(y: &Polar) -> Result<Orbit, String> {
        let [r, th, ur, ut, mu, lr, lth, lur, lut, lmu] = *y;
        if r <= 0.0 || ut <= 0.0 {
            return Err(format!(
                "r = {r}, u_theta = {ut}: z = 1/(r u_theta) (1.1) needs both positive"
            ));
        }
        let z = 1.0 / (r * ut);
        let (s, c) = th.sin_cos();
        let p = lut - z * r * r * lr;
        Ok(Orbit {
            z,
            a: ur * s + (ut - z) * c,
            b: -ur * c + (ut - z) * s,
            lam_z: p - lr * r * r * ut,
            lam_a: p * c + lur * s,
            lam_b: p * s - lur * c,
            lam_theta: lth,
            mu,
            lam_mu: lmu,
        })
    }

    /// Eccentricity, `A^2 + B^2 = z^2 e^2` (1.2).
    pub fn eccentricity(&self) -> f64 {
        self.a.hypot(self.b) / self.z
    }

    /// Argument of pericenter `theta_0`, (1.2); 0 on a circular orbit, where it
    /// is undefined (it is then used only with `e = 0`, where it drops out).
    pub fn pericenter(&self) -> f64 {
        if self.a == 0.0 && self.b == 0.0 {
            0.0
        } else {
            self.b.atan2(self.a)
        }
    }

    /// `u_theta` at polar angle `theta`, (4.6)/(3.13).
    pub fn u_theta(&self, theta: f64) -> f64 {
        self.z + self.a * theta.cos() + self.b * theta.sin()
    }

    /// The polar point at angle `theta`: the inverse of [`Orbit::of`].
    pub fn polar_at(&self, theta: f64) -> Polar {
        let (s, c) = theta.sin_cos();
        let ut = self.u_theta(theta);
        let r = 1.0 / (self.z * ut);
        let ur = self.a * s - self.b * c;
        let lur = self.lam_a * s - self.lam_b * c; // (4.7)
        let p = self.lam_a * c + self.lam_b * s; // (3.5)
        let lr = (p - self.lam_z) / (r * r * ut);
        let lut = p + self.z * r * r * lr;
        [
            r,
            theta,
            ur,
            ut,
            self.mu,
            lr,
            self.lam_theta,
            lur,
            lut,
            self.lam_mu,
        ]
    }

    /// Mean anomaly at true anomaly `f`, continuous across revolutions.
    fn mean_anomaly(&self, f: f64) -> f64 {
        let e = self.eccentricity();
        let k = ((f + PI) / (2.0 * PI)).floor();
        let fr = f - 2.0 * PI * k;
        let big_e =
            2.0 * ((1.0 - e).sqrt() * (fr / 2.0).sin()).atan2((1.0 + e).sqrt() * (fr / 2.0).cos());
        big_e - e * big_e.sin() + 2.0 * PI * k
    }

    /// Time from `theta1` to `theta2` on this orbit (Kepler's equation, GM = 1,
    /// `p = 1/z^2`).
    pub fn time_between(&self, theta1: f64, theta2: f64) -> f64 {
        let e = self.eccentricity();
        let sma = 1.0 / (self.z * self.z * (1.0 - e * e));
        let n = sma.powf(-1.5);
        let th0 = self.pericenter();
        (self.mean_anomaly(theta2 - th0) - self.mean_anomaly(theta1 - th0)) / n
    }
}

/// The coast of a polar point `(t, y)` to the polar angle `theta2 >= theta`,
/// without integration: returns `(t2, y2)`. `h` is the polar Hamiltonian at the
/// point; the constants hold only for `H = 0` (open time, `lambda_t = -H`), so a
/// point with `|H| > 1e-9 (1 + |lambda|)` is refused, as are unbound orbits
/// (`e >= 1`, where Kepler's equation above does not apply).
pub fn coast_to(t: f64, y: &Polar, h: f64, theta2: f64) -> Result<(f64, Polar), String> {
    let lam = y[7].hypot(y[8]);
    if h.abs() > 1e-9 * (1.0 + lam) {
        return Err(format!(
            "H = {h}: the coast constants of section 3 hold for open time (lambda_t = -H = 0)"
        ));
    }
    if theta2 < y[1] {
        return Err(format!(
            "theta2 = {theta2} is before the point's theta = {}",
            y[1]
        ));
    }
    let o = Orbit::of(y)?;
    if o.eccentricity() >= 1.0 {
        return Err(format!(
            "e = {}: the coast is not an ellipse",
            o.eccentricity()
        ));
    }
    Ok((t + o.time_between(y[1], theta2), o.polar_at(theta2)))
}

/// Which relight (3.14)-(3.16) selects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relight {
    Symmetric,
    Asymmetric,
}

/// The relight test of section 3 at a cutoff point: `sigma` (3.12), the kind
/// ((3.14)-(3.16)) and the polar angle of relight ((3.10) or (3.17)).
pub fn relight_angle(y: &Polar) -> Result<(Relight, f64, f64), String> {
    let o = Orbit::of(y)?;
    let th_c = y[1];
    let e = o.eccentricity();
    if e == 0.0 {
        return Err("e = 0: the true anomaly at cutoff (3.9) is undefined".into());
    }
    let th0 = o.pericenter();
    // (3.8), (3.9)
    let f_c = (o.a * th_c.sin() - o.b * th_c.cos()).atan2(o.a * th_c.cos() + o.b * th_c.sin());
    let u_c = o.u_theta(th_c); // (3.13)
    let ratio = if o.lam_a.abs() >= o.lam_b.abs() {
        o.a / o.lam_a
    } else {
        o.b / o.lam_b
    };
    let sigma = o.z / (4.0 * u_c.powi(3)) * (o.z + o.lam_z * ratio).powi(2); // (3.12)
    let k = sigma + (sigma * sigma + 2.0 * sigma).sqrt();
    // (3.14)
    let exists = ((u_c * k - o.z).powi(2)) <= o.a * o.a + o.b * o.b;
    // (3.16)
    let eps = (sigma - 0.25) * (o.a * th_c.sin() - o.b * th_c.cos());
    let two_pi = 2.0 * PI;
    if !exists || eps > 0.0 {
        // (3.10), the first symmetric point (see the module documentation)
        let d = (two_pi - 2.0 * f_c).rem_euclid(two_pi);
        return Ok((Relight::Symmetric, sigma, th_c + d));
    }
    // (3.17): z e cos(theta_r - theta_0) = k u_c - z, the smallest theta_r > theta_c
    let c = ((k * u_c - o.z) / (o.z * e)).clamp(-1.0, 1.0);
    let w = c.acos();
    let mut best = f64::INFINITY;
    for cand in [th0 + w, th0 - w] {
        let d = (cand - th_c).rem_euclid(two_pi);
        let d = if d < 1e-12 { d + two_pi } else { d };
        best = best.min(th_c + d);
    }
    Ok((Relight::Asymmetric, sigma, best))
}
