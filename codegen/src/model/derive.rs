//! The derivation: canonical equations with the controls held fixed, then the
//! control laws substituted, then the closed-loop linearization (docs/design.md,
//! "Controls are substituted after the canonical equations are formed").

use crate::{ExprId, Sym};

use super::lower::{lower, Lowered};
use super::validate::Checked;

/// Everything the emitter and the audit need, as graph nodes.
#[derive(Debug)]
pub struct Derived {
    pub lowered: Lowered,
    /// `[dH/dlambda; -dH/dx]` with every control a free symbol.
    pub rhs_open: Vec<ExprId>,
    /// Each control scalar and its law in terms of (independent, y, p) only.
    pub control_map: Vec<(Sym, ExprId)>,
    /// The closed-loop right-hand side.
    pub rhs: Vec<ExprId>,
    /// `d rhs / d y`, `[row][column]`.
    pub jacobian: Vec<Vec<ExprId>>,
    /// `d rhs / d p`, `[row][column]`.
    pub param_jacobian: Vec<Vec<ExprId>>,
    /// H with the laws substituted.
    pub hamiltonian: ExprId,
    /// The declared functions with the laws substituted.
    pub functions: Vec<ExprId>,
    /// Per function: its gradient in `y`, then its partial in the independent variable.
    pub function_gradients: Vec<Vec<ExprId>>,
    /// Per function: its gradient in `p` (how an event surface moves with a
    /// parameter unknown).
    pub function_param_gradients: Vec<Vec<ExprId>>,
}

/// Derives a checked model.
pub fn derive(m: &Checked) -> Derived {
    let mut l = lower(m);
    let n = l.y.len() / 2;
    let (xs, lams) = l.y.split_at(n);
    let (xs, lams) = (xs.to_vec(), lams.to_vec());

    // x' = dH/dlambda, lambda' = -dH/dx, controls held fixed.
    let mut rhs_open = l.g.gradient(l.h, &lams);
    for d in l.g.gradient(l.h, &xs) {
        rhs_open.push(l.g.neg(d));
    }

    // Close the laws in dependency order: each law sees the closed form of
    // every control it uses.
    let mut offsets = Vec::with_capacity(m.controls.len());
    let mut k = 0;
    for c in &m.controls {
        offsets.push(k);
        k += c.shape.len();
    }
    let mut control_map: Vec<(Sym, ExprId)> = Vec::with_capacity(l.u.len());
    for &c in &m.control_order {
        let range = offsets[c]..offsets[c] + m.controls[c].shape.len();
        let closed = l.g.substitute_all(&l.laws[range.clone()], &control_map);
        control_map.extend(l.u[range].iter().copied().zip(closed));
    }
    control_map.sort_by_key(|(s, _)| l.u.iter().position(|u| u == s));

    let rhs = l.g.substitute_all(&rhs_open, &control_map);
    let jacobian = l.g.jacobian(&rhs, &l.y);
    let param_jacobian = l.g.jacobian(&rhs, &l.p);
    let hamiltonian = l.g.substitute(l.h, &control_map);
    let functions = l.g.substitute_all(&l.functions, &control_map);
    let function_gradients = functions
        .iter()
        .map(|&f| {
            let mut grad = l.g.gradient(f, &l.y);
            grad.push(l.g.derivative(f, l.t));
            grad
        })
        .collect();
    let function_param_gradients = functions.iter().map(|&f| l.g.gradient(f, &l.p)).collect();
    Derived {
        lowered: l,
        rhs_open,
        control_map,
        rhs,
        jacobian,
        param_jacobian,
        hamiltonian,
        functions,
        function_gradients,
        function_param_gradients,
    }
}
