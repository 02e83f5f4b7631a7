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
