//! Central differences of a vector function, for checking integrated partials.

/// Column-major `m x n` Jacobian of `f: R^n -> R^m` at `x0` by central
/// differences, `(f(x0 + h_j e_j) - f(x0 - h_j e_j)) / (2 h_j)` with
/// `h_j = delta * max(1, |x0_j|)`. `f` writes `m` values and may fail (a
/// propagation that does not reach its event); the first failure is returned.
/// Allocates its three work vectors per call: this is a check, not a hot loop.
pub fn central_differences<E>(
    mut f: impl FnMut(&[f64], &mut [f64]) -> Result<(), E>,
    x0: &[f64],
    m: usize,
    delta: f64,
    jac: &mut [f64],
) -> Result<(), E> {
    let n = x0.len();
    assert_eq!(jac.len(), m * n, "central_differences: jac must be m x n");
    let mut x = x0.to_vec();
    let mut plus = vec![0.0; m];
    let mut minus = vec![0.0; m];
    for j in 0..n {
        let h = delta * x0[j].abs().max(1.0);
        x[j] = x0[j] + h;
        f(&x, &mut plus)?;
        x[j] = x0[j] - h;
        f(&x, &mut minus)?;
        x[j] = x0[j];
        for i in 0..m {
            jac[j * m + i] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    Ok(())
}
