//! `costate audit` prints the canonical equations of the models declared with
//! 3-vectors as vector equations, the way TN D-5117 and TM X-67886 print them,
//! so that a reader can hold them against (2a)-(3c), (B1) and (B1)-(B3) term
//! by term.

use costate_models::registry;

fn vector_section(model: &str) -> String {
    let text = registry::find(model).unwrap().audit_text().unwrap();
    let start = text
        .find("Canonical equations in vector form")
        .unwrap_or_else(|| panic!("{model}: no vector form in\n{text}"));
    let rest = &text[start..];
    rest[..rest.find("\n\n").unwrap_or(rest.len())].to_string()
}

fn assert_rows(model: &str, rows: &[&str]) {
    let section = vector_section(model);
    for row in rows {
        assert!(
            section.lines().any(|l| l.trim() == *row),
            "{model}: no row `{row}` in\n{section}"
        );
    }
}

#[test]
fn tn_d5117_launch_arcs_print_2a_to_3c_and_b1() {
    // (2a), (2b), (3a), (3b) = (B1); the mu' terms of (3b) in the derivation's order.
    let b1 = [
        "r' = v",
        "v' = -gm r/|r|^3 + a f",
        "mu' = -3 gm (lambda . r) r/|r|^5 + gm lambda/|r|^3",
        "lambda' = -mu",
    ];
    for model in [
        "launch_singular_free",
        "launch_singular_planar",
        "launch_regular_planar",
        "launch_regular_free",
    ] {
        assert_rows(model, &b1);
    }
    // (2c) and (3c) with rho = 0 on the arcs that integrate f.
    for model in ["launch_regular_planar", "launch_regular_free"] {
        assert_rows(
            model,
            &["f' = (omega x f)", "sigma' = -a lambda - (sigma x omega)"],
        );
    }
}

#[test]
fn tm_x67886_space_tug_prints_b1_and_b3() {
    assert_rows(
        "space_tug",
        &[
            "v' = -gm r/|r|^3 + beta c u f/m",
            "r' = v",
            "m' = -beta u",
            "tau' = 1",
            "lambda' = -mu",
            "mu' = -3 gm (lambda . r) r/|r|^5 + gm lambda/|r|^3",
            "sigma' = beta c u (f . lambda)/m^2",
            "rho' = 0",
            // (B4)
            "f = lambda/|lambda|",
        ],
    );
}

#[test]
fn scalar_models_have_no_vector_form() {
    for model in ["polar_mass", "polar_veubeke", "orbital_veubeke"] {
        let text = registry::find(model).unwrap().audit_text().unwrap();
        assert!(!text.contains("in vector form"), "{model}");
        assert!(
            text.contains("Canonical equations, controls held fixed"),
            "{model}"
        );
    }
}

fn block_section(model: &str) -> String {
    let text = registry::find(model).unwrap().audit_text().unwrap();
    let start = text
        .find("Closed-loop Jacobian by blocks")
        .unwrap_or_else(|| panic!("{model}: no Jacobian blocks in\n{text}"));
    let rest = &text[start..];
    rest[..rest.find("\n\n").unwrap_or(rest.len())].to_string()
}

/// (B2) of TN D-5117 by blocks, with the phase-4 delta f printed after (B11):
/// `a (I - f f^T)/|lambda|` with f = lambda/|lambda|, and the `-15 Gm/r^7` term.
#[test]
fn launch_singular_free_jacobian_blocks_are_b2() {
    let blocks = block_section("launch_singular_free");
    for row in [
        "d(v')/d(r) = 3 gm r r^T/|r|^5 - gm I/|r|^3",
        "d(f)/d(lambda) = (I - f f^T)/|lambda|",
        "d(v')/d(lambda) = a (I - f f^T)/|lambda|",
        "d(mu')/d(r) = 15 gm (lambda . r) r r^T/|r|^7 - 3 gm r lambda^T/|r|^5 - 3 gm (lambda . r) I/|r|^5 - 3 gm lambda r^T/|r|^5",
        "d(mu')/d(lambda) = -3 gm r r^T/|r|^5 + gm I/|r|^3",
        "d(lambda')/d(mu) = -I",
        "d(r')/d(v) = I",
    ] {
        assert!(blocks.lines().any(|l| l.trim() == row), "no `{row}` in\n{blocks}");
    }
    assert_eq!(blocks.lines().count(), 8, "{blocks}");
}

