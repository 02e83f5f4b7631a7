//! Layer 4 of the verification (docs/design.md): the same physical arc propagated in
//! two formulations, mapped through the canonical transformation, agrees.
//!
//! 1. **Cartesian vs polar.** `polar_mass` (Bryson-Ho, states `r, theta, u, v, m`)
//!    against `launch_singular_free` (TN D-5117 phase 4, `r, v` 3-vectors,
//!    `f = lambda-hat`, input `a(t)`) with `a(t) = thrust / (m0 - mdot t)`, the
//!    thrust acceleration of the polar model's mass `m(t) = m0 - mdot t`. The
//!    initial point is mapped by the extended point transformation of
//!    `costate_tests::polar_cartesian` (costates covariant,
//!    `p_c = (dq_p/dq_c)^T p_p`; derivation in that module), in the plane
//!    `z = 0` and, rotated, in an inclined plane; both are propagated with DOP853
//!    to `t = 3.32` (the max-radius data `gm = 1`, `thrust = 0.1405`,
//!    `mdot = 0.0749`) and the mapped polar solution is compared with the
//!    Cartesian one at five times. The mass and `lam_m` have no Cartesian image
//!    (`a(t)` is given), so the Hamiltonians must differ by exactly the mass term,
//!    `H_cart = H_polar + lam_m mdot`, and `lam_theta = -(B5) . n` with `n` the
//!    orbit normal.
//! 2. **Polar vs orbital parameters (de Veubeke).** `polar_veubeke` in `t`
//!    against `orbital_veubeke` in `Phi = c ln mu` (4.1), mapped by
//!    (1.1), (1.3)-(1.8), (4.2) (`costate_tests::de_veubeke::polar_to_orbital`):
//!    the polar arc is stopped by an event at `c ln mu = Phi_k`, the orbital arc
//!    is propagated to `Phi_k`, and the images agree (including the time `t`,
//!    which is a state of the orbital formulation); the orbital Hamiltonian
//!    there is `M = -mu lam_mu / c` ((4.3) as derived, see paper_errata.md).
//! 3. **Variational equivalence.** For a point transformation at equal
//!    independent variable, `Phi_cart(t1) T(t0) = T(t1) Phi_polar(t1)`, `T` the
//!    Jacobian of the transformation (taken with dual numbers), in both
//!    planes with the full 12 x 12 Cartesian STM. Across de Veubeke's change
//!    of independent variable the polar STM is first carried to the surface
//!    `c ln mu = Phi1` (the crossing time moves with `mu0`) and the start
//!    variation is taken at fixed `Phi0`; then
//!    `Phi_orbital dz0 = J(y1) (Phi_polar + f dt) + e_t dt`.
//!
//! Each comparison is paired with a test that the same comparison rejects a
//! plausible wrong mapping (costates rotated like vectors; the sign of
//! `Lambda_theta`; the Jacobian taken at the wrong end), so the tolerances are
//! shown to be tight enough to matter. The largest relative differences are
//! printed (`cargo test -p costate-tests --test equivalence -- --nocapture`).

use costate_models::cartesian::launch_singular_free::LaunchSingularFree;
use costate_models::orbital::orbital_veubeke::OrbitalVeubeke;
use costate_models::polar::polar_mass::PolarMass;
use costate_models::polar::polar_veubeke::PolarVeubeke;
use costate_runtime::integrate::{Event, Options, Sampler, Stop};
use costate_runtime::variational::Propagator;
use costate_runtime::Model;
use costate_tests::de_veubeke as dv;
use costate_tests::polar_cartesian::{self as pc, Rotation};
use costate_tests::vec3::{cross, dot, part};

/// Max-radius data (Bryson & Ho 2.5).
const GM: f64 = 1.0;
const THRUST: f64 = 0.1405;
const MDOT: f64 = 0.0749;
const TF: f64 = 3.32;
const TIMES: [f64; 5] = [0.4, 1.1, 1.9, 2.6, TF];

/// Integrator tolerances of both formulations.
const RTOL: f64 = 1e-12;
const ATOL: f64 = 1e-12;

/// Agreement required of the mapped propagations (about 1000 times the
/// integration tolerance over the arc).
const REL: f64 = 1e-9;
/// What a wrong mapping must exceed for the test to count as sensitive.
const WRONG: f64 = 1e-4;

