//! Acceptance: `costate eval` (through its library entry point
//! `costate_models::cli::eval::evaluate`, JSON in and out) against independent
//! calculations written by hand from the papers' printed equations, corrected
//! where the derivation shows a typo (`costate_tests::{tn_d5117, de_veubeke,
//! tm_x67886}`, themselves checked in `paper_references.rs`).
//!
//! Tolerance 1e-10 relative (entries that vanish in exact arithmetic are compared
//! against 1e-13 of the largest entry, see `point::assert_close`). Where the
//! paper prints no linearized equations, the Jacobian is compared with central
//! finite differences of the reference right-hand side, to 1e-6.
//!
//! Each model is evaluated at several points drawn around a physically sensible
//! one with a fixed seed, so a failure is reproducible.

use costate_tests::de_veubeke as dv;
use costate_tests::point::{assert_close, assert_close_to_scale, eval, fd_jacobian, Point};
use costate_tests::tm_x67886::{self as tug, Tug};
use costate_tests::tn_d5117::{self as tn, Launch, Phase};
use costate_tests::vec3::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const REL: f64 = 1e-10;
const POINTS: usize = 6;

/// `x (1 + spread u)`, u uniform in [-1, 1].
fn jitter(rng: &mut StdRng, x: &[f64], spread: f64) -> Vec<f64> {
    x.iter()
        .map(|v| v * (1.0 + spread * rng.random_range(-1.0..1.0)))
        .collect()
}

fn assert_jacobian(label: &str, got: &[Vec<f64>], want: &[Vec<f64>], rel: f64) {
    assert_eq!(got.len(), want.len(), "{label}: jacobian rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_close(&format!("{label} jacobian row {i}"), g, w, rel);
    }
}

/// Against central finite differences of the reference: 1e-6 of each row's scale.
fn assert_jacobian_fd(label: &str, got: &[Vec<f64>], fd: &[Vec<f64>]) {
    assert_eq!(got.len(), fd.len(), "{label}: jacobian rows");
    for (i, (g, w)) in got.iter().zip(fd).enumerate() {
        assert_close_to_scale(&format!("{label} jacobian row {i}"), g, w, 1e-6);
    }
}

// ---------------------------------------------------------------- TN D-5117

fn launch_point(rng: &mut StdRng, phase: Phase) -> (Point, Launch) {
    let n = unit([0.2, -0.3, 0.93]);
    let launch = Launch {
        gm: 398600.4418,
        a: 0.0213 * (1.0 + 0.3 * rng.random_range(-1.0..1.0)),
        n,
        omega_max: 0.0279,
    };
    let mut states = vec![
        ("r", jitter(rng, &[6578.0, 812.0, -240.0], 0.1)),
        ("v", jitter(rng, &[-0.9, 7.62, 0.35], 0.2)),
    ];
    let mut costates = vec![
        ("mu", jitter(rng, &[1.3e-3, -2.1e-3, 0.4e-3], 0.3)),
        ("lambda", jitter(rng, &[0.31, 0.83, 0.12], 0.3)),
    ];
    if phase.integrates_f() {
        states.push((
            "f",
            unit(jitter(rng, &[0.35, 0.9, 0.2], 0.3).try_into().unwrap()).to_vec(),
        ));
        costates.push(("sigma", jitter(rng, &[0.7, -1.9, 3.1], 0.3)));
    }
    let mut params = vec![("gm", vec![launch.gm]), ("a", vec![launch.a])];
    if matches!(phase, Phase::SingularPlanar | Phase::RegularPlanar) {
        params.push(("n", n.to_vec()));
    }
    if phase.integrates_f() {
        params.push(("omega_max", vec![launch.omega_max]));
    }
    let point = Point {
        t: rng.random_range(100.0..400.0),
        states,
        costates,
        params,
    };
    (point, launch)
}

/// rhs, (B2)-(B4)/(B11) Jacobian and H = -C of one launch model at several points.
fn check_launch(name: &str, phase: Phase, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    for k in 0..POINTS {
        let (point, launch) = launch_point(&mut rng, phase);
        let label = format!("{name} point {k}");
        let e = eval(name, &point);
        assert_eq!(e.model, name);
        assert_eq!(e.order, point.order(), "{label}: order");
        let y = point.y();
        assert_close(
            &format!("{label} rhs"),
            &e.rhs,
            &tn::rhs(phase, &y, &launch),
            REL,
        );
        assert_jacobian(&label, &e.jacobian, &tn::jacobian(phase, &y, &launch), REL);
        let h = tn::hamiltonian(phase, &y, &launch);
        assert_close(&format!("{label} H"), &[e.hamiltonian], &[h], REL);
    }
}

