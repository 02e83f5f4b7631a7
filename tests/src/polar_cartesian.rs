//! The point transformation between the planar polar variables of `polar_mass`
//! and the Cartesian variables of `launch_singular_free`, with the costates
//! carried along covariantly (an extended point transformation, hence canonical).
//!
//! # States
//!
//! Polar `q_p = (r, theta, u, v)` (radius, angle, radial and tangential
//! velocity), Cartesian in the plane `q_c = (x, y, v_x, v_y)`, with
//! `e_r = (cos theta, sin theta)`, `e_theta = (-sin theta, cos theta)`:
//!
//! `(x, y) = r e_r`, `(v_x, v_y) = u e_r + v e_theta`.
//!
//! # Costates
//!
//! A point transformation `q_c = g(q_p)` of the state space extends to a
//! canonical one when the costates transform covariantly,
//! `p_c = (dq_p/dq_c)^T p_p` (equivalently `p_p = (dq_c/dq_p)^T p_c`), because
//! then `p_c . dq_c = p_p . dq_p` (the Liouville form is preserved) and
//! `H_c = p_c . q_c' = p_p . q_p' = H_p` pointwise. The partials of the
//! inverse map, with `u = v_c . e_r`, `v = v_c . e_theta`,
//! `d e_r / d(x, y) = (I - e_r e_r^T) / r`:
//!
//! - `dr/d(x,y) = e_r`, `dtheta/d(x,y) = e_theta / r`, both zero in `v_c`;
//! - `du/d(x,y) = (v_c - u e_r)/r = (v/r) e_theta`, `du/dv_c = e_r`;
//! - `dv/d(x,y) = -(u/r) e_theta`, `dv/dv_c = e_theta`.
//!
//! Hence, with `mu` the multiplier of the Cartesian position and `lambda` that
//! of the velocity (TN D-5117's names, as in `launch_singular_free`):
//!
//! `mu = lam_r e_r + (lam_theta + v lam_u - u lam_v)/r e_theta`,
//! `lambda = lam_u e_r + lam_v e_theta`,
//!
//! and back: `lam_r = mu . e_r`, `lam_u = lambda . e_r`, `lam_v = lambda . e_theta`,
//! `lam_theta = r mu . e_theta + u lambda . e_theta - v lambda . e_r
//! = (r x mu + v x lambda)_z`, which is minus the z component of the (B5) vector
//! `lambda x v + mu x r` of TN D-5117: the conservation of `lam_theta` (theta is
//! ignorable) is the conservation of (B5) about the orbit normal.
//!
//! Consequences used by the equivalence tests: the thrust directions agree
//! (`lambda-hat = (lam_u e_r + lam_v e_theta)/p` is Bryson-Ho's
//! `sin phi = lam_u/p`, `cos phi = lam_v/p` in the local frame), and the
//! Hamiltonians differ only by the mass term that the Cartesian model does
//! not carry: `H_cart = H_polar + lam_m mdot` (the `lam_theta v/r` term is part
//! of `p_p . q_p'` and is carried into `mu`).
//!
//! A plane other than `z = 0` is reached by a rotation `Q` of all four
//! 3-vectors; a rotation is orthogonal, so `Q^{-T} = Q` and the costates rotate
//! like the states.

use num_dual::DualNum;

/// Polar layout without the mass: `[r, theta, u, v, lam_r, lam_theta, lam_u, lam_v]`.
pub type Polar8 = [f64; 8];

/// Planar Cartesian layout: `[x, y, v_x, v_y, mu_x, mu_y, lambda_x, lambda_y]`.
pub type Planar8 = [f64; 8];

/// The extended point transformation polar -> planar Cartesian (module docs),
/// generic so that its Jacobian can be taken with dual numbers.
pub fn polar_to_planar<D: DualNum<Primitive = f64> + Copy>(q: &[D; 8]) -> [D; 8] {
    let [r, th, u, v, lr, lth, lu, lv] = *q;
    let (s, c) = (th.sin(), th.cos());
    let k = (lth + v * lu - u * lv) / r;
    [
        r * c,
        r * s,
        u * c - v * s,
        u * s + v * c,
        lr * c - k * s,
        lr * s + k * c,
        lu * c - lv * s,
        lu * s + lv * c,
    ]
}