/// The converged max-radius costates printed by `costate solve max-radius
/// --json` (lam_theta = 0 there); any costates would do, these give the
/// physical arc.
const BRYSON_HO: [f64; 10] = [
    1.0,
    0.0,
    0.0,
    1.0,
    1.0,
    1.8773359790309956,
    0.0,
    0.928933655777303,
    2.025156217517085,
    -0.5763047298242278,
];

/// A generic point with `lam_theta != 0`, so that the `lam_theta` part of the
/// map (the angular-momentum part of `mu`) is exercised.
const GENERIC: [f64; 10] = [1.1, 0.4, 0.05, 0.95, 1.0, 1.2, 0.35, -0.6, 1.5, -0.4];

/// Largest `|a - b| / |b|` over the 3-vectors of `a`, `b`.
fn vector_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    (0..a.len() / 3)
        .map(|k| {
            let d: f64 = (0..3).map(|i| (a[3 * k + i] - b[3 * k + i]).powi(2)).sum();
            d.sqrt() / dot(part(b, k), part(b, k)).sqrt()
        })
        .fold(0.0, f64::max)
}

/// Largest `|a_i - b_i| / max(|b_i|, 1e-2 max|b|)`: relative per slot, with a
/// floor for slots that are small compared with the rest.
fn scalar_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1e-2 * scale))
        .fold(0.0, f64::max)
}

fn options() -> Options {
    Options::new(RTOL, ATOL)
}

/// `polar_mass` from `y0` at t = 0, sampled at `TIMES`.
fn polar_mass_arc(y0: &[f64; 10]) -> Vec<[f64; 10]> {
    let mut prop = Propagator::new(&PolarMass, &[GM, THRUST, MDOT], options()).unwrap();
    let mut values = vec![0.0; TIMES.len() * 10];
    let mut y = *y0;
    let out = prop
        .propagate(
            0.0,
            TF,
            &mut y,
            &mut [],
            &mut Sampler::new(&TIMES, &mut values),
        )
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);
    values.chunks(10).map(|c| c.try_into().unwrap()).collect()
}

/// The thrust acceleration of the polar model's mass: `m(t) = m0 - mdot t`.
fn accel(m0: f64) -> impl FnMut(f64, &mut [f64]) {
    let slot = LaunchSingularFree.param_slot("a").unwrap();
    move |t, p: &mut [f64]| p[slot] = THRUST / (m0 - MDOT * t)
}

/// `launch_singular_free` from `y0` at t = 0, sampled at `TIMES`.
fn cartesian_arc(y0: &[f64; 12], m0: f64) -> Vec<[f64; 12]> {
    let mut prop =
        Propagator::with_inputs(&LaunchSingularFree, &[GM, 0.0], accel(m0), options()).unwrap();
    let mut values = vec![0.0; TIMES.len() * 12];
    let mut y = *y0;
    let out = prop
        .propagate(
            0.0,
            TF,
            &mut y,
            &mut [],
            &mut Sampler::new(&TIMES, &mut values),
        )
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);
    values.chunks(12).map(|c| c.try_into().unwrap()).collect()
}

