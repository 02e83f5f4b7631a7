//! The `veubeke-transfer` mission (de Veubeke 1966, model `polar_veubeke`):
//! burn-coast-burn from the circular orbit r = 1 to r = 1.5, a = 0.1, c = 0.5,
//! open time and angle, the coast by the closed-form `kepler_polar` flow.
//!
//! 1. It converges from the initial values (5.1)-(5.12) of the file's guesses
//!    of f(a), psi(a) (derived from the impulsive Hohmann transfer) to scaled
//!    residuals below 1e-10; the final orbit is circular at
//!    r = 1.5 (z = 1/sqrt(1.5), e = 0); the characteristic velocity is at least
//!    the impulsive Hohmann Delta v (no finite-thrust transfer does better) and
//!    within 0.5 % of it; the relight is near the apocenter.
//! 2. Along the solution the relight signal (1.18) is >= 0 on the burns and
//!    < 0 on the coast (so the switch times are the cutoff and the relight, not
//!    some other zero), and H = 0.
//! 3. The same transfer with the cutoff and the relight as **events** of the
//!    relight signal converges, from the solution perturbed by 1e-5, to the
//!    same figures (1e-10).
//! 4. The first integral (4.16), `z u_theta^2 (A lam_B - B lam_A) = a s exp(Phi/c)`,
//!    holds along both burns, evaluated through the declared map
//!    (`costate_models::transform`) with `s = lambda - M` (4.14).
//! 5. The coast of the solution by the orbital transfer of variables
//!    (`costate_models::coast`) equals the shot's coast (the `kepler_polar`
//!    flow, itself equal to the integrated coast, item 7) to 1e-10, and the
//!    relight test (3.12)-(3.17) at its cutoff predicts the relight angle the
//!    shooting found (asymmetric relight, 1e-8).
//! 6. The same transfer in orbital parameters (`orbital_veubeke`, coast as the
//!    closed-form junction (3.12), (3.17)) converges from the mapped polar
//!    solution to the same figures and mapped costates (1e-8).
//! 7. The coast arc kind: the mapped coast equals the integrated one (1e-10),
//!    its Jacobian equals central differences, and at H = 0 it is the transfer
//!    of variables of section 3.
//! 8. Elliptic departure and elliptic arrival orbits converge from the same
//!    guesses; the start is on the departure orbit with the multipliers of
//!    (5.8)-(5.12) (lambda(a) = 1, relight signal and H zero).

use costate_models::missions;
use costate_models::registry::find;
use costate_models::transform::{self, ModelPoint};
use costate_runtime::shooting::{PartialsMode, Recorder};

const A: f64 = 0.1;
const C: f64 = 0.5;

fn relight(y: &[f64]) -> f64 {
    (y[7] * y[7] + y[8] * y[8]).sqrt() + y[4] * y[9] / C
}

