//! Declared maps between models: a point of one model (independent variable,
//! states, costates, parameters) carried to the corresponding point of another.
//!
//! Today one pair is declared: de Veubeke's canonical transformation between
//! `polar_veubeke` (independent `t`) and `orbital_veubeke` (independent
//! `Phi = c ln mu`), both directions, written out from the paper's equations
//! (B. Fraeijs de Veubeke, *Optimal steering and cutoff-relight programs for
//! orbital transfers*, Astronautica Acta 1966, sections 1 and 4). The map is
//! not generated from a declaration (issue 8, item 1, is not done); it is the
//! clearly-structured hand map that `costate map` uses, checked by round trips
//! and against the generated Hamiltonians (`tests/tests/veubeke_map.rs`).
//!
//! # Polar to orbital
//!
//! - States: `z = 1/(r u_theta)` (1.1); `A = u_r sin theta + (u_theta - z) cos theta`,
//!   `B = -u_r cos theta + (u_theta - z) sin theta` (1.3); `theta` unchanged; the old
//!   independent variable `t` becomes a state; `Phi = c ln mu` (4.1) becomes the
//!   independent variable.
//! - Costates: (1.4), (1.6), (1.7) solved for `lam_z, lam_A, lam_B`: with
//!   `P = lam_utheta - z r^2 lam_r`, `lam_z = P - r^2 u_theta lam_r`,
//!   `lam_A = P cos theta + lam_ur sin theta`, `lam_B = P sin theta - lam_ur cos theta`.
//!   `lam_t = -H` (1.8), H the polar Hamiltonian (1.9) at the point.
//!   `Lambda_theta = -L` (4.2) with `L = A lam_B - B lam_A - lam_theta` (1.5),
//!   i.e. the first integral (4.15).
//! - `lam_mu` has no image: it is the value of the new Hamiltonian,
//!   `M = -mu lam_mu / c`. **Deviation, (4.3)**: the paper prints `-(1/a) mu lam_mu`;
//!   its own transformation `lam_mu d mu - L d theta = Lambda_theta d theta - M d Phi`
//!   with `d Phi = c d mu / mu` gives `1/c` (documented in `orbital_veubeke`).
//!   `map_round_trip` in the test checks that the generated orbital Hamiltonian
//!   at the image equals `-mu lam_mu / c`.
//!
//! # Orbital to polar
//!
//! The inverse: `mu = exp(Phi/c)`, `u_theta = z + A cos theta + B sin theta` (4.6),
//! `r = 1/(z u_theta)`, `u_r = A sin theta - B cos theta`; `lam_ur` (4.7),
//! `P = lam_A cos theta + lam_B sin theta`, `lam_r = (P - lam_z)/(r^2 u_theta)`,
//! `lam_utheta = P + z r^2 lam_r`, `lam_theta = A lam_B - B lam_A + Lambda_theta`
//! (4.15), and `lam_mu = -c M / mu` with M the orbital Hamiltonian (4.4) at
//! the point; the polar throttle is `xi = 1` (the orbital model is the powered
//! form). `lam_t` has no image: on the polar side it is `-H`, which the inverse
//! reproduces because M at the image is built from it.
//!
//! # Refused points
//!
//! - `z <= 0`, `u_theta <= 0` or `r <= 0`: (1.1) and its inverse `r = 1/(z u_theta)`
//!   are singular or leave the orbits of positive angular momentum the paper treats.
//! - `mu <= 0`: `Phi = c ln mu` (4.1) is undefined.
//! - Polar points with `xi != 1`: on a coast `dPhi/dt = a xi mu = 0`, so Phi is
//!   no independent variable there (the paper's coasts are handled by the
//!   orbital transfer of variables (3.8)-(3.17) instead, not by this map).
//! - `lambda = 0`: the steering (1.16)/(4.11) is undefined and so are both
//!   Hamiltonians.
//! - The angle of pericenter `theta_0` (singular at `e = 0`) is not one of the
//!   variables of either model (A and B replace it, (1.2)), so no point is
//!   refused for `e = 0`.

