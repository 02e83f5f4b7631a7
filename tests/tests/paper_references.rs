//! The hand-written reference implementations (`costate_tests::{tn_d5117,
//! de_veubeke, tm_x67886}`) checked against their own papers before they are
//! used to judge the generated models: the printed right-hand sides must be the
//! symplectic gradient of the printed Hamiltonian, and the printed linearized
//! equations must be the derivative of the printed right-hand side (both by
//! central finite differences, so to about 1e-6). These tests are what
//! establishes which printed equations are right (see the models' "Deviations
//! from the paper" sections).

use costate_tests::de_veubeke as dv;
use costate_tests::point::{assert_close, fd_gradient, fd_jacobian};
use costate_tests::tm_x67886::{self as tug, Tug};
use costate_tests::tn_d5117::{self as tn, Launch, Phase};
use costate_tests::vec3::*;

/// `[dH/dlambda; -dH/dx]` by finite differences of a Hamiltonian on `y = [x; lambda]`.
fn symplectic_gradient(h: &dyn Fn(&[f64]) -> f64, y: &[f64]) -> Vec<f64> {
    let g = fd_gradient(h, y);
    let n = y.len() / 2;
    let mut out: Vec<f64> = g[n..].to_vec();
    out.extend(g[..n].iter().map(|x| -x));
    out
}

fn launch() -> Launch {
    Launch {
        gm: 398600.4418,
        a: 0.0213,
        n: unit([0.2, -0.3, 0.93]),
        omega_max: 0.0279,
    }
}

fn launch_y(phase: Phase) -> Vec<f64> {
    let r = [6578.0, 812.0, -240.0];
    let v = [-0.9, 7.62, 0.35];
    let mu = [1.3e-3, -2.1e-3, 0.4e-3];
    let lambda = [0.31, 0.83, 0.12];
    if phase.integrates_f() {
        let f = unit([0.35, 0.9, 0.2]);
        let sigma = [0.7, -1.9, 3.1];
        flat(&[r, v, f, mu, lambda, sigma])
    } else {
        flat(&[r, v, mu, lambda])
    }
}

const PHASES: [Phase; 4] = [
    Phase::SingularPlanar,
    Phase::RegularPlanar,
    Phase::RegularFree,
    Phase::SingularFree,
];

#[test]
fn tn_d5117_rhs_is_the_symplectic_gradient_of_h() {
    // (2a)-(2c), (3a)-(3c) are the canonical equations of
    // H = lambda.(-Gm r/r^3 + a f) + mu.v + sigma.(omega x f) = -C; the envelope
    // theorem lets the closed-loop H be differentiated since (8), (9), (12), (14)
    // maximize H over the admissible f or omega.
    let p = launch();
    for phase in PHASES {
        let y = launch_y(phase);
        let want = symplectic_gradient(&|y: &[f64]| tn::hamiltonian(phase, y, &p), &y);
        assert_close(
            &format!("{phase:?} rhs"),
            &tn::rhs(phase, &y, &p),
            &want,
            2e-6,
        );
    }
}

#[test]
fn tn_d5117_linearized_equations_are_the_derivative_of_the_rhs() {
    // (B2) with (B11) [phase 1], (B3) [phase 2], (B4) [phase 3], delta lambda-hat [phase 4].
    let p = launch();
    for phase in PHASES {
        let y = launch_y(phase);
        let want = fd_jacobian(&|y: &[f64]| tn::rhs(phase, y, &p), &y);
        let got = tn::jacobian(phase, &y, &p);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_close(&format!("{phase:?} jacobian row {i}"), g, w, 2e-5);
        }
    }
}

#[test]
fn tn_d5117_b3_rate_of_f_cross_sigma_follows_from_2c_and_3c() {
    let p = launch();
    let y = launch_y(Phase::RegularPlanar);
    let d = tn::rhs(Phase::RegularPlanar, &y, &p);
    let (f, sigma) = (part(&y, 2), part(&y, 5));
    let chain = add(cross(part(&d, 2), sigma), cross(f, part(&d, 5)));
    assert_close(
        "d/dt (f x sigma)",
        &chain,
        &tn::b3_f_cross_sigma_rate(&y, &p),
        1e-12,
    );
}

#[test]
fn tn_d5117_b5_vector_is_constant_on_the_free_arcs() {
    let p = launch();
    for phase in [Phase::RegularFree, Phase::SingularFree] {
        let y = launch_y(phase);
        let d = tn::rhs(phase, &y, &p);
        let grad: Vec<Vec<f64>> = (0..3)
            .map(|k| fd_gradient(&|y: &[f64]| tn::b5_vector(phase, y)[k], &y))
            .collect();
        for (k, g) in grad.iter().enumerate() {
            let rate: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
            let size: f64 = g.iter().zip(&d).map(|(a, b)| (a * b).abs()).sum();
            assert!(
                rate.abs() < 1e-6 * size,
                "{phase:?} (B5)[{k}] rate {rate:e}"
            );
        }
    }
}

fn polar_y() -> Vec<f64> {
    vec![1.1, 0.4, 0.05, 0.97, 1.2, -0.3, 0.15, 0.6, 0.8, -0.45]
}

#[test]
fn de_veubeke_polar_rhs_is_the_symplectic_gradient_of_1_9() {
    for xi in [1.0, 0.0] {
        let y = polar_y();
        let want = symplectic_gradient(&|y: &[f64]| dv::polar_hamiltonian(y, 0.1, 0.6, xi), &y);
        assert_close("polar rhs", &dv::polar_rhs(&y, 0.1, 0.6, xi), &want, 2e-6);
    }
}