#[test]
fn veubeke_transfer_converges_to_a_near_hohmann_two_burn_transfer() {
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    let o = &sol.outcome;
    assert!(o.converged, "{:?}\n{}", o.error, o.report);
    assert!(o.residual_norm < 1e-10, "{}", o.residual_norm);
    assert!(o.iterations <= 10, "{}", o.iterations);
    let f = |n: &str| o.figure(n).unwrap();
    assert!((f("z_f") - 1.0 / 1.5f64.sqrt()).abs() < 1e-10);
    assert!(f("e_f").abs() < 1e-10);
    // Impulsive Hohmann 1 -> 1.5 (GM = 1): the lower bound of any transfer.
    let hohmann = ((2.0 * 1.5 / 2.5f64).sqrt() - 1.0)
        + ((1.0 / 1.5f64).sqrt() - (2.0 / (1.5 * 2.5f64)).sqrt());
    let phi = f("phi_total");
    println!("phi_total = {phi:.10}, Hohmann {hohmann:.10}");
    assert!(phi > hohmann && phi < 1.005 * hohmann, "{phi} vs {hohmann}");
    assert!((phi - C * f("mu_f").ln()).abs() < 1e-14);
    assert!(f("phi_cutoff") > 0.0 && f("phi_cutoff") < phi);
    assert_eq!(
        f("phi_cutoff"),
        f("phi_relight"),
        "Phi is constant on the coast"
    );
    let rel = f("theta_relight");
    assert!(
        (rel - std::f64::consts::PI).abs() < 0.5,
        "relight at theta = {rel}"
    );
    assert!(f("theta_cutoff") < rel && rel < f("theta_f"));
    assert!(f("relight_f").abs() < 1e-10 && f("hamiltonian_f").abs() < 1e-10);

    // 2. the switching structure along the solution
    let plan = m.mission.plan().unwrap();
    let sys = plan.system(PartialsMode::Integrated);
    let mut rec = Recorder::new(4);
    sys.problem.shoot_observed(&sol.z, false, &mut rec).unwrap();
    let (pm, om) = (
        find("polar_veubeke").unwrap(),
        find("orbital_veubeke").unwrap(),
    );
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    p[pm.param_slot("xi").unwrap()] = 1.0;
    let (mut burns, mut coast, mut worst_4_16) = (0, 0, 0.0f64);
    let (t1, t2) = (f("t_cutoff"), f("t_relight"));
    for s in &rec.samples {
        let g = relight(&s.y);
        let interior = s.t > t1 + 1e-3 && s.t < t2 - 1e-3;
        match s.arc {
            1 => {
                coast += 1;
                assert!(g < 1e-12, "coasting needs (1.18) <= 0: {g} at t = {}", s.t);
                if interior {
                    assert!(g < 0.0, "{g} at t = {}", s.t);
                }
            }
            _ => {
                burns += 1;
                assert!(
                    g > -1e-10,
                    "thrusting needs (1.18) >= 0: {g} at t = {}",
                    s.t
                );
                // 4. (4.16) through the map
                let x = ModelPoint {
                    t: s.t,
                    y: s.y.clone(),
                    p: p.clone(),
                };
                let o = transform::map(pm, om, &x).unwrap();
                let (phi, y) = (o.t, &o.y);
                let (th, z, ca, cb, lt, la, lb) = (y[1], y[2], y[3], y[4], y[5], y[8], y[9]);
                assert!(lt.abs() < 1e-9, "open time: lam_t = -H = 0, got {lt}");
                let u = z + ca * th.cos() + cb * th.sin();
                let lam = (s.y[7] * s.y[7] + s.y[8] * s.y[8]).sqrt();
                let s_416 = lam - om.hamiltonian(o.t, &o.y, &o.p); // (4.14)
                let lhs = z * u * u * (ca * lb - cb * la);
                let rhs = A * s_416 * (phi / C).exp();
                worst_4_16 = worst_4_16.max((lhs - rhs).abs());
            }
        }
    }
    println!("(4.16) along the burns: max |lhs - rhs| = {worst_4_16:.1e}");
    assert!(burns > 10 && coast > 10);
    assert!(worst_4_16 < 1e-9, "{worst_4_16}");
}

#[test]
fn the_event_form_converges_to_the_same_transfer() {
    let m = missions::load("veubeke-transfer").unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged);
    let text = missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "veubeke-transfer")
        .unwrap()
        .1;
    let signal = "sqrt(lam_ur^2 + lam_utheta^2) + mu*lam_mu/c";
    let mut events = String::new();
    for line in text.lines() {
        let l = line.trim_start();
        // Event ends need the integrated coast.
        if l.starts_with("flow = ") {
            continue;
        }
        if l.starts_with("{ name = \"t1\"")
            || l.starts_with("{ name = \"t2\"")
            || l.starts_with("{ name = \"cutoff\"")
            || l.starts_with("{ name = \"relight\"")
        {
            continue;
        }
        let line = match l {
            "end = { at = \"t1\" }" => {
                format!("end = {{ event = \"{signal}\", direction = \"falling\", max = \"100\" }}")
            }
            "end = { at = \"t2\" }" => {
                format!("end = {{ event = \"{signal}\", direction = \"rising\", max = \"100\" }}")
            }
            _ => line.to_string(),
        };
        events.push_str(&line);
        events.push('\n');
    }
    let mut ev = missions::Mission::from_toml("events.toml", &events).unwrap();
    let start: Vec<(String, f64)> = o
        .unknowns
        .iter()
        .map(|(n, v)| (n.clone(), v * (1.0 + 1e-5) + 1e-7))
        .collect();
    ev.warm_start(&start).unwrap();
    let (e, _) = ev.solve().unwrap();
    assert!(e.converged, "{:?}\n{}", e.error, e.report);
    assert!(e.residual_norm < 1e-10);
    for name in [
        "phi_total",
        "phi_cutoff",
        "theta_cutoff",
        "t_relight",
        "theta_f",
        "tf",
    ] {
        let (a, b) = (o.figure(name).unwrap(), e.figure(name).unwrap());
        assert!((a - b).abs() < 1e-10, "{name}: {a} vs {b}");
    }
}

