//! The comparison rule and the failure report.

use super::points::Point;
use crate::model::Model;

/// Relative tolerance of every check.
pub const REL_TOL: f64 = 1e-10;

/// Absolute floor, relative to the largest magnitude of the compared quantity
/// (the whole Jacobian, the whole right-hand side, the whole gradient). An entry
/// that is exactly zero in closed form may come out as roundoff (`1e-17`) from
/// the dual numbers, which a purely relative test would reject; roundoff in a
/// sum is at most a few ulps of its largest term, so `1e-12` of the quantity's
/// scale accepts it while a real mistake (a wrong term) is far above it.
pub const ABS_FLOOR: f64 = 1e-12;

/// Whether `a` and `b` agree: `|a - b| <= REL_TOL * max(|a|, |b|) + ABS_FLOOR * (1 + scale)`.
/// Non-finite values never agree.
pub fn close(a: f64, b: f64, scale: f64) -> bool {
    if !(a.is_finite() && b.is_finite()) {
        return false;
    }
    (a - b).abs() <= REL_TOL * a.abs().max(b.abs()) + ABS_FLOOR * (1.0 + scale.abs())
}

/// A failed check: which model, which check, which entry, both values, where.
#[derive(Debug, Clone)]
pub struct Mismatch {
    pub model: &'static str,
    pub check: &'static str,
    pub entry: String,
    /// What the model's closed-form code computed.
    pub value: f64,
    /// What the dual numbers (or the other route) give.
    pub expected: f64,
    pub point: String,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "model `{}`, check `{}`: {} = {:e} but the dual-number value is {:e} (difference {:e}, relative tolerance {:e})\n  at {}",
            self.model,
            self.check,
            self.entry,
            self.value,
            self.expected,
            self.value - self.expected,
            REL_TOL,
            self.point
        )
    }
}

impl std::error::Error for Mismatch {}

pub(super) fn entry<M: Model + ?Sized>(
    model: &M,
    check: &'static str,
    point: &Point,
    name: impl FnOnce() -> String,
    value: f64,
    expected: f64,
    scale: f64,
) -> Result<(), Mismatch> {
    if close(value, expected, scale) {
        return Ok(());
    }
    Err(Mismatch {
        model: model.name(),
        check,
        entry: name(),
        value,
        expected,
        point: point.label.clone(),
    })
}

pub(super) fn entry_all<M: Model + ?Sized>(
    model: &M,
    check: &'static str,
    point: &Point,
    name: impl Fn(usize) -> String,
    values: &[f64],
    expected: &[f64],
) -> Result<(), Mismatch> {
    let scale = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (i, (&v, &e)) in values.iter().zip(expected).enumerate() {
        entry(model, check, point, || name(i), v, e, scale)?;
    }
    Ok(())
}
