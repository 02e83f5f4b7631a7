//! `costate sweep` and `costate merge` as a user (or a cluster) runs them:
//! a sweep killed with SIGKILL and restarted ends with the same bytes as an
//! uninterrupted one, shards merge to the unsharded result, and foreign or
//! malformed inputs are refused with exit status 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A 5 x 9 grid around the Bryson-Ho data (thrust 0.1405, tf 3.32), where
/// every point converges; tf is the continuation direction (5 lines of 9).
const GRID: [&str; 4] = [
    "--set",
    "thrust=0.13,0.135,0.14,0.145,0.15",
    "--set",
    "tf=3.1:3.5:9",
];
const POINTS: usize = 45;

fn costate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(args)
        .output()
        .expect("run the costate binary")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("costate-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", "max-radius"];
    args.extend(GRID);
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    costate(&args)
}

fn results(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("results.jsonl")).unwrap_or_default()
}

/// The uninterrupted reference, with two workers.
fn reference(root: &Path) -> String {
    let dir = root.join("reference");
    let o = sweep(&dir, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = results(&dir);
    assert_eq!(text.lines().count(), POINTS);
    for l in text.lines() {
        let j: serde_json::Value = serde_json::from_str(l).unwrap();
        assert_eq!(j["mission"], "max-radius");
        assert_eq!(j["converged"], true, "{l}");
        assert!(j["settings"]["thrust"].is_number() && j["settings"]["tf"].is_number());
        assert!(j["figures"]["r_tf"].as_f64().unwrap() > 1.4);
        assert!(j["unknowns"]["lam_r0"].is_number());
    }
    // Continuation works: points after the first of a line start from their
    // neighbour and need fewer Newton steps than a cold start.
    let steps: Vec<u64> = text
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["iterations"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert!(steps[1] < steps[0], "{steps:?}");
    text
}

#[test]
fn killed_with_sigkill_and_resumed_gives_the_uninterrupted_bytes() {
    let root = scratch("kill");
    let expected = reference(&root);
    let dir = root.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(["sweep", "max-radius"])
        .args(GRID)
        .args(["--out", dir.to_str().unwrap(), "--jobs", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while results(&dir).lines().count() < 3 {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no results appeared"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL on Unix: no chance to clean up
    child.wait().unwrap();
    let partial = results(&dir);
    let done = partial.lines().count();
    assert!(
        (3..POINTS).contains(&done),
        "killed after {done} points: not mid-run"
    );

    let o = sweep(&dir, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains(&format!("{done} already done")), "{out}");
    assert_eq!(results(&dir), expected);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_partial_last_line_is_cut_and_its_point_solved_again() {
    let root = scratch("partial");
    let expected = reference(&root);
    let dir = root.join("reference");
    // The state a kill in the middle of a write leaves: complete lines, then
    // the first half of one more.
    let lines: Vec<&str> = expected.lines().collect();
    let mut cut = lines[..20].join("\n");
    cut.push('\n');
    cut.push_str(&lines[20][..lines[20].len() / 2]);
    std::fs::write(dir.join("results.jsonl"), &cut).unwrap();
    let o = sweep(&dir, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("partial last line"), "{}", stderr(&o));
    assert_eq!(results(&dir), expected);
    // The progress bar's last report (stderr is not a terminal here: plain lines).
    assert!(
        stderr(&o).contains(&format!("{POINTS}/{POINTS} points, 0 failed")),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn shards_merge_to_the_unsharded_results() {
    let root = scratch("shards");
    let expected = reference(&root);
    // Slurm's 1-based task ids: 1/2 and 2/2 (the same shard as 0/2).
    let (a, b) = (root.join("a"), root.join("b"));
    for (dir, spec) in [(&a, "1/2"), (&b, "2/2")] {
        let o = sweep(dir, &["--shard", spec, "--jobs", "1", "--quiet"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let (na, nb) = (results(&a).lines().count(), results(&b).lines().count());
    assert_eq!(
        (na, nb),
        (18, 27),
        "lines 1, 3 and lines 0, 2, 4 of 9 points"
    );
    let merged = root.join("merged");
    let o = costate(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(results(&merged), expected);
    // The merged directory is the unsharded sweep's: the command resumes it
    // with nothing left to do.
    let o = sweep(&merged, &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 solved now"));
    assert_eq!(results(&merged), expected);

    // One shard alone: merged with a warning, and the unsharded command
    // fills in the missing lines.
    let half = root.join("half");
    let o = costate(&[
        "merge",
        a.to_str().unwrap(),
        "--out",
        half.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("27 of 45 points are missing"),
        "{}",
        stderr(&o)
    );
    let o = sweep(&half, &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(results(&half), expected);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn foreign_and_malformed_shards_are_refused() {
    let root = scratch("foreign");
    let a = root.join("a");
    let o = sweep(&a, &["--shard", "0/2", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A shard of another grid (one thrust value fewer).
    let foreign = root.join("foreign");
    let o = costate(&[
        "sweep",
        "max-radius",
        "--set",
        "thrust=0.13,0.135",
        "--set",
        "tf=3.1:3.5:9",
        "--out",
        foreign.to_str().unwrap(),
        "--shard",
        "1/2",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = root.join("out");
    let merge = |inputs: &[&Path]| {
        let mut args = vec!["merge".to_string()];
        args.extend(inputs.iter().map(|p| p.to_str().unwrap().to_string()));
        args.extend(["--out".to_string(), out.to_str().unwrap().to_string()]);
        costate(&args.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let o = merge(&[&a, &foreign]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("different sweeps"), "{}", stderr(&o));
    assert!(
        !out.join("results.jsonl").exists(),
        "a refused merge wrote output"
    );

    // Rerunning a sweep with another grid into a directory is refused too.
    let o = costate(&[
        "sweep",
        "max-radius",
        "--set",
        "thrust=0.13,0.135",
        "--set",
        "tf=3.1:3.5:9",
        "--out",
        a.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds a different sweep"),
        "{}",
        stderr(&o)
    );

    // Malformed lines: garbage, a point of another grid, a line of the other
    // shard. Each is refused by merge and by a resume, naming the line.
    let good = results(&a);
    let first = good.lines().next().unwrap().to_string();
    // The foreign shard solved thrust 0.135: line 1 of this grid, shard 1/2.
    let other_shard = results(&foreign).lines().next().unwrap().to_string();
    assert!(other_shard.contains("\"thrust\":0.135"), "{other_shard}");
    let off_grid = first.replace("\"thrust\":0.13", "\"thrust\":0.131");
    assert_ne!(off_grid, first);
    for (bad, why) in [
        ("{\"converged\": tru".to_string(), "not valid JSON"),
        (off_grid, "not a point of this sweep"),
        (other_shard, "not in shard"),
        (
            "{\"mission\":\"max-radius\",\"converged\":true}".to_string(),
            "no \"unknowns\"",
        ),
    ] {
        let broken = root.join("broken");
        let _ = std::fs::remove_dir_all(&broken);
        std::fs::create_dir_all(&broken).unwrap();
        std::fs::copy(a.join("sweep.json"), broken.join("sweep.json")).unwrap();
        std::fs::write(
            broken.join("results.jsonl"),
            format!("{first}\n{bad}\n{}", &good[first.len() + 1..]),
        )
        .unwrap();
        let o = merge(&[&broken]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&o).contains("line 2") && stderr(&o).contains(why),
            "{}",
            stderr(&o)
        );
        let o = sweep(&broken, &["--shard", "0/2", "--quiet"]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(stderr(&o).contains(why), "{}", stderr(&o));
    }
    // Not a sweep directory at all.
    let o = merge(&[&root.join("nothing")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.join("results.jsonl").exists());
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn bad_command_lines_exit_2_before_solving() {
    let root = scratch("bad");
    let file = root.join("a-file");
    std::fs::write(&file, "").unwrap();
    let under_file = file.join("out");
    let out = root.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["max-radius", "--set", "thrust=", "--out", o],
            "empty value list",
        ),
        (
            vec!["max-radius", "--set", "thrust=0.1,,0.2", "--out", o],
            "empty value",
        ),
        (
            vec!["max-radius", "--set", "thrust=0.1,abc", "--out", o],
            "not a number",
        ),
        (
            vec!["max-radius", "--set", "thrust=0.1,inf", "--out", o],
            "finite",
        ),
        (
            vec!["max-radius", "--set", "thrust", "--out", o],
            "NAME=V1,V2",
        ),
        (
            vec!["max-radius", "--set", "tf=3,3", "--out", o],
            "listed twice",
        ),
        (
            vec!["max-radius", "--set", "tf=3", "--set", "tf=4", "--out", o],
            "given twice",
        ),
        (
            vec!["max-radius", "--set", "nosuch=1,2", "--out", o],
            "no setting `nosuch`",
        ),
        (
            vec!["max-radius", "--set", "tf=3,20", "--out", o],
            "mass runs out",
        ),
        (
            vec!["no-such-mission", "--set", "tf=3", "--out", o],
            "unknown mission",
        ),
        (
            vec!["max-radius", "--set", "tf=3", "--out", o, "--shard", "3/2"],
            "--shard",
        ),
        (
            vec!["max-radius", "--set", "tf=3", "--out", o, "--shard", "1/0"],
            "--shard",
        ),
        (
            vec!["max-radius", "--set", "tf=3", "--out", o, "--shard", "x"],
            "--shard",
        ),
        (
            vec!["max-radius", "--set", "tf=3", "--out", o, "--jobs", "0"],
            "--jobs",
        ),
        (
            vec![
                "max-radius",
                "--set",
                "tf=3",
                "--out",
                under_file.to_str().unwrap(),
            ],
            "cannot create",
        ),
    ];
    for (args, why) in cases {
        let mut full = vec!["sweep"];
        full.extend(&args);
        let r = costate(&full);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(why), "{args:?}: {}", stderr(&r));
        assert!(
            !out.join("results.jsonl").exists(),
            "{args:?} solved something"
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn plot_draws_one_curve_per_group_value() {
    let root = scratch("plot");
    reference(&root);
    let dir = root.join("reference");
    let svg = root.join("r_tf.svg");
    let o = costate(&[
        "plot",
        dir.to_str().unwrap(),
        "--x",
        "tf",
        "--y",
        "r_tf",
        "--group",
        "thrust",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("5 curves, 45 points"));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("<svg") && text.contains("thrust = 0.145"),
        "no legend"
    );
    // Curves are drawn 2 px wide (axes and ticks 1 px): 5 curves and their
    // 5 legend samples, and a marker per point.
    let wide = text
        .split("<polyline")
        .filter(|e| e.split('>').next().unwrap().contains("stroke-width=\"2\""))
        .count();
    assert_eq!(wide, 10);
    assert_eq!(text.matches("<circle").count(), 45);
    // Without --group, thrust varies too: the points are ambiguous.
    let o = costate(&[
        "plot",
        dir.to_str().unwrap(),
        "--x",
        "tf",
        "--y",
        "r_tf",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--where"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_200_point_sweep_finishes_with_a_progress_bar() {
    let root = scratch("200");
    let dir = root.join("s");
    let o = costate(&[
        "sweep",
        "max-radius",
        "--set",
        "thrust=0.12:0.16:20",
        "--set",
        "tf=3.0:3.6:10",
        "--out",
        dir.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    let last = err.lines().last().unwrap();
    assert!(
        last.starts_with("[##############################] 200/200 points, 0 failed, "),
        "{err}"
    );
    assert!(last.contains("points/s, done"), "{last}");
    assert_eq!(results(&dir).lines().count(), 200);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn continuation_reaches_points_a_cold_start_misses_and_failures_are_recorded() {
    // From the default guess, tf = 10 does not converge directly (the solve
    // command would continue from the declared start; that is turned off)...
    let o = costate(&[
        "solve",
        "max-radius",
        "--json",
        "--no-continuation",
        "--set",
        "tf=10",
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "tf = 10 converged from a cold start"
    );
    // ...but walking tf up from 3.32, each point warm-started from the last,
    // it does. Zero thrust never converges (singular Jacobian): those points
    // are recorded as unconverged, with the error, and counted as failures.
    let root = scratch("continuation");
    let dir = root.join("s");
    let o = costate(&[
        "sweep",
        "max-radius",
        "--set",
        "thrust=0,0.1405",
        "--set",
        "tf=3.32,4,5,6,7,8,9,10",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("16 points"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("8 unconverged"));
    assert!(
        stderr(&o).contains("16/16 points, 8 failed"),
        "{}",
        stderr(&o)
    );
    let lines: Vec<serde_json::Value> = results(&dir)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 16);
    for j in &lines[..8] {
        assert_eq!(j["settings"]["thrust"], 0.0);
        assert_eq!(j["converged"], false);
        assert!(j["error"].as_str().unwrap().contains("singular"), "{j}");
    }
    for j in &lines[8..] {
        assert_eq!(j["converged"], true, "{j}");
        assert!(j.get("error").is_none());
    }
    let last = &lines[15];
    assert_eq!(last["settings"]["tf"], 10.0);
    assert!(last["figures"]["r_tf"].as_f64().unwrap() > 8.0, "{last}");
    let _ = std::fs::remove_dir_all(&root);
}
