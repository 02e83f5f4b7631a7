//! Local simplification, applied by every constructor before a node is interned.
//!
//! # What "keeps values" means
//!
//! Each rule is an identity of real arithmetic that holds at **every point where
//! the original expression is defined** (evaluates to a finite number). The
//! result may differ from the original in rounding (re-associated constants,
//! merged powers) and in the sign of a zero, and a few rules only *extend the
//! domain*: where the original evaluates to NaN (`0 * inf`, `0/0`, `inf - inf`,
//! `sqrt` of a negative number) the rewritten expression may give a number.
//! Each such rule says so. No rule turns a finite value into a different one;
//! `sqrt(x^2)` becomes `abs(x)`, not `x`.
//!
//! Zeros are unsigned: constants store `-0.0` as `0.0`, and `x * 0 = 0` drops
//! the sign `x` would give the zero. The sign of a zero only shows where a
//! function is discontinuous at it: `1/(+-0) = +-inf` (not finite), `sign(+-0)`
//! (a kink) and `atan2(+-0, x < 0) = +-pi` (the branch cut); models keep their
//! arcs away from such points anyway, as from every kink.
//!
//! # Rules
//!
//! Constants: every operation on constant operands is folded (the folded value
//! is the one the emitted code would compute).
//!
//! | rule | domain note |
//! |---|---|
//! | `0 + x = x`, `x - 0 = x`, `0 - x = -x` | |
//! | `x + x = 2 x` | exact in floating point |
//! | `x - x = 0` | extends: `inf - inf` is NaN |
//! | `x + (-y) = x - y`, `(-x) + y = y - x`, `x - (-y) = x + y`, `(-x) - y = -(x + y)` | |
//! | `-(-x) = x`, `-(x - y) = y - x`, `-(c x) = (-c) x`, `-(c / x) = (-c) / x` | |
//! | `0 x = 0` | extends: `0 * inf` is NaN |
//! | `1 x = x`, `(-1) x = -x`, `x / 1 = x`, `x / (-1) = -x` | |
//! | `(-x) y = -(x y)`, `(-x) / y = -(x / y)`, `x / (-y) = -(x / y)` | |
//! | `c1 (c2 x) = (c1 c2) x` | rounding only |
//! | `x^m x^n = x^(m+n)` (with `x = x^1`, so `x x = x^2`) | extends at `x = 0, inf` when `m`, `n` differ in sign (`0 * inf`) |
//! | `x^m / x^n = x^(m-n)` (so `x / x = 1`) | extends at `x = 0, inf` when `m`, `n` have the same sign (`0/0`, `inf/inf`); identical for every other real `x` |
//! | `0 / x = 0` | extends: `0/0` is NaN |
//! | `x^0 = 1`, `x^1 = x`, `(x^m)^n = x^(m n)` | `(x^m)^n = x^(mn)` holds for all real `x` incl. 0 and inf; kept only without `i32` overflow |
//! | `(-x)^n = x^n` (n even), `-(x^n)` (n odd) | |
//! | `sqrt(x)^(2k) = x^k` | extends: `sqrt` of a negative number is NaN |
//! | `abs(x)^(2k) = x^(2k)` | |
//! | `x^c = x^n` (`powf` with an integer constant `c = n`), `x^0.5 = sqrt(x)` | identical for every `x` up to rounding |
//! | `sqrt(x^(2k)) = abs(x^k)` | never `x^k`: the sign is kept |
//! | `abs(-x) = abs(x)`; `abs(f) = f` for `f` = `abs(x)`, `x^(2k)`, `sqrt(x)`, `exp(x)`, `cosh(x)` | |
//! | `sign(sign x) = sign x` | |
//! | `f(-x) = -f(x)` for odd `f` = sin, tan, asin, atan, sinh, tanh; `f(-x) = f(x)` for even `f` = cos, cosh | |
//! | `min(x, x) = max(x, x) = x` | |
//! | operands of `+`, `*`, `min`, `max` in canonical order (a constant first, else by id) | so that `a + b` and `b + a` are one node |

