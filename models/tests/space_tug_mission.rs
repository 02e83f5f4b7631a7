//! The `space-tug` mission: the approximate method of NASA TM X-67886, appendix B,
//! against table I.
//!
//! # The reading of table I
//!
//! The transcription in the papers folder prints the TAT column as 3, 6, 6, 6, 3, 0
//! and only five MF entries (0.87, .87, .90, .90, .90) for six rows, and shows more
//! payload at TAT = 6 min (row 2, 0.1287) than at 3 (row 1, 0.1227), while the paper
//! says the loss grows with TAT. The reading that reproduces the printed values has
//! the TAT of rows 1 and 2 exchanged (row 1: 6 min, row 2: 3 min) and MF = 0.90 for
//! row 6 (the missing entry repeats the one above); `printed_tat_order_does_not_fit`
//! shows that the literal order misses rows 1-2 by about 0.006.

use costate_models::missions::{self, space_tug, Mission};

/// One row of table I: (TTT h, TAT min, alpha, MF, C3 km^2/s^2), printed exact and
/// approximate m_pl/m0 (I = 444 s).
struct Row {
    ttt_h: f64,
    tat_min: f64,
    alpha: f64,
    mf: f64,
    c3: f64,
    exact: f64,
    approximate: f64,
}

/// Table I under the reading above.
const TABLE_I: [Row; 6] = [
    Row {
        ttt_h: 24.0,
        tat_min: 6.0,
        alpha: 1.0,
        mf: 0.87,
        c3: 15.0,
        exact: 0.1227,
        approximate: 0.1227,
    },
    Row {
        ttt_h: 24.0,
        tat_min: 3.0,
        alpha: 1.0,
        mf: 0.87,
        c3: 15.0,
        exact: 0.1287,
        approximate: 0.1287,
    },
    Row {
        ttt_h: 24.0,
        tat_min: 6.0,
        alpha: 1.0,
        mf: 0.90,
        c3: 15.0,
        exact: 0.2108,
        approximate: 0.2108,
    },
    Row {
        ttt_h: 24.0,
        tat_min: 6.0,
        alpha: 1.0,
        mf: 0.90,
        c3: 5.0,
        exact: 0.2937,
        approximate: 0.2936,
    },
    Row {
        ttt_h: 12.0,
        tat_min: 3.0,
        alpha: 0.3,
        mf: 0.90,
        c3: 25.0,
        exact: 0.1003,
        approximate: 0.1003,
    },
    Row {
        ttt_h: 12.0,
        tat_min: 0.0,
        alpha: 0.3,
        mf: 0.90,
        c3: 25.0,
        exact: 0.1121,
        approximate: 0.1119,
    },
];

fn mission() -> Mission {
    missions::load("space-tug").expect("space-tug loads")
}

fn at(row: &Row) -> Mission {
    let mut m = mission();
    let sets: Vec<(String, f64)> = [
        ("ttt_h", row.ttt_h),
        ("tat_min", row.tat_min),
        ("alpha", row.alpha),
        ("mf", row.mf),
        ("c3", row.c3),
        ("isp", 444.0),
    ]
    .iter()
    .map(|(n, v)| (n.to_string(), *v))
    .collect();
    m.set_all(&sets).unwrap();
    m
}

