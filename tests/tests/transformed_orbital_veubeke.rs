//! `orbital_veubeke` is derived from `polar_veubeke` by a declared
//! transformation; the hand-written model it replaced is kept as a fixture
//! (`costate_tests::fixtures::orbital_veubeke_hand`). The two must be the same
//! model: same layout, and equal right-hand side, Jacobian, parameter
//! Jacobian, Hamiltonian, controls and functions (with their gradients) at
//! sample points, to 1e-12 relative to the size of each quantity.

use costate_models::orbital::orbital_veubeke::OrbitalVeubeke;
use costate_runtime::dual_check::{sample_points, Ranges};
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

/// The audit shows what the transformation derived, so that a reader can put
/// it beside the paper: the polar momenta in the new variables ((4.7)-(4.10)),
/// the Hamiltonian `(H + lam_t) / (dPhi/dt)` ((4.4)), and canonical equations
/// that read as (4.5).
#[test]
fn audit_shows_the_derivation_beside_the_paper() {
    let audit = OrbitalVeubeke::AUDIT;
    let derived = audit
        .split("Transformation of polar_veubeke (declared)")
        .nth(1)
        .expect("the audit has the transformation's section");
    let line = |name: &str| -> String {
        derived
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{name} = ")))
            .unwrap_or_else(|| panic!("no `{name} = ` in the derived section:\n{derived}"))
            .trim()
            .to_string()
    };
    // (4.1) and (1.1) as declared
    assert_eq!(line("independent phi"), "independent phi = c * ln(mu)");
    assert_eq!(line("z"), "z = 1 / (r * u_theta)");
    // (4.7), derived from the costate map
    assert_eq!(
        line("lam_ur"),
        "lam_ur = sin(theta) * lam_a - cos(theta) * lam_b"
    );
    // lam_mu enters only through p_Phi = -M ((4.3) with 1/c)
    assert_eq!(line("lam_mu"), "lam_mu = 0");
    for name in ["lam_r", "lam_theta", "lam_utheta"] {
        line(name);
    }
    // (4.4): M = (H0 + lam_t)/(a mu) + the steering terms, here (H + lam_t)/(a xi mu)
    let h = line("H'");
    assert!(h.contains("h0 + a * xi * mu * h1 + lam_t"), "{h}");
    assert!(
        h.ends_with("/ (mu * a)") || h.ends_with("/ (a * mu)"),
        "{h}"
    );
    // (4.5): dz/dPhi = -z cos psi / u_theta, dt/dPhi = exp(-Phi/c)/a
    let canonical = audit
        .split("Canonical equations")
        .nth(1)
        .expect("the canonical equations");
    let eq = |name: &str| -> String {
        canonical
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{name}' = ")))
            .unwrap_or_else(|| panic!("no {name}' in the audit"))
            .trim()
            .to_string()
    };
    // The equations are those of the declared (4.4), used because it agrees
    // with the derived Hamiltonian (the audit says so).
    assert_eq!(eq("z"), "z' = -(cos_psi*(z/u_theta))");
    assert!(
        audit.contains(
            "Declared Hamiltonian (used for the equations above): equal to the derived one"
        ),
        "{audit}"
    );
    assert_eq!(eq("t"), "t' = 1/(a*mu)");
    // time does not appear in M: lam_t is constant (4.13, open or fixed time)
    assert_eq!(eq("lam_t"), "lam_t' = 0");
}
