//! Singular and boundary arcs derived by the generator (`control u in a..b;`,
//! `constraint c = ...;`): the brackets against hand derivations, and the
//! Goddard and turnpike missions with the necessary conditions checked along
//! their solutions.

use costate_models::missions;
use costate_models::registry::find;
use costate_runtime::shooting::{PartialsMode, Recorder};
use costate_runtime::Model;

fn f(model: &dyn Model, name: &str, y: &[f64], p: &[f64]) -> f64 {
    let k = model
        .function_index(name)
        .unwrap_or_else(|| panic!("{} has no {name}", model.name()));
    model.function(k, 0.0, y, p)
}

/// Deterministic points in the Goddard model's sample box.
fn goddard_points() -> Vec<([f64; 6], [f64; 6])> {
    let mut out = Vec::new();
    for i in 0..6 {
        let s = i as f64 / 5.0;
        let y = [
            1.0 + 0.02 * s,
            0.01 + 0.08 * s,
            0.95 - 0.3 * s,
            1.2 - 0.5 * s,
            0.1 + 0.3 * s,
            0.02 + 0.1 * s,
        ];
        // cd, tmax, beta, b, vmax, u
        let p = [310.0, 3.5, 500.0, 2.0, 0.1, 0.3 + 0.1 * s];
        out.push((y, p));
    }
    out
}

#[test]
fn goddard_brackets_equal_the_hand_derivation() {
    let g = find("goddard").unwrap();
    for (y, p) in goddard_points() {
        let [r, v, m, lr, lv, lm] = y;
        let [cd, tmax, beta, b, _, _] = p;
        let d = cd * v * v * (-beta * (r - 1.0)).exp();
        let d_v = 2.0 * d / v;
        // H1 = dH/du = lam_v Tmax/m - lam_m b Tmax.
        let h1 = lv * tmax / m - lm * b * tmax;
        // {H1, H0} with H0 = lam_r v + lam_v (-D/m - 1/r^2): only dH1/dlam_v,
        // dH1/dlam_m and dH1/dm are nonzero, and dH0/dlam_m = 0.
        let h10 = -(tmax / m) * (lr - lv * d_v / m) + b * tmax * lv * d / (m * m);
        let (a, e) = (f(g, "h1", &y, &p), f(g, "h10", &y, &p));
        assert!((a - h1).abs() < 1e-12 * h1.abs().max(1.0), "h1 {a} vs {h1}");
        assert!(
            (e - h10).abs() < 1e-10 * h10.abs().max(1.0),
            "h10 {e} vs {h10}"
        );
    }
}

/// `{F, G}` from gradients: `sum dF/dx dG/dlam - dF/dlam dG/dx`.
fn bracket(df: &[f64], dg: &[f64]) -> f64 {
    let n = df.len() / 2;
    (0..n).map(|i| df[i] * dg[n + i] - df[n + i] * dg[i]).sum()
}