fn orbital_y() -> Vec<f64> {
    // t, theta, z, A, B; lam_t = 0 (open time), Lambda_theta, lam_z, lam_A, lam_B
    vec![0.3, 0.7, 0.95, 0.12, -0.05, 0.0, -0.2, -0.8, 0.6, 0.25]
}

#[test]
fn de_veubeke_4_5_and_4_13_are_the_canonical_equations_of_4_4() {
    let (phi, a, c) = (0.15, 0.1, 0.6);
    let y = orbital_y();
    let want = symplectic_gradient(&|y: &[f64]| dv::orbital_hamiltonian(phi, y, a, c), &y);
    assert_close(
        "orbital rhs",
        &dv::orbital_rhs_open_time(phi, &y, a, c),
        &want,
        2e-6,
    );
}

#[test]
fn de_veubeke_m_grows_as_s_over_c_in_powered_flight() {
    // (4.14) printed "dM/dPhi = dM/dPhi-partial = 1/c - s"; the derivative of
    // (4.4) with respect to Phi is -(1/c)(M - lambda) = s/c.
    let (phi, a, c) = (0.15, 0.1, 0.6);
    let y = orbital_y();
    let h = 1e-6;
    let d = dv::orbital_rhs_open_time(phi, &y, a, c);
    let step = |k: f64| -> f64 {
        let yk: Vec<f64> = y.iter().zip(&d).map(|(x, dx)| x + k * h * dx).collect();
        dv::orbital_hamiltonian(phi + k * h, &yk, a, c)
    };
    let rate = (step(1.0) - step(-1.0)) / (2.0 * h);
    let s = dv::orbital_switching(phi, &y, a, c);
    assert!(
        (rate - s / c).abs() < 1e-7,
        "dM/dPhi {rate} vs s/c {}",
        s / c
    );
    assert!(
        (rate - (1.0 / c - s)).abs() > 1e-2,
        "the printed 1/c - s is not the rate"
    );
}

#[test]
fn de_veubeke_4_16_holds_when_the_polar_angle_is_open() {
    // lambda_theta = 0 in (4.15): Lambda_theta = -(A lam_B - B lam_A); then
    // z u^2 (A lam_B - B lam_A) = a s exp(Phi/c).
    let (phi, a, c) = (0.15, 0.1, 0.6);
    let mut y = orbital_y();
    y[6] = -(y[3] * y[9] - y[4] * y[8]);
    let u = dv::aux(&y).u_theta;
    let lhs = y[2] * u * u * (y[3] * y[9] - y[4] * y[8]);
    let rhs = a * dv::orbital_switching(phi, &y, a, c) * (phi / c).exp();
    assert!((lhs - rhs).abs() < 1e-14, "{lhs} vs {rhs}");
}

fn tug_y() -> Vec<f64> {
    let mut y = flat(&[[-1.1, 7.4, 0.3], [6800.0, 900.0, -150.0]]);
    y.extend([2.35e4, 120.0]); // m, tau
    y.extend(flat(&[[310.0, 830.0, -40.0], [0.9, -0.2, 0.05]])); // lambda, mu
    y.extend([0.011, 2.5]); // sigma, rho
    y
}

#[test]
fn tm_x67886_b1_b3_are_the_canonical_equations_of_b2() {
    let y = tug_y();
    assert_eq!(y.len(), 16);
    for u in [1.0, 0.0] {
        let p = Tug {
            gm: 398600.4418,
            c: 4.4,
            beta: 25.0,
            u,
        };
        let want = symplectic_gradient(&|y: &[f64]| tug::hamiltonian(y, &p), &y);
        assert_close("space tug rhs", &tug::rhs(&y, &p), &want, 2e-6);
    }
}

#[test]
fn de_veubeke_kepler_h0_in_polar_variables_becomes_1_10() {
    // The polar H0 of `polar_hamiltonian` (not printed in the paper) mapped to the
    // orbital variables by (1.1), (1.3), (1.4)-(1.7) must be (1.10),
    // H0 = -z u_theta^2 L, with L from (1.5).
    for (th, z, ca, cb, lz, la, lb, lth) in [
        (0.7, 0.95, 0.12, -0.05, -0.8, 0.6, 0.25, 0.3),
        (2.9, 1.1, -0.3, 0.2, 0.4, -0.7, 1.3, -0.6),
    ] {
        let u_theta = z + ca * f64::cos(th) + cb * f64::sin(th); // (1.17)
        let r = 1.0 / (z * u_theta); // (1.1)
        let u_r = ca * f64::sin(th) - cb * f64::cos(th); // (1.3)
        let lc = la * f64::cos(th) + lb * f64::sin(th);
        let lam_r = (-lz + lc) / (r * r * u_theta); // (1.4)
        let lam_ur = la * f64::sin(th) - lb * f64::cos(th); // (1.6)
        let lam_ut = -z / u_theta * lz + (1.0 + z / u_theta) * lc; // (1.7)
        let l = ca * lb - cb * la - lth; // (1.5)
                                         // xi = 0 leaves H0 alone.
        let y = [r, th, u_r, u_theta, 1.0, lam_r, lth, lam_ur, lam_ut, 0.0];
        let h0 = dv::polar_hamiltonian(&y, 0.1, 0.6, 0.0);
        let want = -z * u_theta * u_theta * l; // (1.10)
        assert!((h0 - want).abs() < 1e-13, "H0 {h0} vs (1.10) {want}");
    }
}
