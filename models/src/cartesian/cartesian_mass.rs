//! The indirect low-thrust problem in Cartesian coordinates with mass: 14
//! equations, the system pykep 3 integrates as its Cartesian Pontryagin
//! dynamics (`pykep.ta.get_pc`, time-optimal form).
//!
//! States position `r` and velocity `v` (3-vectors, inertial), mass `m`, with
//! costates `lam_r`, `lam_v`, `lam_m`; parameters gravity `gm`, thrust
//! `thrust` and effective exhaust velocity `c` (mass flow `thrust / c`). With
//! the thrust direction `i` held fixed,
//! `H = lam_r.v + lam_v.(-gm r/|r|^3 + (thrust/m) i) - lam_m thrust/c`,
//! and `i = lam_v/|lam_v|` (the primer vector, maximizing H) is substituted.
//! pykep writes the same system with the opposite sign convention (it
//! minimizes H, `i = -lam_v/|lam_v|`) and a throttle; at full throttle the
//! state equations agree and the costates differ by their sign.

use costate_macros::hamiltonian;

hamiltonian! {
    /// Low-thrust Cartesian system with mass (pykep's Pontryagin Cartesian dynamics, full thrust): r, v, m with lam_r, lam_v, lam_m; thrust along the primer vector lam_v/|lam_v|.
    ///
    /// Boundary functions: `radius`, `speed`, `energy` (per unit mass) and
    /// `mass`; switching function `throttle` = |lam_v|/m - lam_m/c (dH/dthrust).
    model CartesianMass = "cartesian_mass";
    independent t;
    param gm, thrust, c;
    state r: vec3 -> lam_r, v: vec3 -> lam_v, m -> lam_m;
    control i: vec3 = unit(lam_v);
    hamiltonian = dot(lam_r, v) + dot(lam_v, -gm*r/norm(r)^3 + thrust/m*i) - lam_m*thrust/c;
    boundary radius = norm(r);
    boundary speed = norm(v);
    boundary energy = dot(v, v)/2 - gm/norm(r);
    boundary mass = m;
    switching throttle = norm(lam_v)/m - lam_m/c;
    sample r in -1.5..1.5, v in -1.0..1.0, m in 0.5..1.5, lam_r in -1.0..1.0, lam_v in -1.0..1.0, lam_m in -1.0..1.0;
}

#[cfg(test)]
mod tests {
    //! The generated right-hand side against the equations written out by hand.
    use super::CartesianMass;
    use costate_runtime::Model;

    #[test]
    fn rhs_matches_the_hand_derived_equations() {
        let (gm, thrust, c) = (1.0, 0.01, 1.0);
        let y = [
            1.0, 0.1, 0.05, -0.05, 1.0, 0.02, 1.0, 0.3, -0.2, 0.1, 0.5, 0.4, -0.1, 0.2,
        ];
        let mut dy = [0.0; 14];
        CartesianMass.rhs(0.0, &y, &[gm, thrust, c], &mut dy);
        let (r, v, m) = (&y[0..3], &y[3..6], y[6]);
        let (lr, lv) = (&y[7..10], &y[10..13]);
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let ln = (lv[0] * lv[0] + lv[1] * lv[1] + lv[2] * lv[2]).sqrt();
        let r3 = rn * rn * rn;
        let lv_dot_r: f64 = (0..3).map(|k| lv[k] * r[k]).sum();
        let mut expected = [0.0; 14];
        for k in 0..3 {
            expected[k] = v[k];
            expected[3 + k] = -gm * r[k] / r3 + thrust / m * lv[k] / ln;
            // lam_r' = -dH/dr = gm (lam_v / r^3 - 3 (lam_v . r) r / r^5)
            expected[7 + k] = gm * (lv[k] / r3 - 3.0 * lv_dot_r * r[k] / (r3 * rn * rn));
            expected[10 + k] = -lr[k];
        }
        expected[6] = -thrust / c;
        expected[13] = thrust * ln / (m * m);
        for (i, (a, b)) in dy.iter().zip(expected).enumerate() {
            assert!(
                (a - b).abs() <= 1e-14 * (1.0 + b.abs()),
                "{}: {a} vs {b}",
                CartesianMass.order()[i]
            );
        }
    }
}
