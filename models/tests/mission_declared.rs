//! The mission-layer features the space tug needed, on a problem with a known
//! answer (the shipped double integrator: t1 = 1, tf = 2): `[define]` named
//! expressions, `conditions = "declared"` (the targets are the whole set of
//! necessary conditions) and `warm_start`.

use costate_models::missions::{self, Mission};

fn shipped(name: &str) -> &'static str {
    missions::SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap()
        .1
}

fn edited(from: &str, to: &str) -> String {
    let text = shipped("double-integrator");
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

fn err(r: Result<Mission, costate_mission::Errors>) -> String {
    match r {
        Ok(_) => panic!("the file loads"),
        Err(e) => e.to_string(),
    }
}

fn figure(m: &Mission, name: &str) -> f64 {
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    o.figure(name).unwrap()
}

#[test]
fn declared_conditions_written_by_hand_give_the_derived_solution() {
    // Minimum time: the derived conditions are the two targets and H(tf) = 1,
    // with H = lam_x v + lam_v u and u = -1 on the braking arc.
    let text = edited("minimize = \"t\"", "minimize = \"t\"\nconditions = \"declared\"").replacen(
        "  { name = \"v\", expr = \"v = 0\" },",
        "  { name = \"v\", expr = \"v = 0\" },\n  { name = \"h\", expr = \"lam_x*v - lam_v = 1\" },",
        1,
    );
    let m = Mission::from_toml("declared.toml", &text).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    assert!((o.figure("t1").unwrap() - 1.0).abs() < 1e-10);
    assert!((o.figure("tf").unwrap() - 2.0).abs() < 1e-10);
    // No multipliers are added in the declared form.
    assert!(o.multipliers.is_empty(), "{:?}", o.multipliers);
    // Without the H condition the count is short, and the layer says so.
    let short = edited(
        "minimize = \"t\"",
        "minimize = \"t\"\nconditions = \"declared\"",
    );
    let e = err(Mission::from_toml("short.toml", &short));
    assert!(
        e.contains("3 unknowns") && e.contains("2 conditions"),
        "{e}"
    );
}

#[test]
fn only_declared_conditions_allow_unknowns_in_the_objective() {
    let derived = edited("minimize = \"t\"", "minimize = \"t + 1e-9*tf\"");
    let e = err(Mission::from_toml("derived.toml", &derived));
    assert!(e.contains("final states and time only"), "{e}");
    let bad = edited(
        "minimize = \"t\"",
        "minimize = \"t\"\nconditions = \"by hand\"",
    );
    let e = err(Mission::from_toml("bad.toml", &bad));
    assert!(e.contains("`derived` (the default) or `declared`"), "{e}");
}

#[test]
fn defined_names_stand_for_their_expressions_in_every_scope() {
    // `miss` uses the arc's variables, `twice` an earlier definition and a setting.
    let text = edited(
        "[start]",
        "[define]\nmiss = \"x - x_goal\"\ntwice = \"2*miss\"\n\n[start]",
    )
    .replacen(
        "x0 = {",
        "x_goal = { default = 0.0, min = -10, max = 10 }\nx0 = {",
        1,
    )
    .replacen(
        "{ name = \"x\", expr = \"x = 0\" }",
        "{ name = \"x\", expr = \"twice = 0\" }",
        1,
    )
    .replacen(
        "  { name = \"x_tf\", expr = \"x\" },",
        "  { name = \"x_tf\", expr = \"x\" },\n  { name = \"miss_tf\", expr = \"miss\" },",
        1,
    );
    let mut m = Mission::from_toml("define.toml", &text).unwrap();
    assert!((figure(&m, "tf") - 2.0).abs() < 1e-10);
    assert!(figure(&m, "miss_tf").abs() < 1e-10);
    // Moving the goal moves the solution: from (-1, 0) to (0.5, 0) takes 2 sqrt(1.5).
    m.set("x_goal", 0.5).unwrap();
    assert!((figure(&m, "tf") - 2.0 * 1.5f64.sqrt()).abs() < 1e-9);
    assert!((figure(&m, "x_tf") - 0.5).abs() < 1e-10);
    // A definition may not take a setting's name, and must be an expression.
    let clash = edited("[start]", "[define]\nx0 = \"1\"\n\n[start]");
    let e = err(Mission::from_toml("clash.toml", &clash));
    assert!(e.contains("define x0"), "{e}");
    let eq = edited("[start]", "[define]\nd = \"x = 1\"\n\n[start]");
    let e = err(Mission::from_toml("eq.toml", &eq));
    assert!(e.contains("without `=`"), "{e}");
}

#[test]
fn warm_start_takes_unknowns_still_at_their_guess_from_the_other_mission() {
    // The exact space tug at TAT = 6 min converges only from the approximate
    // method's solution (see space_tug_mission.rs); an unknown set explicitly
    // keeps its value as the start.
    let mut m = missions::load("space-tug-exact").unwrap();
    m.set_all(&[("tat_min".to_string(), 6.0)]).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let mut far = m.clone();
    far.set("t_retro_off", 100.0).unwrap();
    let (o, _) = far.solve().unwrap();
    assert!(!o.converged);
}

#[test]
fn grad_is_the_exact_derivative_with_respect_to_a_variable() {
    // At the start x = -1: d(x^3 + x lam_v)/dx = 3 x^2 + lam_v.
    let text = edited(
        "  { name = \"x_tf\", expr = \"x\" },",
        "  { name = \"x_tf\", expr = \"x\" },\n  { name = \"g0\", expr = \"grad(x^3 + x*lam_v, x)\", at = \"start\" },\n  { name = \"l0\", expr = \"lam_v\", at = \"start\" },",
    );
    let m = Mission::from_toml("grad.toml", &text).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{}", o.report);
    let (g, l) = (o.figure("g0").unwrap(), o.figure("l0").unwrap());
    assert!((g - (3.0 + l)).abs() < 1e-12, "{g} {l}");
    // The second argument must be a variable of the scope, the first a scalar.
    for (bad, why) in [
        ("grad(x, 2)", "variable's name"),
        ("grad(x, nothing)", "not a variable here"),
        ("grad(x)", "two arguments"),
    ] {
        let text = edited(
            "  { name = \"x_tf\", expr = \"x\" },",
            &format!(
                "  {{ name = \"x_tf\", expr = \"x\" }},\n  {{ name = \"bad\", expr = \"{bad}\" }},"
            ),
        );
        let e = err(Mission::from_toml("bad.toml", &text));
        assert!(e.contains(why), "{bad}: {e}");
    }
}

#[test]
fn a_figure_with_a_requirement_refuses_a_solution_where_it_is_not_positive() {
    // The double integrator switches at t1 = 1: `t - 1.5` at the switch is negative
    // there, `t - 0.5` positive. The solve itself converges in both cases.
    let holds = edited(
        "  { name = \"t1\", expr = \"t\", at = \"accelerate\" },",
        "  { name = \"t1\", expr = \"t\", at = \"accelerate\" },\n  { name = \"late\", expr = \"t - 0.5\", at = \"accelerate\", require = \"switch too early\" },",
    );
    let m = Mission::from_toml("holds.toml", &holds).unwrap();
    assert!((figure(&m, "late") - 0.5).abs() < 1e-9);
    let fails = holds.replacen("t - 0.5", "t - 1.5", 1);
    let m = Mission::from_toml("fails.toml", &fails).unwrap();
    let (o, _) = m.solve().unwrap();
    assert!(!o.converged);
    assert!(o.residual_norm < 1e-10, "{}", o.residual_norm);
    assert!((o.figure("late").unwrap() + 0.5).abs() < 1e-9);
    let msg = o.error.unwrap_or_default();
    assert!(
        msg.starts_with("switch too early (figure late = -0.4999"),
        "{msg}"
    );
    assert!(msg.ends_with("must be positive)"), "{msg}");
}
