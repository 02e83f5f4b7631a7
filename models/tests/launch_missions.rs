//! TN D-5117's sample missions on the mission layer (`models/missions/sun-synchronous.toml`,
//! `interplanetary.toml` and their unlimited twins; vehicle `models/missions/atlas-centaur.md`).
//!
//! The sun-synchronous mission must converge from the appendix-C guesses shipped in its file,
//! its solution must satisfy the necessary conditions the solve does not impose directly, its
//! arc structure must be the paper's, and its Newton Jacobian (integrated partials through the
//! staging arcs, the four phases and the energy event) must equal central differences of whole
//! trajectories.

use costate_models::missions::{load, Mission};

use costate_runtime::newton::System;
use costate_runtime::shooting::PartialsMode;

fn cross(a: &[f64], b: &[f64]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn setting(m: &Mission, name: &str) -> f64 {
    m.parameters()
        .into_iter()
        .find(|p| p.name == name)
        .unwrap()
        .value
}

// Arcs of the rate-limited files: sustainer-1..3, coast, centaur-planar (phase 1 after
// ignition), regular-planar (phase 2), regular-free (phase 3), singular-free (phase 4).
const PHASE2: usize = 5;
const PHASE3: usize = 6;
const PHASE4: usize = 7;

/// The paper's figures and ours: table I's t2 - t1, the regular unconstrained arc, and the
/// rate-limit payload loss.
struct Expect {
    name: &'static str,
    payload: f64,
    /// Bounds on t3 - t2. Sun-synchronous: the paper's 34 s (table I: 33.96 s) to 10 %; ours
    /// 32.7 s. Interplanetary: the paper's 17 s is not reproduced (ours 33.2 s, with the
    /// unlimited twin's attitude jump at t2, 49 deg against about 27 deg, which no figure of
    /// the data sheet moves; docs/launch.md), so only "tens of seconds".
    regular: (f64, f64),
    /// Bounds on the rate-limit payload loss. Sun-synchronous: the paper's 20 kg to 25 %
    /// (ours 23.3 kg); interplanetary: positive (paper about 2 kg, ours 16.6 kg).
    loss: (f64, f64),
    /// Table I's t3 and a tolerance, where it is reproduced.
    t3: Option<(f64, f64)>,
}

const MISSIONS: [Expect; 2] = [
    Expect {
        name: "sun-synchronous",
        payload: 800.0,
        regular: (0.9 * 33.96, 1.1 * 33.96),
        loss: (0.75 * 20.0, 1.25 * 20.0),
        t3: Some((301.76, 3.0)),
    },
    Expect {
        name: "interplanetary",
        payload: 227.0,
        regular: (10.0, 60.0),
        loss: (0.0, 40.0),
        t3: None,
    },
];

#[test]
fn both_missions_converge_from_appendix_c_guesses_with_the_papers_arc_structure() {
    for e in &MISSIONS {
        let m = load(e.name).unwrap();
        let sol = m.solve_full().unwrap();
        let o = &sol.outcome;
        assert!(o.converged, "{}: {:?}", e.name, o.error);
        // Directly, not by the declared continuation.
        assert!(o.continuation.is_none(), "{}", e.name);
        assert!(
            o.residual_norm < 1e-10,
            "{}: residual {}",
            e.name,
            o.residual_norm
        );
        let fig = |n: &str| {
            o.figure(n)
                .unwrap_or_else(|| panic!("{}: figure {n}", e.name))
        };
        let (t1, t2, t3, tf) = (fig("t1"), fig("t2"), fig("t3"), fig("tf"));
        // Table I: t2 - t1 = 0.07 s and 0.42 s (a regular planar arc under a second).
        assert!(
            t2 - t1 > 0.0 && t2 - t1 < 1.0,
            "{}: t2 - t1 = {}",
            e.name,
            t2 - t1
        );
        assert!(
            t3 - t2 > e.regular.0 && t3 - t2 < e.regular.1,
            "{}: t3 - t2 = {}",
            e.name,
            t3 - t2
        );
        assert!((fig("regular_arc_duration") - (t3 - t2)).abs() < 1e-12);
        if let Some((paper, tol)) = e.t3 {
            assert!((t3 - paper).abs() < tol, "{}: t3 = {t3}", e.name);
        }
        // The calibration (the sun-synchronous start state's pitch-over, the interplanetary
        // centaur_burnout_mass) makes the rate-limited solution inject the paper's payload at
        // depletion, tf = t_dep (table I's tf).
        assert!(
            (tf - setting(&m, "t_dep")).abs() < 1e-5,
            "{}: tf = {tf}",
            e.name
        );
        assert!((fig("payload") - e.payload).abs() < 1e-3);
        assert_eq!(
            fig("centaur_burnout_mass"),
            setting(&m, "centaur_burnout_mass")
        );
        if e.name == "interplanetary" {
            // The targets s_t . h-hat = 0, s_t . e = -1 admit the incoming asymptote too;
            // the solution's outgoing asymptote is the declared one.
            assert!((fig("asymptote_declination") + 45.0).abs() < 1e-6);
            assert!((fig("asymptote_right_ascension") - (190.5 - 360.0)).abs() < 1e-6);
        }
        // The unlimited twin carries more: the rate-limit payload loss is positive.
        let loss = fig("payload_unlimited") - fig("payload");
        assert!(
            loss > e.loss.0 && loss < e.loss.1,
            "{}: loss {loss} kg",
            e.name
        );
    }
}

#[test]
fn solutions_satisfy_the_necessary_conditions() {
    for e in &MISSIONS {
        necessary_conditions(e.name);
    }
}

fn necessary_conditions(name: &str) {
    let m = load(name).unwrap();
    let sol = m.solve_full().unwrap();
    assert!(sol.outcome.converged);
    let plan = m.mission.plan().unwrap();
    let sys = plan.system(PartialsMode::Integrated);
    let traj = sys.problem.shoot(&sol.z, false).unwrap();
    let w_max = setting(&m, "omega_max");
    // Phase 3 (18 variables: r, v, f, mu, lambda, sigma): the (B5) vector
    // lambda x v + mu x r - f x sigma is constant, and |f'| = omega_max.
    let b5 = |y: &[f64]| {
        sub(
            add(cross(&y[12..15], &y[3..6]), cross(&y[9..12], &y[0..3])),
            cross(&y[6..9], &y[15..18]),
        )
    };
    let a = &traj.arcs[PHASE3];
    let (s, e) = (b5(&a.start.y), b5(&a.end.y));
    let scale = norm(&s);
    assert!(norm(&sub(s, e)) < 1e-8 * scale, "B5 {s:?} -> {e:?}");
    for arc in [PHASE2, PHASE3] {
        for b in [&traj.arcs[arc].start, &traj.arcs[arc].end] {
            let rate = norm(&b.f[6..9]);
            assert!((rate - w_max).abs() < 1e-12, "arc {arc}: |f'| = {rate}");
        }
    }
    // t3: f x sigma = 0 and f = lambda-hat (in the paper's lambda(t0) = 1 units).
    let y3 = &a.end.y;
    let lam = norm(&y3[12..15]);
    assert!(norm(&cross(&y3[6..9], &y3[15..18])) / lam < 1e-9);
    let cos = dot(&y3[6..9], &y3[12..15]) / lam;
    assert!(
        cos.min(1.0).acos() < 1e-4,
        "angle(f, lambda) at t3 = {}",
        cos.acos()
    );
    // Phase 4 (12 variables: r, v, mu, lambda): lambda x v + mu x r is constant.
    let l = |y: &[f64]| add(cross(&y[9..12], &y[3..6]), cross(&y[6..9], &y[0..3]));
    let a4 = &traj.arcs[PHASE4];
    let (s4, e4) = (l(&a4.start.y), l(&a4.end.y));
    assert!(norm(&sub(s4, e4)) < 1e-8 * norm(&s4), "{s4:?} -> {e4:?}");
    // ... and it is continuous at t3 (f x sigma = 0 there), i.e. equals the phase-3 (B5).
    assert!(norm(&sub(s4, e)) < 1e-8 * norm(&s4));
    // The paper's "simplified" auxiliary end conditions hold at injection although the
    // layer derived the full transversality conditions (multipliers nu) instead: the
    // targets are invariant under the rotations (and, interplanetary, the Kepler flow)
    // that (22)-(25) are the variations of.
    let y = &a4.end.y;
    let (r, v, mu, lambda) = (&y[0..3], &y[3..6], &y[6..9], &y[9..12]);
    let scale = norm(lambda) * norm(v);
    let h = cross(r, v);
    if name == "sun-synchronous" {
        assert!(e4[2].abs() < 1e-9 * scale, "(22): {}", e4[2]);
        assert!(dot(&e4, &h).abs() / norm(&h) < 1e-9 * scale, "(23)");
    } else {
        let gm = setting(&m, "gm");
        let r3 = norm(r).powi(3);
        let g = [-gm * r[0] / r3, -gm * r[1] / r3, -gm * r[2] / r3];
        let c24 = dot(lambda, &g) + dot(mu, v);
        assert!(c24.abs() < 1e-9 * norm(lambda) * norm(&g), "(24): {c24}");
        let (d, a) = (
            setting(&m, "decl_deg").to_radians(),
            setting(&m, "ra_deg").to_radians(),
        );
        let s = [d.cos() * a.cos(), d.cos() * a.sin(), d.sin()];
        assert!(dot(&e4, &s).abs() < 1e-9 * scale, "(25)");
    }
}

#[test]
fn integrated_partials_equal_central_differences() {
    for e in &MISSIONS {
        partials(e.name);
    }
}

fn partials(name: &str) {
    let mut m = load(name).unwrap();
    // Central differences of whole trajectories need accurate trajectories (the
    // shipped rtol = 1e-10 would put 1e-5 of noise into a 1e-5 step).
    m.set_all(&[("rtol".into(), 1e-12), ("atol".into(), 1e-13)])
        .unwrap();
    let plan = m.mission.plan().unwrap();
    let k = plan.unknowns.len();
    assert_eq!(k, plan.conditions.len());
    // The appendix-C guesses, multipliers by least squares: a point off the solution,
    // where every arc, junction and switching-time partial is exercised.
    let mut z = vec![0.0; k];
    z[..plan.guess.len()].copy_from_slice(&plan.guess);
    plan.start_multipliers(&mut z);
    let mut sys = plan.system(PartialsMode::Integrated);
    let mut r = vec![0.0; k];
    let mut ji = vec![0.0; k * k];
    sys.evaluate(&z, &mut r, Some(&mut ji)).unwrap();
    let mut jd = vec![0.0; k * k];
    sys.jacobian_by_differences(&z, 1e-5, &mut jd).unwrap();
    let mut worst = 0.0f64;
    for i in 0..k {
        let row = (0..k).fold(0.0f64, |a, j| a.max(ji[i * k + j].abs()));
        for j in 0..k {
            let (a, b) = (ji[i * k + j], jd[i * k + j]);
            let rel = (a - b).abs() / row.max(1e-300);
            worst = worst.max(rel);
            assert!(
                rel <= 1e-6,
                "{name}: d {} / d {}: integrated {a:e}, differences {b:e}",
                plan.conditions[i].name,
                plan.unknowns[j].name
            );
        }
    }
    eprintln!("{name}: worst relative difference {worst:e}");
}

#[test]
fn turning_rate_reaches_the_limit_only_on_the_regular_arcs() {
    for e in &MISSIONS {
        let m = load(e.name).unwrap();
        let (o, table) = m.solve().unwrap();
        let table = table.expect("the files declare a table");
        let t = table.column("t").unwrap();
        let rate = table.column("turn_rate_deg_s").unwrap();
        let (t2, t3) = (o.figure("t2").unwrap(), o.figure("t3").unwrap());
        let mut regular = 0;
        for (t, w) in t.iter().zip(&rate) {
            // The singular arcs' commanded rate (from (B10) and (12)) stays below
            // 1.6 deg/s: the arc structure of table I needs no other regular arc.
            assert!(*w <= 1.6 + 1e-9, "{}: {w} deg/s at t = {t}", e.name);
            if *t > t2 + 1e-6 && *t < t3 - 1e-6 {
                assert!((w - 1.6).abs() < 1e-9, "{}: {w} deg/s at t = {t}", e.name);
                regular += 1;
            }
        }
        assert!(
            regular > 10,
            "{}: {regular} points on the regular arc",
            e.name
        );
        // Pitch and yaw are continuous across t1 and t2 (f is continuous there).
        let yaw = table.column("yaw_deg").unwrap();
        for w in yaw.windows(2) {
            assert!((w[1] - w[0]).abs() < 5.0, "{}: yaw jumps {w:?}", e.name);
        }
    }
}

#[test]
fn an_arc_table_column_must_be_a_column_of_the_table() {
    let text = costate_models::missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "sun-synchronous")
        .unwrap()
        .1
        .replacen("table = { pitch_deg", "table = { pitch_degrees", 1);
    let err = Mission::from_toml("bad.toml", &text)
        .err()
        .expect("refused");
    let msg = err.to_string();
    assert!(
        msg.contains("`pitch_degrees` is not a column of `[table]`"),
        "{msg}"
    );
}

