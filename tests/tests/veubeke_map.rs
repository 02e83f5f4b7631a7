//! The declared de Veubeke map (`costate_models::transform`, used by `costate
//! map`): polar_veubeke <-> orbital_veubeke.
//!
//! 1. Round trips polar -> orbital -> polar and orbital -> polar -> orbital at
//!    20 random points each, to 1e-13 relative.
//! 2. The image agrees with the independent hand-written reference
//!    `costate_tests::de_veubeke::polar_to_orbital` (used by `equivalence.rs`),
//!    and the generated orbital Hamiltonian at the image is `M = -mu lam_mu / c`
//!    ((4.3) with 1/c) while `lam_t` is `-H` (1.8).
//! 3. A powered arc propagated in both forms agrees after mapping: orbital from
//!    `Phi0` to `Phi1`, mapped back, equals polar from `t0` to the orbital
//!    `t(Phi1)`, to 1e-10 relative; a plausible wrong map (the sign of
//!    `Lambda_theta`, (4.2)) is shown to fail the same comparison.
//! 4. Refusals: undeclared pairs, coasts (`xi = 0`), `z <= 0`, `u_theta <= 0`.

use costate_models::registry;
use costate_models::transform::{self, ModelPoint};
use costate_runtime::integrate::Options;
use costate_runtime::shooting::{Arc, End, Problem};
use costate_runtime::Model;
use costate_tests::de_veubeke as dv;
use costate_tests::model_point::{max_rel, rel};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn polar() -> &'static dyn Model {
    registry::find("polar_veubeke").expect("registered")
}
fn orbital() -> &'static dyn Model {
    registry::find("orbital_veubeke").expect("registered")
}

/// Polar params in the model's slots.
fn polar_params(a: f64, c: f64, xi: f64) -> Vec<f64> {
    let m = polar();
    let mut p = vec![0.0; m.n_params()];
    for (name, v) in [("a", a), ("c", c), ("xi", xi)] {
        p[m.param_slot(name).unwrap()] = v;
    }
    p
}

/// A random powered polar point near the orbits of the paper's examples.
fn random_polar(rng: &mut StdRng) -> ModelPoint {
    let y = vec![
        rng.random_range(0.8..1.6),   // r
        rng.random_range(-3.0..3.0),  // theta
        rng.random_range(-0.2..0.2),  // u_r
        rng.random_range(0.7..1.2),   // u_theta
        rng.random_range(1.0..2.0),   // mu
        rng.random_range(-1.0..1.0),  // lam_r
        rng.random_range(-0.5..0.5),  // lam_theta
        rng.random_range(-1.0..1.0),  // lam_ur
        rng.random_range(0.5..1.5),   // lam_utheta
        rng.random_range(-1.5..-0.5), // lam_mu
    ];
    ModelPoint {
        t: rng.random_range(0.0..3.0),
        y,
        p: polar_params(rng.random_range(0.05..0.5), rng.random_range(0.3..1.5), 1.0),
    }
}

