//! Butcher's order conditions of an explicit Runge-Kutta tableau, one per
//! rooted tree: `sum_i b_i Phi_i(t) = 1 / gamma(t)` (Hairer, Norsett,
//! Wanner, *Solving ODEs I*, section II.2). Used by the tableau tests, so
//! that a mistyped digit in a coefficient fails a test.

/// A tableau with dense rows (`a[i][j]`, zero for `j >= i`).
pub(crate) struct Tableau {
    pub a: Vec<Vec<f64>>,
    pub c: Vec<f64>,
    pub b: Vec<f64>,
}

/// Residuals by order (index `q - 1` for order `q`).
pub(crate) struct Report {
    /// Number of trees of each order.
    pub conditions: Vec<usize>,
    /// Largest `|b . Phi(t) - 1/gamma(t)|` over the trees of each order.
    pub worst: Vec<f64>,
    /// Largest `gamma(t) |b . Phi(t) - 1/gamma(t)|` (relative residual).
    pub worst_relative: Vec<f64>,
}

struct Tree {
    order: usize,
    gamma: f64,
    /// `Phi_i(t)`, one entry per stage.
    phi: Vec<f64>,
    /// `sum_j a_ij Phi_j(t)`: what a parent multiplies in for this child.
    a_phi: Vec<f64>,
}

/// Every tree up to `max_order`, each condition evaluated.
pub(crate) fn check(tab: &Tableau, max_order: usize) -> Report {
    let s = tab.b.len();
    let mut trees: Vec<Tree> = Vec::new();
    let mut report = Report {
        conditions: vec![0; max_order],
        worst: vec![0.0; max_order],
        worst_relative: vec![0.0; max_order],
    };
    for order in 1..=max_order {
        let first_new = trees.len();
        let mut children = Vec::new();
        // Children are multisets of earlier trees (indices nondecreasing, so
        // each tree is generated once) whose orders sum to `order - 1`.
        let mut found = Vec::new();
        multisets(&trees, 0, order - 1, &mut children, &mut found);
        for kids in found {
            let mut phi = vec![1.0; s];
            let mut gamma = order as f64;
            for &k in &kids {
                for (p, v) in phi.iter_mut().zip(&trees[k].a_phi) {
                    *p *= v;
                }
                gamma *= trees[k].gamma;
            }
            let a_phi = (0..s)
                .map(|i| (0..i).map(|j| tab.a[i][j] * phi[j]).sum())
                .collect();
            trees.push(Tree {
                order,
                gamma,
                phi,
                a_phi,
            });
        }
        for t in &trees[first_new..] {
            let lhs: f64 = tab.b.iter().zip(&t.phi).map(|(b, p)| b * p).sum();
            let res = (lhs - 1.0 / t.gamma).abs();
            let q = order - 1;
            report.conditions[q] += 1;
            report.worst[q] = report.worst[q].max(res);
            report.worst_relative[q] = report.worst_relative[q].max(res * t.gamma);
        }
    }
    // The nodes enter through the bushy trees only if `c_i = sum_j a_ij`;
    // the tableau tests check that separately.
    let _ = &tab.c;
    report
}

fn multisets(
    trees: &[Tree],
    start: usize,
    remaining: usize,
    current: &mut Vec<usize>,
    out: &mut Vec<Vec<usize>>,
) {
    if remaining == 0 {
        out.push(current.clone());
        return;
    }
    for k in start..trees.len() {
        if trees[k].order > remaining {
            // Trees are stored by increasing order.
            break;
        }
        current.push(k);
        multisets(trees, k, remaining - trees[k].order, current, out);
        current.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_counts_are_the_known_ones() {
        // Classical RK4: order 4 exactly; 1, 1, 2, 4, 9 trees of orders 1..=5.
        let tab = Tableau {
            a: vec![
                vec![0.0; 4],
                vec![0.5, 0.0, 0.0, 0.0],
                vec![0.0, 0.5, 0.0, 0.0],
                vec![0.0, 0.0, 1.0, 0.0],
            ],
            c: vec![0.0, 0.5, 0.5, 1.0],
            b: vec![1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
        };
        let r = check(&tab, 5);
        assert_eq!(r.conditions, [1, 1, 2, 4, 9]);
        assert!(r.worst[..4].iter().all(|&e| e < 1e-15), "{:?}", r.worst);
        assert!(r.worst[4] > 1e-3, "{:?}", r.worst);
    }
}
