//! The Newton step's linear solve.

use nalgebra::{DMatrix, DVector};

/// Pivot ratio below which the matrix counts as singular: a few hundred ulps,
/// where the step would be mostly rounding error.
const SINGULAR_RCOND: f64 = 1e-13;

/// Solve `a x = b` by LU with partial pivoting. `Err(rcond)` when the ratio of the
/// smallest to the largest pivot magnitude is below [`SINGULAR_RCOND`] (a cheap
/// condition estimate that catches exact and numerical singularity alike).
pub(crate) fn solve(a: DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>, f64> {
    let lu = a.lu();
    let u = lu.u();
    let diag = u.diagonal();
    let max = diag.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let min = diag.iter().fold(f64::INFINITY, |m, d| m.min(d.abs()));
    let rcond = if max > 0.0 { min / max } else { 0.0 };
    if rcond.is_nan() || rcond < SINGULAR_RCOND {
        return Err(rcond);
    }
    lu.solve(b).ok_or(rcond)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_detects_singularity() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
        let x = solve(a, &DVector::from_vec(vec![3.0, 5.0])).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-15 && (x[1] - 1.4).abs() < 1e-15);
        let s = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(solve(s, &DVector::from_vec(vec![1.0, 1.0])).is_err());
    }
}