use costate_runtime::Model;

/// The pairs of models related by a declared map, `(from, to)`.
pub const PAIRS: &[(&str, &str)] = &[
    ("polar_veubeke", "orbital_veubeke"),
    ("orbital_veubeke", "polar_veubeke"),
];

/// A point of a model: the independent variable, `y` (states then costates, in
/// the model's order) and the parameters (in the model's slots).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelPoint {
    pub t: f64,
    pub y: Vec<f64>,
    pub p: Vec<f64>,
}

/// Maps a point of `from` to `to`; `Err` names why the pair or the point is refused.
pub fn map(from: &dyn Model, to: &dyn Model, point: &ModelPoint) -> Result<ModelPoint, String> {
    match (from.name(), to.name()) {
        ("polar_veubeke", "orbital_veubeke") => veubeke::polar_to_orbital(from, to, point),
        ("orbital_veubeke", "polar_veubeke") => veubeke::orbital_to_polar(from, to, point),
        (f, t) => {
            let known: Vec<String> = PAIRS.iter().map(|(a, b)| format!("{a} -> {b}")).collect();
            Err(format!(
                "no declared transformation from {f} to {t} (declared: {})",
                known.join(", ")
            ))
        }
    }
}

/// de Veubeke's polar <-> orbital-parameter map (module documentation above).
pub mod veubeke {
    use super::ModelPoint;
    use costate_runtime::Model;

    fn param(model: &dyn Model, p: &[f64], name: &str) -> f64 {
        p[model
            .param_slot(name)
            .expect("the de Veubeke models declare this parameter")]
    }

    fn set_param(model: &dyn Model, p: &mut [f64], name: &str, v: f64) {
        p[model
            .param_slot(name)
            .expect("the de Veubeke models declare this parameter")] = v;
    }