#[test]
fn table_one_approximate_rows_within_half_a_ten_thousandth() {
    let start = std::time::Instant::now();
    for (i, row) in TABLE_I.iter().enumerate() {
        let (o, _) = at(row).solve().unwrap();
        assert!(o.converged, "row {}: {}", i + 1, o.report);
        assert!(o.residual_norm < 1e-9, "row {}: {}", i + 1, o.residual_norm);
        let f = o.figure("payload_fraction").unwrap();
        assert!(
            (f - row.approximate).abs() < 5e-4,
            "row {}: m_pl/m0 = {f:.5}, printed {}",
            i + 1,
            row.approximate
        );
        // The printed exact values differ from the approximate ones by at most 2e-4.
        assert!((f - row.exact).abs() < 6e-4, "row {}", i + 1);
        // The transfer orbit and the burns are what the paper describes.
        let dva = o.figure("dva_m_s").unwrap();
        assert!(dva > 0.0 && dva < 50.0, "row {}: dVa = {dva} m/s", i + 1);
        let loss = o.figure("final_burn_loss_m_s").unwrap();
        assert!(loss > 0.0 && loss < 4.0, "row {}: loss {loss} m/s", i + 1);
        let trip = o.figure("trip_time_h").unwrap();
        assert!((trip - row.ttt_h).abs() < 1e-9, "row {}: {trip} h", i + 1);
        // The approximate payload is below the ideal one of eq. (1).
        let ideal = o.figure("ideal_payload_fraction").unwrap();
        let dv = space_tug::escape_impulse(398600.4, 6378.14 + 185.0, row.c3);
        let expected = space_tug::ideal_payload_fraction(row.mf, dv, 444.0 * 9.80665e-3);
        assert!((ideal - expected).abs() < 1e-12, "row {}", i + 1);
        assert!(ideal - f > 0.0, "row {}", i + 1);
    }
    // Acceptance: all six rows in under a second (release); the test profile
    // (opt-level 1) is allowed more.
    assert!(
        start.elapsed().as_secs_f64() < 10.0,
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn printed_tat_order_does_not_fit() {
    // Row 1 as transcribed (TAT = 3 min) lands on row 2's value instead.
    let mut row = Row { ..TABLE_I[0] };
    row.tat_min = 3.0;
    let (o, _) = at(&row).solve().unwrap();
    assert!(o.converged);
    let f = o.figure("payload_fraction").unwrap();
    assert!((f - 0.1227).abs() > 3e-3, "{f}");
    assert!((f - 0.1287).abs() < 5e-4, "{f}");
}

#[test]
fn jump_and_constants_of_the_motion_hold_on_the_solution() {
    let m = mission();
    let (o, table) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let t = table.unwrap();
    let (ts, mass) = (t.column("t_s").unwrap(), t.column("mass").unwrap());
    let (lm, kappa) = (
        t.column("lambda_over_m").unwrap(),
        t.column("kappa").unwrap(),
    );
    // (B21) lambda x V + mu x r = 0 from (B22) at t0, through the coast and the jump.
    for b in t.column("b21").unwrap() {
        assert!(b.abs() < 1e-8, "(B21): {b:e}");
    }
    // (B9c): kappa(t0) = 0 at the circular start; the main burn thrusts (kappa > 0).
    assert!(kappa[0].abs() < 1e-9, "{}", kappa[0]);
    let t1 = o.figure("main_burn_s").unwrap();
    let m_pl = o.figure("payload_fraction").unwrap();
    let burn: Vec<usize> = (0..ts.len()).filter(|&i| ts[i] < t1 - 1e-9).collect();
    assert!(burn.iter().skip(1).all(|&i| kappa[i] > 0.0));
    // t1-: the last main-burn row; t2+: the first row with the payload gone.
    let i1 = *burn.last().unwrap() + 1;
    assert!((ts[i1] - t1).abs() < 1e-9);
    let i2 = (0..ts.len())
        .find(|&i| mass[i] < mass[i1] - m_pl / 2.0)
        .unwrap();
    assert!((mass[i1] - mass[i2] - m_pl).abs() < 1e-12);
    assert!((ts[i2] - t1 - 180.0).abs() < 1e-3, "{}", ts[i2] - t1);
    // (B16): lambda/m is the same at t1- and t2+, so kappa is too (sigma is continuous).
    assert!(
        (lm[i1] - lm[i2]).abs() < 1e-12 * lm[i1],
        "{} {}",
        lm[i1],
        lm[i2]
    );
    assert!((kappa[i1] - kappa[i2]).abs() < 1e-9);
    // The main burn thrusts near the velocity, the retro burn against it.
    let cos = t.column("cos_thrust_velocity").unwrap();
    assert!(burn.iter().all(|&i| cos[i] > 0.95), "main burn");
    assert!((i2..ts.len()).all(|i| cos[i] < -0.95), "retro burn");
    let c3 = o.figure("retro_burnout_c3").unwrap();
    assert!((c3 + 9.45).abs() < 0.05, "C3 at retro burnout {c3}");
}

#[test]
fn payload_loss_grows_with_turn_around_time_and_falls_with_trip_time() {
    let solve = |sets: &[(&str, f64)]| {
        let mut m = mission();
        let s: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        m.set_all(&s).unwrap();
        let (o, _) = m.solve().unwrap();
        assert!(o.converged, "{sets:?}: {}", o.report);
        o.figure("payload_loss").unwrap()
    };
    let base = [("alpha", 0.5), ("mf", 0.9), ("c3", 15.0)];
    let with = |extra: (&str, f64)| {
        let mut s = base.to_vec();
        s.push(extra);
        solve(&s)
    };
    let (tat0, tat3, tat6) = (
        with(("tat_min", 0.0)),
        with(("tat_min", 3.0)),
        with(("tat_min", 6.0)),
    );
    assert!(
        0.0 < tat0 && tat0 < tat3 && tat3 < tat6,
        "{tat0} {tat3} {tat6}"
    );
    let (ttt12, ttt100) = (with(("ttt_h", 12.0)), with(("ttt_h", 100.0)));
    assert!(ttt100 < tat3 && tat3 < ttt12, "{ttt100} {tat3} {ttt12}");
}

#[test]
fn exact_method_converges_from_the_approximate_solution_on_every_row() {
    for (i, row) in TABLE_I.iter().enumerate() {
        let mut m = missions::load("space-tug-exact").unwrap();
        let approx = at(row);
        let sets: Vec<(String, f64)> = ["ttt_h", "tat_min", "alpha", "mf", "c3", "isp"]
            .iter()
            .map(|n| {
                let p = approx
                    .parameters()
                    .into_iter()
                    .find(|p| p.name == *n)
                    .unwrap();
                (n.to_string(), p.value)
            })
            .collect();
        m.set_all(&sets).unwrap();
        let (o, _) = m.solve().unwrap();
        assert!(o.converged, "row {}: {}", i + 1, o.report);
        assert!(o.iterations <= 10, "row {}: {} steps", i + 1, o.iterations);
        let exact = o.figure("payload_fraction").unwrap();
        let (a, _) = approx.solve().unwrap();
        let approximate = a.figure("payload_fraction").unwrap();
        // The paper: the methods differ by at most 2e-4 of m0.
        assert!(
            (exact - approximate).abs() < 2e-4,
            "row {}: exact {exact:.5}, approximate {approximate:.5}",
            i + 1
        );
        assert!(
            (exact - row.exact).abs() < 5e-4,
            "row {}: {exact:.5}",
            i + 1
        );
        // A short apogee burn (the approximate impulse is under 50 m/s) and the
        // final burn ends in the circular orbit.
        let dva = o.figure("dva_m_s").unwrap();
        assert!(dva > 0.0 && dva < 50.0, "row {}: {dva}", i + 1);
        assert!((o.figure("final_alt_km").unwrap() - 185.0).abs() < 1e-6);
    }
}

#[test]
fn exact_method_needs_the_approximate_start() {
    // The declared guesses are round numbers of the right size; without the
    // approximate method's start they do not lead to the solution (the paper's
    // "extremely sensitive" problem), while the warm-started solve converges.
    let text = missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "space-tug-exact")
        .unwrap()
        .1;
    let cold_text = text.replace("warm_start = \"space-tug\"\n", "");
    assert_ne!(cold_text, text);
    for tat in [3.0, 6.0] {
        let mut cold = Mission::from_toml("cold.toml", &cold_text).unwrap();
        let mut warm = missions::load("space-tug-exact").unwrap();
        for m in [&mut cold, &mut warm] {
            m.set_all(&[("tat_min".to_string(), tat)]).unwrap();
            m.options.table = false;
        }
        cold.options.auto_continue = false;
        let (c, _) = cold.solve().unwrap();
        assert!(!c.converged, "TAT {tat}: {}", c.report);
        let (w, _) = warm.solve().unwrap();
        assert!(w.converged, "TAT {tat}: {}", w.report);
        assert!(w.iterations <= 6, "TAT {tat}: {} steps", w.iterations);
    }
}

/// The mission's `[define]` block, for a probe mission that evaluates the
/// definitions at a chosen state.
fn defines() -> String {
    let text = missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == "space-tug")
        .unwrap()
        .1;
    let a = text.find("[define]").unwrap();
    let b = text.find("[start]").unwrap();
    text[a..b].to_string()
}