#[test]
fn costate_solve_prints_the_contract_object_and_writes_the_plots() {
    let dir = std::env::temp_dir().join(format!("costate-launch-{}", std::process::id()));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(["solve", "sun-synchronous", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "mission",
        "converged",
        "iterations",
        "residual_norm",
        "unknowns",
        "figures",
    ] {
        assert!(j.get(key).is_some(), "no {key}");
    }
    assert_eq!(j["mission"], "sun-synchronous");
    assert_eq!(j["converged"], true);
    for f in [
        "t1",
        "t2",
        "t3",
        "tf",
        "payload",
        "payload_unlimited",
        "centaur_burnout_mass",
        "regular_arc_duration",
    ] {
        assert!(j["figures"][f].is_f64(), "figure {f}: {}", j["figures"]);
    }
    // Table I's t2 is an input of the mission (the release of the planar constraint).
    assert_eq!(j["figures"]["t2"], 267.8);
    for file in [
        "trajectory.csv",
        "trajectory.svg",
        "trajectory-iip_lon_deg.svg",
    ] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(text.len() > 1000, "{file}");
    }
    let svg = std::fs::read_to_string(dir.join("trajectory.svg")).unwrap();
    assert!(svg.contains("pitch") && svg.contains("inertial flight-path angle"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The first design, kept as the contrast of docs/launch.md: the data sheet's start
/// state (its pitch-over 3.5 deg) with the Centaur burnout mass calibrated instead of the
/// pitch-over (936.40 kg, 48 % below the sheet's 1800 kg) also injects 800 kg at depletion,
/// but with the paper's arc structure at a third of its length: a 12 s regular arc and a
/// 1.7 kg loss against 34 s and 20 kg. The start state's lofting sets the attitude jump at
/// t2, hence both.
#[test]
fn the_sheets_start_state_with_a_calibrated_burnout_mass_gives_a_short_regular_arc() {
    let mut m = load("sun-synchronous").unwrap();
    for (name, x) in [
        ("r0x", 5679.788),
        ("r0y", 143.492),
        ("r0z", 3050.539),
        ("v0x", 1.3720),
        ("v0y", 2.5696),
        ("v0z", -0.0569),
        ("centaur_burnout_mass", 936.3979909828258),
        // That state's appendix-C guesses (its unlimited twin's attitude, (C9), (C11)).
        ("psi", 1.4348258045090025),
        ("psi_dot", 0.00024938888394937704),
        ("beta", -0.22738975255417646),
        ("beta_dot", -0.0005743574821446059),
        ("lam_dot", -0.002211870437),
        ("lam0", 36.915753896419645),
        ("t1", 266.6588906),
        ("sigma_mag", -0.4305086243),
        ("t3", 279.2110939),
    ] {
        m.set(name, x).unwrap();
    }
    let sol = m.solve_full().unwrap();
    let o = &sol.outcome;
    assert!(o.converged, "{:?}", o.error);
    assert!(o.residual_norm < 1e-10, "residual {}", o.residual_norm);
    let fig = |n: &str| o.figure(n).unwrap_or_else(|| panic!("figure {n}"));
    assert!(
        (fig("tf") - setting(&m, "t_dep")).abs() < 1e-4,
        "tf {}",
        fig("tf")
    );
    assert!((fig("payload") - 800.0).abs() < 1e-3);
    let (t1, t2, t3) = (fig("t1"), fig("t2"), fig("t3"));
    assert!(t2 - t1 > 0.0 && t2 - t1 < 0.1, "t2 - t1 = {}", t2 - t1);
    assert!(t3 - t2 > 10.0 && t3 - t2 < 14.0, "t3 - t2 = {}", t3 - t2);
    let loss = fig("payload_unlimited") - fig("payload");
    assert!(loss > 1.0 && loss < 3.0, "loss {loss} kg");
}

#[test]
fn a_solution_with_the_incoming_asymptote_on_the_target_is_refused() {
    // The asymptote targets, S . h = 0 and S . e = -1, hold for both asymptotes of a
    // hyperbola. From these guesses Newton meets them with the incoming one (tf 721.55 s,
    // docs/launch.md); the figure `asymptote_outgoing` (sin of the target's true anomaly)
    // is then negative, and its requirement turns the root into a failed solve.
    let mut m = load("interplanetary-unlimited").unwrap();
    let shipped = m.solve().unwrap().0;
    assert!(shipped.converged, "{:?}", shipped.error);
    assert!(shipped.figure("asymptote_outgoing").unwrap() > 0.3);
    for (name, x) in [
        ("psi", 0.8),
        ("beta", 0.3),
        ("psi_dot", 0.0),
        ("beta_dot", -0.002),
        ("lam_dot", -0.0025),
        ("lam0", 20.0),
    ] {
        m.set(name, x).unwrap();
    }
    let (o, _) = m.solve().unwrap();
    assert!(!o.converged);
    assert!(
        o.residual_norm < 1e-10,
        "a root of the conditions: {}",
        o.residual_norm
    );
    assert!(o.figure("asymptote_outgoing").unwrap() < -0.3);
    let msg = o.error.unwrap_or_default();
    assert!(msg.contains("incoming asymptote"), "{msg}");
}
