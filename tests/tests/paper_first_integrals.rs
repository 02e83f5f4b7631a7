//! First integrals of the papers along trajectories of the generated models,
//! integrated with the runtime's DOP853 at tight tolerances: the Hamiltonian on
//! every autonomous arc (TN D-5117: `C = -H` under (16); TM X-67886: "H is a
//! constant of the motion"), the vector (B5) of TN D-5117 on the unconstrained
//! regular arc, and de Veubeke's (4.15) in the orbital formulation (whose M
//! depends on Phi explicitly, so M itself is not constant there: it grows as
//! s/c, (4.14) corrected).
//!
//! A drift larger than the integration error would mean the right-hand side is
//! not the canonical flow of the Hamiltonian the paper states.

use costate_models::registry;
use costate_runtime::integrate::{Dop853, Options};
use costate_runtime::Model;

fn model(name: &str) -> &'static dyn Model {
    registry::find(name).unwrap_or_else(|| panic!("{name} is not registered"))
}

/// `p` from named values, through the model's own slot map.
fn params(m: &dyn Model, named: &[(&str, &[f64])]) -> Vec<f64> {
    let mut p = vec![f64::NAN; m.n_params()];
    for (name, value) in named {
        let slot = m
            .param_slot(name)
            .unwrap_or_else(|| panic!("{}: no {name}", m.name()));
        p[slot..slot + value.len()].copy_from_slice(value);
    }
    assert!(
        p.iter().all(|x| x.is_finite()),
        "{}: every parameter given",
        m.name()
    );
    p
}

/// Integrate `m` from `t0` to `t1`; returns the final `y`.
fn flow(m: &dyn Model, p: &[f64], t0: f64, t1: f64, y0: &[f64]) -> Vec<f64> {
    let mut y = y0.to_vec();
    let mut sys = |t: f64, y: &[f64], dy: &mut [f64]| m.rhs(t, y, p, dy);
    let mut integrator = Dop853::new(Options::new(1e-13, 1e-15));
    let out = integrator
        .integrate_to(&mut sys, t0, t1, &mut y)
        .unwrap_or_else(|e| panic!("{}: integration failed: {e:?}", m.name()));
    assert_eq!(out.t, t1);
    y
}

fn function(m: &dyn Model, name: &str, t: f64, y: &[f64], p: &[f64]) -> f64 {
    let k = m
        .function_index(name)
        .unwrap_or_else(|| panic!("{}: no function {name}", m.name()));
    m.function(k, t, y, p)
}

fn assert_conserved(label: &str, before: f64, after: f64, scale: f64, tol: f64) {
    assert!(
        (after - before).abs() <= tol * scale,
        "{label}: {before:e} -> {after:e} (drift {:e}, allowed {:e})",
        after - before,
        tol * scale
    );
}

fn launch_y(with_f: bool) -> Vec<f64> {
    let mut y = vec![6578.0, 812.0, -240.0, -0.9, 7.62, 0.35];
    if with_f {
        let f = [0.35f64, 0.9, 0.2];
        let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        y.extend(f.iter().map(|x| x / n));
    }
    y.extend([1.3e-3, -2.1e-3, 0.4e-3, 0.31, 0.83, 0.12]);
    if with_f {
        y.extend([0.7, -1.9, 3.1]);
    }
    y
}

#[test]
fn launch_hamiltonian_is_constant_for_constant_thrust_acceleration() {
    let n = [0.2f64, -0.3, 0.93];
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let n = [n[0] / norm, n[1] / norm, n[2] / norm];
    for (name, with_f) in [
        ("launch_singular_planar", false),
        ("launch_regular_planar", true),
        ("launch_regular_free", true),
    ] {
        let m = model(name);
        let mut named: Vec<(&str, &[f64])> = vec![("gm", &[398600.4418]), ("a", &[0.0213])];
        if name.ends_with("planar") {
            named.push(("n", &n));
        }
        if with_f {
            named.push(("omega_max", &[0.0279]));
        }
        let p = params(m, &named);
        let y0 = launch_y(with_f);
        // 20 s: short enough that (f x sigma).n keeps its sign on the regular planar arc.
        let y1 = flow(m, &p, 100.0, 120.0, &y0);
        let (h0, h1) = (m.hamiltonian(100.0, &y0, &p), m.hamiltonian(120.0, &y1, &p));
        // The scale of H: its largest term, |mu.v|.
        let scale = 1.3e-3 * 0.9 + 2.1e-3 * 7.62 + 0.4e-3 * 0.35;
        assert_conserved(&format!("{name} H"), h0, h1, scale, 1e-10);
        assert!((y1[0] - y0[0]).abs() > 1.0, "{name}: the vehicle moved");
    }
}