#[test]
fn the_coast_is_a_transfer_of_variables() {
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    let o = &sol.outcome;
    let plan = m.mission.plan().unwrap();
    let sys = plan.system(PartialsMode::Integrated);
    let traj = sys.problem.shoot(&sol.z, false).unwrap();
    let pm = find("polar_veubeke").unwrap();
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    // the boundaries: end of burn1 (cutoff) and end of the coast (relight)
    let cut = &traj.arcs[0].end;
    let rel = &traj.arcs[1].end;
    let yc: [f64; 10] = cut.y.as_slice().try_into().unwrap();
    let yr: [f64; 10] = rel.y.as_slice().try_into().unwrap();
    let h = pm.hamiltonian(cut.t, &yc, &p);
    let (t2, y2) = costate_models::coast::coast_to(cut.t, &yc, h, yr[1]).unwrap();
    let mut worst = ((t2 - rel.t) / rel.t).abs();
    for (a, b) in y2.iter().zip(&yr) {
        worst = worst.max((a - b).abs() / (1.0 + b.abs()));
    }
    println!("coast by transfer of variables vs the shot's coast: {worst:.1e}");
    assert!(worst < 1e-10, "{worst:e}");
    let (kind, sigma, th_r) = costate_models::coast::relight_angle(&yc).unwrap();
    // the figure is the angle travelled from the departure
    let th_sol = o.figure("theta_relight").unwrap() + o.figure("theta_departure").unwrap();
    println!("relight {kind:?}, sigma = {sigma}, theta_r = {th_r} (solution {th_sol})");
    // (3.12)-(3.17) at the cutoff predict the relight the shooting found.
    assert_eq!(kind, costate_models::coast::Relight::Asymmetric);
    assert!((th_r - th_sol).abs() < 1e-8, "{th_r} vs {th_sol}");
}