#[test]
fn space_tug_sigma_rate_block_simplifies_lambda_dot_lambda() {
    let blocks = block_section("space_tug");
    assert!(
        blocks
            .lines()
            .any(|l| l.trim() == "d(sigma')/d(lambda) = (beta c u lambda/(m^2 |lambda|))^T"),
        "{blocks}"
    );
}

fn assert_blocks(model: &str, rows: &[&str]) -> String {
    let blocks = block_section(model);
    for row in rows {
        assert!(
            blocks.lines().any(|l| l.trim() == *row),
            "{model}: no `{row}` in\n{blocks}"
        );
    }
    blocks
}

/// (B4) of TN D-5117, phase 3: `delta f' = omega x delta f + delta omega x f`
/// with `delta omega = omega_m [delta w/|w| - w (w . delta w)/|w|^3]`,
/// `w = f x sigma`, `delta w = -[sigma x] delta f + [f x] delta sigma`.
#[test]
fn launch_regular_free_jacobian_blocks_are_b4() {
    let blocks = assert_blocks(
        "launch_regular_free",
        &[
            "d(omega)/d(f) = -omega_max (I - unit(f x sigma) unit(f x sigma)^T) [sigma x]/|f x sigma|",
            "d(omega)/d(sigma) = omega_max (I - unit(f x sigma) unit(f x sigma)^T) [f x]/|f x sigma|",
            "d(f')/d(f) = [omega x] - [f x] d(omega)/d(f)",
            "d(f')/d(sigma) = -[f x] d(omega)/d(sigma)",
            // (B2) with f integrated: a delta f.
            "d(v')/d(f) = a I",
            "d(mu')/d(lambda) = -3 gm r r^T/|r|^5 + gm I/|r|^3",
            // (3c): sigma' = -a lambda - sigma x omega.
            "d(sigma')/d(sigma) = [omega x] - [sigma x] d(omega)/d(sigma)",
            "d(sigma')/d(lambda) = -a I",
        ],
    );
    assert!(blocks.contains("chain rule"), "{blocks}");
}

/// (B3) of TN D-5117, phase 2: `delta f' = omega x delta f`, `delta omega = 0`
/// (sign is piecewise constant).
#[test]
fn launch_regular_planar_jacobian_blocks_are_b3() {
    let blocks = assert_blocks(
        "launch_regular_planar",
        &[
            "d(f')/d(f) = [omega x]",
            "d(sigma')/d(sigma) = [omega x]",
            "d(v')/d(f) = a I",
        ],
    );
    assert!(blocks.contains("d(omega)/d(y) = 0 for every y"), "{blocks}");
    // No chain term: omega does not move with the state.
    assert!(!blocks.contains("d(omega)/d(f)"), "{blocks}");
}

/// (B11) of TN D-5117, phase 1: `delta f` of the planar thrust direction (B10),
/// with `delta lambda-hat = delta lambda/lambda - lambda (delta lambda . lambda)/lambda^3`.
#[test]
fn launch_singular_planar_jacobian_blocks_are_b11() {
    assert_blocks(
        "launch_singular_planar",
        &[
            "d(lam_hat)/d(lambda) = (I - lam_hat lam_hat^T)/|lambda|",
            "d(f)/d(lambda) = ((I - n n^T)/sqrt(1 - (lam_hat . n)^2) + (lam_hat . n) (lam_hat - (lam_hat . n) n) n^T/(1 - (lam_hat . n)^2)^(3/2)) d(lam_hat)/d(lambda)",
            "d(v')/d(lambda) = a d(f)/d(lambda)",
            "d(v')/d(r) = 3 gm r r^T/|r|^5 - gm I/|r|^3",
        ],
    );
}

/// The turning laws (8), (9) and the planar thrust direction (B10), which the
/// polynomial algebra cannot substitute, still print in the vector notation.
#[test]
fn tn_d5117_control_laws_print_8_9_and_b10() {
    assert_rows(
        "launch_regular_free",
        &["omega = omega_max unit(f x sigma)"],
    );
    assert_rows(
        "launch_regular_planar",
        &["omega = omega_max sign((f x sigma) . n) n"],
    );
    assert_rows(
        "launch_singular_planar",
        &["f = (lam_hat - (lam_hat . n) n)/sqrt(1 - (lam_hat . n)^2)"],
    );
}
