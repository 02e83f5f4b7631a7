//! Comparison of two model points (`costate_models::transform::ModelPoint`),
//! for the tests that carry points through declared transformations.

use costate_models::transform::ModelPoint;

/// `|a - b| / (1 + max(|a|, |b|))`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + a.abs().max(b.abs()))
}

/// The largest [`rel`] over the independent variable, the variables and the
/// parameters of two points of the same model.
pub fn max_rel(a: &ModelPoint, b: &ModelPoint) -> f64 {
    assert_eq!(a.y.len(), b.y.len());
    let mut m = rel(a.t, b.t);
    for (x, y) in a.y.iter().zip(&b.y).chain(a.p.iter().zip(&b.p)) {
        m = m.max(rel(*x, *y));
    }
    m
}