/// Item 6 of the module documentation. The same transfer in orbital parameters: `orbital_veubeke` burns in Phi,
/// the coast as the closed-form junction (3.12), (3.17) with Kepler's time
/// (fixture `veubeke-transfer-orbital.toml`), started from the polar solution's
/// departure point mapped through the declared transformation (costates scaled
/// to the fixture's `M(Phi_f) = 1`) and perturbed by 1e-4: it converges to the
/// polar solution, figures and mapped costates to 1e-8.
#[test]
fn the_orbital_parameter_form_converges_to_the_polar_solution() {
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    let o = &sol.outcome;
    let plan = m.mission.plan().unwrap();
    let traj = plan
        .system(PartialsMode::Integrated)
        .problem
        .shoot(&sol.z, false)
        .unwrap();
    let (pm, om) = (
        find("polar_veubeke").unwrap(),
        find("orbital_veubeke").unwrap(),
    );
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    p[pm.param_slot("xi").unwrap()] = 1.0;
    let start = &traj.arcs[0].start;
    // The fixture departs at theta = 0; the problem is invariant under
    // rotation, which leaves the polar multipliers unchanged.
    let mut y0 = start.y.clone();
    y0[1] -= o.figure("theta_departure").unwrap();
    let x = ModelPoint {
        t: start.t,
        y: y0,
        p,
    };
    let img = transform::map(pm, om, &x).unwrap();
    // the mission's scaling is lambda(a) = 1 (5.9); the fixture's is M(Phi_f) =
    // -mu lam_mu / c = 1 at the end
    let end = traj.last();
    let scale = C / (-end.y[4] * end.y[9]);
    let names = ["lam_t0", "cap_lam_theta0", "lam_z0", "lam_a0", "lam_b0"];
    let mapped: Vec<f64> = (5..10).map(|i| img.y[i] * scale).collect();
    let mut guess: Vec<(String, f64)> = names
        .iter()
        .zip(&mapped)
        .map(|(n, v)| (n.to_string(), v * (1.0 + 1e-4) + 1e-6))
        .collect();
    guess.push((
        "phi_c".into(),
        o.figure("phi_cutoff").unwrap() * (1.0 + 1e-4),
    ));
    guess.push((
        "phi_f".into(),
        o.figure("phi_total").unwrap() * (1.0 - 1e-4),
    ));
    let mut orb = missions::Mission::from_toml(
        "veubeke-transfer-orbital.toml",
        include_str!("veubeke-transfer-orbital.toml"),
    )
    .unwrap();
    orb.warm_start(&guess).unwrap();
    let (r, _) = orb.solve().unwrap();
    assert!(r.converged, "{:?}\n{}", r.error, r.report);
    assert!(r.residual_norm < 1e-10);
    for (a, b) in [
        ("phi_total", "phi_total"),
        ("phi_cutoff", "phi_cutoff"),
        ("theta_cutoff", "theta_cutoff"),
        ("theta_f", "theta_f"),
        ("tf", "tf"),
    ] {
        let (u, v) = (o.figure(a).unwrap(), r.figure(b).unwrap());
        println!("{a}: polar {u:.12}, orbital {v:.12}");
        assert!((u - v).abs() < 1e-8 * (1.0 + u.abs()), "{a}: {u} vs {v}");
    }
    for (n, v) in names.iter().zip(&mapped) {
        let u = r.unknowns.iter().find(|(k, _)| k == n).unwrap().1;
        assert!((u - v).abs() < 1e-8, "{n}: orbital {u} vs mapped polar {v}");
    }
}

/// The finite-thrust loss shrinks as the thrust grows: `phi_total` decreases
/// with `a` towards the impulsive Hohmann value, and the solve converges from
/// the same (Hohmann-derived) guesses for these settings.
#[test]
fn the_gravity_loss_decreases_with_the_thrust() {
    let hohmann = ((2.0 * 1.5 / 2.5f64).sqrt() - 1.0)
        + ((1.0 / 1.5f64).sqrt() - (2.0 / (1.5 * 2.5f64)).sqrt());
    let mut last = f64::INFINITY;
    for a in [0.05, 0.1, 0.3] {
        let mut m = missions::load("veubeke-transfer").unwrap();
        m.set("a", a).unwrap();
        let (o, _) = m.solve().unwrap();
        assert!(o.converged, "a = {a}: {:?}", o.error);
        let phi = o.figure("phi_total").unwrap();
        assert!(
            phi < last && phi > hohmann,
            "a = {a}: {phi} (previous {last})"
        );
        last = phi;
    }
    assert!(last - hohmann < 1e-4, "{last} vs {hohmann}");
}

/// The shipped mission with its coast integrated instead of mapped.
fn integrated_coast_mission() -> missions::Mission {
    let text = missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "veubeke-transfer")
        .unwrap()
        .1;
    assert!(text.contains("flow = \"kepler_polar\""));
    let integrated: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("flow = "))
        .map(|l| format!("{l}\n"))
        .collect();
    missions::Mission::from_toml("integrated.toml", &integrated).unwrap()
}

