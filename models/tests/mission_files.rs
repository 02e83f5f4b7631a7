//! Mission files as a user writes them: the shipped declarations load and
//! solve through `costate solve --mission FILE`, every kind of mistake in a
//! file is a message naming the file, the line and the item (exit 2), and a
//! failing run leaves an earlier result alone.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const MAX_RADIUS: &str = include_str!("../missions/max-radius.toml");

fn costate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .output()
        .expect("run the costate binary")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("costate-missions-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// `MAX_RADIUS` with `from` replaced by `to` (which must occur).
fn edited(from: &str, to: &str) -> String {
    assert!(
        MAX_RADIUS.contains(from),
        "`{from}` is not in max-radius.toml"
    );
    MAX_RADIUS.replacen(from, to, 1)
}

#[test]
fn the_shipped_file_equals_the_named_mission() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/max-radius.toml");
    let a = costate(&["solve", "--mission", file, "--json"]);
    let b = costate(&["solve", "max-radius", "--json"]);
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    assert_eq!(text(&a.stdout), text(&b.stdout));
    let j: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert!((j["figures"]["r_tf"].as_f64().unwrap() - 1.525).abs() < 5e-4);
}

#[test]
fn the_declaration_is_short() {
    // Issue acceptance: the max-radius declaration stays under 80 lines.
    assert!(
        MAX_RADIUS.lines().count() < 80,
        "{} lines",
        MAX_RADIUS.lines().count()
    );
}

