//! `costate solve` as a user runs it: exit codes, the one-object JSON contract,
//! the written files, and clear errors for bad `--set` values.

use std::process::{Command, Output};

fn costate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .output()
        .expect("run the costate binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn json_mode_prints_exactly_one_converged_object() {
    let o = costate(&["solve", "max-radius", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let mut stream = serde_json::Deserializer::from_str(&text).into_iter::<serde_json::Value>();
    let j = stream.next().expect("one object").expect("valid JSON");
    assert!(stream.next().is_none(), "more than one JSON value: {text}");
    assert_eq!(j["mission"], "max-radius");
    assert_eq!(j["converged"], true);
    assert!(j["residual_norm"].as_f64().unwrap() < 1e-10);
    let r = j["figures"]["r_tf"].as_f64().unwrap();
    assert!((r - 1.525).abs() < 5e-4, "{r}");
    assert!(j["unknowns"]["lam_u0"].is_number());
}

#[test]
fn text_mode_reports_and_writes_csv_and_svg() {
    let dir = std::env::temp_dir().join(format!("costate-solve-test-{}", std::process::id()));
    let o = costate(&["solve", "max-radius", "--out", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("converged: residual norm"), "{text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("r(tf) = "))
        .expect("r(tf) line");
    let r: f64 = line["r(tf) = ".len()..].trim().parse().unwrap();
    assert!((r - 1.525).abs() < 5e-4);
    assert!(
        line.trim().len() >= "r(tf) = 1.525278".len(),
        "six digits at least: {line}"
    );
    assert!(text.contains("lam_r0"));
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,r,theta,u,v,m,lam_r"), "{header}");
    assert!(csv.lines().count() > 50);
    let svg = std::fs::read_to_string(dir.join("trajectory.svg")).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("<polyline"),
        "not an SVG plot"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn set_changes_parameters() {
    let o = costate(&[
        "solve",
        "max-radius",
        "--json",
        "--set",
        "thrust=0.1",
        "--set",
        "tf=4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let r = j["figures"]["r_tf"].as_f64().unwrap();
    assert!(
        (r - 1.525).abs() > 1e-3,
        "thrust and tf must change r(tf): {r}"
    );
}

#[test]
fn bad_command_lines_are_clear_errors() {
    for (args, needle) in [
        (
            vec!["solve", "max-radius", "--set", "bogus=1"],
            "no setting `bogus`",
        ),
        (
            vec!["solve", "max-radius", "--set", "thrust=abc"],
            "not a number",
        ),
        (vec!["solve", "max-radius", "--set", "thrust=inf"], "finite"),
        (vec!["solve", "max-radius", "--set", "thrust=NaN"], "finite"),
        (vec!["solve", "max-radius", "--set", "thrust"], "NAME=VALUE"),
        (
            vec!["solve", "max-radius", "--set", "m0=-1"],
            "setting `m0` = -1 is outside its range",
        ),
        (
            vec!["solve", "max-radius", "--set", "thrust=1e300"],
            "setting `thrust`",
        ),
        (
            vec!["solve", "max-radius", "--set", "tf=4", "--set", "tf=5"],
            "given twice",
        ),
        (vec!["solve", "max-radius", "--tolerance", "0"], "tolerance"),
        (
            vec!["solve", "max-radius", "--tolerance", "NaN"],
            "tolerance",
        ),
        (vec!["solve", "max-radius", "--max-step", "0"], "step cap"),
        (
            vec!["solve", "max-radius", "--max-iterations", "0"],
            "iteration limit",
        ),
        (
            vec!["solve", "max-radius", "--continue", "tf=3.32"],
            "NAME=FROM:TO",
        ),
        (
            vec!["solve", "max-radius", "--set", "rtol=0"],
            "setting `rtol`",
        ),
        (vec!["solve", "no-such-mission"], "unknown mission"),
    ] {
        let o = costate(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn a_run_that_does_not_converge_prints_the_object_and_exits_nonzero() {
    let o = costate(&["solve", "max-radius", "--json", "--set", "thrust=0"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["converged"], false);
    assert!(j["error"].as_str().unwrap().contains("singular"), "{j}");
    assert!(stderr(&o).contains("did not converge"));
}

#[test]
fn differenced_partials_reach_the_same_solution() {
    let a = costate(&["solve", "max-radius", "--json"]);
    let b = costate(&["solve", "max-radius", "--json", "--partials", "differences"]);
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    let ja: serde_json::Value = serde_json::from_str(&stdout(&a)).unwrap();
    let jb: serde_json::Value = serde_json::from_str(&stdout(&b)).unwrap();
    let (ra, rb) = (
        ja["figures"]["r_tf"].as_f64().unwrap(),
        jb["figures"]["r_tf"].as_f64().unwrap(),
    );
    assert!((ra - rb).abs() < 1e-9, "{ra} vs {rb}");
    let bad = costate(&["solve", "max-radius", "--partials", "bogus"]);
    assert_eq!(bad.status.code(), Some(2));
}