/// The coast arc kind (`flow = "kepler_polar"`): shot from the solution's
/// unknowns, the mapped coast ends where the integrated one does (1e-10,
/// relative), with the same boundary sensitivities (1e-7: the integrated ones
/// carry the integrator's error), and both solves give the same transfer.
#[test]
fn the_coast_arc_kind_equals_the_integrated_coast() {
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    assert!(sol.outcome.converged);
    let integ = integrated_coast_mission();
    let (pf, pi) = (m.mission.plan().unwrap(), integ.mission.plan().unwrap());
    let (sf, si) = (
        pf.system(PartialsMode::Integrated),
        pi.system(PartialsMode::Integrated),
    );
    let tf = sf.problem.shoot(&sol.z, true).unwrap();
    let ti = si.problem.shoot(&sol.z, true).unwrap();
    assert_eq!(tf.arcs[1].steps, 0, "the mapped coast takes no step");
    assert!(ti.arcs[1].steps > 10);
    let (ef, ei) = (&tf.arcs[1].end, &ti.arcs[1].end);
    let mut worst = 0.0f64;
    for (a, b) in ef.y.iter().zip(&ei.y) {
        worst = worst.max((a - b).abs() / (1.0 + b.abs()));
    }
    println!("mapped vs integrated coast end: {worst:.1e}");
    assert!(worst < 1e-10, "{worst:e}");
    let mut worst_d = 0.0f64;
    for (a, b) in ef.dy.iter().zip(&ei.dy) {
        worst_d = worst_d.max((a - b).abs() / (1.0 + b.abs()));
    }
    println!("mapped vs integrated coast sensitivities: {worst_d:.1e}");
    assert!(worst_d < 1e-7, "{worst_d:e}");
    let (o, _) = integ.solve().unwrap();
    assert!(o.converged);
    for name in ["phi_total", "theta_relight", "tf"] {
        let (a, b) = (sol.outcome.figure(name).unwrap(), o.figure(name).unwrap());
        assert!((a - b).abs() < 1e-9, "{name}: mapped {a} vs integrated {b}");
    }
}

/// A coast point off the optimum (H != 0, where the section-3 constants do
/// not hold but the adjoint map does): the `kepler_polar` map equals the
/// integrated `polar_veubeke` coast (1e-10), and its Jacobian equals central
/// differences of the map (1e-7; the differences themselves are good to
/// about 6e-9 on the long coast, their truncation and rounding balanced).
#[test]
fn the_closed_form_coast_is_exact_and_its_partials_are_central_differences() {
    let pm = find("polar_veubeke").unwrap();
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    // an ellipse (e = 0.2) part of a revolution, and one of e = 0.72 over
    // more than one, with costates that make H != 0
    let cases = [
        ([1.05, 0.9, 0.08, 1.02, 1.2, 2.1, 0.3, -0.4, 2.5, -1.3], 3.1),
        (
            [1.0, -0.4, 0.3, 1.25, 1.0, 0.7, -0.2, 0.9, -1.1, -0.6],
            40.0,
        ),
    ];
    for (y0, tau) in cases {
        check_kepler_polar(&p, y0, tau);
    }
}

fn check_kepler_polar(p: &[f64], y0: [f64; 10], tau: f64) {
    use costate_models::kepler_flow::KEPLER_POLAR;
    use costate_runtime::integrate::Options;
    use costate_runtime::shooting::{Arc, End, Problem};
    let pm = find("polar_veubeke").unwrap();
    let p = p.to_vec();
    let h = pm.hamiltonian(0.0, &y0, &p);
    assert!(h.abs() > 1e-2, "{h}");
    let mut y1 = [0.0; 10];
    let mut jac = [0.0; 100];
    KEPLER_POLAR
        .map_polar(&y0, tau, &mut y1, Some(&mut jac))
        .unwrap();
    let init: costate_runtime::shooting::InitialState<'_> =
        Box::new(move |_z: &[f64], y: &mut [f64], _d: Option<&mut [f64]>| y.copy_from_slice(&y0));
    let prob = Problem::single(
        0.0,
        init,
        Arc::new(pm, p.clone(), End::At(tau)),
        0,
        Options::new(1e-13, 1e-13),
    );
    let traj = prob.shoot(&[], false).unwrap();
    let yi = &traj.last().y;
    let mut worst = 0.0f64;
    for (a, b) in y1.iter().zip(yi) {
        worst = worst.max((a - b).abs() / (1.0 + b.abs()));
    }
    println!("kepler_polar vs integrated, H = {h:.3}, tau = {tau}: {worst:.1e}");
    assert!(worst < 1e-10, "{worst:e}");
    // Fourth-order central differences: the long coast's Jacobian has
    // entries of a few hundred, whose second-order truncation and rounding
    // would otherwise hide a wrong partial.
    let mut worst_j = 0.0f64;
    for k in 0..10 {
        let step = 3e-5 * (1.0 + y0[k].abs());
        let at = |d: f64| {
            let mut y = y0;
            y[k] += d;
            let mut o = [0.0; 10];
            KEPLER_POLAR.map_polar(&y, tau, &mut o, None).unwrap();
            o
        };
        let (p2, p1, m1, m2) = (at(2.0 * step), at(step), at(-step), at(-2.0 * step));
        for i in 0..10 {
            let fd = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * step);
            worst_j = worst_j.max((fd - jac[i * 10 + k]).abs() / (1.0 + fd.abs()));
        }
    }
    println!("kepler_polar Jacobian vs central differences: {worst_j:.1e}");
    assert!(worst_j < 1e-7, "{worst_j:e}");
}