#[test]
fn map_round_trip() {
    let mut rng = StdRng::seed_from_u64(8);
    let (pm, om) = (polar(), orbital());
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..20 {
        let x = random_polar(&mut rng);
        let o = transform::map(pm, om, &x).expect("a regular point maps");
        let back = transform::map(om, pm, &o).expect("its image maps back");
        worst.0 = worst.0.max(max_rel(&x, &back));
        // orbital -> polar -> orbital, starting from the image (a valid orbital point)
        let again = transform::map(pm, om, &back).unwrap();
        worst.1 = worst.1.max(max_rel(&o, &again));

        // 2. the independent hand reference and the Hamiltonian identities
        let (a, c) = (
            x.p[pm.param_slot("a").unwrap()],
            x.p[pm.param_slot("c").unwrap()],
        );
        let (phi, y_ref) = dv::polar_to_orbital(x.t, &x.y, a, c, 1.0);
        assert!(rel(phi, o.t) < 1e-14);
        for (u, v) in y_ref.iter().zip(&o.y) {
            assert!(rel(*u, *v) < 1e-14, "{u} vs {v}");
        }
        let m = om.hamiltonian(o.t, &o.y, &o.p);
        let (mu, lmu) = (x.y[4], x.y[9]);
        assert!(
            rel(m, -mu * lmu / c) < 1e-13,
            "M = {m}, -mu lam_mu/c = {}",
            -mu * lmu / c
        );
        assert!(rel(o.y[5], -pm.hamiltonian(x.t, &x.y, &x.p)) < 1e-14);
    }
    println!(
        "round trips: polar {:.1e}, orbital {:.1e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-13 && worst.1 < 1e-13, "{worst:?}");
}

fn propagate(model: &'static dyn Model, x: &ModelPoint, to: f64) -> ModelPoint {
    let y0 = x.y.clone();
    let initial = Box::new(move |_z: &[f64], y: &mut [f64], _d: Option<&mut [f64]>| {
        y.copy_from_slice(&y0);
    });
    let arc = Arc::new(model, x.p.clone(), End::At(to));
    let problem = Problem::single(x.t, initial, arc, 0, Options::new(1e-13, 1e-13));
    let traj = problem.shoot(&[], false).expect("the arc integrates");
    let end = traj.last();
    ModelPoint {
        t: end.t,
        y: end.y.clone(),
        p: x.p.clone(),
    }
}

#[test]
fn powered_arc_agrees_in_both_forms() {
    let (pm, om) = (polar(), orbital());
    // a = 0.1, c = 0.5 (the veubeke-transfer vehicle), a powered point near r = 1
    let x = ModelPoint {
        t: 0.0,
        y: vec![1.0, 0.0, 0.0, 1.0, 1.0, 0.3, 0.0, -0.42, 0.9, -0.5],
        p: polar_params(0.1, 0.5, 1.0),
    };
    let o0 = transform::map(pm, om, &x).unwrap();
    let phi1 = o0.t + 0.08;
    let o1 = propagate(om, &o0, phi1);
    let t1 = o1.y[0]; // the time is a state of the orbital form
    assert!(t1 > 0.5, "the arc is long enough to matter: t1 = {t1}");
    let from_orbital = transform::map(om, pm, &o1).unwrap();
    let polar1 = propagate(pm, &x, t1);
    let err = max_rel(&from_orbital, &polar1);
    println!("powered arc, polar vs orbital after mapping: {err:.1e}");
    assert!(err < 1e-10, "{err:e}");
    // c ln mu(t1) = Phi1 on the polar side
    assert!(rel(0.5 * polar1.y[4].ln(), phi1) < 1e-10);

    // A wrong map (Lambda_theta = +L instead of -L, (4.2)) fails the same check.
    let mut wrong = o0.clone();
    wrong.y[6] = -wrong.y[6] + 0.2;
    let w1 = propagate(om, &wrong, phi1);
    let w_back = transform::map(om, pm, &w1).unwrap();
    let w_polar = propagate(pm, &x, w1.y[0]);
    assert!(max_rel(&w_back, &w_polar) > 1e-6);
}

#[test]
fn refusals() {
    let (pm, om) = (polar(), orbital());
    let goddard = registry::find("goddard").expect("registered");
    let x = ModelPoint {
        t: 0.0,
        y: vec![1.0, 0.0, 0.0, 1.0, 1.0, 0.3, 0.0, -0.42, 0.9, -0.5],
        p: polar_params(0.1, 0.5, 1.0),
    };
    let e = transform::map(pm, goddard, &x).unwrap_err();
    assert!(e.contains("no declared transformation"), "{e}");
    let e = transform::map(pm, pm, &x).unwrap_err();
    assert!(e.contains("no declared transformation"), "{e}");

    let mut coast = x.clone();
    coast.p = polar_params(0.1, 0.5, 0.0);
    let e = transform::map(pm, om, &coast).unwrap_err();
    assert!(e.contains("xi = 0"), "{e}");

    let mut retro = x.clone();
    retro.y[3] = -1.0;
    let e = transform::map(pm, om, &retro).unwrap_err();
    assert!(e.contains("u_theta"), "{e}");

    let mut o = transform::map(pm, om, &x).unwrap();
    o.y[2] = 0.0; // z
    let e = transform::map(om, pm, &o).unwrap_err();
    assert!(e.contains("z = 0"), "{e}");
    o.y[2] = 1.0;
    o.y[3] = -1.5; // A: u_theta = z + A cos theta + B sin theta < 0 at theta = 0
    let e = transform::map(om, pm, &o).unwrap_err();
    assert!(e.contains("u_theta"), "{e}");
}

#[test]
fn coasts_by_transfer_of_variables_equal_integration() {
    use costate_models::coast;
    let pm = polar();
    let mut rng = StdRng::seed_from_u64(3);
    let mut worst = 0.0f64;
    for k in 0..6 {
        let mut x = random_polar(&mut rng);
        x.p = polar_params(0.1, 0.5, 0.0);
        // open time: lam_theta = A lam_B - B lam_A makes L = 0 (1.5), so H0 = 0 (1.10)
        let y: [f64; 10] = x.y.clone().try_into().unwrap();
        let o = coast::Orbit::of(&y).unwrap();
        x.y[6] = o.a * o.lam_b - o.b * o.lam_a;
        let h = pm.hamiltonian(x.t, &x.y, &x.p);
        assert!(h.abs() < 1e-13, "H = {h}");
        // up to two revolutions, so that Kepler's equation is unwrapped
        let span = 1.0 + 5.0 * k as f64;
        let end = propagate(pm, &x, x.t + span);
        let y0: [f64; 10] = x.y.clone().try_into().unwrap();
        let (t2, y2) = coast::coast_to(x.t, &y0, h, end.y[1]).unwrap();
        worst = worst.max(rel(t2, end.t));
        for (a, b) in y2.iter().zip(&end.y) {
            worst = worst.max(rel(*a, *b));
        }
    }
    println!("coast transfer of variables vs integration: {worst:.1e}");
    assert!(worst < 1e-10, "{worst:e}");
    // H != 0 (lambda_t != 0): the costates are not orbital constants; refused
    let mut x = random_polar(&mut rng);
    x.p = polar_params(0.1, 0.5, 0.0);
    let y: [f64; 10] = x.y.clone().try_into().unwrap();
    let h = pm.hamiltonian(x.t, &x.y, &x.p);
    assert!(h.abs() > 1e-6);
    let e = coast::coast_to(x.t, &y, h, y[1] + 1.0).unwrap_err();
    assert!(e.contains("open time"), "{e}");
}
