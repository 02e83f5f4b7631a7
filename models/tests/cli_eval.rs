//! The `costate` program as a process: `list`, `eval` (docs/cli.md contract) and
//! `audit`, with good and bad input. Bad input must give a message on standard
//! error, nothing on standard output, a non-zero exit and no panic.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::{json, Value};

fn costate(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the costate binary runs");
    {
        let mut input = child.stdin.take().unwrap();
        if let Some(text) = stdin {
            // The program may exit before reading (an unknown model is reported
            // first), which closes the pipe: that is not a test failure.
            let _ = input.write_all(text.as_bytes());
        }
    }
    child.wait_with_output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Run `costate eval MODEL --point -` with `point` on standard input.
fn eval_stdin(model: &str, point: &str) -> Output {
    costate(&["eval", model, "--point", "-"], Some(point))
}

/// Assert a clean failure whose message contains `needle`.
fn assert_fails(out: &Output, needle: &str) {
    let err = text(&out.stderr);
    assert!(
        !out.status.success(),
        "expected failure, got success: {}",
        text(&out.stdout)
    );
    assert!(
        out.stdout.is_empty(),
        "nothing on stdout on failure: {}",
        text(&out.stdout)
    );
    assert!(
        !err.contains("panicked"),
        "a panic is not an error message: {err}"
    );
    assert!(
        err.contains(needle),
        "stderr {err:?} should mention {needle:?}"
    );
}

fn launch_point() -> Value {
    json!({"t": 120.0,
           "state": {"r": [6578.0, 812.0, -240.0], "v": [-0.9, 7.62, 0.35],
                     "f": [0.3528, 0.9072, 0.2016]},
           "costate": {"mu": [1.3e-3, -2.1e-3, 0.4e-3], "lambda": [0.31, 0.83, 0.12],
                       "sigma": [0.7, -1.9, 3.1]},
           "params": {"gm": 398600.4418, "a": 0.0213, "omega_max": 0.0279}})
}

fn with(mut point: Value, edit: impl FnOnce(&mut Value)) -> String {
    edit(&mut point);
    point.to_string()
}

#[test]
fn list_prints_one_line_per_model() {
    let out = costate(&["list"], None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let names: Vec<&str> = stdout
        .lines()
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .collect();
    for model in [
        "polar_veubeke",
        "orbital_veubeke",
        "launch_singular_planar",
        "launch_regular_planar",
        "launch_regular_free",
        "space_tug",
    ] {
        assert_eq!(
            names.iter().filter(|n| **n == model).count(),
            1,
            "{model} in {stdout}"
        );
    }
}

#[test]
fn eval_prints_the_contract_json_for_a_good_point() {
    let dir = std::env::temp_dir().join(format!("costate-cli-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("point.json");
    std::fs::write(&file, launch_point().to_string()).unwrap();
    let out = costate(
        &[
            "eval",
            "launch_regular_free",
            "--point",
            file.to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("stdout is one JSON object");
    assert_eq!(v["model"], "launch_regular_free");
    let order: Vec<&str> = v["order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    let mut want = Vec::new();
    for name in ["r", "v", "f", "mu", "lambda", "sigma"] {
        for k in 0..3 {
            want.push(format!("{name}[{k}]"));
        }
    }
    assert_eq!(order, want);
    let rhs = v["rhs"].as_array().unwrap();
    assert_eq!(rhs.len(), 18);
    // r' = v and lambda' = -mu (2b), (3a): exact, whatever else the model does.
    assert_eq!(rhs[0], -0.9);
    assert_eq!(rhs[2], 0.35);
    assert_eq!(rhs[12], -1.3e-3);
    let jac = v["jacobian"].as_array().unwrap();
    assert_eq!(jac.len(), 18);
    assert!(jac.iter().all(|row| row.as_array().unwrap().len() == 18));
    // d r[0]' / d v[0] = 1.
    assert_eq!(jac[0][3], 1.0);
    assert!(v["hamiltonian"].as_f64().unwrap().is_finite());

    // The same point on standard input gives the same output.
    let piped = eval_stdin("launch_regular_free", &launch_point().to_string());
    assert!(piped.status.success());
    assert_eq!(piped.stdout, out.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eval_accepts_scalar_models() {
    let point = json!({"t": 0.0,
        "state": {"r": 1.1, "theta": 0.4, "u_r": 0.05, "u_theta": 0.97, "mu": 1.2},
        "costate": {"lam_r": -0.3, "lam_theta": 0.15, "lam_ur": 0.6, "lam_utheta": 0.8, "lam_mu": -0.45},
        "params": {"a": 0.1, "c": 0.6, "xi": 1.0}});
    let out = eval_stdin("polar_veubeke", &point.to_string());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["order"][4], "mu");
    assert_eq!(v["order"][9], "lam_mu");
    // r' = u_r.
    assert_eq!(v["rhs"][0], 0.05);
}

#[test]
fn eval_rejects_an_unknown_model() {
    let out = eval_stdin("launch_free", &launch_point().to_string());
    assert_fails(&out, "unknown model 'launch_free'");
}

#[test]
fn eval_rejects_missing_and_extra_names() {
    let missing = with(launch_point(), |p| {
        p["costate"].as_object_mut().unwrap().remove("sigma");
    });
    assert_fails(
        &eval_stdin("launch_regular_free", &missing),
        "costate: missing 'sigma'",
    );

    let extra = with(launch_point(), |p| p["params"]["n"] = json!([0, 0, 1]));
    assert_fails(
        &eval_stdin("launch_regular_free", &extra),
        "params: unknown name 'n'",
    );

    let misplaced = with(launch_point(), |p| {
        let mu = p["costate"].as_object_mut().unwrap().remove("mu").unwrap();
        p["state"]["mu"] = mu;
    });
    assert_fails(
        &eval_stdin("launch_regular_free", &misplaced),
        "under \"costate\"",
    );

    let no_t = with(launch_point(), |p| {
        p.as_object_mut().unwrap().remove("t");
    });
    assert_fails(&eval_stdin("launch_regular_free", &no_t), "missing key 't'");
}

#[test]
fn eval_rejects_wrong_lengths_and_shapes() {
    let short = with(launch_point(), |p| p["state"]["v"] = json!([1.0, 2.0]));
    assert_fails(&eval_stdin("launch_regular_free", &short), "instead of 3");
    let long = with(launch_point(), |p| {
        p["costate"]["lambda"] = json!([1, 2, 3, 4])
    });
    assert_fails(
        &eval_stdin("launch_regular_free", &long),
        "4 elements instead of 3",
    );
    let scalar = with(launch_point(), |p| p["params"]["gm"] = json!([1, 2, 3]));
    assert_fails(&eval_stdin("launch_regular_free", &scalar), "is a scalar");
}

#[test]
fn eval_rejects_non_finite_values() {
    // JSON has no NaN or infinity; an overflowing literal and a string are the ways to try.
    let huge = launch_point().to_string().replace("6578.0", "1e999");
    assert_fails(&eval_stdin("launch_regular_free", &huge), "malformed JSON");
    let nan = with(launch_point(), |p| p["state"]["r"][0] = json!("NaN"));
    assert_fails(
        &eval_stdin("launch_regular_free", &nan),
        "state.r[0]: expected a number",
    );
    // A point where the model itself is singular (r = 0).
    let origin = with(launch_point(), |p| p["state"]["r"] = json!([0, 0, 0]));
    assert_fails(&eval_stdin("launch_regular_free", &origin), "not finite");
}

#[test]
fn eval_rejects_malformed_json_and_unreadable_files() {
    assert_fails(
        &eval_stdin("launch_regular_free", "{\"t\": 0,"),
        "malformed JSON in standard input",
    );
    assert_fails(&eval_stdin("launch_regular_free", ""), "malformed JSON");
    let out = costate(
        &[
            "eval",
            "launch_regular_free",
            "--point",
            "/nonexistent/point.json",
        ],
        None,
    );
    assert_fails(&out, "cannot read '/nonexistent/point.json'");
    let twice = launch_point()
        .to_string()
        .replacen("\"gm\":", "\"gm\":1.0,\"gm\":", 1);
    assert_fails(
        &eval_stdin("launch_regular_free", &twice),
        "key 'gm' appears twice",
    );
    let out = costate(&["eval", "launch_regular_free"], None);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("--point"));
}

#[test]
fn audit_prints_the_derived_equations() {
    let out = costate(&["audit", "launch_regular_free"], None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let plain = text(&out.stdout);
    assert!(
        plain.contains("sigma") && plain.contains("lambda"),
        "{plain}"
    );
    let out = costate(&["audit", "launch_regular_free", "--latex"], None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let latex = text(&out.stdout);
    assert!(latex.contains('\\'), "LaTeX has commands: {latex}");
    assert_ne!(plain, latex);
    assert_fails(
        &costate(&["audit", "nonesuch"], None),
        "unknown model 'nonesuch'",
    );
}

/// What the program reads and what it echoes are bounded: a megabyte-long
/// unknown key or model name gives a one-line message, and an endless input
/// stops at the size limit.
#[test]
fn huge_or_endless_input_gives_a_short_error() {
    let key = "k".repeat(1 << 20);
    let point = format!(r#"{{"t": 0, "{key}": 1}}"#);
    let out = eval_stdin("polar_mass", &point);
    assert_fails(&out, "unknown key 'kkkk");
    assert!(
        out.stderr.len() < 400,
        "{} bytes of message",
        out.stderr.len()
    );

    // One argument is at most 128 KiB on Linux.
    let name = "k".repeat(100_000);
    let out = costate(&["eval", &name, "--point", "-"], Some("{}"));
    assert_fails(&out, "unknown model 'kkkk");
    assert!(
        out.stderr.len() < 2000,
        "{} bytes of message",
        out.stderr.len()
    );

    if std::path::Path::new("/dev/zero").exists() {
        let out = costate(&["eval", "polar_mass", "--point", "/dev/zero"], None);
        assert_fails(&out, "larger than 4194304 bytes");
    }
}
