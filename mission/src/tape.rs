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

/// Tapes of at most this many operations are evaluated in a stack buffer.
const SMALL: usize = 64;

/// Outputs of a graph as a tape; symbol `s` reads `inputs[slot_of(s)]`.
#[derive(Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<usize>,
    /// What an evaluation starts from: the constants in their slots.
    init: Vec<f64>,
    /// The operations that are not constants, with their slots.
    code: Vec<(usize, Op)>,
    scratch: Mutex<Vec<f64>>,
}

impl Clone for Tape {
    fn clone(&self) -> Self {
        Tape::from_ops(self.ops.clone(), self.outputs.clone())
    }
}

impl Tape {
    /// Compiles `roots`; `slot_of` maps every symbol they use to an input slot.
    pub fn new(g: &Graph, roots: &[ExprId], slot_of: &dyn Fn(Sym) -> usize) -> Tape {
        let order = g.reachable(roots);
        let mut index =
            costate_codegen::FastMap::with_capacity_and_hasher(order.len(), Default::default());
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
        Tape::from_ops(ops, outputs)
    }

    fn from_ops(ops: Vec<Op>, outputs: Vec<usize>) -> Tape {
        let init = ops
            .iter()
            .map(|op| match *op {
                Op::Const(c) => c,
                _ => 0.0,
            })
            .collect();
        let code = ops
            .iter()
            .enumerate()
            .filter(|(_, op)| !matches!(op, Op::Const(_)))
            .map(|(i, &op)| (i, op))
            .collect();
        let n = ops.len();
        Tape {
            ops,
            outputs,
            init,
            code,
            scratch: Mutex::new(vec![0.0; n]),
        }
    }

    pub fn len_ops(&self) -> usize {
        self.ops.len()
    }

    pub fn len_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The same outputs with input slots `0..fixed.len()` fixed to `fixed`:
    /// every operation that depends only on them and on constants is done
    /// once here, and what no output needs any more is dropped. A plan's
    /// settings are fixed for its lifetime, and most of an expression is
    /// settings (`a = F/(m0 + payload - mdot*t)/1000` leaves one subtraction,
    /// one product and two divisions of `t` to evaluate at every stage).
    /// Each folded value is the operation [`Tape::eval`] would do on the same
    /// operands, so the outputs are bit-identical.
    pub fn fixing(&self, fixed: &[f64]) -> Tape {
        self.fold(fixed, 0)
    }

    /// [`Tape::fixing`], and the remaining inputs renumbered from 0: the
    /// result reads `inputs[k - fixed.len()]` where this tape read
    /// `inputs[k]` (an arc's inputs then take `[t]` alone).
    pub fn binding(&self, fixed: &[f64]) -> Tape {
        self.fold(fixed, fixed.len())
    }

    fn fold(&self, fixed: &[f64], shift: usize) -> Tape {
        let known: Vec<Option<f64>> = {
            let mut known: Vec<Option<f64>> = Vec::with_capacity(self.ops.len());
            for op in &self.ops {
                let k = |a: usize| known[a];
                let v: Option<f64> = match *op {
                    Op::Const(c) => Some(c),
                    Op::Input(i) => fixed.get(i).copied(),
                    Op::Neg(a) => k(a).map(|x| -x),
                    Op::Powi(a, n) => k(a).map(|x| x.powi(n)),
                    Op::Call(f, a) => k(a).map(|x| f.apply(x)),
                    Op::Bin(o, a, b) => match (k(a), k(b)) {
                        (Some(x), Some(y)) => Some(o.apply(x, y)),
                        _ => None,
                    },
                };
                known.push(v);
            }
            known
        };
        // Operations the outputs still need, from the outputs back.
        let mut needed = vec![false; self.ops.len()];
        for &o in &self.outputs {
            needed[o] = true;
        }
        for i in (0..self.ops.len()).rev() {
            if !needed[i] || known[i].is_some() {
                continue;
            }
            match self.ops[i] {
                Op::Neg(a) | Op::Powi(a, _) | Op::Call(_, a) => needed[a] = true,
                Op::Bin(_, a, b) => {
                    needed[a] = true;
                    needed[b] = true;
                }
                Op::Const(_) | Op::Input(_) => {}
            }
        }
        let mut index = vec![usize::MAX; self.ops.len()];
        let mut ops = Vec::new();
        for (i, op) in self.ops.iter().enumerate() {
            if !needed[i] {
                continue;
            }
            let at = |a: usize| index[a];
            let folded = match known[i] {
                Some(c) => Op::Const(c),
                None => match *op {
                    Op::Neg(a) => Op::Neg(at(a)),
                    Op::Powi(a, n) => Op::Powi(at(a), n),
                    Op::Call(f, a) => Op::Call(f, at(a)),
                    Op::Bin(o, a, b) => Op::Bin(o, at(a), at(b)),
                    Op::Input(k) => Op::Input(k - shift),
                    other => other,
                },
            };
            index[i] = ops.len();
            ops.push(folded);
        }
        let outputs = self.outputs.iter().map(|&o| index[o]).collect();
        Tape::from_ops(ops, outputs)
    }