#[test]
fn launch_singular_planar_matches_b1_b2_b10_b11() {
    check_launch("launch_singular_planar", Phase::SingularPlanar, 1);
}

#[test]
fn launch_regular_planar_matches_b1_b2_b3_and_9() {
    check_launch("launch_regular_planar", Phase::RegularPlanar, 2);
}

#[test]
fn launch_regular_free_matches_b1_b2_b4_and_8() {
    check_launch("launch_regular_free", Phase::RegularFree, 3);
}

#[test]
fn launch_singular_free_matches_b1_b2_and_12() {
    check_launch("launch_singular_free", Phase::SingularFree, 4);
}

#[test]
fn launch_regular_planar_rate_of_f_cross_sigma_is_b3() {
    // The model integrates sigma; the paper integrates f x sigma by (B3). The
    // chain rule on the model's rates must give (B3)'s first line.
    let mut rng = StdRng::seed_from_u64(5);
    for k in 0..POINTS {
        let (point, launch) = launch_point(&mut rng, Phase::RegularPlanar);
        let e = eval("launch_regular_planar", &point);
        let y = point.y();
        let (f, sigma) = (part(&y, 2), part(&y, 5));
        let chain = add(cross(part(&e.rhs, 2), sigma), cross(f, part(&e.rhs, 5)));
        let b3 = tn::b3_f_cross_sigma_rate(&y, &launch);
        assert_close(&format!("point {k} d/dt (f x sigma)"), &chain, &b3, 1e-9);
    }
}

#[test]
fn launch_regular_free_keeps_the_b5_vector_constant() {
    // (B5): lambda x v + mu x r - f x sigma is constant on the unconstrained arcs.
    let mut rng = StdRng::seed_from_u64(6);
    for k in 0..POINTS {
        let (point, _) = launch_point(&mut rng, Phase::RegularFree);
        let e = eval("launch_regular_free", &point);
        let y = point.y();
        let d = &e.rhs;
        let (r, v, f, mu, lambda, sigma) = (
            part(&y, 0),
            part(&y, 1),
            part(&y, 2),
            part(&y, 3),
            part(&y, 4),
            part(&y, 5),
        );
        let terms = [
            cross(part(d, 4), v),
            cross(lambda, part(d, 1)),
            cross(part(d, 3), r),
            cross(mu, part(d, 0)),
            scale(-1.0, cross(part(d, 2), sigma)),
            scale(-1.0, cross(f, part(d, 5))),
        ];
        let rate = terms.iter().fold([0.0; 3], |s, t| add(s, *t));
        let size = terms.iter().map(|t| norm(*t)).fold(0.0, f64::max);
        assert!(
            norm(rate) <= 1e-12 * size,
            "point {k}: d(B5)/dt = {rate:?}, terms of size {size:e}"
        );
    }
}

// ------------------------------------------------------------- de Veubeke

fn polar_point(rng: &mut StdRng, xi: f64) -> (Point, [f64; 2]) {
    let (a, c) = (0.1 * (1.0 + 0.3 * rng.random_range(-1.0..1.0)), 0.6);
    let y = jitter(
        rng,
        &[1.1, 0.4, 0.05, 0.97, 1.2, -0.3, 0.15, 0.6, 0.8, -0.45],
        0.3,
    );
    let names = ["r", "theta", "u_r", "u_theta", "mu"];
    let costates = ["lam_r", "lam_theta", "lam_ur", "lam_utheta", "lam_mu"];
    let point = Point {
        t: rng.random_range(0.0..5.0),
        states: names
            .iter()
            .zip(&y[..5])
            .map(|(n, v)| (*n, vec![*v]))
            .collect(),
        costates: costates
            .iter()
            .zip(&y[5..])
            .map(|(n, v)| (*n, vec![*v]))
            .collect(),
        params: vec![("a", vec![a]), ("c", vec![c]), ("xi", vec![xi])],
    };
    (point, [a, c])
}

#[test]
fn polar_veubeke_matches_the_canonical_equations_of_1_9_to_1_11() {
    let mut rng = StdRng::seed_from_u64(11);
    for xi in [1.0, 0.0] {
        for k in 0..POINTS {
            let (point, [a, c]) = polar_point(&mut rng, xi);
            let label = format!("polar_veubeke xi={xi} point {k}");
            let e = eval("polar_veubeke", &point);
            assert_eq!(e.order, point.order(), "{label}: order");
            let y = point.y();
            assert_close(
                &format!("{label} rhs"),
                &e.rhs,
                &dv::polar_rhs(&y, a, c, xi),
                REL,
            );
            let h = dv::polar_hamiltonian(&y, a, c, xi);
            assert_close(&format!("{label} H"), &[e.hamiltonian], &[h], REL);
            let fd = fd_jacobian(&|y: &[f64]| dv::polar_rhs(y, a, c, xi), &y);
            assert_jacobian_fd(&label, &e.jacobian, &fd);
        }
    }
}

