//! Exact symbolic differentiation.
//!
//! Derivatives are memoised per `(node, wrt)` in the graph, so a subexpression
//! shared by several outputs (or by several derivatives of one output) is
//! differentiated once and its derivative is shared too. The rules reuse the
//! node being differentiated where they can (`d sqrt(u) = (du/2) / sqrt(u)`,
//! `d(a/b) = (da - (a/b) db) / b`, `d exp(u) = exp(u) du`), which keeps a
//! Jacobian close to the size of the function it differentiates.
//!
//! Non-smooth functions (docs/design.md): `d|u| = sign(u) du`, `d sign(u) = 0`, and
//! `min`/`max` take the derivative of the selected operand, written with the
//! exact 0/1 step `H(z) = (1 + sign z)/2` as `d min(a, b) = H(b - a) da + H(a - b) db`.
//! At a kink (`u = 0`, `a = b`) the value is one of the one-sided ones or their
//! sum; the runtime never asks for it there.

use crate::ir::{ExprId, Func, Graph, Node, Op2, Sym};

impl Graph {
    /// `d e / d wrt`.
    pub fn derivative(&mut self, e: ExprId, wrt: Sym) -> ExprId {
        if let Some(&d) = self.diff_memo.get(&(e, wrt)) {
            return d;
        }
        let order = self.reachable_until(&[e], |n| self.diff_memo.contains_key(&(n, wrt)));
        for n in order {
            if !self.diff_memo.contains_key(&(n, wrt)) {
                let d = self.diff_node(n, wrt);
                self.diff_memo.insert((n, wrt), d);
            }
        }
        self.diff_memo[&(e, wrt)]
    }

    /// `[d e / d s for s in wrt]`.
    pub fn gradient(&mut self, e: ExprId, wrt: &[Sym]) -> Vec<ExprId> {
        wrt.iter().map(|&s| self.derivative(e, s)).collect()
    }

    /// `jac[i][j] = d outputs[i] / d wrt[j]`.
    pub fn jacobian(&mut self, outputs: &[ExprId], wrt: &[Sym]) -> Vec<Vec<ExprId>> {
        outputs.iter().map(|&e| self.gradient(e, wrt)).collect()
    }

    /// `sum_j (d e / d wrt[j]) dir[j]`, the derivative of `e` along `dir`.
    pub fn directional(&mut self, e: ExprId, wrt: &[Sym], dir: &[ExprId]) -> ExprId {
        assert_eq!(wrt.len(), dir.len(), "one direction component per symbol");
        let terms: Vec<ExprId> = wrt
            .iter()
            .zip(dir)
            .map(|(&s, &v)| {
                let d = self.derivative(e, s);
                self.mul(d, v)
            })
            .collect();
        self.sum(&terms)
    }

    /// Derivative of node `n`, its operands' derivatives being memoised already.
    fn diff_node(&mut self, n: ExprId, wrt: Sym) -> ExprId {
        let d = |g: &Self, a: ExprId| g.diff_memo[&(a, wrt)];
        let zero = self.constant(0.0);
        match self.node(n) {
            Node::Const(_) => zero,
            Node::Sym(s) => self.constant(if s == wrt { 1.0 } else { 0.0 }),
            Node::Neg(a) => {
                let da = d(self, a);
                self.neg(da)
            }
            Node::Powi(a, k) => {
                let da = d(self, a);
                if da == zero {
                    return zero;
                }
                let p = match k.checked_sub(1) {
                    Some(m) => self.powi(a, m),
                    None => {
                        let m = self.constant(f64::from(k) - 1.0);
                        self.powf(a, m)
                    }
                };
                let c = self.constant(f64::from(k));
                let cp = self.mul(c, p);
                self.mul(cp, da)
            }
            Node::Call(f, a) => {
                let da = d(self, a);
                if da == zero || f == Func::Sign {
                    return zero;
                }
                self.diff_call(f, n, a, da)
            }
            Node::Bin(op, a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                if da == zero && db == zero {
                    return zero;
                }
                self.diff_bin(op, n, a, b, da, db)
            }
        }
    }