#[test]
fn the_unconstrained_arcs_keep_the_b5_vector() {
    // Phase 3 (f integrated) and phase 4 (f = lambda-hat, f x sigma = 0).
    for (name, with_f) in [
        ("launch_regular_free", true),
        ("launch_singular_free", false),
    ] {
        let m = model(name);
        let mut named: Vec<(&str, &[f64])> = vec![("gm", &[398600.4418]), ("a", &[0.0213])];
        if with_f {
            named.push(("omega_max", &[0.0279]));
        }
        let p = params(m, &named);
        let y0 = launch_y(with_f);
        let y1 = flow(m, &p, 100.0, 160.0, &y0);
        for c in ["b5_x", "b5_y", "b5_z"] {
            let (s0, s1) = (
                function(m, c, 100.0, &y0, &p),
                function(m, c, 160.0, &y1, &p),
            );
            // lambda x v ~ 8, mu x r ~ 15: the scale of the terms of (B5).
            assert_conserved(&format!("{name} (B5) {c}"), s0, s1, 15.0, 1e-10);
        }
        let (h0, h1) = (m.hamiltonian(100.0, &y0, &p), m.hamiltonian(160.0, &y1, &p));
        assert_conserved(&format!("{name} H"), h0, h1, 0.02, 1e-10);
    }
}

#[test]
fn space_tug_hamiltonian_is_constant_on_burns_and_coasts() {
    let m = model("space_tug");
    let mut y0 = vec![-1.1, 7.4, 0.3, 6800.0, 900.0, -150.0, 2.35e4, 120.0];
    y0.extend([310.0, 830.0, -40.0, 0.9, -0.2, 0.05, 0.011, 2.5]);
    for u in [1.0, 0.0] {
        let p = params(
            m,
            &[
                ("gm", &[398600.4418]),
                ("c", &[4.4]),
                ("beta", &[25.0]),
                ("u", &[u]),
            ],
        );
        let y1 = flow(m, &p, 0.0, 200.0, &y0);
        let (h0, h1) = (m.hamiltonian(0.0, &y0, &p), m.hamiltonian(200.0, &y1, &p));
        assert_conserved(&format!("space_tug u={u} H"), h0, h1, 10.0, 1e-10);
        // m' = -beta u, tau' = 1 (B1c), (B1d): exact on any arc.
        assert!((y1[6] - (2.35e4 - 25.0 * u * 200.0)).abs() < 1e-8);
        assert!((y1[7] - 320.0).abs() < 1e-10);
    }
}

#[test]
fn polar_veubeke_hamiltonian_is_constant_powered_and_coasting() {
    let m = model("polar_veubeke");
    let y0 = [1.1, 0.4, 0.05, 0.97, 1.2, -0.3, 0.15, 0.6, 0.8, -0.45];
    for xi in [1.0, 0.0] {
        let p = params(m, &[("a", &[0.1]), ("c", &[0.6]), ("xi", &[xi])]);
        let y1 = flow(m, &p, 0.0, 3.0, &y0);
        let (h0, h1) = (m.hamiltonian(0.0, &y0, &p), m.hamiltonian(3.0, &y1, &p));
        assert_conserved(&format!("polar_veubeke xi={xi} H"), h0, h1, 1.0, 1e-11);
        assert!((y1[1] - y0[1]).abs() > 0.5, "the vehicle went round");
    }
}

#[test]
fn orbital_veubeke_keeps_4_15_and_m_grows_by_the_integral_of_s_over_c() {
    let m = model("orbital_veubeke");
    let p = params(m, &[("a", &[0.1]), ("c", &[0.6])]);
    let y0 = [0.0, 0.7, 0.95, 0.12, 0.05, 0.0, -0.2, -0.8, 0.6, 0.25];
    let (phi0, phi1) = (0.0, 0.3);
    let y1 = flow(m, &p, phi0, phi1, &y0);
    let (i0, i1) = (
        function(m, "polar_first_integral", phi0, &y0, &p),
        function(m, "polar_first_integral", phi1, &y1, &p),
    );
    assert_conserved("(4.15)", i0, i1, 1.0, 1e-11);
    // dM/dPhi = s/c (4.14, corrected): integrate M and s/c together by
    // appending a quadrature state.
    let k = m.function_index("s").unwrap();
    let dim = m.dim();
    let mut sys = |phi: f64, y: &[f64], dy: &mut [f64]| {
        m.rhs(phi, &y[..dim], &p, &mut dy[..dim]);
        dy[dim] = m.function(k, phi, &y[..dim], &p) / 0.6;
    };
    let mut y = y0.to_vec();
    y.push(0.0);
    Dop853::new(Options::new(1e-13, 1e-15))
        .integrate_to(&mut sys, phi0, phi1, &mut y)
        .unwrap();
    let growth = m.hamiltonian(phi1, &y[..dim], &p) - m.hamiltonian(phi0, &y0, &p);
    assert!(growth.abs() > 1e-3, "M changes along a powered arc");
    assert_conserved("M(Phi1) - M(Phi0) - int s/c", growth, y[dim], 1.0, 1e-11);
}
