//! The derivation on small declarations written as text: the new
//! Hamiltonian and the maps agree with a hand derivation, and mistakes are
//! reported at the offending declaration.

use super::super::parse::Parsed;
use super::super::spec::{Decl, ModelSpec};
use super::expand;

const FREE: &str = "model Free = \"free\"; export source; independent t; param a; \
    state x -> lam_x, v -> lam_v; hamiltonian = lam_x * v + lam_v * a;";

fn target(body: &str) -> ModelSpec {
    let source = syn::parse_str::<Parsed>(FREE).expect("the source parses").0;
    let mut spec = syn::parse_str::<Parsed>(&format!(
        "model ByVelocity = \"by_velocity\"; transformation of free {{ {body} }}"
    ))
    .expect("the target parses")
    .0;
    for d in &mut spec.decls {
        if let Decl::Transformation(t) = d {
            t.source = Some(Box::new(source.clone()));
        }
    }
    spec
}

const BY_VELOCITY: &str = "independent s = v; state t -> lam_t, x -> lam_xs; t = t; x = x; \
    inverse { t = t; x = x; v = s; }";

fn message(body: &str) -> String {
    match expand(&target(body)) {
        Ok(_) => panic!("`{body}` should be refused"),
        Err(e) => e
            .iter()
            .map(|e| e.message.clone())
            .collect::<Vec<_>>()
            .join("\n"),
    }
}

#[test]
fn velocity_as_independent_variable_divides_by_the_acceleration() {
    // K = lam_x v + lam_v a + lam_t with lam_v = p_s (s = v): B = ds/dt = a,
    // H' = (lam_x v + lam_t) / a with v = s.
    let e = expand(&target(BY_VELOCITY)).expect("a valid declaration");
    let h = e
        .spec
        .decls
        .iter()
        .find_map(|d| match d {
            Decl::Hamiltonian { value, .. } => Some(value.to_string()),
            _ => None,
        })
        .expect("a Hamiltonian");
    assert_eq!(h, "(lam_x * v + lam_v * a + lam_t) / a");
    let lets: Vec<String> = e
        .spec
        .decls
        .iter()
        .filter_map(|d| match d {
            Decl::Let { name, value } => Some(format!("{} = {value}", name.text)),
            _ => None,
        })
        .collect();
    assert!(lets.contains(&"v = s".to_string()), "{lets:?}");
    assert!(lets.contains(&"lam_v = 0".to_string()), "{lets:?}");
    assert!(lets.contains(&"lam_x = lam_xs".to_string()), "{lets:?}");
    assert!(
        e.audit.contains("H' = (lam_x * v + lam_v * a + lam_t) / a"),
        "{}",
        e.audit
    );
}

#[test]
fn mistakes_are_named() {
    let m = message("independent s = v; state t -> lam_t; t = t; inverse { t = t; v = s; }");
    assert!(m.contains("has 2 states, so the new model needs 2"), "{m}");
    let m = message(
        "independent s = v; state t -> lam_t, x -> lam_xs; t = t; inverse { t = t; x = x; v = s; }",
    );
    assert!(m.contains("the new state `x` has no definition"), "{m}");
    let m = message("independent s = v; state t -> lam_t, x -> lam_xs; t = t; x = x; y = x; inverse { t = t; x = x; v = s; }");
    assert!(m.contains("`y` is not a new state"), "{m}");
    let m = message("independent s = v; state t -> lam_t, x -> lam_xs; t = t; x = x; inverse { t = t; x = x; v = s; w = s; }");
    assert!(m.contains("`w` is not a coordinate of `free`"), "{m}");
    let m = message("independent s = v; state t -> lam_t, x -> lam_x; t = t; x = 2*x; inverse { t = t; x = x/2; v = s; }");
    assert!(m.contains("`x` is also a variable of `free`"), "{m}");
}

#[test]
fn a_kept_costate_name_is_the_new_costate() {
    // s = x: v is left alone and nothing else depends on it, so the old and
    // the new lam_v are the same; lam_x only carries p_s.
    let e = expand(&target(
        "independent s = x; state t -> lam_t, v -> lam_v; t = t; v = v; inverse { t = t; v = v; x = s; }",
    ))
    .expect("a valid declaration");
    let lets: Vec<String> = e
        .spec
        .decls
        .iter()
        .filter_map(|d| match d {
            Decl::Let { name, value } => Some(format!("{} = {value}", name.text)),
            _ => None,
        })
        .collect();
    assert!(lets.contains(&"lam_x = 0".to_string()), "{lets:?}");
    assert!(!lets.iter().any(|l| l.starts_with("lam_v =")), "{lets:?}");
    // The same name for a mixed costate is refused.
    let m = message(
        "independent s = x; state t -> lam_t, w -> lam_v; t = t; w = 2*v; inverse { t = t; v = w/2; x = s; }",
    );
    assert!(
        m.contains("`lam_v` is a costate of `free` with another value"),
        "{m}"
    );
}