use crate::ir::{ExprId, Func, Graph, Node, Op2};

impl Graph {
    /// `e` as a power `(base, n)`: `x^n` gives `(x, n)`, anything else `(e, 1)`.
    fn as_power(&self, e: ExprId) -> (ExprId, i32) {
        match self.node(e) {
            Node::Powi(b, n) => (b, n),
            _ => (e, 1),
        }
    }

    /// Binary operation with the rules of the module docs.
    pub(crate) fn make_bin(&mut self, op: Op2, a: ExprId, b: ExprId) -> ExprId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(op.apply(x, y));
        }
        let (na, nb) = (self.node(a), self.node(b));
        match op {
            Op2::Add => {
                if self.is_const(a, 0.0) {
                    return b;
                }
                if self.is_const(b, 0.0) {
                    return a;
                }
                if a == b {
                    let two = self.constant(2.0);
                    return self.make_bin(Op2::Mul, two, a);
                }
                if let Node::Neg(y) = nb {
                    return self.make_bin(Op2::Sub, a, y);
                }
                if let Node::Neg(x) = na {
                    return self.make_bin(Op2::Sub, b, x);
                }
            }
            Op2::Sub => {
                if self.is_const(b, 0.0) {
                    return a;
                }
                if self.is_const(a, 0.0) {
                    return self.make_neg(b);
                }
                if a == b {
                    return self.constant(0.0);
                }
                if let Node::Neg(y) = nb {
                    return self.make_bin(Op2::Add, a, y);
                }
                if let Node::Neg(x) = na {
                    let s = self.make_bin(Op2::Add, x, b);
                    return self.make_neg(s);
                }
            }
            Op2::Mul => {
                for (c, x) in [(a, b), (b, a)] {
                    match self.as_const(c) {
                        Some(0.0) => return c,
                        Some(1.0) => return x,
                        Some(-1.0) => return self.make_neg(x),
                        Some(k) => {
                            if let Node::Bin(Op2::Mul, p, q) = self.node(x) {
                                if let Some(k2) = self.as_const(p) {
                                    let kk = self.constant(k * k2);
                                    return self.make_bin(Op2::Mul, kk, q);
                                }
                            }
                        }
                        None => {}
                    }
                }
                if let Node::Neg(x) = na {
                    let m = self.make_bin(Op2::Mul, x, b);
                    return self.make_neg(m);
                }
                if let Node::Neg(y) = nb {
                    let m = self.make_bin(Op2::Mul, a, y);
                    return self.make_neg(m);
                }
                let ((xa, m), (xb, n)) = (self.as_power(a), self.as_power(b));
                if xa == xb {
                    if let Some(k) = m.checked_add(n) {
                        return self.make_powi(xa, k);
                    }
                }
            }
            Op2::Div => {
                if self.is_const(a, 0.0) {
                    return a;
                }
                if self.is_const(b, 1.0) {
                    return a;
                }
                if self.is_const(b, -1.0) {
                    return self.make_neg(a);
                }
                if let Node::Neg(x) = na {
                    let q = self.make_bin(Op2::Div, x, b);
                    return self.make_neg(q);
                }
                if let Node::Neg(y) = nb {
                    let q = self.make_bin(Op2::Div, a, y);
                    return self.make_neg(q);
                }
                let ((xa, m), (xb, n)) = (self.as_power(a), self.as_power(b));
                if xa == xb && self.as_const(xa).is_none() {
                    if let Some(k) = m.checked_sub(n) {
                        return self.make_powi(xa, k);
                    }
                }
            }
            Op2::Powf => {
                if let Some(c) = self.as_const(b) {
                    if c.fract() == 0.0 && c.abs() <= i32::MAX as f64 {
                        return self.make_powi(a, c as i32);
                    }
                    if c == 0.5 {
                        return self.make_call(Func::Sqrt, a);
                    }
                }
            }
            Op2::Min | Op2::Max => {
                if a == b {
                    return a;
                }
            }
            Op2::Atan2 => {}
        }
        let rank = |e: ExprId| (self.as_const(e).is_none(), e);
        let (a, b) = if op.commutes() && rank(b) < rank(a) {
            (b, a)
        } else {
            (a, b)
        };
        self.raw(Node::Bin(op, a, b))
    }

    pub(crate) fn make_neg(&mut self, a: ExprId) -> ExprId {
        match self.node(a) {
            Node::Const(c) => self.constant(-c),
            Node::Neg(x) => x,
            Node::Bin(Op2::Sub, x, y) => self.make_bin(Op2::Sub, y, x),
            Node::Bin(op @ (Op2::Mul | Op2::Div), p, q) => match self.as_const(p) {
                Some(c) => {
                    let c = self.constant(-c);
                    self.make_bin(op, c, q)
                }
                None => self.raw(Node::Neg(a)),
            },
            _ => self.raw(Node::Neg(a)),
        }
    }

    pub(crate) fn make_powi(&mut self, a: ExprId, n: i32) -> ExprId {
        if n == 0 {
            return self.constant(1.0);
        }
        if n == 1 {
            return a;
        }
        match self.node(a) {
            Node::Const(c) => return self.constant(c.powi(n)),
            Node::Powi(x, m) => {
                if let Some(k) = m.checked_mul(n) {
                    return self.make_powi(x, k);
                }
            }
            Node::Neg(x) => {
                let p = self.make_powi(x, n);
                return if n % 2 == 0 { p } else { self.make_neg(p) };
            }
            Node::Call(Func::Sqrt, x) if n % 2 == 0 => return self.make_powi(x, n / 2),
            Node::Call(Func::Abs, x) if n % 2 == 0 => return self.make_powi(x, n),
            _ => {}
        }
        self.raw(Node::Powi(a, n))
    }

    pub(crate) fn make_call(&mut self, f: Func, a: ExprId) -> ExprId {
        if let Some(c) = self.as_const(a) {
            return self.constant(f.apply(c));
        }
        let node = self.node(a);
        match (f, node) {
            (Func::Sqrt, Node::Powi(x, n)) if n % 2 == 0 => {
                let p = self.make_powi(x, n / 2);
                return self.make_call(Func::Abs, p);
            }
            (Func::Abs, Node::Neg(x)) => return self.make_call(Func::Abs, x),
            (Func::Abs, Node::Powi(_, n)) if n % 2 == 0 => return a,
            (Func::Abs, Node::Call(Func::Abs | Func::Sqrt | Func::Exp | Func::Cosh, _))
            | (Func::Sign, Node::Call(Func::Sign, _)) => return a,
            (
                Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Sinh | Func::Tanh,
                Node::Neg(x),
            ) => {
                let y = self.make_call(f, x);
                return self.make_neg(y);
            }
            (Func::Cos | Func::Cosh, Node::Neg(x)) => return self.make_call(f, x),
            _ => {}
        }
        self.raw(Node::Call(f, a))
    }

    /// Rebuilds `e` bottom-up through the simplifying constructors (a no-op on
    /// expressions that were built with them; useful after [`Graph::raw`]).
    pub fn simplify(&mut self, e: ExprId) -> ExprId {
        self.substitute(e, &[])
    }

    /// Rebuilds one node from already-rebuilt operands.
    pub(crate) fn rebuild(&mut self, node: Node, map: impl Fn(ExprId) -> ExprId) -> ExprId {
        match node {
            Node::Const(c) => self.constant(c),
            Node::Sym(_) => unreachable!("symbols are mapped by the caller"),
            Node::Neg(a) => self.make_neg(map(a)),
            Node::Powi(a, n) => self.make_powi(map(a), n),
            Node::Call(f, a) => self.make_call(f, map(a)),
            Node::Bin(op, a, b) => self.make_bin(op, map(a), map(b)),
        }
    }
}
