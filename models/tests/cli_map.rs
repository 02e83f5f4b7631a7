//! `costate map FROM TO --point FILE` as a process (docs/cli.md contract): the
//! image is in the `eval` input format, so `eval` and `propagate` of TO take it
//! and mapping it back returns the point; undeclared pairs and singular points
//! are refused with a message, exit 2 and nothing on standard output.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::{json, Value};

fn costate(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the costate binary runs");
    {
        let mut input = child.stdin.take().unwrap();
        // The program may exit before reading (a refused pair), closing the pipe.
        let _ = input.write_all(stdin.as_bytes());
    }
    child.wait_with_output().unwrap()
}

fn polar_point(xi: f64, u_theta: f64) -> String {
    json!({"t": 0.3,
        "state": {"r": 1.05, "theta": 0.3, "u_r": 0.04, "u_theta": u_theta, "mu": 1.1},
        "costate": {"lam_r": 0.9, "lam_theta": 0.25, "lam_ur": 0.45, "lam_utheta": 1.2, "lam_mu": -0.8},
        "params": {"a": 0.1, "c": 0.5, "xi": xi}})
    .to_string()
}

fn ok_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn refused(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(out.stdout.is_empty());
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(needle), "{err:?} should mention {needle:?}");
}

#[test]
fn map_output_feeds_eval_propagate_and_maps_back() {
    let p = polar_point(1.0, 0.99);
    let o = ok_json(&costate(
        &["map", "polar_veubeke", "orbital_veubeke", "--point", "-"],
        &p,
    ));
    // t is TO's independent variable: Phi = c ln mu (4.1); the old t is a state.
    assert!((o["t"].as_f64().unwrap() - 0.5 * 1.1f64.ln()).abs() < 1e-15);
    assert_eq!(o["state"]["t"].as_f64(), Some(0.3));
    assert!((o["state"]["z"].as_f64().unwrap() - 1.0 / (1.05 * 0.99)).abs() < 1e-15);
    let text = o.to_string();
    let e = ok_json(&costate(
        &["eval", "orbital_veubeke", "--point", "-"],
        &text,
    ));
    // M = -mu lam_mu / c ((4.3) with 1/c) at the image
    let m = e["hamiltonian"].as_f64().unwrap();
    assert!((m - 1.1 * 0.8 / 0.5).abs() < 1e-13, "M = {m}");
    let to = format!("{}", o["t"].as_f64().unwrap() + 0.02);
    let prop = ok_json(&costate(
        &[
            "propagate",
            "orbital_veubeke",
            "--point",
            "-",
            "--to",
            &to,
            "--json",
        ],
        &text,
    ));
    assert!(prop["state"]["t"].as_f64().unwrap() > 0.3);
    let back = ok_json(&costate(
        &["map", "orbital_veubeke", "polar_veubeke", "--point", "-"],
        &text,
    ));
    let orig: Value = serde_json::from_str(&p).unwrap();
    for section in ["state", "costate", "params"] {
        for (k, v) in orig[section].as_object().unwrap() {
            let (a, b) = (v.as_f64().unwrap(), back[section][k].as_f64().unwrap());
            assert!(
                (a - b).abs() < 1e-13 * (1.0 + a.abs()),
                "{section}.{k}: {a} vs {b}"
            );
        }
    }
    assert!((back["t"].as_f64().unwrap() - 0.3).abs() < 1e-15);
}

#[test]
fn map_refuses_undeclared_pairs_and_singular_points() {
    let p = polar_point(1.0, 0.99);
    refused(
        &costate(&["map", "polar_veubeke", "polar_mass", "--point", "-"], &p),
        "no declared transformation from polar_veubeke to polar_mass",
    );
    refused(
        &costate(
            &["map", "polar_veubeke", "no_such_model", "--point", "-"],
            &p,
        ),
        "no_such_model",
    );
    refused(
        &costate(
            &["map", "polar_veubeke", "orbital_veubeke", "--point", "-"],
            &polar_point(0.0, 0.99),
        ),
        "xi = 0",
    );
    refused(
        &costate(
            &["map", "polar_veubeke", "orbital_veubeke", "--point", "-"],
            &polar_point(1.0, -0.99),
        ),
        "u_theta",
    );
    let o = json!({"t": 0.0,
        "state": {"t": 0.0, "theta": 0.0, "z": -1.0, "a_orb": 0.1, "b_orb": 0.0},
        "costate": {"lam_t": 0.0, "cap_lam_theta": 0.0, "lam_z": 1.0, "lam_a": 0.1, "lam_b": 0.0},
        "params": {"a": 0.1, "c": 0.5}})
    .to_string();
    refused(
        &costate(
            &["map", "orbital_veubeke", "polar_veubeke", "--point", "-"],
            &o,
        ),
        "z = -1",
    );
}