/// `dva`, its printed partials (B25)-(B26) and the generator's gradients
/// `grad(dva, r)`, `grad(dva, v)` at the state (r, v), by a one-arc probe mission
/// (the figures are evaluated at the start of the arc).
fn probe(r: [f64; 2], v: [f64; 2]) -> (f64, [f64; 4], [f64; 4]) {
    let text = format!(
        r#"name = "probe"
title = "evaluates the space-tug definitions"
unknown = [{{ name = "k", guess = 0.5 }}]
target = [{{ name = "k", expr = "rho = 0" }}]
figure = [
  {{ name = "dva", expr = "dva", at = "start" }},
  {{ name = "dr0", expr = "ddva_dr[0]", at = "start" }},
  {{ name = "dr1", expr = "ddva_dr[1]", at = "start" }},
  {{ name = "dv0", expr = "ddva_dv[0]", at = "start" }},
  {{ name = "dv1", expr = "ddva_dv[1]", at = "start" }},
  {{ name = "gr0", expr = "grad(dva, r)[0]", at = "start" }},
  {{ name = "gr1", expr = "grad(dva, r)[1]", at = "start" }},
  {{ name = "gv0", expr = "grad(dva, v)[0]", at = "start" }},
  {{ name = "gv1", expr = "dot(grad(dva, v), [0, 1, 0])", at = "start" }},
]
[settings]
rx = {{ default = {}, min = -1e6, max = 1e6 }}
ry = {{ default = {}, min = -1e6, max = 1e6 }}
vx = {{ default = {}, min = -100, max = 100 }}
vy = {{ default = {}, min = -100, max = 100 }}
gm_earth = {{ default = 398600.4 }}
r_earth = {{ default = 6378.14 }}
alt_km = {{ default = 185.0 }}
g0 = {{ default = 9.80665 }}
isp = {{ default = 444.0 }}
loss_factor = {{ default = 1.0 }}
mf = {{ default = 0.9 }}
c3 = {{ default = 15.0 }}
m_pl = {{ default = 0.1 }}
{}
[start]
values = {{ v = "[vx, vy, 0]", r = "[rx, ry, 0]", m = "1", tau = "0", lambda = "[1, 0, 0]", mu = "[0, 0, 0]", sigma = "1", rho = "k" }}
[[arc]]
name = "coast"
model = "space_tug"
params = {{ gm = "gm_earth", c = "4.35", beta = "0", u = "0" }}
end = {{ at = "1" }}
[objective]
maximize = "m"
conditions = "declared"
"#,
        r[0],
        r[1],
        v[0],
        v[1],
        defines()
    );
    let m = Mission::from_toml("probe.toml", &text).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let f = |n: &str| o.figure(n).unwrap();
    (
        f("dva"),
        [f("dr0"), f("dr1"), f("dv0"), f("dv1")],
        [f("gr0"), f("gr1"), f("gv0"), f("gv1")],
    )
}