    fn finite(name: &str, v: f64) -> Result<f64, String> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("the image's {name} is not finite ({v})"))
        }
    }

    /// `polar_veubeke` (layout `r, theta, u_r, u_theta, mu, lam_r, lam_theta,
    /// lam_ur, lam_utheta, lam_mu`; params a, c, xi) to `orbital_veubeke`
    /// (`t, theta, z, a_orb, b_orb, lam_t, cap_lam_theta, lam_z, lam_a, lam_b`; a, c).
    pub fn polar_to_orbital(
        polar: &dyn Model,
        orbital: &dyn Model,
        point: &ModelPoint,
    ) -> Result<ModelPoint, String> {
        let [r, th, ur, ut, mu, lr, lth, lur, lut, _lmu]: [f64; 10] = point
            .y
            .as_slice()
            .try_into()
            .map_err(|_| "a polar_veubeke point has 10 scalars".to_string())?;
        let (a, c, xi) = (
            param(polar, &point.p, "a"),
            param(polar, &point.p, "c"),
            param(polar, &point.p, "xi"),
        );
        if xi != 1.0 {
            return Err(format!(
                "xi = {xi}: orbital_veubeke is the powered form (xi = 1); on a coast dPhi/dt = a xi mu = 0 and Phi = c ln mu (4.1) is no independent variable"
            ));
        }
        if r <= 0.0 || ut <= 0.0 {
            return Err(format!(
                "r = {r}, u_theta = {ut}: z = 1/(r u_theta) (1.1) needs r > 0 and u_theta > 0"
            ));
        }
        if mu <= 0.0 || c <= 0.0 || a <= 0.0 {
            return Err(format!(
                "mu = {mu}, c = {c}, a = {a}: Phi = c ln mu (4.1) needs mu > 0, and the orbital Hamiltonian (4.4) a > 0, c > 0"
            ));
        }
        if lur == 0.0 && lut == 0.0 {
            return Err(
                "lam_ur = lam_utheta = 0: the steering (1.16) is undefined (lambda = 0)".into(),
            );
        }
        let z = 1.0 / (r * ut); // (1.1)
        let (s, co) = th.sin_cos();
        let ca = ur * s + (ut - z) * co; // (1.3)
        let cb = -ur * co + (ut - z) * s;
        // (1.4) and (1.7): P = lam_A cos + lam_B sin = lam_utheta - z r^2 lam_r;
        // lam_z from (1.4); lam_A, lam_B from P and (1.6).
        let pp = lut - z * r * r * lr;
        let lz = pp - lr * r * r * ut;
        let la = pp * co + lur * s;
        let lb = pp * s - lur * co;
        let l = ca * lb - cb * la - lth; // (1.5)
        let lt = -polar.hamiltonian(point.t, &point.y, &point.p); // (1.8)
        let phi = c * mu.ln(); // (4.1)
        let y = vec![point.t, th, z, ca, cb, lt, -l, lz, la, lb]; // (4.2): Lambda_theta = -L
        for (v, name) in y.iter().zip(orbital.order()) {
            finite(name, *v)?;
        }
        let mut p = vec![0.0; orbital.n_params()];
        set_param(orbital, &mut p, "a", a);
        set_param(orbital, &mut p, "c", c);
        Ok(ModelPoint {
            t: finite("phi", phi)?,
            y,
            p,
        })
    }

    /// The inverse of [`polar_to_orbital`]; the polar throttle of the image is 1.
    pub fn orbital_to_polar(
        orbital: &dyn Model,
        polar: &dyn Model,
        point: &ModelPoint,
    ) -> Result<ModelPoint, String> {
        let [t, th, z, ca, cb, _lt, cth, lz, la, lb]: [f64; 10] = point
            .y
            .as_slice()
            .try_into()
            .map_err(|_| "an orbital_veubeke point has 10 scalars".to_string())?;
        let (a, c) = (param(orbital, &point.p, "a"), param(orbital, &point.p, "c"));
        if a <= 0.0 || c <= 0.0 {
            return Err(format!(
                "a = {a}, c = {c}: (4.1) and (4.4) need a > 0 and c > 0"
            ));
        }
        if z <= 0.0 {
            return Err(format!(
                "z = {z}: r = 1/(z u_theta), the inverse of (1.1), needs z > 0"
            ));
        }
        let (s, co) = th.sin_cos();
        let ut = z + ca * co + cb * s; // (4.6)
        if ut <= 0.0 {
            return Err(format!(
                "u_theta = z + A cos theta + B sin theta = {ut} (4.6): r = 1/(z u_theta) needs u_theta > 0"
            ));
        }
        let lur = la * s - lb * co; // (4.7)
        let pp = la * co + lb * s;
        if lur == 0.0 && lz - (1.0 + z / ut) * (lz - pp) == 0.0 {
            return Err("lambda = 0 (4.10): the steering (4.11) is undefined".into());
        }
        let r = 1.0 / (z * ut);
        let ur = ca * s - cb * co;
        let lr = (pp - lz) / (r * r * ut);
        let lut = pp + z * r * r * lr;
        let lth = ca * lb - cb * la + cth; // (4.15)
        let mu = (point.t / c).exp(); // (4.1)
                                      // M = -mu lam_mu / c, (4.3) with 1/c (see the module documentation).
        let m = orbital.hamiltonian(point.t, &point.y, &point.p);
        let lmu = -c * m / mu;
        let y = vec![r, th, ur, ut, mu, lr, lth, lur, lut, lmu];
        for (v, name) in y.iter().zip(polar.order()) {
            finite(name, *v)?;
        }
        let mut p = vec![0.0; polar.n_params()];
        set_param(polar, &mut p, "a", a);
        set_param(polar, &mut p, "c", c);
        set_param(polar, &mut p, "xi", 1.0);
        Ok(ModelPoint {
            t: finite("t", t)?,
            y,
            p,
        })
    }
}