#[test]
fn goddard_second_brackets_are_the_derivatives_of_h10_along_h0_and_h1() {
    // Independent of the generator's bracket code: the gradient of the
    // generated h10 (its generated gradient) against the canonical gradients
    // of H0 and H1, read off the right-hand sides at u = 0 and u = 1
    // (rhs = (dH/dlam, -dH/dx)).
    let g = find("goddard").unwrap();
    let k10 = g.function_index("h10").unwrap();
    for (y, mut p) in goddard_points() {
        let mut dh10 = vec![0.0; 6];
        g.function_gradient(k10, 0.0, &y, &p, &mut dh10);
        let grad_h = |p: &[f64]| {
            let mut f = vec![0.0; 6];
            g.rhs(0.0, &y, p, &mut f);
            // dH/dx = -lam', dH/dlam = x'.
            vec![-f[3], -f[4], -f[5], f[0], f[1], f[2]]
        };
        p[5] = 0.0;
        let dh0 = grad_h(&p);
        p[5] = 1.0;
        let dh1: Vec<f64> = grad_h(&p).iter().zip(&dh0).map(|(a, b)| a - b).collect();
        let h100 = bracket(&dh10, &dh0);
        let h101 = bracket(&dh10, &dh1);
        let (a, b) = (f(g, "h100", &y, &p), f(g, "h101", &y, &p));
        assert!(
            (a - h100).abs() < 1e-8 * h100.abs().max(1.0),
            "h100 {a} vs {h100}"
        );
        assert!(
            (b - h101).abs() < 1e-8 * h101.abs().max(1.0),
            "h101 {b} vs {h101}"
        );
        assert_eq!(f(g, "glc", &y, &p), b);
        // The singular model's control law is -h100/h101.
        let s = find("goddard_singular").unwrap();
        let mut u = [0.0];
        s.control_values(0.0, &y, &p[..5], &mut u);
        assert!(
            (u[0] + a / b).abs() < 1e-12 * (a / b).abs().max(1.0),
            "u_s {} vs {}",
            u[0],
            -a / b
        );
    }
}

#[test]
fn goddard_boundary_control_keeps_v_constant() {
    let bm = find("goddard_boundary_vmax").unwrap();
    for (y, p) in goddard_points() {
        let mut dy = vec![0.0; 6];
        bm.rhs(0.0, &y, &p[..5], &mut dy);
        assert!(dy[1].abs() < 1e-12, "v' = {} on the boundary model", dy[1]);
    }
}

#[test]
fn turnpike_brackets_equal_the_hand_derivation() {
    let t = find("turnpike").unwrap();
    for (x, lx, lz) in [(0.3, -0.2, -1.0), (-0.7, 0.4, -0.6), (1.1, 0.0, -1.4)] {
        let y = [x, 0.2, lx, lz];
        let p = [0.5];
        assert_eq!(f(t, "h1", &y, &p), lx);
        assert!((f(t, "h10", &y, &p) - (-2.0 * lz * x)).abs() < 1e-15);
        assert_eq!(f(t, "h100", &y, &p), 0.0);
        assert!((f(t, "h101", &y, &p) - (-2.0 * lz)).abs() < 1e-15);
        let mut u = [1.0];
        find("turnpike_singular")
            .unwrap()
            .control_values(0.0, &y, &[], &mut u);
        assert_eq!(u[0], 0.0);
    }
}

#[test]
fn turnpike_matches_its_analytic_solution() {
    let m = missions::load("turnpike").unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{:?}", o.error);
    // u = -1 to t1 = 1, singular (x = 0) to t2 = 3/2, u = +1 to 2; cost 1/3 + 1/24.
    assert!((o.figure("t1").unwrap() - 1.0).abs() < 1e-10);
    assert!((o.figure("t2").unwrap() - 1.5).abs() < 1e-10);
    assert!((o.figure("cost").unwrap() - 0.375).abs() < 1e-10);
}