/// At H = 0 (the solution's cutoff) the adjoint map is de Veubeke's transfer
/// of variables: the section-3 constants z, A, B, lam_z, lam_A, lam_B carried
/// to the relight angle (`costate_models::coast::coast_to`) give the same
/// point (1e-10); an orbit the closed form does not cover is an error, not a
/// panic.
#[test]
fn the_closed_form_coast_at_h_zero_is_the_transfer_of_variables() {
    use costate_models::kepler_flow::KEPLER_POLAR;
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    let plan = m.mission.plan().unwrap();
    let traj = plan
        .system(PartialsMode::Integrated)
        .problem
        .shoot(&sol.z, false)
        .unwrap();
    let pm = find("polar_veubeke").unwrap();
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    let cut = &traj.arcs[0].end;
    let yc: [f64; 10] = cut.y.as_slice().try_into().unwrap();
    let h = pm.hamiltonian(cut.t, &yc, &p);
    for theta2 in [yc[1] + 0.5, yc[1] + 2.0, yc[1] + 2.5227] {
        let (t2, y2) = costate_models::coast::coast_to(cut.t, &yc, h, theta2).unwrap();
        let mut y1 = [0.0; 10];
        KEPLER_POLAR
            .map_polar(&yc, t2 - cut.t, &mut y1, None)
            .unwrap();
        let mut worst = 0.0f64;
        for (a, b) in y1.iter().zip(&y2) {
            worst = worst.max((a - b).abs() / (1.0 + b.abs()));
        }
        assert!(worst < 1e-10, "theta2 = {theta2}: {worst:e}");
    }
    let mut out = [0.0; 10];
    let mut escape = yc;
    escape[3] = 2.0; // u_theta above escape speed
    let e = KEPLER_POLAR.map_polar(&escape, 1.0, &mut out, None);
    assert!(e.is_err_and(|m| m.contains("ellipses only")));
}

/// The departure point of a solve and its Hamiltonian.
fn departure(m: &missions::Mission, z: &[f64]) -> (Vec<f64>, f64) {
    let plan = m.mission.plan().unwrap();
    let traj = plan
        .system(PartialsMode::Integrated)
        .problem
        .shoot(z, false)
        .unwrap();
    let pm = find("polar_veubeke").unwrap();
    let mut p = vec![0.0; pm.n_params()];
    let setting = |n: &str| m.parameters().iter().find(|q| q.name == n).unwrap().value;
    p[pm.param_slot("a").unwrap()] = setting("a");
    p[pm.param_slot("c").unwrap()] = setting("c");
    p[pm.param_slot("xi").unwrap()] = 1.0;
    let y = traj.arcs[0].start.y.clone();
    let h = pm.hamiltonian(0.0, &y, &p);
    (y, h)
}