/// A deliberately wrong costate map, for the tests that show the comparison
/// can fail: `(lam_r, lam_theta / r)` rotated as if they were the components of
/// a vector, which drops the `(v lam_u - u lam_v)/r` part of `mu` that comes
/// from the dependence of `u` and `v` on the position.
pub fn polar_to_planar_rotated_costates(q: &Polar8) -> Planar8 {
    let mut out = polar_to_planar(q);
    let [r, th, _, _, lr, lth, _, _] = *q;
    let k = lth / r;
    out[4] = lr * th.cos() - k * th.sin();
    out[5] = lr * th.sin() + k * th.cos();
    out
}

/// The inverse transformation, planar Cartesian -> polar (theta in (-pi, pi]).
pub fn planar_to_polar(c: &Planar8) -> Polar8 {
    let [x, y, vx, vy, mx, my, lx, ly] = *c;
    let r = x.hypot(y);
    let th = y.atan2(x);
    let (er, et) = ([x / r, y / r], [-y / r, x / r]);
    let d = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let (u, v) = (d([vx, vy], er), d([vx, vy], et));
    let (lu, lv) = (d([lx, ly], er), d([lx, ly], et));
    let lth = r * d([mx, my], et) + u * lv - v * lu;
    [r, th, u, v, d([mx, my], er), lth, lu, lv]
}

/// The Jacobian `T = d(planar)/d(polar)` of [`polar_to_planar`] at `q`,
/// row-major 8 x 8, by forward-mode dual numbers (exact to rounding).
pub fn polar_to_planar_jacobian(q: &Polar8) -> [[f64; 8]; 8] {
    use num_dual::Dual64;
    let columns: [[f64; 8]; 8] = std::array::from_fn(|j| {
        let seeded: [Dual64; 8] =
            std::array::from_fn(|i| Dual64::new(q[i], if i == j { 1.0 } else { 0.0 }));
        polar_to_planar(&seeded).map(|d| d.eps)
    });
    std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i]))
}

/// A 3 x 3 rotation, row-major.
pub type Rotation = [[f64; 3]; 3];

/// The rotation taking the `z = 0` plane to an orbit plane of inclination
/// `inc` and ascending node `node`: `Rz(node) Rx(inc)`.
pub fn orbit_plane(inc: f64, node: f64) -> Rotation {
    let (si, ci) = inc.sin_cos();
    let (sn, cn) = node.sin_cos();
    [
        [cn, -sn * ci, sn * si],
        [sn, cn * ci, -cn * si],
        [0.0, si, ci],
    ]
}

/// The planar Cartesian point embedded in 3D and rotated by `q`, in the
/// `launch_singular_free` layout `[r, v, mu, lambda]` (four 3-vectors).
pub fn embed(c: &Planar8, q: &Rotation) -> [f64; 12] {
    let mut y = [0.0; 12];
    for k in 0..4 {
        let w = [c[2 * k], c[2 * k + 1], 0.0];
        for i in 0..3 {
            y[3 * k + i] = q[i][0] * w[0] + q[i][1] * w[1] + q[i][2] * w[2];
        }
    }
    y
}

/// Polar point (with or without mass slots; the first ten of the
/// `polar_mass` layout `[r, theta, u, v, m, lam_r, lam_theta, lam_u, lam_v, lam_m]`)
/// reduced to the eight slots that have a Cartesian image.
pub fn without_mass(y: &[f64]) -> Polar8 {
    [y[0], y[1], y[2], y[3], y[5], y[6], y[7], y[8]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_undoes_the_transformation_and_preserves_the_liouville_form() {
        let q: Polar8 = [1.3, 2.2, -0.15, 0.85, 0.7, 0.3, -0.4, 1.1];
        let back = planar_to_polar(&polar_to_planar(&q));
        for i in 0..8 {
            assert!(
                (back[i] - q[i]).abs() < 1e-14,
                "slot {i}: {} vs {}",
                back[i],
                q[i]
            );
        }
        // p_c . dq_c = p_p . dq_p for every direction dq_p: T_q^T p_c = p_p,
        // with T_q the state block of the Jacobian.
        let t = polar_to_planar_jacobian(&q);
        let c = polar_to_planar(&q);
        for j in 0..4 {
            let pulled: f64 = (0..4).map(|i| t[i][j] * c[4 + i]).sum();
            assert!((pulled - q[4 + j]).abs() < 1e-14, "costate {j}: {pulled}");
        }
    }
}
