//! Reference implementation of B. Fraeijs de Veubeke, *Optimal steering and
//! cutoff-relight programs for orbital transfers* (Astronautica Acta, 1966),
//! written by hand, for comparison with the generated `polar_veubeke` and
//! `orbital_veubeke` models. Units: GM = 1.
//!
//! Polar layout (docs/design.md): `y = [r, theta, u_r, u_theta, mu, lam_r, lam_theta,
//! lam_ur, lam_utheta, lam_mu]`. Orbital layout: `y = [t, theta, z, A, B, lam_t,
//! Lambda_theta, lam_z, lam_A, lam_B]`, independent variable `Phi = c ln mu` (4.1).

/// Polar formulation, Hamiltonian (1.9) `H = H0 + a xi mu H1`.
///
/// The paper prints `H1` (1.11) only in the orbital variables and refers to \[1\]
/// for `H0` and `H1` in polar variables. Written back through (1.6), (1.7):
/// `H1 = mu lam_mu / c + lam_ur sin psi + lam_utheta cos psi`, and `H0` is the
/// Kepler Hamiltonian `lam_r u_r + lam_theta u_theta / r + lam_ur (u_theta^2/r -
/// 1/r^2) - lam_utheta u_r u_theta / r` (its substitution by (1.4)-(1.7) gives
/// (1.10)). Hence `mu` is the inverse mass ratio `m0/m`: the thrust acceleration
/// is `a mu` and `mu' = a xi mu^2 / c`. The canonical equations below are worked
/// out by hand from that H, with psi from (1.16) substituted after differentiation.
pub fn polar_rhs(y: &[f64], a: f64, c: f64, xi: f64) -> Vec<f64> {
    let [r, _theta, ur, ut, mu, lr, lt, lur, lut, lmu] = take10(y);
    let lam = (lur * lur + lut * lut).sqrt(); // (1.16)
    let (sin_psi, cos_psi) = (lur / lam, lut / lam);
    let thrust = a * xi * mu;
    vec![
        ur,
        ut / r,
        ut * ut / r - 1.0 / (r * r) + thrust * sin_psi,
        -ur * ut / r + thrust * cos_psi,
        a * xi * mu * mu / c,
        // -dH/dr
        lt * ut / (r * r) + lur * (ut * ut / (r * r) - 2.0 / r.powi(3)) - lut * ur * ut / (r * r),
        // -dH/dtheta: theta is ignorable
        0.0,
        // -dH/du_r
        -lr + lut * ut / r,
        // -dH/du_theta
        -lt / r - 2.0 * lur * ut / r + lut * ur / r,
        // -dH/dmu
        -a * xi * (2.0 * mu * lmu / c + lur * sin_psi + lut * cos_psi),
    ]
}

/// Polar Hamiltonian (1.9) with psi from (1.16).
pub fn polar_hamiltonian(y: &[f64], a: f64, c: f64, xi: f64) -> f64 {
    let [r, _theta, ur, ut, mu, lr, lt, lur, lut, _lmu] = take10(y);
    let h0 = lr * ur + lt * ut / r + lur * (ut * ut / r - 1.0 / (r * r)) - lut * ur * ut / r;
    h0 + a * xi * mu * polar_switching(y, c)
}

/// The cutoff-relight signal (1.18): `H1-bar = lambda + mu lam_mu / c`.
pub fn polar_switching(y: &[f64], c: f64) -> f64 {
    let [_, _, _, _, mu, _, _, lur, lut, lmu] = take10(y);
    (lur * lur + lut * lut).sqrt() + mu * lmu / c
}

/// The auxiliary quantities (4.6)-(4.11) of the orbital formulation.
pub struct Aux {
    pub u_theta: f64,
    pub lam_ur: f64,
    pub lam_utheta: f64,
    pub cap_lam_z: f64,
    pub lambda: f64,
    pub sin_psi: f64,
    pub cos_psi: f64,
}

pub fn aux(y: &[f64]) -> Aux {
    let [_t, th, z, ca, cb, _lt, _cth, lz, la, lb] = take10(y);
    let u_theta = z + ca * th.cos() + cb * th.sin(); // (4.6)
    let lam_ur = la * th.sin() - lb * th.cos(); // (4.7)
    let cap_lam_z = lz - (la * th.cos() + lb * th.sin()); // (4.9)
    let lam_utheta = lz - (1.0 + z / u_theta) * cap_lam_z; // (4.8)
    let lambda = (lam_ur * lam_ur + lam_utheta * lam_utheta).sqrt(); // (4.10)
    Aux {
        u_theta,
        lam_ur,
        lam_utheta,
        cap_lam_z,
        lambda,
        sin_psi: lam_ur / lambda, // (4.11)
        cos_psi: lam_utheta / lambda,
    }
}