/// Item 8: from an elliptic departure orbit (apocenter 1.2, pericenter 1)
/// to the circular r = 1.5, and from the circular r = 1 to an arrival of
/// z = 1/sqrt(1.5), e = 0.1 (the final cutoff then a target): both converge
/// from the file's guesses to scaled residuals below 1e-10 with the arrival
/// orbit reached, the departure on its orbit at the solved true anomaly, and
/// the section-5 multipliers: lambda(a) = 1 (5.9), psi(a) = psi_a, the relight
/// signal and H zero at departure.
#[test]
fn elliptic_departure_and_arrival_converge_from_the_section_5_initial_values() {
    for (alpha, beta, ef) in [(1.2, 1.0, 0.0), (1.0, 1.0, 0.1), (1.1, 1.0, 0.1)] {
        let mut m = missions::load("veubeke-transfer").unwrap();
        m.set("alpha", alpha).unwrap();
        m.set("beta", beta).unwrap();
        m.set("ef", ef).unwrap();
        let sol = m.solve_full().unwrap();
        let o = &sol.outcome;
        let case = format!("alpha = {alpha}, beta = {beta}, ef = {ef}");
        assert!(o.converged, "{case}: {:?}\n{}", o.error, o.report);
        assert!(o.residual_norm < 1e-10, "{case}: {}", o.residual_norm);
        let f = |n: &str| o.figure(n).unwrap();
        println!(
            "{case}: phi_total = {:.10}, f(a) = {:.6}, psi(a) = {:.6}, {} iterations",
            f("phi_total"),
            f("theta_departure"),
            f("psi_departure"),
            o.iterations
        );
        assert!((f("z_f") - 1.0 / 1.5f64.sqrt()).abs() < 1e-10, "{case}");
        assert!((f("e_f") - ef).abs() < 1e-10, "{case}: {}", f("e_f"));
        assert!(f("relight_f").abs() < 1e-10, "{case}");
        let (y, h) = departure(&m, &sol.z);
        let (r, fa) = (y[0], y[1]);
        // on the departure orbit: r = p / (1 + e cos f) (5.1), (5.2)
        let (e0, p0) = (
            (alpha - beta) / (alpha + beta),
            2.0 * alpha * beta / (alpha + beta),
        );
        assert!(
            (r - p0 / (1.0 + e0 * fa.cos())).abs() < 1e-12,
            "{case}: r = {r}"
        );
        let lam = y[7].hypot(y[8]);
        assert!((lam - 1.0).abs() < 1e-12, "{case}: lambda(a) = {lam}");
        assert!((y[7].atan2(y[8]) - f("psi_departure")).abs() < 1e-12);
        assert!(
            (lam + y[4] * y[9] / C).abs() < 1e-12,
            "{case}: relight signal at departure"
        );
        assert!(h.abs() < 1e-10, "{case}: H(a) = {h}");
        // a faster or slower departure costs: the burn is not degenerate
        assert!(f("phi_cutoff") > 0.01 && f("phi_cutoff") < f("phi_total"));
    }
}

/// Mistakes in a flow arc or a `when` are reported errors naming the arc or
/// the target, never panics.
#[test]
fn flow_and_when_mistakes_are_clear_errors() {
    let text = missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "veubeke-transfer")
        .unwrap()
        .1;
    let err = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        let edited = text.replacen(from, to, 1);
        match missions::Mission::from_toml("edited.toml", &edited) {
            Ok(_) => panic!("`{to}` was accepted"),
            Err(e) => e.to_string(),
        }
    };
    let coast = "params = { a = \"a\", c = \"c\", xi = \"0\" }\nflow = \"kepler_polar\"";
    let e = err(
        coast,
        "params = { a = \"a\", c = \"c\", xi = \"0\" }\nflow = \"kepler\"",
    );
    assert!(
        e.contains("no registered flow `kepler`") && e.contains("arc coast"),
        "{e}"
    );
    let e = err(
        coast,
        "params = { a = \"a\", c = \"c\", xi = \"1\" }\nflow = \"kepler_polar\"",
    );
    assert!(e.contains("needs xi = 0") && e.contains("arc coast"), "{e}");
    let e = err(
        "flow = \"kepler_polar\"\nend = { at = \"t2\" }",
        "flow = \"kepler_polar\"\nend = { event = \"lam_ur\", max = \"100\" }",
    );
    assert!(e.contains("not on an event"), "{e}");
    let e = err("when = \"1e-12 - ef\" }", "when = \"1e-12 - nonsense\" }");
    assert!(e.contains("circular_a"), "{e}");
}

