//! Expressions compiled for evaluation: a straight-line tape over an input
//! vector, built once from the codegen graph (exact derivatives included), and
//! evaluated without allocating (event functions are called at every step).

use std::sync::Mutex;

use costate_codegen::{ExprId, Func, Graph, Node, Op2, Sym};

#[derive(Debug, Clone, Copy)]
enum Op {
    Const(f64),
    Input(usize),
    Neg(usize),
    Powi(usize, i32),
    Call(Func, usize),
    Bin(Op2, usize, usize),
}

/// Outputs of a graph as a tape; symbol `s` reads `inputs[slot_of(s)]`.
#[derive(Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<usize>,
    scratch: Mutex<Vec<f64>>,
}

impl Clone for Tape {
    fn clone(&self) -> Self {
        Tape {
            ops: self.ops.clone(),
            outputs: self.outputs.clone(),
            scratch: Mutex::new(vec![0.0; self.ops.len()]),
        }
    }
}

impl Tape {
    /// Compiles `roots`; `slot_of` maps every symbol they use to an input slot.
    pub fn new(g: &Graph, roots: &[ExprId], slot_of: &dyn Fn(Sym) -> usize) -> Tape {
        let order = g.reachable(roots);
        let mut index = std::collections::HashMap::with_capacity(order.len());
        let mut ops = Vec::with_capacity(order.len());
        for e in order {
            let at = |x: ExprId| index[&x];
            let op = match g.node(e) {
                Node::Const(c) => Op::Const(c),
                Node::Sym(s) => Op::Input(slot_of(s)),
                Node::Neg(a) => Op::Neg(at(a)),
                Node::Powi(a, n) => Op::Powi(at(a), n),
                Node::Call(f, a) => Op::Call(f, at(a)),
                Node::Bin(op, a, b) => Op::Bin(op, at(a), at(b)),
            };
            index.insert(e, ops.len());
            ops.push(op);
        }
        let outputs = roots.iter().map(|r| index[r]).collect();
        let n = ops.len();
        Tape {
            ops,
            outputs,
            scratch: Mutex::new(vec![0.0; n]),
        }
    }

    pub fn len_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Writes every output into `out` (`len_outputs` values).
    pub fn eval(&self, inputs: &[f64], out: &mut [f64]) {
        // A poisoned lock only means another evaluation panicked; the scratch
        // holds no state between calls, so it is still usable.
        let mut guard = match self.scratch.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let v = &mut *guard;
        for (i, op) in self.ops.iter().enumerate() {
            v[i] = match *op {
                Op::Const(c) => c,
                Op::Input(k) => inputs[k],
                Op::Neg(a) => -v[a],
                Op::Powi(a, n) => v[a].powi(n),
                Op::Call(f, a) => f.apply(v[a]),
                Op::Bin(op, a, b) => op.apply(v[a], v[b]),
            };
        }
        for (o, &k) in out.iter_mut().zip(&self.outputs) {
            *o = v[k];
        }
    }

    /// The first output.
    pub fn eval1(&self, inputs: &[f64]) -> f64 {
        let mut out = [0.0];
        self.eval(inputs, &mut out);
        out[0]
    }
}