/// The Hamiltonian M of (4.4) in powered flight (xi = 1), psi from (4.11); equal
/// to (4.12).
pub fn orbital_hamiltonian(phi: f64, y: &[f64], a: f64, c: f64) -> f64 {
    let [_t, _th, z, _ca, _cb, lt, cth, _lz, _la, _lb] = take10(y);
    let x = aux(y);
    (-phi / c).exp() / a * (lt + z * x.u_theta * x.u_theta * cth) + x.lambda
}

/// The switching function (4.14): `s = lambda - M`.
pub fn orbital_switching(phi: f64, y: &[f64], a: f64, c: f64) -> f64 {
    aux(y).lambda - orbital_hamiltonian(phi, y, a, c)
}

/// Orbital right-hand side `d y / d Phi` in powered flight.
///
/// State rows: (4.5). `lam_t' = 0`: M does not contain t (as (1.14) for L).
/// `lam_z', lam_A', lam_B'`: (4.13), which the paper derives for open time
/// (`lam_t = 0`) after eliminating `Lambda_theta` with (4.12); valid only there.
/// `Lambda_theta'` is not printed; it follows from the first integral (4.15),
/// `A lam_B - B lam_A + Lambda_theta = const`, differentiated along (4.5), (4.13).
pub fn orbital_rhs_open_time(phi: f64, y: &[f64], a: f64, c: f64) -> Vec<f64> {
    let [_t, th, z, ca, cb, lt, _cth, _lz, la, lb] = take10(y);
    assert!(lt == 0.0, "(4.13) holds for open time, lam_t = 0");
    let x = aux(y);
    let e = (-phi / c).exp();
    let u = x.u_theta;
    let s = orbital_switching(phi, y, a, c);
    // (4.5)
    let dt = e / a;
    let dth = z * u * u / a * e;
    let dz = -z / u * x.cos_psi;
    let da = x.sin_psi * th.sin() + (1.0 + z / u) * x.cos_psi * th.cos();
    let db = -x.sin_psi * th.cos() + (1.0 + z / u) * x.cos_psi * th.sin();
    // (4.13)
    let dlz = (2.0 / u + 1.0 / z) * s + x.cap_lam_z / u * (1.0 - z / u) * x.cos_psi;
    let common = 2.0 * s - z / u * x.cap_lam_z * x.cos_psi;
    let dla = th.cos() / u * common;
    let dlb = th.sin() / u * common;
    // (4.15) differentiated
    let dcth = -(da * lb + ca * dlb - db * la - cb * dla);
    vec![dt, dth, dz, da, db, 0.0, dcth, dlz, dla, dlb]
}

fn take10(y: &[f64]) -> [f64; 10] {
    y.try_into().expect("the de Veubeke models have 10 scalars")
}

/// The canonical transformation of section 1 and 4 from a polar point (time `t`,
/// polar layout) to the orbital one: `(Phi, [t, theta, z, A, B, lam_t,
/// Lambda_theta, lam_z, lam_A, lam_B])`.
///
/// States: (1.1), (1.3), (4.1). Costates: (1.4), (1.6), (1.7) solved for
/// `lam_z, lam_A, lam_B`; `lam_t = -H` (1.8); `Lambda_theta = -L` (4.2) with L
/// from (1.5). `lam_mu` has no image: it is eliminated by (4.3), `M = -mu lam_mu / c`.
pub fn polar_to_orbital(t: f64, y: &[f64], a: f64, c: f64, xi: f64) -> (f64, Vec<f64>) {
    let [r, th, ur, ut, mu, lr, lth, lur, lut, _lmu] = take10(y);
    let z = 1.0 / (r * ut); // (1.1)
    let ca = ur * th.sin() + (ut - z) * th.cos(); // (1.3)
    let cb = -ur * th.cos() + (ut - z) * th.sin();
    // (1.4) and (1.7) give P = lam_A cos + lam_B sin = lam_utheta - z r^2 lam_r,
    // then lam_z from (1.4) and lam_A, lam_B from P and (1.6).
    let p = lut - z * r * r * lr;
    let lz = p - lr * r * r * ut;
    let la = p * th.cos() + lur * th.sin();
    let lb = p * th.sin() - lur * th.cos();
    let l = ca * lb - cb * la - lth; // (1.5)
    let lt = -polar_hamiltonian(y, a, c, xi); // (1.8)
    let phi = c * mu.ln(); // (4.1)
    (phi, vec![t, th, z, ca, cb, lt, -l, lz, la, lb])
}
