//! The Bryson-Ho maximum-radius orbit transfer in polar coordinates, with mass.
//!
//! A. E. Bryson, Y.-C. Ho, *Applied Optimal Control*, section 2.5 (the
//! maximum-radius transfer of a constant-thrust rocket): states radius `r`,
//! polar angle `theta`, radial and tangential velocity `u`, `v`, mass `m`;
//! constant thrust `thrust` and mass flow `mdot`, gravity `gm`. The thrust angle
//! `phi` (from the local horizontal) maximizes H: `sin phi = lam_u / p`,
//! `cos phi = lam_v / p`, `p = sqrt(lam_u^2 + lam_v^2)`.
//!
//! Equations of motion (contract, docs/cli.md):
//! `r' = u`, `theta' = v/r`, `u' = v^2/r - gm/r^2 + (thrust/m) sin phi`,
//! `v' = -u v/r + (thrust/m) cos phi`, `m' = -mdot`.
//!
//! Deviation from the book: Bryson and Ho eliminate the mass by writing the
//! thrust acceleration as `T/(m0 - |mdot| t)`; here `m` is a state (with costate
//! `lam_m`) so the same model serves free-final-mass variants. With `m' = -mdot`
//! the two are the same trajectory. The book's costates `lambda_r, lambda_u,
//! lambda_v` are `lam_r, lam_u, lam_v`; `lam_theta` is zero for their free-angle
//! transfer and is kept here so that the angle can be constrained.

use costate_macros::hamiltonian;

hamiltonian! {
    /// Bryson-Ho maximum-radius transfer in polar coordinates with mass
    /// (Bryson & Ho, Applied Optimal Control, 2.5): thrust angle from
    /// sin = lam_u/p, cos = lam_v/p, p = sqrt(lam_u^2 + lam_v^2).
    ///
    /// Functions: `circular` (v - sqrt(gm/r), zero on a circular orbit, with u = 0),
    /// `radius` (r, the quantity maximized) and the throttle switching function
    /// `throttle` = p/m - lam_m (dH/dthrust when mdot = thrust/c with exhaust
    /// velocity c = 1; a throttled engine would switch at its zeros).
    model PolarMass = "polar_mass";
    independent t;
    param gm, thrust, mdot;
    state r -> lam_r, theta -> lam_theta, u -> lam_u, v -> lam_v, m -> lam_m;
    let p = sqrt(lam_u^2 + lam_v^2);
    control sin_phi = lam_u / p;
    control cos_phi = lam_v / p;
    hamiltonian = lam_r*u + lam_theta*v/r
        + lam_u*(v^2/r - gm/r^2 + thrust/m*sin_phi)
        + lam_v*(-u*v/r + thrust/m*cos_phi)
        - lam_m*mdot;
    boundary circular = v - sqrt(gm/r);
    boundary radius = r;
    switching throttle = p/m - lam_m;
    sample r in 0.8..1.6, m in 0.5..1.0, lam_u in -1.0..1.0, theta in -3.0..3.0;
}

#[cfg(test)]
mod tests {
    //! The generated right-hand side against the equations written out by hand
    //! from the contract (docs/cli.md) and the costate equations derived on paper.
    use super::PolarMass;
    use costate_runtime::Model;

    #[test]
    fn rhs_matches_the_hand_derived_equations() {
        let (r, theta, u, v, m) = (1.3, 0.4, 0.2, 0.9, 0.8);
        let (lr, lt, lu, lv, lm) = (0.7, -0.3, 0.5, 1.1, 0.6);
        let (gm, thrust, mdot) = (1.0, 0.1405, 0.0749);
        let y = [r, theta, u, v, m, lr, lt, lu, lv, lm];
        let mut dy = [0.0; 10];
        PolarMass.rhs(0.0, &y, &[gm, thrust, mdot], &mut dy);
        let p = (lu * lu + lv * lv).sqrt();
        let (s, c) = (lu / p, lv / p);
        let expected = [
            u,
            v / r,
            v * v / r - gm / (r * r) + thrust / m * s,
            -u * v / r + thrust / m * c,
            -mdot,
            -(-lt * v / (r * r)
                + lu * (-v * v / (r * r) + 2.0 * gm / (r * r * r))
                + lv * u * v / (r * r)),
            0.0,
            -lr + lv * v / r,
            -(lt / r + 2.0 * lu * v / r - lv * u / r),
            thrust * p / (m * m),
        ];
        for (i, (a, b)) in dy.iter().zip(expected).enumerate() {
            assert!(
                (a - b).abs() <= 1e-14 * (1.0 + b.abs()),
                "{}: {a} vs {b}",
                PolarMass.order()[i]
            );
        }
        let mut ctl = [0.0; 2];
        PolarMass.control_values(0.0, &y, &[gm, thrust, mdot], &mut ctl);
        assert_eq!(ctl, [s, c]);
    }
}