    /// Writes every output into `out` (`len_outputs` values).
    pub fn eval(&self, inputs: &[f64], out: &mut [f64]) {
        // Small tapes (inputs, event surfaces once the settings are folded)
        // run on the stack: they are evaluated at every stage of every step,
        // where a lock would cost more than the arithmetic.
        if self.ops.len() <= SMALL {
            let mut v = [0.0; SMALL];
            self.run(inputs, &mut v[..self.ops.len()], out);
            return;
        }
        // A poisoned lock only means another evaluation panicked; the scratch
        // holds no state between calls, so it is still usable.
        let mut guard = match self.scratch.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        self.run(inputs, &mut guard, out);
    }

    #[inline]
    fn run(&self, inputs: &[f64], v: &mut [f64], out: &mut [f64]) {
        v.copy_from_slice(&self.init);
        for &(i, op) in &self.code {
            v[i] = match op {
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

#[cfg(test)]
mod tests {
    use super::*;
    use costate_codegen::SymKind;

    /// `a = F/((m0 + pay) + mdot*(t1 - t))/1000` and its rate, over
    /// `[F, m0, pay, mdot, t1, t]`.
    fn input_tape() -> (Tape, usize) {
        let mut g = Graph::new();
        let names = ["F", "m0", "pay", "mdot", "t1", "t"];
        let s: Vec<ExprId> = names.iter().map(|n| g.symbol(n, SymKind::Param)).collect();
        let dt = g.sub(s[4], s[5]);
        let burn = g.mul(s[3], dt);
        let dry = g.add(s[1], s[2]);
        let m = g.add(dry, burn);
        let f = g.div(s[0], m);
        let k = g.constant(1000.0);
        let a = g.div(f, k);
        let t_sym = g.sym("t").unwrap();
        let rate = g.derivative(a, t_sym);
        let slot = |sym: Sym| names.iter().position(|n| g.sym(n) == Some(sym)).unwrap();
        let tape = Tape::new(&g, &[a, rate], &slot);
        let n = tape.ops.len();
        (tape, n)
    }

    #[test]
    fn fixing_the_settings_leaves_the_same_bits_and_fewer_operations() {
        let (tape, n) = input_tape();
        let settings = [133446.6, 936.4, 800.0, 30.648, 706.54];
        let fixed = tape.fixing(&settings);
        let bound = tape.binding(&settings);
        assert!(fixed.ops.len() < n, "{} of {n} operations", fixed.ops.len());
        assert_eq!(fixed.ops.len(), bound.ops.len());
        let consts = fixed
            .ops
            .iter()
            .filter(|o| matches!(o, Op::Const(_)))
            .count();
        let inputs = fixed
            .ops
            .iter()
            .filter(|o| matches!(o, Op::Input(_)))
            .count();
        assert_eq!(inputs, 1, "only t is left to read");
        assert!(consts >= 1);
        for t in [262.8, 400.0, 706.5, 1e4, f64::NAN] {
            let mut full = settings.to_vec();
            full.push(t);
            let (mut a, mut b, mut c) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            tape.eval(&full, &mut a);
            fixed.eval(&full, &mut b);
            bound.eval(&[t], &mut c);
            for i in 0..2 {
                assert_eq!(a[i].to_bits(), b[i].to_bits(), "t = {t}, output {i}");
                assert_eq!(a[i].to_bits(), c[i].to_bits(), "t = {t}, output {i}");
            }
        }
    }

    #[test]
    fn large_tapes_evaluate_through_the_shared_scratch() {
        // A sum of many terms is longer than the stack buffer.
        let mut g = Graph::new();
        let x = g.symbol("x", SymKind::Param);
        let mut acc = g.constant(0.0);
        for i in 1..=3 * SMALL {
            let c = g.constant(i as f64);
            let p = g.powi(x, (i % 7) as i32 + 1);
            let term = g.mul(c, p);
            acc = g.add(acc, term);
        }
        let tape = Tape::new(&g, &[acc], &|_| 0);
        assert!(tape.ops.len() > SMALL);
        let x0: f64 = 0.5;
        let want: f64 = (1..=3 * SMALL)
            .map(|i| i as f64 * x0.powi((i % 7) as i32 + 1))
            .sum();
        let got = tape.eval1(&[x0]);
        assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
    }
}
