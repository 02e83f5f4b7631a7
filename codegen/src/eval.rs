//! The interpreter: reference semantics for the emitted code and the tests.

use crate::fast_hash::FastMap;

use crate::ir::{ExprId, Graph, Node, Sym};

impl Graph {
    /// Value of `e` with each symbol given by `env`.
    pub fn eval(&self, e: ExprId, env: &dyn Fn(Sym) -> f64) -> f64 {
        self.eval_all(&[e], env)[0]
    }

    /// Values of several roots, sharing the evaluation of common nodes.
    pub fn eval_all(&self, roots: &[ExprId], env: &dyn Fn(Sym) -> f64) -> Vec<f64> {
        let mut val: FastMap<ExprId, f64> = FastMap::default();
        for n in self.reachable(roots) {
            let v = eval_node(self.node(n), env, |c| val[&c]);
            val.insert(n, v);
        }
        roots.iter().map(|r| val[r]).collect()
    }
}

/// Value of one node from its operands' values.
pub(crate) fn eval_node(node: Node, env: &dyn Fn(Sym) -> f64, val: impl Fn(ExprId) -> f64) -> f64 {
    match node {
        Node::Const(c) => c,
        Node::Sym(s) => env(s),
        Node::Neg(a) => -val(a),
        Node::Powi(a, n) => val(a).powi(n),
        Node::Call(f, a) => f.apply(val(a)),
        Node::Bin(op, a, b) => op.apply(val(a), val(b)),
    }
}