/// Largest relative differences (states, costates, Hamiltonian) between the
/// Cartesian arc and the image of the polar arc under `map` and the rotation
/// `q`, over `TIMES`; asserts along the way that the samples are finite.
fn cartesian_vs_polar(
    y0: &[f64; 10],
    q: &Rotation,
    map: fn(&pc::Polar8) -> pc::Planar8,
) -> [f64; 4] {
    let m0 = y0[4];
    let polar = polar_mass_arc(y0);
    let cart = cartesian_arc(&pc::embed(&map(&pc::without_mass(y0)), q), m0);
    let normal = [q[0][2], q[1][2], q[2][2]];
    let b5 = ["b5_x", "b5_y", "b5_z"].map(|n| LaunchSingularFree.function_index(n).unwrap());
    let mut worst = [0.0f64; 4];
    let mut largest_mass_term = 0.0f64;
    for ((t, yp), yc) in TIMES.iter().zip(&polar).zip(&cart) {
        let image = pc::embed(&map(&pc::without_mass(yp)), q);
        assert!(yc.iter().chain(&image).all(|x| x.is_finite()));
        worst[0] = worst[0].max(vector_rel_diff(&image[..6], &yc[..6]));
        worst[1] = worst[1].max(vector_rel_diff(&image[6..], &yc[6..]));
        // H_cart = H_polar + lam_m mdot (the mass term has no Cartesian image).
        let p_cart = [GM, THRUST / (m0 - MDOT * t)];
        let h_cart = LaunchSingularFree.hamiltonian(*t, yc, &p_cart);
        let h_polar = PolarMass.hamiltonian(*t, yp, &[GM, THRUST, MDOT]);
        let mass_term = yp[9] * MDOT;
        largest_mass_term = largest_mass_term.max(mass_term.abs());
        let h_scale = h_cart.abs().max(h_polar.abs());
        worst[2] = worst[2].max((h_cart - (h_polar + mass_term)).abs() / h_scale);
        // lam_theta = (r x mu + v x lambda) . n = -(B5) . n.
        let b5n: f64 = (0..3)
            .map(|i| LaunchSingularFree.function(b5[i], *t, yc, &p_cart) * normal[i])
            .sum();
        let (r, v) = (part(yc, 0), part(yc, 1));
        let (mu, lam) = (part(yc, 2), part(yc, 3));
        let scale =
            dot(cross(r, mu), cross(r, mu)).sqrt() + dot(cross(v, lam), cross(v, lam)).sqrt();
        worst[3] = worst[3].max((yp[6] + b5n).abs() / scale);
    }
    // lam_m(tf) = 0 on the Bryson-Ho arc, but not along it: the Hamiltonian
    // check must see the mass term somewhere to mean anything.
    assert!(
        largest_mass_term > 1e-2,
        "the mass term lam_m mdot ({largest_mass_term:e}) is too small to test"
    );
    worst
}