fn orbital_point(rng: &mut StdRng, lam_t: f64) -> (Point, [f64; 2], f64) {
    let (a, c) = (0.1 * (1.0 + 0.3 * rng.random_range(-1.0..1.0)), 0.6);
    let y = jitter(
        rng,
        &[0.3, 0.7, 0.95, 0.12, -0.05, 1.0, -0.2, -0.8, 0.6, 0.25],
        0.3,
    );
    let states = ["t", "theta", "z", "a_orb", "b_orb"];
    let costates = ["lam_t", "cap_lam_theta", "lam_z", "lam_a", "lam_b"];
    let mut costate_values: Vec<(&'static str, Vec<f64>)> = costates
        .iter()
        .zip(&y[5..])
        .map(|(n, v)| (*n, vec![*v]))
        .collect();
    costate_values[0].1[0] = lam_t;
    let phi = rng.random_range(0.0..0.5);
    let point = Point {
        t: phi,
        states: states
            .iter()
            .zip(&y[..5])
            .map(|(n, v)| (*n, vec![*v]))
            .collect(),
        costates: costate_values,
        params: vec![("a", vec![a]), ("c", vec![c])],
    };
    (point, [a, c], phi)
}

#[test]
fn orbital_veubeke_matches_4_4_4_5_and_4_13_for_open_time() {
    let mut rng = StdRng::seed_from_u64(12);
    for k in 0..POINTS {
        let (point, [a, c], phi) = orbital_point(&mut rng, 0.0);
        let label = format!("orbital_veubeke point {k}");
        let e = eval("orbital_veubeke", &point);
        assert_eq!(e.order, point.order(), "{label}: order");
        let y = point.y();
        let want = dv::orbital_rhs_open_time(phi, &y, a, c);
        assert_close(&format!("{label} rhs"), &e.rhs, &want, REL);
        let m = dv::orbital_hamiltonian(phi, &y, a, c);
        assert_close(&format!("{label} M"), &[e.hamiltonian], &[m], REL);
        let open_time = |y: &[f64]| {
            let mut y = y.to_vec();
            y[5] = 0.0;
            dv::orbital_rhs_open_time(phi, &y, a, c)
        };
        let fd = fd_jacobian(&open_time, &y);
        // The finite differences keep lam_t = 0, so its column is not compared.
        let got: Vec<Vec<f64>> = e.jacobian.iter().map(|row| without(row, 5)).collect();
        let want: Vec<Vec<f64>> = fd.iter().map(|row| without(row, 5)).collect();
        assert_jacobian_fd(&label, &got, &want);
    }
}

fn without(row: &[f64], j: usize) -> Vec<f64> {
    row.iter()
        .enumerate()
        .filter(|(k, _)| *k != j)
        .map(|(_, v)| *v)
        .collect()
}

#[test]
fn orbital_veubeke_state_equations_4_5_and_first_integral_4_15_hold_for_any_lam_t() {
    let mut rng = StdRng::seed_from_u64(13);
    for k in 0..POINTS {
        let (point, [a, c], phi) = orbital_point(&mut rng, 0.37);
        let e = eval("orbital_veubeke", &point);
        let y = point.y();
        // (4.5) does not involve lam_t: compare with the open-time rows.
        let mut open = y.clone();
        open[5] = 0.0;
        let want = dv::orbital_rhs_open_time(phi, &open, a, c);
        assert_close(&format!("point {k} (4.5)"), &e.rhs[..5], &want[..5], REL);
        // lam_t' = 0: M does not contain t.
        assert_eq!(e.rhs[5], 0.0, "point {k}: lam_t'");
        // (4.15): A lam_B - B lam_A + Lambda_theta is constant.
        let d = &e.rhs;
        let terms = [d[3] * y[9], y[3] * d[9], -d[4] * y[8], -y[4] * d[8], d[6]];
        let rate: f64 = terms.iter().sum();
        let size = terms.iter().map(|t| t.abs()).fold(0.0, f64::max);
        assert!(
            rate.abs() <= 1e-12 * size,
            "point {k}: d(4.15)/dPhi = {rate:e}"
        );
    }
}

// ------------------------------------------------------------- TM X-67886

#[test]
fn space_tug_matches_b1_to_b4() {
    let mut rng = StdRng::seed_from_u64(21);
    for u in [1.0, 0.0] {
        for k in 0..POINTS {
            let p = Tug {
                gm: 398600.4418,
                c: 4.4,
                beta: 25.0 * (1.0 + 0.2 * rng.random_range(-1.0..1.0)),
                u,
            };
            let point = Point {
                t: rng.random_range(0.0..1000.0),
                states: vec![
                    ("v", jitter(&mut rng, &[-1.1, 7.4, 0.3], 0.2)),
                    ("r", jitter(&mut rng, &[6800.0, 900.0, -150.0], 0.1)),
                    ("m", jitter(&mut rng, &[2.35e4], 0.2)),
                    ("tau", jitter(&mut rng, &[120.0], 0.5)),
                ],
                costates: vec![
                    ("lambda", jitter(&mut rng, &[310.0, 830.0, -40.0], 0.3)),
                    ("mu", jitter(&mut rng, &[0.9, -0.2, 0.05], 0.3)),
                    ("sigma", jitter(&mut rng, &[0.011], 0.3)),
                    ("rho", jitter(&mut rng, &[2.5], 0.3)),
                ],
                params: vec![
                    ("gm", vec![p.gm]),
                    ("c", vec![p.c]),
                    ("u", vec![u]),
                    ("beta", vec![p.beta]),
                ],
            };
            let label = format!("space_tug u={u} point {k}");
            let e = eval("space_tug", &point);
            assert_eq!(e.order, point.order(), "{label}: order");
            let y = point.y();
            assert_close(&format!("{label} rhs"), &e.rhs, &tug::rhs(&y, &p), REL);
            let h = tug::hamiltonian(&y, &p);
            assert_close(&format!("{label} H"), &[e.hamiltonian], &[h], REL);
            let fd = fd_jacobian(&|y: &[f64]| tug::rhs(y, &p), &y);
            assert_jacobian_fd(&label, &e.jacobian, &fd);
        }
    }
}

#[test]
fn polar_and_orbital_veubeke_agree_through_the_canonical_transformation() {
    // A polar point mapped by (1.1), (1.3)-(1.8), (4.1), (4.2): the orbital
    // model's M must be -mu lam_mu / c, (4.3) as derived (the printed 1/a would
    // fail whenever a != c), and the orbital rates d/dPhi must be the polar
    // rates d/dt of the mapped variables divided by dPhi/dt = c mu'/mu.
    let mut rng = StdRng::seed_from_u64(14);
    for k in 0..POINTS {
        let (point, [a, c]) = polar_point(&mut rng, 1.0);
        assert!((a - c).abs() > 0.1);
        let y = point.y();
        let polar = eval("polar_veubeke", &point);
        let (phi, orbital_y) = dv::polar_to_orbital(point.t, &y, a, c, 1.0);
        let states = ["t", "theta", "z", "a_orb", "b_orb"];
        let costates = ["lam_t", "cap_lam_theta", "lam_z", "lam_a", "lam_b"];
        let orbital_point = Point {
            t: phi,
            states: states
                .iter()
                .zip(&orbital_y[..5])
                .map(|(n, v)| (*n, vec![*v]))
                .collect(),
            costates: costates
                .iter()
                .zip(&orbital_y[5..])
                .map(|(n, v)| (*n, vec![*v]))
                .collect(),
            params: vec![("a", vec![a]), ("c", vec![c])],
        };
        let orbital = eval("orbital_veubeke", &orbital_point);
        let (mu, lam_mu) = (y[4], y[9]);
        assert_close(
            &format!("point {k}: M vs (4.3)"),
            &[orbital.hamiltonian],
            &[-mu * lam_mu / c],
            REL,
        );

        let dphi_dt = c * polar.rhs[4] / mu;
        let h = 1e-5;
        let along = |s: f64| {
            let ys: Vec<f64> = y
                .iter()
                .zip(&polar.rhs)
                .map(|(x, d)| x + s * h * d)
                .collect();
            dv::polar_to_orbital(point.t + s * h, &ys, a, c, 1.0).1
        };
        let (fwd, back) = (along(1.0), along(-1.0));
        let mapped: Vec<f64> = fwd
            .iter()
            .zip(&back)
            .map(|(p, m)| (p - m) / (2.0 * h) / dphi_dt)
            .collect();
        assert_close_to_scale(
            &format!("point {k}: mapped rates"),
            &orbital.rhs,
            &mapped,
            1e-7,
        );
    }
}