    /// `d f(a)` for `n = f(a)` and `da != 0`.
    fn diff_call(&mut self, f: Func, n: ExprId, a: ExprId, da: ExprId) -> ExprId {
        let one = self.constant(1.0);
        match f {
            Func::Sqrt => {
                // (du/2) / sqrt(u): the 1/2 meets the 2 of d(x^2) = 2x dx.
                let half = self.constant(0.5);
                let h = self.mul(half, da);
                self.div(h, n)
            }
            Func::Exp => self.mul(n, da),
            Func::Ln => self.div(da, a),
            Func::Sin => {
                let c = self.cos(a);
                self.mul(c, da)
            }
            Func::Cos => {
                let s = self.sin(a);
                let m = self.mul(s, da);
                self.neg(m)
            }
            Func::Tan => {
                let t2 = self.powi(n, 2);
                let s = self.add(one, t2);
                self.mul(s, da)
            }
            Func::Asin | Func::Acos => {
                let a2 = self.powi(a, 2);
                let s = self.sub(one, a2);
                let r = self.sqrt(s);
                let q = self.div(da, r);
                if f == Func::Asin {
                    q
                } else {
                    self.neg(q)
                }
            }
            Func::Atan => {
                let a2 = self.powi(a, 2);
                let s = self.add(one, a2);
                self.div(da, s)
            }
            Func::Sinh => {
                let c = self.cosh(a);
                self.mul(c, da)
            }
            Func::Cosh => {
                let s = self.sinh(a);
                self.mul(s, da)
            }
            Func::Tanh => {
                let t2 = self.powi(n, 2);
                let s = self.sub(one, t2);
                self.mul(s, da)
            }
            Func::Abs => {
                let s = self.sign(a);
                self.mul(s, da)
            }
            Func::Sign => unreachable!("handled by the caller"),
        }
    }

    /// `d (a op b)` for `n = a op b`, not both derivatives zero.
    fn diff_bin(
        &mut self,
        op: Op2,
        n: ExprId,
        a: ExprId,
        b: ExprId,
        da: ExprId,
        db: ExprId,
    ) -> ExprId {
        let zero = self.constant(0.0);
        match op {
            Op2::Add => self.add(da, db),
            Op2::Sub => self.sub(da, db),
            Op2::Mul => {
                let x = self.mul(da, b);
                let y = self.mul(a, db);
                self.add(x, y)
            }
            Op2::Div => {
                let ndb = self.mul(n, db);
                let num = self.sub(da, ndb);
                self.div(num, b)
            }
            Op2::Powf => {
                if db == zero {
                    // b * a^(b - 1) da: for a constant b this is the power rule.
                    let one = self.constant(1.0);
                    let bm1 = self.sub(b, one);
                    let p = self.powf(a, bm1);
                    let bp = self.mul(b, p);
                    return self.mul(bp, da);
                }
                // a^b (db ln a + b da / a)
                let ln = self.ln(a);
                let x = self.mul(db, ln);
                let bda = self.mul(b, da);
                let y = self.div(bda, a);
                let s = self.add(x, y);
                self.mul(n, s)
            }
            Op2::Atan2 => {
                // n = atan2(y = a, x = b): (x dy - y dx) / (x^2 + y^2)
                let x_dy = self.mul(b, da);
                let y_dx = self.mul(a, db);
                let num = self.sub(x_dy, y_dx);
                let (x2, y2) = (self.powi(b, 2), self.powi(a, 2));
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            Op2::Min | Op2::Max => {
                let (first, second) = if op == Op2::Min { (b, a) } else { (a, b) };
                // H(first - second) selects `a`, H(second - first) selects `b`.
                let mut terms = Vec::with_capacity(2);
                if da != zero {
                    let h = self.step(first, second);
                    terms.push(self.mul(h, da));
                }
                if db != zero {
                    let h = self.step(second, first);
                    terms.push(self.mul(h, db));
                }
                self.sum(&terms)
            }
        }
    }

    /// `H(p - q) = (1 + sign(p - q)) / 2`, exactly 0 or 1.
    fn step(&mut self, p: ExprId, q: ExprId) -> ExprId {
        let z = self.sub(p, q);
        let s = self.sign(z);
        let one = self.constant(1.0);
        let half = self.constant(0.5);
        let t = self.add(one, s);
        self.mul(half, t)
    }
}
