//! `orbital_veubeke` is derived from `polar_veubeke` by a declared
//! transformation; the hand-written model it replaced is kept as a fixture
//! (`costate_tests::fixtures::orbital_veubeke_hand`). The two must be the same
//! model: same layout, and equal right-hand side, Jacobian, parameter
//! Jacobian, Hamiltonian, controls and functions (with their gradients) at
//! sample points, to 1e-12 relative to the size of each quantity.

use costate_models::orbital::orbital_veubeke::OrbitalVeubeke;
use costate_runtime::check::{sample_points, Ranges};
use costate_runtime::Model;
use costate_tests::fixtures::orbital_veubeke_hand::OrbitalVeubekeHand;

const TOL: f64 = 1e-12;

fn assert_close(what: &str, a: &[f64], b: &[f64], at: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = a.iter().chain(b).fold(1.0_f64, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= TOL * scale,
            "{what}[{i}]: generated {x:e}, hand-written {y:e} (scale {scale:e}) at {at}"
        );
    }
}

#[test]
fn same_layout() {
    let (g, h) = (OrbitalVeubeke, OrbitalVeubekeHand);
    assert_eq!(g.independent(), h.independent());
    assert_eq!(g.order(), h.order());
    assert_eq!(g.param_order(), h.param_order());
    let names = |m: &dyn Model| m.functions().iter().map(|f| f.name).collect::<Vec<_>>();
    assert_eq!(names(&g), names(&h));
    let controls = |m: &dyn Model| m.controls().iter().map(|c| c.name).collect::<Vec<_>>();
    assert_eq!(controls(&g), controls(&h));
}

#[test]
fn generated_equals_hand_written() {
    let (g, h) = (OrbitalVeubeke, OrbitalVeubekeHand);
    let ranges = Ranges {
        independent: (0.0, 1.0),
        // t, theta, z, A, B, then the costates
        y: &[
            (0.0, 3.0),
            (-3.0, 3.0),
            (0.8, 1.2),
            (0.05, 0.3),
            (0.05, 0.3),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, 1.0),
        ],
        p: &[(0.05, 0.5), (0.5, 1.5)],
    };
    let n = g.dim();
    let np = g.n_params();
    let points = sample_points(&g, &ranges, 20, 0x7EA5_F0E1);
    assert_eq!(points.len(), 20);
    for pt in &points {
        let (t, y, p) = (pt.t, &pt.y[..], &pt.p[..]);
        let at = &pt.label;
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        g.rhs(t, y, p, &mut a);
        h.rhs(t, y, p, &mut b);
        assert_close("rhs", &a, &b, at);
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
        g.jacobian(t, y, p, &mut a);
        h.jacobian(t, y, p, &mut b);
        assert_close("jacobian", &a, &b, at);
        let (mut a, mut b) = (vec![0.0; n * np], vec![0.0; n * np]);
        g.param_jacobian(t, y, p, &mut a);
        h.param_jacobian(t, y, p, &mut b);
        assert_close("param_jacobian", &a, &b, at);
        assert_close(
            "hamiltonian",
            &[g.hamiltonian(t, y, p)],
            &[h.hamiltonian(t, y, p)],
            at,
        );
        let (mut a, mut b) = (vec![0.0; g.n_controls()], vec![0.0; h.n_controls()]);
        g.control_values(t, y, p, &mut a);
        h.control_values(t, y, p, &mut b);
        assert_close("controls", &a, &b, at);
        for k in 0..g.functions().len() {
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            let da = g.function_gradient(k, t, y, p, &mut a);
            let db = h.function_gradient(k, t, y, p, &mut b);
            let name = g.functions()[k].name;
            assert_close(
                name,
                &[g.function(k, t, y, p)],
                &[h.function(k, t, y, p)],
                at,
            );
            assert_close(&format!("d {name} / d phi"), &[da], &[db], at);
            assert_close(&format!("gradient of {name}"), &a, &b, at);
        }
    }
}
