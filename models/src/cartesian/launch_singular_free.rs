//! Phase 4 of the launch trajectory of NASA TN D-5117: the singular arc with
//! unconstrained attitude, thrust along the primer vector.
//!
//! F. Teren, O. F. Spurlock, *Optimal three dimensional launch vehicle
//! trajectories with attitude and attitude rate constraints*, NASA TN D-5117,
//! 1969: equations of motion (2a), (2b); Euler-Lagrange equations (3a), (3b);
//! singular thrust direction `f = lambda / |lambda|` (12); appendix B (B1), (B2)
//! and the phase-4 `delta f` printed after (B11).
//!
//! # Variables
//!
//! States `r`, `v` (3-vectors, inertial Cartesian) with multipliers `mu` and
//! `lambda` (the primer vector). Parameter `gm` (the paper's `Gm`); input `a`,
//! the thrust acceleration, "a definite function of time" (after (2e)): an
//! `input`, so the runtime writes `a(t)` of the staged vehicle before each
//! evaluation, and `costate eval` sets it by name like a parameter.
//!
//! # Hamiltonian
//!
//! With `f` held fixed, `H = lambda.(-Gm r/r^3 + a f) + mu.v` (the Bolza form
//! (1a)-(1c) rewritten as in `launch_singular_planar`), so
//! `r' = v`, `v' = -Gm r/r^3 + a f` (2a)-(2b), `mu' = -dH/dr` (3b),
//! `lambda' = -mu` (3a); then `f = lambda-hat` (12) is substituted. The
//! Jacobian therefore keeps the `a delta f` term of (B2) with
//! `delta f = delta lambda/lambda - lambda (delta lambda . lambda)/lambda^3`.
//!
//! # Comparison with the paper
//!
//! - (3a), (3b), (B1) agree with the derivation term by term (the test
//!   `rhs_matches_b1` evaluates (B1) as printed).
//! - (B2) agrees with the derived Jacobian, including the `(r . delta r) lambda`
//!   term inside the bracket and the `-15 Gm/r^7` term, and the phase-4
//!   `delta f` after (B11) (test `jacobian_matches_b2`).
//! - (12) is printed `f = lambda / lambda`: the numerator is the vector
//!   lambda-bar, the denominator its magnitude (the bar is lost in the scan).
//! - On this arc `f x sigma = 0`, so the vector (B5) reduces to
//!   `lambda x v + mu x r`, constant along the arc; it is declared as the
//!   boundary functions `b5_x`, `b5_y`, `b5_z` and the test
//!   `b5_is_a_first_integral` checks that its rate along the flow is zero.

use costate_macros::hamiltonian;

hamiltonian! {
    /// TN D-5117 phase 4, singular unconstrained arc: r, v with multipliers mu, lambda; thrust along the primer vector, f = lambda-hat (12).
    ///
    /// Boundary functions: `radius`, `speed`, `energy` (per unit mass),
    /// `flight_path_sine` (r.v/(|r||v|)), `inclination_cosine` (h_z/|h|,
    /// h = r x v), and the (B5) first integral `b5_x`, `b5_y`, `b5_z`.
    model LaunchSingularFree = "launch_singular_free";
    independent t;
    param gm;
    input a;
    state r: vec3 -> mu, v: vec3 -> lambda;
    // (12)
    control f: vec3 = unit(lambda);
    hamiltonian = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v);
    let h = cross(r, v);
    let b5 = cross(lambda, v) + cross(mu, r);
    boundary radius = norm(r);
    boundary speed = norm(v);
    boundary energy = dot(v, v)/2 - gm/norm(r);
    boundary flight_path_sine = dot(r, v)/(norm(r)*norm(v));
    boundary inclination_cosine = h[2]/norm(h);
    boundary b5_x = b5[0];
    boundary b5_y = b5[1];
    boundary b5_z = b5[2];
    sample r in -1.5..1.5, v in -1.0..1.0, mu in -1.0..1.0, lambda in -1.0..1.0;
}

#[cfg(test)]
mod tests {
    //! The generated equations against the paper's printed (B1), (B2), (B5).
    use super::LaunchSingularFree;
    use costate_runtime::Model;