fn report_and_check(label: &str, worst: [f64; 4]) {
    println!(
        "{label}: largest relative difference states {:.2e}, costates {:.2e}, \
         H_cart - (H_polar + lam_m mdot) {:.2e}, lam_theta + (B5).n {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    for (what, w) in ["states", "costates", "Hamiltonian", "lam_theta vs (B5)"]
        .iter()
        .zip(worst)
    {
        assert!(w <= REL, "{label}: {what} differ by {w:e} (relative)");
    }
}

const IDENTITY: Rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[test]
fn cartesian_in_the_plane_z0_agrees_with_polar_mass() {
    for (label, y0) in [("Bryson-Ho costates", BRYSON_HO), ("generic", GENERIC)] {
        let worst = cartesian_vs_polar(&y0, &IDENTITY, pc::polar_to_planar);
        report_and_check(&format!("z = 0, {label}"), worst);
    }
}

#[test]
fn cartesian_in_an_inclined_plane_agrees_with_polar_mass() {
    let q = pc::orbit_plane(0.9, -2.1);
    for (label, y0) in [("Bryson-Ho costates", BRYSON_HO), ("generic", GENERIC)] {
        let worst = cartesian_vs_polar(&y0, &q, pc::polar_to_planar);
        report_and_check(&format!("inclined 0.9 rad, {label}"), worst);
    }
}

#[test]
fn costates_rotated_like_vectors_do_not_agree() {
    // The same comparison with mu = lam_r e_r + (lam_theta/r) e_theta: the
    // Cartesian arc then starts from other costates and departs.
    for q in [IDENTITY, pc::orbit_plane(0.9, -2.1)] {
        let worst = cartesian_vs_polar(&GENERIC, &q, pc::polar_to_planar_rotated_costates);
        println!(
            "wrong costate map: states {:.2e}, costates {:.2e}",
            worst[0], worst[1]
        );
        assert!(
            worst[0] > WRONG && worst[1] > WRONG,
            "a wrong costate map went unnoticed: {worst:?}"
        );
    }
}

/// de Veubeke data: `a` (thrust acceleration at departure) and `c` (jet
/// velocity) deliberately different, so that (4.3) with 1/a would fail.
const A: f64 = 0.12;
const C: f64 = 0.7;
/// Polar point `[r, theta, u_r, u_theta, mu, lam_r, lam_theta, lam_ur,
/// lam_utheta, lam_mu]`, slightly eccentric, mu = m0/m = 1.1 (already burning).
const VEUBEKE: [f64; 10] = [1.05, 0.3, 0.04, 0.99, 1.1, 0.9, 0.25, 0.45, 1.2, -0.8];

/// The polar arc stopped where `c ln mu = target`, mapped to orbital
/// variables; and the orbital arc propagated from the image of the start
/// to `target`. Returns (mapped polar, orbital, polar end point).
fn veubeke_pair(
    target: f64,
    map: fn(f64, &[f64]) -> (f64, Vec<f64>),
) -> (Vec<f64>, Vec<f64>, [f64; 10]) {
    let mut polar = Propagator::new(&PolarVeubeke, &[A, C, 1.0], options()).unwrap();
    let mut y = VEUBEKE;
    let mut events = [Event::new(move |_t, y: &[f64]| C * y[4].ln() - target).rising()];
    let out = polar
        .propagate(0.0, 100.0, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    let (phi_end, mapped) = map(out.t, &y);
    assert!(
        (phi_end - target).abs() < 1e-13,
        "event missed: {phi_end} vs {target}"
    );

    let (phi0, start) = map(0.0, &VEUBEKE);
    let mut orbital = Propagator::new(&OrbitalVeubeke, &[A, C], options()).unwrap();
    let mut z: [f64; 10] = start.try_into().unwrap();
    let out = orbital
        .propagate(phi0, target, &mut z, &mut [], &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);
    (mapped, z.to_vec(), y)
}

fn canonical(t: f64, y: &[f64]) -> (f64, Vec<f64>) {
    dv::polar_to_orbital(t, y, A, C, 1.0)
}

/// `Lambda_theta = +L` instead of `-L` (4.2): a sign slip in the map.
fn wrong_lambda_theta(t: f64, y: &[f64]) -> (f64, Vec<f64>) {
    let (phi, mut z) = dv::polar_to_orbital(t, y, A, C, 1.0);
    // z[6] = -L with L = A lam_B - B lam_A - lam_theta (1.5); flip it.
    z[6] = -z[6];
    (phi, z)
}

#[test]
fn polar_veubeke_in_t_agrees_with_orbital_veubeke_in_phi() {
    let phi0 = C * VEUBEKE[4].ln();
    let (mut worst_state, mut worst_costate, mut worst_m) = (0.0f64, 0.0f64, 0.0f64);
    for dphi in [0.02, 0.08, 0.15, 0.25] {
        let target = phi0 + dphi;
        let (mapped, orbital, end) = veubeke_pair(target, canonical);
        worst_state = worst_state.max(scalar_rel_diff(&mapped[..5], &orbital[..5]));
        worst_costate = worst_costate.max(scalar_rel_diff(&mapped[5..], &orbital[5..]));
        // (4.3) as derived: M = -mu lam_mu / c, evaluated on the orbital arc
        // against the polar lam_mu (which has no orbital image).
        let m = OrbitalVeubeke.hamiltonian(target, &orbital, &[A, C]);
        let m_polar = -end[4] * end[9] / C;
        worst_m = worst_m.max((m - m_polar).abs() / m_polar.abs());
    }
    println!(
        "de Veubeke: largest relative difference states {worst_state:.2e}, \
         costates {worst_costate:.2e}, M vs -mu lam_mu/c {worst_m:.2e}"
    );
    assert!(worst_state <= 1e-8, "states differ by {worst_state:e}");
    assert!(
        worst_costate <= 1e-8,
        "costates differ by {worst_costate:e}"
    );
    assert!(
        worst_m <= 1e-8,
        "M differs from -mu lam_mu/c by {worst_m:e}"
    );
}

#[test]
fn a_sign_slip_in_lambda_theta_does_not_agree() {
    let target = C * VEUBEKE[4].ln() + 0.15;
    let (mapped, orbital, _) = veubeke_pair(target, wrong_lambda_theta);
    let d = scalar_rel_diff(&mapped, &orbital);
    println!("de Veubeke with Lambda_theta = +L: relative difference {d:.2e}");
    assert!(d > WRONG, "a wrong Lambda_theta went unnoticed: {d:e}");
}

/// Slots of `polar_mass` with a Cartesian image (all but `m`, `lam_m`).
const POLAR_SLOTS: [usize; 8] = [0, 1, 2, 3, 5, 6, 7, 8];

/// Row-major matrix product of `a` (`n x k`) and `b` (`k x m`).
fn mul(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    a.iter()
        .map(|row| {
            (0..b[0].len())
                .map(|j| row.iter().zip(b).map(|(x, bk)| x * bk[j]).sum())
                .collect()
        })
        .collect()
}

/// `E(Q) T(y)`: the Jacobian of polar (8 slots) -> 3D Cartesian (12 slots)
/// in the plane rotated by `q`, row-major 12 x 8.
fn transformation_jacobian(y: &[f64; 10], q: &Rotation) -> Vec<Vec<f64>> {
    let t = pc::polar_to_planar_jacobian(&pc::without_mass(y));
    // The embedding is linear: column j of E T is embed(column j of T).
    let columns: Vec<[f64; 12]> = (0..8)
        .map(|j| pc::embed(&std::array::from_fn(|i| t[i][j]), q))
        .collect();
    (0..12)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// `Phi_cart(t1) E T(t0)` and `E T(ta) Phi_polar(t1)` (12 x 8) with `ta` = t1
/// (correct) or t0 (`wrong_end`). The full 12 x 12 Cartesian STM is used, so
/// the out-of-plane rows (zero for in-plane variations) are compared too.
fn stm_pair(y0: &[f64; 10], q: &Rotation, wrong_end: bool) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut polar = Propagator::new(&PolarMass, &[GM, THRUST, MDOT], options()).unwrap();
    let mut yp = *y0;
    let mut phi_p = vec![0.0; 100];
    polar
        .propagate_stm(0.0, TF, &mut yp, &mut phi_p, &mut [])
        .unwrap();
    let mut cart =
        Propagator::with_inputs(&LaunchSingularFree, &[GM, 0.0], accel(y0[4]), options()).unwrap();
    let mut yc = pc::embed(&pc::polar_to_planar(&pc::without_mass(y0)), q);
    let mut phi_c = vec![0.0; 144];
    cart.propagate_stm(0.0, TF, &mut yc, &mut phi_c, &mut [])
        .unwrap();
    // The mass is not perturbed (a(t) is fixed) and lam_m feeds back into
    // nothing, so the 8 x 8 block of the polar STM is the reduced system's.
    let pp: Vec<Vec<f64>> = POLAR_SLOTS
        .iter()
        .map(|&i| POLAR_SLOTS.iter().map(|&j| phi_p[j * 10 + i]).collect())
        .collect();
    let cc: Vec<Vec<f64>> = (0..12)
        .map(|i| (0..12).map(|j| phi_c[j * 12 + i]).collect())
        .collect();
    let t0 = transformation_jacobian(y0, q);
    let t1 = transformation_jacobian(if wrong_end { y0 } else { &yp }, q);
    (mul(&cc, &t0), mul(&t1, &pp))
}

/// Largest entry of `a - b` relative to the largest entry of `b`.
fn matrix_rel_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn state_transition_matrices_agree_through_the_jacobian_of_the_transformation() {
    let planes = [
        ("z = 0", IDENTITY),
        ("inclined", pc::orbit_plane(0.9, -2.1)),
    ];
    for (plane, q) in planes {
        for (label, y0) in [("Bryson-Ho costates", BRYSON_HO), ("generic", GENERIC)] {
            let (lhs, rhs) = stm_pair(&y0, &q, false);
            let d = matrix_rel_diff(&lhs, &rhs);
            println!(
                "STM, {plane}, {label}: Phi_cart E T(t0) - E T(t1) Phi_polar \
                 {d:.2e} of the largest entry"
            );
            assert!(d <= REL, "{plane}, {label}: STMs differ by {d:e}");
            let (lhs, rhs) = stm_pair(&y0, &q, true);
            let d = matrix_rel_diff(&lhs, &rhs);
            println!("STM, {plane}, {label}, T(t0) at both ends: {d:.2e}");
            assert!(
                d > WRONG,
                "{plane}, {label}: the wrong end went unnoticed: {d:e}"
            );
        }
    }
}

/// `Phi_orbital(Phi1, Phi0) dz0` against the image of the polar variations
/// at the surface `c ln mu = Phi1` (10 x 10, one column per polar direction).
///
/// `J` is the Jacobian of the map (1.1)-(1.8) at fixed `t` (central
/// differences). `mu` evolves on its own (`mu' = a mu^2/c`), so only a
/// variation of `mu0` moves the crossing time, by `dt = -dmu / mu'` (the
/// variation of a point on a moving end, cf. TN D-5117 (B12)): at the end the
/// image is `J(y1) (Phi_polar + f dt) + e_t dt` (`f` the polar rate, `e_t` the
/// orbital `t` slot). At the start the same variation moves `Phi0` by
/// `c dmu0 / mu0`; the orbital variation at fixed `Phi0` is
/// `dz0 = J(y0) dy0 - z'(Phi0) c dmu0 / mu0`. `surface = false` leaves out
/// both corrections (comparing at equal `t` instead of equal `Phi`), which
/// must fail in the `mu0` column.
fn veubeke_stm_pair(target: f64, surface: bool) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    use costate_runtime::variational::central_differences;
    let map_jacobian = |t: f64, y: &[f64; 10]| -> Vec<Vec<f64>> {
        let mut jac = vec![0.0; 100];
        central_differences(
            |x: &[f64], out: &mut [f64]| {
                out.copy_from_slice(&canonical(t, x).1);
                Ok::<(), ()>(())
            },
            y,
            10,
            1e-5,
            &mut jac,
        )
        .unwrap();
        (0..10)
            .map(|i| (0..10).map(|j| jac[j * 10 + i]).collect())
            .collect()
    };
    let mut polar = Propagator::new(&PolarVeubeke, &[A, C, 1.0], options()).unwrap();
    let mut y1 = VEUBEKE;
    let mut phi_p = vec![0.0; 100];
    let mut events = [Event::new(move |_t, z: &[f64]| C * z[4].ln() - target).rising()];
    let out = polar
        .propagate_stm(0.0, 100.0, &mut y1, &mut phi_p, &mut events)
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    let t1 = out.t;
    let mut f = [0.0; 10];
    polar.rhs(t1, &y1, &mut f);

    let (phi0, start) = canonical(0.0, &VEUBEKE);
    let mut orbital = Propagator::new(&OrbitalVeubeke, &[A, C], options()).unwrap();
    let mut z: [f64; 10] = start.try_into().unwrap();
    let mut phi_o = vec![0.0; 100];
    orbital
        .propagate_stm(phi0, target, &mut z, &mut phi_o, &mut [])
        .unwrap();

    let columns: Vec<usize> = (0..10).collect();
    let mut j0 = map_jacobian(0.0, &VEUBEKE);
    let j1 = map_jacobian(t1, &y1);
    let po: Vec<Vec<f64>> = (0..10)
        .map(|i| (0..10).map(|j| phi_o[j * 10 + i]).collect())
        .collect();
    if surface {
        let mut zdot = [0.0; 10];
        orbital.rhs(phi0, &canonical(0.0, &VEUBEKE).1, &mut zdot);
        for (row, zd) in j0.iter_mut().zip(zdot) {
            row[4] -= zd * C / VEUBEKE[4];
        }
    }
    let lhs = mul(&po, &j0);
    // Polar variations at the surface: Phi dy0 + f dt, dt = -(Phi dy0)_mu / mu'.
    let dt: Vec<f64> = columns.iter().map(|&j| -phi_p[j * 10 + 4] / f[4]).collect();
    let at_surface: Vec<Vec<f64>> = (0..10)
        .map(|i| {
            columns
                .iter()
                .zip(&dt)
                .map(|(&j, d)| phi_p[j * 10 + i] + if surface { f[i] * d } else { 0.0 })
                .collect()
        })
        .collect();
    let mut rhs = mul(&j1, &at_surface);
    if surface {
        for (x, d) in rhs[0].iter_mut().zip(&dt) {
            *x += d;
        }
    }
    (lhs, rhs)
}

#[test]
fn veubeke_state_transition_matrices_agree_across_the_change_of_independent_variable() {
    let target = C * VEUBEKE[4].ln() + 0.15;
    let (lhs, rhs) = veubeke_stm_pair(target, true);
    let d = matrix_rel_diff(&lhs, &rhs);
    println!("de Veubeke STM: Phi_orb dz0 vs J(y1) (Phi_polar + f dt) + e_t dt: {d:.2e}");
    assert!(d <= 1e-8, "de Veubeke STMs differ by {d:e}");
    let (lhs, rhs) = veubeke_stm_pair(target, false);
    let d = matrix_rel_diff(&lhs, &rhs);
    println!("de Veubeke STM at equal t instead of equal Phi: {d:.2e}");
    assert!(d > WRONG, "comparing at equal t went unnoticed: {d:e}");
}