/// (5.13) on the circular departure orbit: the osculating true anomaly just
/// after the thrust starts is `tan f = tan(psi)/2`, with `f` of the sign of
/// `sin psi` (the paper prints the opposite sign rule; the mission file
/// documents it). Here `psi(a) < 0`, and the first burn, integrated for 1e-6
/// from the solution's departure, gives `-pi < f < 0`.
#[test]
fn the_true_anomaly_at_a_circular_departure_follows_5_13() {
    use costate_runtime::integrate::Options;
    use costate_runtime::shooting::{Arc, End, Problem};
    let m = missions::load("veubeke-transfer").unwrap();
    let sol = m.solve_full().unwrap();
    let (y0, _) = departure(&m, &sol.z);
    let psi = y0[7].atan2(y0[8]);
    assert!(psi < 0.0, "{psi}");
    let pm = find("polar_veubeke").unwrap();
    let mut p = vec![0.0; pm.n_params()];
    p[pm.param_slot("a").unwrap()] = A;
    p[pm.param_slot("c").unwrap()] = C;
    p[pm.param_slot("xi").unwrap()] = 1.0;
    let init: costate_runtime::shooting::InitialState<'_> =
        Box::new(move |_z: &[f64], y: &mut [f64], _d: Option<&mut [f64]>| y.copy_from_slice(&y0));
    let prob = Problem::single(
        0.0,
        init,
        Arc::new(pm, p, End::At(1e-6)),
        0,
        Options::new(1e-13, 1e-15),
    );
    let y: [f64; 10] = prob
        .shoot(&[], false)
        .unwrap()
        .last()
        .y
        .as_slice()
        .try_into()
        .unwrap();
    let o = costate_models::coast::Orbit::of(&y).unwrap();
    let f = y[1] - o.pericenter();
    let f =
        (f + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    let expected = psi.sin().atan2(2.0 * psi.cos());
    println!("f just after departure {f:.8}, (5.13) {expected:.8}, psi(a) = {psi:.8}");
    assert!(f < 0.0 && f > -std::f64::consts::PI);
    assert!((f - expected).abs() < 1e-4, "{f} vs {expected}");
}

/// "One or more burns" (item 5 of the issue): the same declaration with the
/// coast and the second burn removed (fixture `veubeke-one-burn.toml`) reaches
/// an orbit whose pericenter is on the departure circle from the section-5
/// initial values, with the arrival z, e and the final relight condition met,
/// at a characteristic velocity a little above the impulsive tangential burn's.
#[test]
fn a_single_burn_transfer_converges_from_the_section_5_initial_values() {
    let mut m = missions::Mission::from_toml(
        "veubeke-one-burn.toml",
        include_str!("veubeke-one-burn.toml"),
    )
    .unwrap();
    m.options.table = false;
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{:?}\n{}", o.error, o.report);
    assert!(o.residual_norm < 1e-10, "{}", o.residual_norm);
    let f = |n: &str| o.figure(n).unwrap();
    // apocenter 1.2, pericenter 1: p = 2 * 1.2 / 2.2, e = 0.2 / 2.2
    let p: f64 = 2.0 * 1.2 / 2.2;
    assert!((f("z_f") - 1.0 / p.sqrt()).abs() < 1e-10, "{}", f("z_f"));
    assert!((f("e_f") - 0.2 / 2.2).abs() < 1e-10, "{}", f("e_f"));
    assert!(f("relight_f").abs() < 1e-10, "{}", f("relight_f"));
    let impulsive = p.sqrt() - 1.0;
    let phi = f("phi_total");
    assert!(
        phi > impulsive && phi < 1.01 * impulsive,
        "phi_total {phi} against the impulsive {impulsive}"
    );
}
