//! Models far larger than any paper's compile and evaluate correctly: the
//! parser and every pass of `hamiltonian!` run on a deep stack (see
//! `costate_codegen::model::deep`), where a sum of 3,000 terms or 1,000 nested
//! parentheses used to overflow rustc's stack. The models are written by
//! `build.rs`.

use costate_runtime::Model;

include!(concat!(env!("OUT_DIR"), "/large_models.rs"));

fn rhs(m: &dyn Model, y: [f64; 2], k: f64) -> [f64; 2] {
    let mut dy = [0.0; 2];
    m.rhs(0.0, &y, &[k], &mut dy);
    dy
}

#[test]
fn a_sum_of_20000_terms_compiles_and_evaluates() {
    // sum over the terms of (i mod 7 + 1)
    let weight: f64 = (0..TERMS).map(|i| (i % 7 + 1) as f64).sum();
    let [dx, dlam] = rhs(&LongSum, [0.8, 1.3], 0.5);
    assert!((dx - weight * 0.5 * 0.8).abs() < 1e-9 * weight, "{dx}");
    assert!((dlam + weight * 0.5 * 1.3).abs() < 1e-9 * weight, "{dlam}");
}

#[test]
fn five_thousand_nested_parentheses_compile() {
    let [dx, dlam] = rhs(&DeepParens, [0.8, 1.3], 0.5);
    assert_eq!((dx, dlam), (0.8, -1.3));
}

#[test]
fn five_thousand_nested_sums_compile_and_evaluate() {
    let [dx, dlam] = rhs(&DeepChain, [0.8, 1.3], 0.5);
    assert!((dx - (CHAIN as f64 * 0.5 + 0.8)).abs() < 1e-9, "{dx}");
    assert_eq!(dlam, -1.3);
}

#[test]
fn two_thousand_nested_sines_compile_and_evaluate() {
    let s = (0..SINES).fold(0.5_f64, |v, _| v.sin());
    let [dx, dlam] = rhs(&DeepSines, [0.8, 1.3], 0.5);
    assert!((dx - 0.8 * s).abs() < 1e-12, "{dx} vs {}", 0.8 * s);
    assert!((dlam + 1.3 * s).abs() < 1e-12, "{dlam}");
    // The parameter Jacobian differentiates through all 2,000 levels.
    let mut pjac = [0.0; 2];
    DeepSines.param_jacobian(0.0, &[0.8, 1.3], &[0.5], &mut pjac);
    let ds = (0..SINES)
        .fold((0.5_f64, 1.0_f64), |(v, d), _| (v.sin(), d * v.cos()))
        .1;
    assert!(
        (pjac[0] - 0.8 * ds).abs() < 1e-12,
        "{} vs {}",
        pjac[0],
        0.8 * ds
    );
}
