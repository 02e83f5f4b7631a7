//! `costate verify` as a process: exit 0 when every equation agrees, 1 when
//! one differs (with the report on standard output), 2 for a file that does
//! not parse (a message with line and column on standard error).

use std::process::Command;

fn verify(model: &str, file: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_costate"))
        .args(["verify", model, "--against", file])
        .output()
        .expect("the costate binary runs")
}

fn paper(file: &str) -> String {
    format!("{}/paper/{file}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn exit_codes_say_agree_differ_or_unreadable() {
    let out = verify("space_tug", &paper("space_tug.corrected.txt"));
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("(B3b) mu'") && text.contains("11 agree, 0 differ"),
        "{text}"
    );

    let out = verify("space_tug", &paper("space_tug.printed.txt"));
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    let b1a = text.lines().find(|l| l.contains("(B1a) v'")).unwrap();
    assert!(
        b1a.contains("DIFFER") && b1a.contains("components [0], [1], [2] differ"),
        "{b1a}"
    );

    let dir = std::env::temp_dir().join(format!("costate-verify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "# a comment\n(B1) v' = -gm*r/norm(r)^3 +* a;\n").unwrap();
    let out = verify("launch_singular_free", bad.to_str().unwrap());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.txt:2:28:") && err.contains("expected an expression"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--points FILE`: the points of a JSON array in the format of `costate eval`.
#[test]
fn points_are_read_from_a_file() {
    let dir = std::env::temp_dir().join(format!("costate-points-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let points = dir.join("points.json");
    std::fs::write(
        &points,
        r#"[{"t": 0, "state": {"r": [1.02, 0.31, -0.2], "v": [-0.25, 0.93, 0.12]},
             "costate": {"mu": [0.4, -0.7, 0.15], "lambda": [0.6, 0.35, -0.5]},
             "params": {"gm": 1.0, "a": 0.07}}]"#,
    )
    .unwrap();
    let run = |points: &str| {
        Command::new(env!("CARGO_BIN_EXE_costate"))
            .args(["verify", "launch_singular_free", "--against"])
            .arg(paper("launch_singular_free.txt"))
            .args(["--points", points])
            .output()
            .unwrap()
    };
    let out = run(points.to_str().unwrap());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("at 1 point ("), "{text}");
    std::fs::write(&points, r#"[{"t": 0}]"#).unwrap();
    let out = run(points.to_str().unwrap());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("point 0: missing key 'state'"));
    let _ = std::fs::remove_dir_all(&dir);
}
