//! `orbital_veubeke_theta`, de Veubeke's theta form, derived from
//! `polar_veubeke` by a declared transformation:
//!
//! 1. its Hamiltonian is L of (1.12) with H1 of (1.11) at the optimal
//!    steering, its time equation is (1.13) and `lam_t` is constant (1.14);
//! 2. a powered arc propagated in the three forms (polar in t, orbital in Phi,
//!    theta form in theta) agrees after mapping, to 1e-10 relative, and so
//!    does a coast in the polar and theta forms (the theta form covers coasts).

use costate_models::registry;
use costate_models::transform::{self, ModelPoint};
use costate_runtime::dual_check::{sample_points, Ranges};
use costate_runtime::integrate::Options;
use costate_runtime::shooting::{Arc, End, Problem};
use costate_runtime::Model;
use costate_tests::model_point::{max_rel, rel};

fn model(name: &str) -> &'static dyn Model {
    registry::find(name).expect("registered")
}

#[test]
fn hamiltonian_is_l_of_1_12_and_time_follows_1_13() {
    let m = model("orbital_veubeke_theta");
    assert_eq!(
        m.order(),
        ["t", "z", "a_orb", "b_orb", "mu", "lam_t", "lam_z", "lam_a", "lam_b", "lam_mu"]
    );
    assert_eq!(m.param_order(), ["a", "c", "xi"]);
    let ranges = Ranges {
        independent: (-3.0, 3.0),
        y: &[
            (0.0, 3.0),
            (0.8, 1.2),
            (0.05, 0.3),
            (0.05, 0.3),
            (1.0, 2.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
        ],
        p: &[(0.05, 0.5), (0.5, 1.5), (0.0, 1.0)],
    };
    let mut dy = vec![0.0; m.dim()];
    for pt in sample_points(m, &ranges, 20, 0x1_12) {
        let (th, y, p) = (pt.t, &pt.y, &pt.p);
        let [_, z, ca, cb, mu, lt, lz, la, lb, lmu]: [f64; 10] = y.as_slice().try_into().unwrap();
        let (a, c, xi) = (p[0], p[1], p[2]);
        let (s, co) = th.sin_cos();
        let ut = z + ca * co + cb * s;
        // (1.11) at the optimal steering: sin psi, cos psi along (lam_ur, lam_utheta)
        let lur = la * s - lb * co;
        let lut = la * co + lb * s + z * (-lz + la * co + lb * s) / ut;
        let h1 = mu * lmu / c + (lur * lur + lut * lut).sqrt();
        // (1.12)
        let l = (lt + a * xi * mu * h1) / (z * ut * ut);
        let got = m.hamiltonian(th, y, p);
        assert!(
            rel(got, l) < 1e-12,
            "L = {got}, (1.12) = {l} at {}",
            pt.label
        );
        m.rhs(th, y, p, &mut dy);
        // (1.13) and (1.14)
        assert!(rel(dy[0], 1.0 / (z * ut * ut)) < 1e-12, "{}", pt.label);
        assert_eq!(dy[5], 0.0);
    }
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

fn polar_point(xi: f64) -> ModelPoint {
    let pm = model("polar_veubeke");
    let mut p = vec![0.0; pm.n_params()];
    for (name, v) in [("a", 0.1), ("c", 0.5), ("xi", xi)] {
        p[pm.param_slot(name).unwrap()] = v;
    }
    ModelPoint {
        t: 0.0,
        y: vec![1.0, 0.2, 0.01, 1.0, 1.0, 0.3, 0.0, -0.42, 0.9, -0.5],
        p,
    }
}

#[test]
fn a_powered_arc_agrees_in_the_three_forms() {
    let (pm, om, tm) = (
        model("polar_veubeke"),
        model("orbital_veubeke"),
        model("orbital_veubeke_theta"),
    );
    let x = polar_point(1.0);
    // Orbital form: Phi0 -> Phi1; its time state gives t1.
    let o0 = transform::map(pm, om, &x).unwrap();
    let o1 = propagate(om, &o0, o0.t + 0.08);
    let t1 = o1.y[0];
    assert!(t1 > 0.5, "the arc is long enough to matter: t1 = {t1}");
    let polar1 = propagate(pm, &x, t1);
    let from_orbital = transform::map(om, pm, &o1).unwrap();
    // Theta form: theta0 -> theta(t1) of the polar arc.
    let th0 = transform::map(pm, tm, &x).unwrap();
    assert_eq!(th0.t, 0.2);
    let th1 = propagate(tm, &th0, polar1.y[1]);
    let from_theta = transform::map(tm, pm, &th1).unwrap();
    let (e_orbital, e_theta) = (
        max_rel(&from_orbital, &polar1),
        max_rel(&from_theta, &polar1),
    );
    println!("powered arc vs polar after mapping: orbital {e_orbital:.1e}, theta {e_theta:.1e}");
    assert!(
        e_orbital < 1e-10 && e_theta < 1e-10,
        "{e_orbital:e} {e_theta:e}"
    );
}

#[test]
fn a_coast_agrees_in_the_polar_and_theta_forms() {
    let (pm, tm) = (model("polar_veubeke"), model("orbital_veubeke_theta"));
    let x = polar_point(0.0);
    // Phi is no independent variable on a coast ...
    let e = transform::map(pm, model("orbital_veubeke"), &x).unwrap_err();
    assert!(e.contains("xi"), "{e}");
    // ... theta is.
    let polar1 = propagate(pm, &x, 1.5);
    let th0 = transform::map(pm, tm, &x).unwrap();
    let th1 = propagate(tm, &th0, polar1.y[1]);
    let back = transform::map(tm, pm, &th1).unwrap();
    let e = max_rel(&back, &polar1);
    println!("coast vs polar after mapping: {e:.1e}");
    assert!(e < 1e-10, "{e:e}");
    // On a coast A, B and z are constants of the Kepler motion.
    for k in 1..4 {
        assert!(
            rel(th1.y[k], th0.y[k]) < 1e-12,
            "{k}: {} vs {}",
            th1.y[k],
            th0.y[k]
        );
    }
}

#[test]
fn polar_theta_polar_round_trips() {
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};
    let (pm, tm) = (model("polar_veubeke"), model("orbital_veubeke_theta"));
    let mut rng = StdRng::seed_from_u64(12);
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let mut x = polar_point(rng.random_range(0.0..1.0));
        x.t = rng.random_range(0.0..3.0);
        x.y = vec![
            rng.random_range(0.8..1.6),
            rng.random_range(-3.0..3.0),
            rng.random_range(-0.2..0.2),
            rng.random_range(0.7..1.2),
            rng.random_range(1.0..2.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-0.5..0.5),
            rng.random_range(-1.0..1.0),
            rng.random_range(0.5..1.5),
            rng.random_range(-1.5..-0.5),
        ];
        let image = transform::map(pm, tm, &x).unwrap();
        let back = transform::map(tm, pm, &image).unwrap();
        worst = worst.max(max_rel(&x, &back));
    }
    println!("polar -> theta -> polar: {worst:.1e}");
    assert!(worst < 1e-13, "{worst:e}");
}