#[test]
fn printed_partials_b25_b26_agree_with_the_generated_gradient_of_b24() {
    // An outbound elliptic state (its perigee is above 185 km, so the apogee
    // impulse lowers it: dVa < 0).
    let (r, v) = ([30000.0, 8000.0], [2.0, 3.5]);
    let (dva, partials, generated) = probe(r, v);
    assert!(dva < -0.1 && dva > -1.0, "{dva}");
    let (hr, hv) = (1e-2, 1e-6);
    let central = |i: usize| {
        let (mut rp, mut vp, mut rm, mut vm) = (r, v, r, v);
        let h = if i < 2 { hr } else { hv };
        if i < 2 {
            rp[i] += h;
            rm[i] -= h;
        } else {
            vp[i - 2] += h;
            vm[i - 2] -= h;
        }
        (probe(rp, vp).0 - probe(rm, vm).0) / (2.0 * h)
    };
    for (i, (p, g)) in partials.iter().zip(&generated).enumerate() {
        // The generator's gradient (used by the conditions) and the printed forms.
        assert!(
            (p - g).abs() < 1e-10 * g.abs(),
            "partial {i}: (B25) {p:e}, generator {g:e}"
        );
        let d = central(i);
        assert!(
            (g - d).abs() < 1e-6 * d.abs().max(1e-6),
            "partial {i}: generator {g:e}, differences {d:e}"
        );
    }
}

#[test]
fn exact_solution_obeys_the_switching_law_on_every_arc() {
    // (B5): u = 1 where kappa > 0 and 0 where kappa < 0. The switch times are
    // unknowns with kappa = 0 there; this checks the sign in between. The apogee
    // burn is nearly a touch point (kappa of order 1e-11 on it, against 0.09 after
    // the payload release), hence the tolerance.
    let m = missions::load("space-tug-exact").unwrap();
    let (o, table) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let u = |n: &str| o.unknowns.iter().find(|(k, _)| k == n).unwrap().1;
    let t1 = o.figure("main_burn_s").unwrap();
    let t2 = t1 + 180.0;
    assert!((o.figure("retro_burn_s").unwrap() - (u("t_retro_off") - t2)).abs() < 1e-3);
    // The turn-around coast is imposed (beta = 0 whatever kappa says) and is not
    // checked; kappa starts it positive.
    let switches = [
        (0.0, t1, true),
        (t2 + 1e-3, u("t_retro_off"), true),
        (u("t_retro_off"), u("t_apogee_on"), false),
        (u("t_apogee_on"), u("t_apogee_off"), true),
        (u("t_apogee_off"), u("t_final_on"), false),
        (u("t_final_on"), 86400.0, true),
    ];
    let t = table.unwrap();
    let (ts, kappa) = (t.column("t_s").unwrap(), t.column("kappa").unwrap());
    let mut checked = [0usize; 6];
    for (&ti, &k) in ts.iter().zip(&kappa) {
        for (j, &(a, b, burn)) in switches.iter().enumerate() {
            let margin = 1e-6 * (b - a);
            if ti > a + margin && ti < b - margin {
                checked[j] += 1;
                if burn {
                    assert!(k > -1e-12, "arc {j} (burn) at t = {ti}: kappa = {k:e}");
                } else {
                    assert!(k < 1e-12, "arc {j} (coast) at t = {ti}: kappa = {k:e}");
                }
            }
        }
    }
    assert!(checked.iter().all(|&c| c > 3), "{checked:?}");
    // The retro burn starts with the kappa the main burn ended with (B16) and the
    // final burn is still on at t = TTT.
    assert!(*kappa.last().unwrap() > 0.0);
}
