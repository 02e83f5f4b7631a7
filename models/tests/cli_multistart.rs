//! `costate solve MISSION --starts N`: the distinct solutions of many
//! perturbed guesses, reproducible from the seed whatever the thread count,
//! the best one first and identical to what a single solve from its start
//! gives; bad multi-start options are clear errors.

use std::process::{Command, Output};

use serde_json::Value;

fn costate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .output()
        .expect("run the costate binary")
}

fn json(o: &Output) -> Value {
    assert!(
        o.status.code() == Some(0),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

#[test]
fn geo_min_time_finds_several_extremals_and_ranks_the_minimum_first() {
    // Wide guesses (each unknown x (1 + 1.5 U(-1, 1))) reach other extremals
    // of the minimum-time problem (longer transfers); the declared guess's
    // solution is the fastest.
    let args = [
        "solve",
        "geo-min-time",
        "--json",
        "--starts",
        "40",
        "--spread",
        "1.5",
        "--seed",
        "1",
    ];
    let two = json(&costate(&[&args[..], &["--jobs", "2"]].concat()));
    let m = &two["multistart"];
    assert_eq!(m["starts"], 40);
    let sols = m["solutions"].as_array().unwrap();
    assert!(sols.len() >= 2, "one extremal only: {m}");
    let obj: Vec<f64> = sols
        .iter()
        .map(|s| s["objective"].as_f64().unwrap())
        .collect();
    assert!(
        obj.windows(2).all(|w| w[0] < w[1]),
        "not ranked, minimum first: {obj:?}"
    );
    let counted: u64 = sols.iter().map(|s| s["count"].as_u64().unwrap()).sum();
    assert_eq!(Some(counted), m["converged"].as_u64());
    // The object is the best solution's, and a plain solve finds the same.
    let single = json(&costate(&["solve", "geo-min-time", "--json"]));
    assert_eq!(two["converged"], true);
    for (k, v) in single["unknowns"].as_object().unwrap() {
        let (a, b) = (v.as_f64().unwrap(), two["unknowns"][k].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-8 * (1.0 + a.abs()), "{k}: {a} vs {b}");
    }
    // Same seed, one thread: the same starts and the same solutions.
    let one = json(&costate(&[&args[..], &["--jobs", "1"]].concat()));
    assert_eq!(one["multistart"], two["multistart"]);
}

#[test]
fn a_different_seed_draws_different_guesses() {
    let run = |seed: &str| {
        json(&costate(&[
            "solve",
            "max-radius",
            "--json",
            "--starts",
            "6",
            "--spread",
            "0.3",
            "--seed",
            seed,
        ]))
    };
    let (a, b) = (run("1"), run("2"));
    // Within +-30 % every max-radius guess converges to the one solution.
    for j in [&a, &b] {
        let m = &j["multistart"];
        assert_eq!(m["converged"], 6, "{m}");
        assert_eq!(m["solutions"].as_array().unwrap().len(), 1, "{m}");
        let r = j["figures"]["r_tf"].as_f64().unwrap();
        let obj = m["solutions"][0]["objective"].as_f64().unwrap();
        assert!((r - obj).abs() < 1e-12, "objective {obj} is not r(tf) {r}");
    }
    // Start 0 is the declared guess in both runs; the others differ.
    let its = |j: &Value| -> Vec<u64> {
        j["multistart"]["per_start"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["iterations"].as_u64().unwrap())
            .collect()
    };
    let (ia, ib) = (its(&a), its(&b));
    assert_eq!(ia[0], ib[0]);
    assert_ne!(ia[1..], ib[1..], "seeds 1 and 2 drew the same guesses");
}

#[test]
fn bad_multistart_options_are_errors_with_exit_2() {
    for (args, says) in [
        (vec!["--starts", "0"], "--starts 0"),
        (vec!["--starts", "3", "--spread", "nan"], "--spread"),
        (vec!["--starts", "3", "--spread=-1"], "--spread"),
        (vec!["--starts", "3", "--jobs", "0"], "--jobs"),
        (vec!["--spread", "0.2"], "--starts"),
        (
            vec!["--starts", "3", "--continue", "tf=3.32:4"],
            "--continue",
        ),
    ] {
        let o = costate(&[&["solve", "max-radius"][..], &args].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}
