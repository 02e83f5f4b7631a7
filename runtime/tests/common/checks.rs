//! Comparisons shared by the variational tests.

use costate_runtime::Model;

/// Largest entry difference relative to the largest entry of `reference`.
pub fn relative_max_diff(a: &[f64], reference: &[f64]) -> f64 {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(reference)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Number of significant digits to which `a` agrees with `reference`, entry by
/// entry, over entries at least `floor` times the largest one (smaller ones
/// are compared absolutely against that floor).
pub fn significant_digits(a: &[f64], reference: &[f64], floor: f64) -> f64 {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(reference) {
        let denom = y.abs().max(floor * scale);
        worst = worst.max((x - y).abs() / denom);
    }
    -worst.log10()
}

/// `max |Phi^T J Phi - J|` for a column-major `2n x 2n` matrix, with
/// `J = [[0, I], [-I, 0]]` (states first, then costates).
pub fn symplectic_defect(phi: &[f64], dim: usize) -> f64 {
    let n = dim / 2;
    let col = |c: usize| &phi[c * dim..(c + 1) * dim];
    let mut worst: f64 = 0.0;
    for a in 0..dim {
        for b in 0..dim {
            // (Phi^T J Phi)_{ab} = sum_k x_k(a) l_k(b) - l_k(a) x_k(b)
            let (ca, cb) = (col(a), col(b));
            let mut v = 0.0;
            for k in 0..n {
                v += ca[k] * cb[n + k] - ca[n + k] * cb[k];
            }
            let j = if b == a + n {
                1.0
            } else if a == b + n {
                -1.0
            } else {
                0.0
            };
            worst = worst.max((v - j).abs());
        }
    }
    worst
}

/// Largest difference between the model's Jacobian and central differences of
/// its right-hand side, relative to the largest Jacobian entry.
pub fn jacobian_vs_differences<M: Model>(m: &M, t: f64, y: &[f64], p: &[f64]) -> f64 {
    let n = m.dim();
    let mut jac = vec![0.0; n * n];
    m.jacobian(t, y, p, &mut jac);
    let mut fd = vec![0.0; n * n];
    let (mut yp, mut ym) = (y.to_vec(), y.to_vec());
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let h = 1e-6 * y[j].abs().max(1.0);
        yp[j] = y[j] + h;
        ym[j] = y[j] - h;
        m.rhs(t, &yp, p, &mut fp);
        m.rhs(t, &ym, p, &mut fm);
        yp[j] = y[j];
        ym[j] = y[j];
        for i in 0..n {
            fd[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    relative_max_diff(&jac, &fd)
}
