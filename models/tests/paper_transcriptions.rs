//! The transcriptions of the papers' printed equations in `models/paper/`
//! against the generated models, through `costate verify`'s library entry
//! point: every corrected (or misprint-free) file agrees, and every printed
//! file differs exactly at the equations its misprints reach, so that the
//! errata documented with the models are demonstrated by the tool itself.

use costate_models::cli::verify::{sample_points, verify, Outcome};
use costate_models::registry;

fn outcomes(model: &str, file: &str) -> Vec<Outcome> {
    let path = format!("{}/paper/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let model = registry::find(model).unwrap();
    verify(model, &text, &sample_points(model, 16)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn differing(model: &str, file: &str) -> Vec<String> {
    outcomes(model, file)
        .into_iter()
        .filter(|o| !o.agrees())
        .map(|o| o.title)
        .collect()
}

#[test]
fn every_corrected_transcription_agrees() {
    for (model, file) in [
        ("launch_singular_free", "launch_singular_free.txt"),
        ("launch_regular_planar", "launch_regular_planar.txt"),
        (
            "launch_singular_planar",
            "launch_singular_planar.corrected.txt",
        ),
        ("launch_regular_free", "launch_regular_free.corrected.txt"),
        ("space_tug", "space_tug.corrected.txt"),
        ("polar_veubeke", "polar_veubeke.corrected.txt"),
        ("orbital_veubeke", "orbital_veubeke.corrected.txt"),
    ] {
        let o = outcomes(model, file);
        assert!(o.len() >= 8, "{file}: only {} equations", o.len());
        let bad: Vec<&Outcome> = o.iter().filter(|o| !o.agrees()).collect();
        assert!(bad.is_empty(), "{file}: {bad:?}");
    }
}

/// TM X-67886 (B1a) and (B3b).
#[test]
fn space_tug_printed_b1a_and_b3b_differ() {
    assert_eq!(
        differing("space_tug", "space_tug.printed.txt"),
        ["(B1a) v'", "(B3b) mu'"]
    );
}

/// TN D-5117: the rate of f at t1- printed without its dots, and the vector
/// term in the scalar rate of lambda-hat . f before (B14).
#[test]
fn tn_d5117_printed_f_dot_and_b14_bracket_differ() {
    assert_eq!(
        differing(
            "launch_singular_planar",
            "launch_singular_planar.printed.txt"
        ),
        ["(f-dot t1-) f'"]
    );
    let o = outcomes("launch_regular_free", "launch_regular_free.printed.txt");
    let bad: Vec<&Outcome> = o.iter().filter(|o| !o.agrees()).collect();
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert_eq!(bad[0].title, "(B14 bracket) lambda_hat_dot_f'");
    assert!(bad[0]
        .note
        .as_deref()
        .unwrap()
        .contains("cannot add a scalar and a 3-vector"));
}

/// de Veubeke (4.3) 1/a for 1/c, seen through s = lambda - M (4.14) against
/// the relight signal (1.18).
#[test]
fn de_veubeke_printed_4_3_differs() {
    assert_eq!(
        differing("polar_veubeke", "polar_veubeke.printed.txt"),
        ["(4.14) relight"]
    );
}

/// de Veubeke (4.14) dM/dPhi = 1/c - s for s/c, and the subscripts of
/// lambda_{u_r} in (4.7), (4.10), (4.11): lambda is then undefined, and so
/// are the equations written with it.
#[test]
fn de_veubeke_printed_4_14_and_subscripts_differ() {
    assert_eq!(
        differing("orbital_veubeke", "orbital_veubeke.printed.txt"),
        [
            "(4.10) let lam",
            "(4.11) sin_psi",
            "(4.11) cos_psi",
            "(4.12) let M",
            "(4.14) s",
            "(4.14) dH/dphi"
        ]
    );
    let o = outcomes("orbital_veubeke", "orbital_veubeke.printed.txt");
    let sin_psi = o.iter().find(|o| o.title == "(4.11) sin_psi").unwrap();
    assert!(sin_psi
        .note
        .as_deref()
        .unwrap()
        .contains("cannot find `lam_ux`"));
    let partial = o.iter().find(|o| o.title == "(4.14) dH/dphi").unwrap();
    assert!(partial.max_relative_difference > 0.1 && partial.note.is_none());
}