#[test]
fn goddard_converges_and_the_necessary_conditions_hold_along_the_solution() {
    let m = missions::load("goddard").unwrap();
    let sol = m.solve_full().unwrap();
    let o = &sol.outcome;
    assert!(o.converged, "{:?}\n{}", o.error, o.report);
    assert!(o.residual_norm < 1e-10);
    let (t1, t2, t3, tf) = (
        o.figure("t1").unwrap(),
        o.figure("t2").unwrap(),
        o.figure("t3").unwrap(),
        o.figure("tf").unwrap(),
    );
    assert!(
        0.0 < t1 && t1 < t2 && t2 < t3 && t3 < tf,
        "{t1} {t2} {t3} {tf}"
    );
    assert!((o.figure("m_tf").unwrap() - 0.6).abs() < 1e-10);
    assert!(
        o.figure("r_tf").unwrap() > 1.01,
        "{}",
        o.figure("r_tf").unwrap()
    );
    // H is constant (zero: free final time, autonomous) across all four arcs.
    assert!(o.figure("hamiltonian_drift").unwrap() < 1e-9);
    assert!(o.figure("hamiltonian").unwrap().abs() < 1e-9);

    let plan = m.mission.plan().unwrap();
    let sys = plan.system(PartialsMode::Integrated);
    let mut rec = Recorder::new(6);
    sys.problem.shoot_observed(&sol.z, false, &mut rec).unwrap();
    let bang = find("goddard").unwrap();
    let p = [310.0, 3.5, 500.0, 2.0, 0.1, 0.0];
    let (mut on_singular, mut on_boundary) = (0, 0);
    for s in &rec.samples {
        let h1 = f(bang, "h1", &s.y, &p);
        match s.arc {
            0 => assert!(
                h1 > -1e-9,
                "full thrust needs h1 >= 0, got {h1} at t = {}",
                s.t
            ),
            1 => {
                on_singular += 1;
                assert!(
                    h1.abs() < 1e-8,
                    "h1 = {h1} on the singular arc at t = {}",
                    s.t
                );
                assert!(f(bang, "h10", &s.y, &p).abs() < 1e-7);
                assert!(f(bang, "glc", &s.y, &p) >= 0.0, "Legendre-Clebsch");
                let mut u = [0.0];
                find("goddard_singular")
                    .unwrap()
                    .control_values(s.t, &s.y, &p[..5], &mut u);
                assert!(
                    (-1e-9..=1.0 + 1e-9).contains(&u[0]),
                    "u_s = {} within the bounds",
                    u[0]
                );
            }
            2 => {
                on_boundary += 1;
                assert!(
                    (s.y[1] - 0.1).abs() < 1e-9,
                    "v = {} on the boundary arc",
                    s.y[1]
                );
            }
            _ => assert!(h1 < 1e-9, "coasting needs h1 <= 0, got {h1}"),
        }
    }
    assert!(on_singular > 5 && on_boundary > 5);
}

#[test]
fn the_audit_shows_the_derived_brackets() {
    let a = find("goddard").unwrap().audit_text().unwrap();
    for f in ["h1", "h10", "h100", "h101", "glc", "constraint_vmax"] {
        assert!(a.contains(f), "{f} missing from the audit");
    }
    let s = find("goddard_singular").unwrap().audit_text().unwrap();
    assert!(s.contains("u ="), "the singular control law is printed");
}

#[test]
fn dubins_brackets_and_the_turn_straight_turn_path() {
    let d = find("dubins").unwrap();
    for (th, lx, ly, lt) in [(0.3, 0.8, 0.4, 0.2), (-1.2, -0.5, 1.1, -0.7)] {
        let y = [0.5, -0.2, th, lx, ly, lt];
        let p = [0.3];
        let (s, c) = (f64::sin(th), f64::cos(th));
        assert_eq!(f(d, "h1", &y, &p), lt);
        assert!((f(d, "h10", &y, &p) - (lx * s - ly * c)).abs() < 1e-15);
        assert_eq!(f(d, "h100", &y, &p), 0.0);
        assert!((f(d, "h101", &y, &p) - (lx * c + ly * s)).abs() < 1e-15);
    }
    let (o, _) = missions::load("dubins").unwrap().solve().unwrap();
    assert!(o.converged, "{:?}", o.error);
    // Inner tangent of the unit circles centred at (0, 1) and (4, 1): turn
    // by pi/6, 2 sqrt(3) straight, turn back by pi/6.
    let pi6 = std::f64::consts::FRAC_PI_6;
    let s = 2.0 * 3f64.sqrt();
    assert!((o.figure("t1").unwrap() - pi6).abs() < 1e-10);
    assert!((o.figure("t2").unwrap() - (pi6 + s)).abs() < 1e-10);
    assert!((o.figure("tf").unwrap() - (2.0 * pi6 + s)).abs() < 1e-10);
}