    type V = [f64; 3];
    fn dot(a: V, b: V) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn cross(a: V, b: V) -> V {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn lin(terms: &[(f64, V)]) -> V {
        let mut out = [0.0; 3];
        for (c, v) in terms {
            for i in 0..3 {
                out[i] += c * v[i];
            }
        }
        out
    }

    const R: V = [1.02, 0.31, -0.2];
    const VEL: V = [-0.25, 0.93, 0.12];
    const MU: V = [0.4, -0.7, 0.15];
    const LAMBDA: V = [0.6, 0.35, -0.5];
    const GM: f64 = 1.0;
    const A: f64 = 0.07;

    fn y() -> [f64; 12] {
        let mut y = [0.0; 12];
        for (k, v) in [R, VEL, MU, LAMBDA].iter().enumerate() {
            y[3 * k..3 * k + 3].copy_from_slice(v);
        }
        y
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-13 * (1.0 + b.abs())
    }

    #[test]
    fn rhs_matches_b1() {
        let mut dy = [0.0; 12];
        LaunchSingularFree.rhs(0.0, &y(), &[GM, A], &mut dy);
        let r = dot(R, R).sqrt();
        let lam = dot(LAMBDA, LAMBDA).sqrt();
        let f = lin(&[(1.0 / lam, LAMBDA)]);
        // (B1): v' = -Gm r/r^3 + a f, r' = v, lambda' = -mu,
        // mu' = Gm lambda/r^3 - 3 Gm (lambda.r) r/r^5.
        let vdot = lin(&[(-GM / r.powi(3), R), (A, f)]);
        let mudot = lin(&[
            (GM / r.powi(3), LAMBDA),
            (-3.0 * GM * dot(LAMBDA, R) / r.powi(5), R),
        ]);
        let lamdot = lin(&[(-1.0, MU)]);
        let expected: Vec<f64> = [VEL, vdot, mudot, lamdot].concat();
        for i in 0..12 {
            assert!(
                close(dy[i], expected[i]),
                "{}': {} vs {}",
                LaunchSingularFree.order()[i],
                dy[i],
                expected[i]
            );
        }
    }

    #[test]
    fn jacobian_matches_b2() {
        let mut jac = [0.0; 144];
        LaunchSingularFree.jacobian(0.0, &y(), &[GM, A], &mut jac);
        let r = dot(R, R).sqrt();
        let lam = dot(LAMBDA, LAMBDA).sqrt();
        // Each column j of the Jacobian is the response to a unit delta y_j.
        for j in 0..12 {
            let mut d = [[0.0; 3]; 4];
            d[j / 3][j % 3] = 1.0;
            let [dr, dv, dmu, dlam] = d;
            // Phase 4, after (B11): delta f = delta lambda/lambda - lambda (delta lambda . lambda)/lambda^3.
            let df = lin(&[
                (1.0 / lam, dlam),
                (-dot(dlam, LAMBDA) / lam.powi(3), LAMBDA),
            ]);
            // (B2), solved for the rates.
            let ddv = lin(&[
                (-GM / r.powi(3), dr),
                (3.0 * GM * dot(R, dr) / r.powi(5), R),
                (A, df),
            ]);
            let ddr = dv;
            let ddlam = lin(&[(-1.0, dmu)]);
            let c = 3.0 * GM / r.powi(5);
            let ddmu = lin(&[
                (GM / r.powi(3), dlam),
                (-c * dot(R, dr), LAMBDA),
                (-c * dot(dlam, R), R),
                (-c * dot(LAMBDA, dr), R),
                (-c * dot(LAMBDA, R), dr),
                (15.0 * GM / r.powi(7) * dot(LAMBDA, R) * dot(R, dr), R),
            ]);
            let column: Vec<f64> = [ddr, ddv, ddmu, ddlam].concat();
            for i in 0..12 {
                let (a, b) = (jac[i * 12 + j], column[i]);
                let o = LaunchSingularFree.order();
                assert!(
                    close(a, b),
                    "d {}'/d {}: generated {a}, (B2) {b}",
                    o[i],
                    o[j]
                );
            }
        }
    }

    #[test]
    fn b5_is_a_first_integral() {
        let y = y();
        let mut dy = [0.0; 12];
        LaunchSingularFree.rhs(0.0, &y, &[GM, A], &mut dy);
        let mut grad = [0.0; 12];
        for name in ["b5_x", "b5_y", "b5_z"] {
            let k = LaunchSingularFree.function_index(name).unwrap();
            let dt = LaunchSingularFree.function_gradient(k, 0.0, &y, &[GM, A], &mut grad);
            let rate: f64 = dt + grad.iter().zip(&dy).map(|(g, d)| g * d).sum::<f64>();
            assert!(rate.abs() < 1e-14, "{name} changes at rate {rate}");
            // ... while the function itself is not trivially zero.
            assert!(LaunchSingularFree.function(k, 0.0, &y, &[GM, A]).abs() > 1e-3);
        }
        let b5 = cross(LAMBDA, VEL);
        let b5 = lin(&[(1.0, b5), (1.0, cross(MU, R))]);
        let k = LaunchSingularFree.function_index("b5_y").unwrap();
        assert!(close(
            LaunchSingularFree.function(k, 0.0, &y, &[GM, A]),
            b5[1]
        ));
    }
}