#[test]
fn every_kind_of_mistake_is_located_and_exits_2() {
    let dir = scratch("bad");
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "unknown model",
            edited("model = \"polar_mass\"", "model = \"polar_mas\""),
            "no registered model `polar_mas`",
        ),
        (
            "unknown variable",
            edited("expr = \"u = 0\"", "expr = \"w = 0\""),
            "cannot find `w`",
        ),
        (
            "target does not parse",
            edited("expr = \"u = 0\"", "expr = \"u + * 2\""),
            "target u",
        ),
        (
            "two equals signs",
            edited("expr = \"u = 0\"", "expr = \"u = 0 = 1\""),
            "at most one `=`",
        ),
        (
            "vector where a scalar is needed",
            edited("expr = \"u = 0\"", "expr = \"[u, v, 0]\""),
            "a scalar is needed",
        ),
        (
            "shape mismatch inside",
            edited("expr = \"u = 0\"", "expr = \"u + cross(u, v)\""),
            "target u",
        ),
        (
            "count mismatch",
            edited("{ name = \"lam_theta0\", guess = 0.0 },", "")
                .replace("lam_theta = \"lam_theta0\"", "lam_theta = \"0\""),
            "6 unknowns",
        ),
        (
            "TOML syntax",
            edited("maximize = \"r\"", "maximize = \"r"),
            "file",
        ),
        (
            "unknown field",
            edited("[objective]", "[objectiv]"),
            "unknown field",
        ),
        (
            "start value missing",
            edited(", lam_m = \"lam_m0\"", ""),
            "initial value of `lam_m`",
        ),
        (
            "start value of no variable",
            edited(
                "values = { r = \"r0\",",
                "values = { rr = \"r0\", r = \"r0\",",
            ),
            "no state or costate `rr`",
        ),
        (
            "parameter missing",
            edited(", mdot = \"mdot\"", ""),
            "parameter `mdot`",
        ),
        (
            "parameter unknown to the model",
            edited(
                "params = { gm = \"gm\",",
                "params = { isp = \"1\", gm = \"gm\",",
            ),
            "no parameter `isp`",
        ),
        (
            "default out of range",
            edited("default = 3.32,", "default = -3.32,"),
            "setting tf",
        ),
        (
            "unknown used nowhere",
            edited(
                "unknown = [",
                "unknown = [\n  { name = \"spare\", guess = 1.0 },",
            ),
            "used nowhere",
        ),
        (
            "end with at and event",
            edited(
                "end = { at = \"tf\" }",
                "end = { at = \"tf\", event = \"u\" }",
            ),
            "exactly one of `at`",
        ),
        (
            "both objectives",
            edited("maximize = \"r\"", "maximize = \"r\"\nminimize = \"m\""),
            "exactly one of `maximize`",
        ),
        (
            "objective of a costate",
            edited("maximize = \"r\"", "maximize = \"lam_r\""),
            "final states and time only",
        ),
        (
            "continuation of no setting",
            edited("setting = \"tf\"", "setting = \"tff\""),
            "no setting `tff`",
        ),
        (
            "requirement of no setting",
            edited(
                "positive = \"m0 - mdot*tf\"",
                "positive = \"m0 - mdott*tf\"",
            ),
            "cannot find `mdott`",
        ),
        (
            "a number that is text",
            edited("default = 0.1405,", "default = \"fast\","),
            "file",
        ),
        (
            "bad event direction",
            edited(
                "end = { at = \"tf\" }",
                "end = { event = \"u\", direction = \"up\", max = \"10\" }",
            ),
            "direction `up`",
        ),
        (
            "unknown clashes with a setting",
            edited(
                "{ name = \"lam_r0\", guess = 1.0 }",
                "{ name = \"tf\", guess = 1.0 }",
            ),
            "also a setting",
        ),
    ];
    assert!(cases.len() >= 15);
    for (what, body, needle) in &cases {
        let file = write(&dir, "bad.toml", body);
        let o = costate(&["solve", "--mission", file.to_str().unwrap(), "--json"]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(needle), "{what}: expected `{needle}` in {err}");
        assert!(err.contains("bad.toml"), "{what}: the file is named: {err}");
        assert!(!err.contains("panicked"), "{what}: {err}");
        assert!(o.stdout.is_empty(), "{what}: nothing solved");
    }
    // The line is the one of the mistake.
    let body = edited("expr = \"u = 0\"", "expr = \"w = 0\"");
    let line = body.lines().position(|l| l.contains("\"w = 0\"")).unwrap() + 1;
    let file = write(&dir, "bad.toml", &body);
    let o = costate(&["solve", "--mission", file.to_str().unwrap()]);
    assert!(
        text(&o.stderr).contains(&format!("bad.toml:{line}: target u")),
        "{}",
        text(&o.stderr)
    );
    // Files that cannot be read.
    for (path, needle) in [
        ("/nonexistent/m.toml", "cannot read"),
        ("/dev/zero", "larger than"),
    ] {
        let o = costate(&["solve", "--mission", path]);
        assert_eq!(o.status.code(), Some(2));
        assert!(text(&o.stderr).contains(needle), "{}", text(&o.stderr));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failing_run_leaves_an_earlier_result_untouched() {
    let dir = scratch("keep");
    let out = dir.to_str().unwrap();
    let good = costate(&["solve", "max-radius", "--out", out]);
    assert_eq!(good.status.code(), Some(0), "{}", text(&good.stderr));
    let csv = dir.join("trajectory.csv");
    let before = std::fs::read(&csv).unwrap();
    let svg_before = std::fs::read(dir.join("trajectory.svg")).unwrap();
    let bad = costate(&[
        "solve",
        "max-radius",
        "--out",
        out,
        "--set",
        "tf=8",
        "--no-continuation",
        "--max-iterations",
        "3",
    ]);
    assert_eq!(bad.status.code(), Some(1), "{}", text(&bad.stderr));
    assert_eq!(
        std::fs::read(&csv).unwrap(),
        before,
        "the converged CSV is unchanged"
    );
    assert_eq!(
        std::fs::read(dir.join("trajectory.svg")).unwrap(),
        svg_before
    );
    assert!(
        dir.join("trajectory-unconverged.csv").exists(),
        "the failed run says so in its own file"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "no temporary files are left");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn json_is_printed_even_when_the_files_cannot_be_written() {
    let o = costate(&[
        "solve",
        "max-radius",
        "--json",
        "--out",
        "/proc/costate-cannot-write",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the result is printed");
    assert_eq!(j["converged"], true);
    assert!(text(&o.stderr).contains("not saved"), "{}", text(&o.stderr));
}

#[test]
fn the_other_missions_converge_from_their_documented_guesses() {
    let o = costate(&["solve", "double-integrator", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Analytic solution: switch at t1 = 1, arrive at tf = 2 (bang-bang).
    assert!(
        (j["figures"]["t1"].as_f64().unwrap() - 1.0).abs() < 1e-10,
        "{j}"
    );
    assert!(
        (j["figures"]["tf"].as_f64().unwrap() - 2.0).abs() < 1e-10,
        "{j}"
    );
    // H = 1 at the free final time of a minimum-time problem, and constant.
    assert!((j["figures"]["hamiltonian"].as_f64().unwrap() - 1.0).abs() < 1e-10);

    let o = costate(&["solve", "geo-min-time", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tf = j["figures"]["tf"].as_f64().unwrap();
    // The guesses (tangential thrust, tf = 3 target-orbit units, about 11.4 h)
    // are not the answer; the transfer takes about 13.4 hours.
    assert!(tf > 12.0 && tf < 15.0, "{tf}");
    assert!(j["figures"]["radius_error_km"].as_f64().unwrap().abs() < 1e-6);
    assert!(j["figures"]["speed_error_km_h"].as_f64().unwrap().abs() < 1e-6);
    assert!(j["figures"]["hamiltonian_drift"].as_f64().unwrap() < 1e-9);
    assert!((j["figures"]["hamiltonian"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn audits_show_the_derived_conditions() {
    let o = costate(&["audit", "--mission", "geo-min-time"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let a = text(&o.stdout);
    assert!(a.contains("conditions (8 for 8 unknowns)"), "{a}");
    assert!(
        a.contains("transversality lam_vx(tf): lam_vx - nu_radial_velocity*x - 2*vx*nu_speed = 0"),
        "{a}"
    );
    assert!(a.contains("H(tf): H = 1"), "{a}");
    let o = costate(&["audit", "--mission", "double-integrator"]);
    let a = text(&o.stdout);
    assert!(
        a.contains("transversality lam_x(tf): lam_x - nu_x = 0"),
        "{a}"
    );
    assert!(a.contains("H(tf): H = 1"), "{a}");
    assert!(a.contains("ends when lam_v crosses zero (falling)"), "{a}");
    let o = costate(&["audit", "--mission", "max-radius"]);
    let a = text(&o.stdout);
    assert!(
        a.contains("transversality lam_theta(tf): lam_theta = 0"),
        "{a}"
    );
    assert!(a.contains("transversality lam_m(tf): lam_m = 0"), "{a}");
    assert!(!a.contains("H(tf)"), "tf is fixed: no condition on H\n{a}");
}

#[test]
fn propagate_continues_from_its_own_output() {
    let dir = scratch("prop");
    let p = write(
        &dir,
        "p.json",
        r#"{"t": 0, "state": {"r": 1, "theta": 0, "u": 0, "v": 1, "m": 1},
            "costate": {"lam_r": 1.8, "lam_theta": 0, "lam_u": 0.9, "lam_v": 2.0, "lam_m": -0.6},
            "params": {"gm": 1, "thrust": 0.1405, "mdot": 0.0749}}"#,
    );
    let whole = costate(&[
        "propagate",
        "polar_mass",
        "--point",
        p.to_str().unwrap(),
        "--to",
        "2",
    ]);
    assert_eq!(whole.status.code(), Some(0), "{}", text(&whole.stderr));
    let half = costate(&[
        "propagate",
        "polar_mass",
        "--point",
        p.to_str().unwrap(),
        "--to",
        "1",
        "--json",
    ]);
    let mid = write(
        &dir,
        "mid.json",
        &text(&half.stdout)
            .replace(",\"steps\"", ",\"_\"")
            .replace("\"_\":", "\"steps_ignored\":"),
    );
    // The printed point (without `steps`) is valid `eval`/`propagate` input.
    let mut j: serde_json::Value = serde_json::from_slice(&half.stdout).unwrap();
    assert!(j["steps"].as_u64().unwrap() > 0);
    j.as_object_mut().unwrap().remove("steps");
    std::fs::write(&mid, j.to_string()).unwrap();
    let second = costate(&[
        "propagate",
        "polar_mass",
        "--point",
        mid.to_str().unwrap(),
        "--to",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let a: serde_json::Value = serde_json::from_slice(&whole.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&second.stdout).unwrap();
    assert_eq!(a["t"], 2.0);
    for k in ["r", "theta", "u", "v", "m"] {
        let (x, y) = (
            a["state"][k].as_f64().unwrap(),
            b["state"][k].as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-9, "{k}: {x} vs {y}");
    }
    assert!(dir.join("trajectory.csv").exists());
    for (args, needle) in [
        (vec!["--to", "2", "--atol", "0"], "--atol"),
        (vec!["--to", "-1"], "before"),
        (vec!["--to", "2", "--rtol", "0"], "--rtol"),
    ] {
        let mut all = vec!["propagate", "polar_mass", "--point", p.to_str().unwrap()];
        all.extend(args);
        let o = costate(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(text(&o.stderr).contains(needle), "{}", text(&o.stderr));
    }
    let o = costate(&[
        "propagate",
        "polar_mass",
        "--point",
        "/dev/zero",
        "--to",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("larger than"),
        "{}",
        text(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missions_lists_every_shipped_mission() {
    let o = costate(&["missions"]);
    assert_eq!(o.status.code(), Some(0));
    let t = text(&o.stdout);
    for m in ["max-radius", "geo-min-time", "double-integrator"] {
        assert!(t.lines().any(|l| l.starts_with(m)), "{t}");
    }
}

/// The last arc may end on an event: the event function becomes a final
/// target with its own multiplier, and the final time is free (H condition).
#[test]
fn a_final_event_is_a_terminal_condition_with_a_multiplier() {
    let text = include_str!("../missions/double-integrator.toml")
        .replace(
            "  { name = \"tf\", guess = 3.0, min = 0, doc = \"final time\" },\n",
            "",
        )
        .replace("  { name = \"v\", expr = \"v = 0\" },\n", "")
        .replace(
            "end = { at = \"tf\" }",
            "end = { event = \"v\", direction = \"falling\", max = \"100\" }",
        );
    assert!(text.contains("event = \"v\""));
    let m = costate_models::missions::Mission::from_toml("event-end.toml", &text).unwrap();
    let audit = m.mission.audit().unwrap();
    assert!(audit.contains("nu_brake_event"), "{audit}");
    assert!(audit.contains("H(tf): H = 1"), "{audit}");
    let (o, _) = m.solve().unwrap();
    assert!(o.converged, "{:?}", o.error);
    assert!((o.figure("t1").unwrap() - 1.0).abs() < 1e-10);
    assert!((o.figure("tf").unwrap() - 2.0).abs() < 1e-10);
}
