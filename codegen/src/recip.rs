//! Fewer divisions in a [`Program`]: one reciprocal per shared denominator
//! base, and multiplications for everything else.
//!
//! A division costs several times a multiplication in latency and in
//! throughput, and the derived equations of a model divide by the same few
//! quantities over and over (`r`, `m`, `|r|^3`, `|r|^5`, `|lam_v|`, ...). The
//! product normal form of [`crate::simplify`] writes every quotient as
//! `num / den` again, so the rewrite is done here, on the scheduled program,
//! where nothing rewrites it back.
//!
//! Each denominator (of a `/` or a negative `powi`) is read as a monomial
//! `c * prod(base^k)`: products, positive powers and negations are opened,
//! and `sqrt(x)` of an `x` that cannot be negative counts as `x^(1/2)` (so
//! that `|r|`, `|r|^2 = r.r`, `|r|^3` and `|r|^5` share the base `r.r`).
//! A base in at least two denominators gets one reciprocal, `1 / base` (or
//! `1 / sqrt(base)` when a half power occurs, or `sqrt(base) * (1 / base)`
//! where latency counts, [`Goal::Latency`]), and its powers are products
//! of that reciprocal; each quotient whose bases all have one becomes
//! `num * (1/c) * prod(recip^k)`. A base in a single denominator, and every
//! quotient that involves one, is left alone (a reciprocal would not save a
//! division there). When the result would not have fewer divisions, the
//! program is returned unchanged.
//!
//! Products in the rewritten program are re-associated so that the factor
//! ready last (by rough latencies) is multiplied last: `x * (1/d) * y` is
//! `(x * y) * (1/d)`, which waits for `d` no longer than `x / d * y` did. A
//! product that is computed anyway is split only when that saves most of a
//! division's latency, since splitting it costs a multiplication.
//!
//! Values change in rounding only (a few ulps for high powers), and
//! `1/sqrt(x)^2` is used for `1/x` only where `x` is provably not negative,
//! so no finite value becomes NaN.

use std::collections::{BTreeMap, HashMap, HashSet};

use crate::cse::Program;
use crate::ir::{ExprId, Func, Graph, Node, Op2};

/// Largest power (in half units) built from a reciprocal by multiplications;
/// beyond it the quotient keeps its division.
const MAX_HALVES: i64 = 64;

/// Rough latencies (cycles) for ordering products: `+ - *`, `/`, `sqrt`, other calls.
const MUL: u32 = 4;
const DIV: u32 = 14;
const SQRT: u32 = 18;
const CALL: u32 = 40;
/// Latency a re-association must save to be worth an extra multiplication.
const SHARED_GAIN: u32 = 12;

/// A quotient of the program read as `num * coef / prod(base^(halves/2))`.
struct Quotient {
    /// The local node doing the division.
    at: usize,
    /// `None` for `1` (a negative power).
    num: Option<ExprId>,
    /// `1 / c` of the denominator's constant factor (with its sign).
    coef: f64,
    /// Bases (local nodes) and their exponents in half units, by base.
    bases: BTreeMap<usize, i64>,
}

/// Whether each local node is `>= 0` or NaN (never a negative number).
fn not_negative(nodes: &[Node]) -> Vec<bool> {
    let mut nn: Vec<bool> = Vec::with_capacity(nodes.len());
    for n in nodes {
        let v = match *n {
            Node::Const(c) => c >= 0.0 || c.is_nan(),
            Node::Powi(_, k) if k % 2 == 0 => true,
            Node::Powi(a, _) => nn[a.index()],
            Node::Call(Func::Sqrt | Func::Abs | Func::Exp | Func::Cosh, _) => true,
            Node::Bin(Op2::Add | Op2::Mul | Op2::Div, a, b) => nn[a.index()] && nn[b.index()],
            _ => false,
        };
        nn.push(v);
    }
    nn
}

/// Reads `e^n` (`n > 0`) as a monomial into `coef` and `bases`; `false` when
/// a factor cannot be read (exponent too large, a zero or non-finite constant).
fn monomial(
    nodes: &[Node],
    nn: &[bool],
    e: ExprId,
    n: i64,
    coef: &mut f64,
    bases: &mut BTreeMap<usize, i64>,
) -> bool {
    if n > MAX_HALVES {
        return false;
    }
    match nodes[e.index()] {
        Node::Const(c) => {
            *coef *= c.powi(n as i32);
            *coef != 0.0 && coef.is_finite()
        }
        Node::Neg(a) => {
            if n % 2 != 0 {
                *coef = -*coef;
            }
            monomial(nodes, nn, a, n, coef, bases)
        }
        Node::Powi(a, k) if k > 0 => monomial(nodes, nn, a, n * i64::from(k), coef, bases),
        Node::Bin(Op2::Mul, a, b) => {
            monomial(nodes, nn, a, n, coef, bases) && monomial(nodes, nn, b, n, coef, bases)
        }
        Node::Call(Func::Sqrt, a) if nn[a.index()] => {
            *bases.entry(a.index()).or_insert(0) += n;
            true
        }
        _ => {
            *bases.entry(e.index()).or_insert(0) += 2 * n;
            true
        }
    }
}

/// The quotients of the program that can be read as monomials.
fn quotients(nodes: &[Node]) -> Vec<Quotient> {
    let nn = not_negative(nodes);
    let mut out = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        let (num, den, k) = match *n {
            Node::Bin(Op2::Div, a, d) => (Some(a), d, 1),
            Node::Powi(x, k) if k < 0 => (None, x, -i64::from(k)),
            _ => continue,
        };
        let mut coef = 1.0;
        let mut bases = BTreeMap::new();
        if monomial(nodes, &nn, den, k, &mut coef, &mut bases)
            && !bases.is_empty()
            && bases.values().all(|&h| h <= MAX_HALVES)
        {
            let coef = 1.0 / coef;
            if coef != 0.0 && coef.is_finite() {
                out.push(Quotient {
                    at: i,
                    num,
                    coef,
                    bases,
                });
            }
        }
    }
    out
}

/// Divisions of one run of the program (as [`Program::op_count`] counts them).
fn divisions(nodes: &[Node]) -> usize {
    nodes
        .iter()
        .filter(|n| matches!(n, Node::Bin(Op2::Div, ..) | Node::Powi(_, i32::MIN..=-1)))
        .count()
}

/// Which quotients are rewritten: those whose bases all occur in at least
/// two rewritten quotients (a reciprocal used once saves nothing).
fn select(qs: &[Quotient]) -> Vec<bool> {
    let mut keep = vec![true; qs.len()];
    loop {
        let mut count: HashMap<usize, usize> = HashMap::new();
        for q in qs.iter().zip(&keep).filter(|p| *p.1).map(|p| p.0) {
            for &b in q.bases.keys() {
                *count.entry(b).or_insert(0) += 1;
            }
        }
        let mut changed = false;
        for (q, k) in qs.iter().zip(keep.iter_mut()) {
            if *k && q.bases.keys().any(|b| count[b] < 2) {
                *k = false;
                changed = true;
            }
        }
        if !changed {
            return keep;
        }
    }
}

/// The rewritten program being built in a fresh graph with the same symbols.
struct Builder<'p> {
    p: &'p Program,
    g: Graph,
    /// Local node of the old program to node of `g`.
    map: Vec<ExprId>,
    /// Per base: whether its unit is `1 / sqrt(base)`, and its powers built so far.
    powers: HashMap<usize, (bool, HashMap<i64, ExprId>)>,
    /// Per node of `g`: when its value is ready, in rough cycles of latency.
    ready: Vec<u32>,
    /// Nodes the program computes anyway: its temporaries, the powers of
    /// reciprocals and the reciprocal of each denominator.
    shared: HashSet<ExprId>,
    goal: Goal,
}

/// What the emitted code is evaluated for, which decides how a half-power
/// reciprocal `1 / sqrt(x)` is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// Many independent evaluations (Jacobians, lanes, batches): the fewest
    /// operations, `1 / sqrt(x)`.
    Throughput,
    /// One evaluation waited for by the next (the right-hand side between
    /// an integrator's stages): the shortest chain, `sqrt(x) * (1 / x)`,
    /// whose square root and division run side by side (about 22 cycles
    /// instead of 32 on current x86-64). Measured on the Bryson-Ho
    /// propagation (BENCHMARKS.md): about a tenth of the time. The
    /// reciprocal `1 / x` overflows for a subnormal `x`, where `1 / sqrt(x)`
    /// would not; the square root of a subnormal sum of squares is below
    /// 1.5e-154, far outside any model's scale.
    Latency,
}

impl Builder<'_> {
    fn raw(&mut self, n: Node) -> ExprId {
        let e = self.g.raw(n);
        if e.index() == self.ready.len() {
            let t = |c: ExprId| self.ready[c.index()];
            let r = match n {
                Node::Const(_) | Node::Sym(_) => 0,
                Node::Neg(a) => t(a) + 1,
                Node::Powi(a, k) => {
                    t(a) + MUL * (32 - k.unsigned_abs().leading_zeros())
                        + if k < 0 { DIV } else { 0 }
                }
                Node::Call(Func::Sqrt, a) => t(a) + SQRT,
                Node::Call(_, a) => t(a) + CALL,
                Node::Bin(op, a, b) => {
                    t(a).max(t(b))
                        + match op {
                            Op2::Add | Op2::Sub | Op2::Mul => MUL,
                            Op2::Div => DIV,
                            _ => CALL,
                        }
                }
            };
            self.ready.push(r);
        }
        e
    }

    /// `a * b`, re-associated so that the operand ready last is multiplied
    /// last: `(p * late) * q` becomes `(p * q) * late`. A reciprocal comes
    /// from a division, often after a square root; without this, `x / d * y`
    /// written `x * (1/d) * y` would wait one multiplication longer for `d`
    /// than the quotient did.
    fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let t = |e: ExprId, s: &Self| s.ready[e.index()];
        let (x, y) = if t(a, self) >= t(b, self) {
            (a, b)
        } else {
            (b, a)
        };
        // Splitting a product that is computed anyway (a temporary, a power
        // of a reciprocal) adds a multiplication: worth it only when that
        // saves a good part of a division's latency.
        let margin = if self.shared.contains(&x) {
            SHARED_GAIN
        } else {
            1
        };
        if let Node::Bin(Op2::Mul, p, q) = self.g.node(x) {
            let (early, late) = if t(p, self) <= t(q, self) {
                (p, q)
            } else {
                (q, p)
            };
            if t(early, self).max(t(y, self)) + margin <= t(late, self) {
                let first = self.mul(early, y);
                return self.ordered_mul(first, late);
            }
        }
        self.ordered_mul(x, y)
    }

    /// `a * b` with a constant operand first (as the simplifier writes it).
    fn ordered_mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if matches!(self.g.node(b), Node::Const(_)) {
            self.raw(Node::Bin(Op2::Mul, b, a))
        } else {
            self.raw(Node::Bin(Op2::Mul, a, b))
        }
    }

    /// `base^(-k)` in units of the base's reciprocal, by binary splitting (so
    /// that `k = 3, 5, 10` share their squares).
    fn power(&mut self, base: usize, k: i64) -> ExprId {
        if let Some(&e) = self.powers[&base].1.get(&k) {
            return e;
        }
        let e = if k == 1 {
            let half = self.powers[&base].0;
            let x = self.map[base];
            let one = self.raw(Node::Const(1.0));
            match (half, self.goal) {
                (true, Goal::Latency) => {
                    let root = self.raw(Node::Call(Func::Sqrt, x));
                    let inv = self.raw(Node::Bin(Op2::Div, one, x));
                    self.raw(Node::Bin(Op2::Mul, root, inv))
                }
                (true, Goal::Throughput) => {
                    let root = self.raw(Node::Call(Func::Sqrt, x));
                    self.raw(Node::Bin(Op2::Div, one, root))
                }
                (false, _) => self.raw(Node::Bin(Op2::Div, one, x)),
            }
        } else {
            let a = self.power(base, k / 2);
            let b = self.power(base, k - k / 2);
            self.mul(a, b)
        };
        self.powers
            .get_mut(&base)
            .expect("known base")
            .1
            .insert(k, e);
        self.shared.insert(e);
        e
    }

    /// `num * coef * prod(base^-k)` for a selected quotient.
    fn quotient(&mut self, q: &Quotient) -> ExprId {
        let mut acc: Option<ExprId> = None;
        for (&b, &h) in &q.bases {
            let k = if self.powers[&b].0 { h } else { h / 2 };
            let f = self.power(b, k);
            acc = Some(match acc {
                None => f,
                Some(a) => self.mul(a, f),
            });
        }
        let mut acc = acc.expect("a quotient has a base");
        self.shared.insert(acc);
        let num = q.num.map(|n| (n, self.p.nodes[n.index()]));
        let coef = match num {
            // A constant numerator folds into the coefficient.
            Some((_, Node::Const(c))) => q.coef * c,
            _ => q.coef,
        };
        if coef == -1.0 {
            acc = self.raw(Node::Neg(acc));
        } else if coef != 1.0 {
            let c = self.raw(Node::Const(coef));
            acc = self.mul(c, acc);
        }
        match num {
            Some((n, node)) if !matches!(node, Node::Const(_)) => {
                let n = self.map[n.index()];
                self.mul(n, acc)
            }
            _ => acc,
        }
    }
}

impl Program {
    /// The same outputs with as few divisions as the module docs describe
    /// (a clone when that does not lower the count), for [`Goal::Throughput`].
    pub fn with_fewer_divisions(&self) -> Program {
        self.with_fewer_divisions_for(Goal::Throughput)
    }

    /// [`Program::with_fewer_divisions`] for the given [`Goal`].
    pub fn with_fewer_divisions_for(&self, goal: Goal) -> Program {
        let qs = quotients(&self.nodes);
        let selected = select(&qs);
        let mut powers: HashMap<usize, (bool, HashMap<i64, ExprId>)> = HashMap::new();
        for q in qs.iter().zip(&selected).filter(|p| *p.1).map(|p| p.0) {
            for (&b, &h) in &q.bases {
                powers.entry(b).or_insert((false, HashMap::new())).0 |= h % 2 != 0;
            }
        }
        let before = divisions(&self.nodes);
        let rewritten = selected.iter().filter(|&&s| s).count();
        if before.saturating_sub(rewritten) + powers.len() >= before {
            return self.clone();
        }
        let mut g = Graph::new();
        for (name, kind) in &self.syms {
            g.symbol(name, *kind);
        }
        let ready = vec![0; g.len()];
        let mut b = Builder {
            p: self,
            g,
            map: Vec::with_capacity(self.nodes.len()),
            powers,
            ready,
            shared: HashSet::new(),
            goal,
        };
        let by_node: HashMap<usize, &Quotient> = qs
            .iter()
            .zip(&selected)
            .filter(|p| *p.1)
            .map(|(q, _)| (q.at, q))
            .collect();
        for (i, &n) in self.nodes.iter().enumerate() {
            let e = match by_node.get(&i) {
                Some(q) => b.quotient(q),
                None => {
                    let m = |c: ExprId| b.map[c.index()];
                    let node = match n {
                        Node::Neg(a) => Node::Neg(m(a)),
                        Node::Powi(a, k) => Node::Powi(m(a), k),
                        Node::Call(f, a) => Node::Call(f, m(a)),
                        Node::Bin(op, x, y) => Node::Bin(op, m(x), m(y)),
                        leaf => leaf,
                    };
                    match node {
                        Node::Bin(Op2::Mul, x, y) => b.mul(x, y),
                        _ => b.raw(node),
                    }
                }
            };
            if self.temp[i].is_some() {
                b.shared.insert(e);
            }
            b.map.push(e);
        }
        let outputs: Vec<ExprId> = self.outputs.iter().map(|o| b.map[o.index()]).collect();
        Program::new(&b.g, &outputs)
    }
}

#[cfg(test)]
mod tests {
    use crate::{Graph, Program, Sym, SymKind};

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / a.abs().max(b.abs())
    }

    /// For latency the half-power reciprocal is `sqrt(x) * (1/x)`: the
    /// same divisions and square roots, one multiplication more, and values
    /// within a few ulps of `1 / sqrt(x)`.
    #[test]
    fn the_latency_goal_forms_the_inverse_root_from_the_root_and_the_reciprocal() {
        use super::Goal;
        let mut g = Graph::new();
        let lam = g.vector_symbol("lam", SymKind::Costate);
        let ln = g.norm(lam);
        let syms: Vec<Sym> = ["lam[0]", "lam[1]", "lam[2]"]
            .map(|s| g.sym(s).unwrap())
            .to_vec();
        let mut outs: Vec<_> = syms
            .iter()
            .map(|&s| {
                let l = g.sym_expr(s);
                g.div(l, ln)
            })
            .collect();
        outs.push(ln);
        let before = Program::new(&g, &outs);
        let throughput = before.with_fewer_divisions_for(Goal::Throughput);
        let latency = before.with_fewer_divisions_for(Goal::Latency);
        let (t, l) = (throughput.op_count(), latency.op_count());
        assert_eq!((t.div, l.div), (1, 1), "{t} / {l}");
        assert_eq!(l.calls, t.calls, "the root is shared with |lam|");
        assert_eq!(l.mul, t.mul + 1, "{t} / {l}");
        for point in [
            [1.0, 0.1, -0.05],
            [-0.3, 2.0, 0.7],
            [1e-3, 4e-3, -2e-3],
            [3e5, -1e5, 2e4],
        ] {
            let env = |s: Sym| point[s.index()];
            let exact = before.eval(&env);
            for (x, y) in exact.iter().zip(latency.eval(&env)) {
                assert!(rel(*x, y) <= 1e-15, "{x} vs {y}");
            }
        }
    }

    /// `gm r_i / |r|^3`, its derivatives (`|r|^-5`), `thrust / m`, `thrust / m^2`
    /// and `lam_i / |lam|`: 3 bases, many quotients.
    #[test]
    fn repeated_denominators_share_one_reciprocal_per_base() {
        let mut g = Graph::new();
        let r = g.vector_symbol("r", SymKind::State);
        let lam = g.vector_symbol("lam", SymKind::Costate);
        let m = g.symbol("m", SymKind::State);
        let gm = g.symbol("gm", SymKind::Param);
        let thrust = g.symbol("thrust", SymKind::Param);
        let n = g.norm(r);
        let n3 = g.powi(n, 3);
        let ln = g.norm(lam);
        let syms: Vec<Sym> = ["r[0]", "r[1]", "r[2]"].map(|s| g.sym(s).unwrap()).to_vec();
        let mut outs = Vec::new();
        for (k, &s) in syms.iter().enumerate() {
            let rk = g.sym_expr(s);
            let a = g.mul(gm, rk);
            let acc = g.div(a, n3);
            outs.push(acc);
            for &t in &syms {
                outs.push(g.derivative(acc, t));
            }
            let lk = g.sym_expr(g.sym(&format!("lam[{k}]")).unwrap());
            let dir = g.div(lk, ln);
            let f = g.div(thrust, m);
            let thrust_acc = g.mul(f, dir);
            outs.push(thrust_acc);
            let dm = g.derivative(thrust_acc, g.sym("m").unwrap());
            outs.push(dm);
        }
        let before = Program::new(&g, &outs);
        let after = before.with_fewer_divisions();
        let (b, a) = (before.op_count(), after.op_count());
        assert_eq!(b.div, 17, "{b}");
        // 1/sqrt(r.r), 1/sqrt(lam.lam), 1/m
        assert_eq!(a.div, 3, "{a}");
        assert_eq!(a.calls, b.calls, "no square root added");
        for point in [[1.0, 0.1, -0.05], [-0.3, 2.0, 0.7], [1e-3, 4e-3, -2e-3]] {
            let env = |s: Sym| {
                let i = s.index();
                match i {
                    0..=2 => point[i],
                    3..=5 => 0.5 - point[i - 3],
                    6 => 0.8,
                    7 => 1.3,
                    _ => 0.1,
                }
            };
            for (x, y) in before.eval(&env).into_iter().zip(after.eval(&env)) {
                assert!(rel(x, y) <= 2e-15, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn a_denominator_used_once_keeps_its_division() {
        let mut g = Graph::new();
        let x = g.symbol("x", SymKind::State);
        let y = g.symbol("y", SymKind::State);
        let q = g.div(x, y);
        let s = g.sqrt(y);
        let p = Program::new(&g, &[q, s]);
        let after = p.with_fewer_divisions();
        assert_eq!(after.op_count(), p.op_count());
        assert_eq!(after.to_text(&[]), p.to_text(&[]));
    }

    /// `1/x` is not written `(1/sqrt(x))^2` when `x` may be negative: there the
    /// square root is NaN and the quotient is not.
    #[test]
    fn a_base_that_may_be_negative_is_not_read_through_its_square_root() {
        let mut g = Graph::new();
        let a = g.symbol("a", SymKind::State);
        let b = g.symbol("b", SymKind::State);
        let t = g.sub(a, b);
        let st = g.sqrt(t);
        let q1 = g.div(a, t);
        let q2 = g.div(b, t);
        let q3 = g.div(a, st);
        let q4 = g.div(b, st);
        let p = Program::new(&g, &[q1, q2, q3, q4]);
        let after = p.with_fewer_divisions();
        assert_eq!(p.op_count().div, 4);
        assert_eq!(after.op_count().div, 2);
        let env = |s: Sym| [1.0, 3.0][s.index()];
        let v = after.eval(&env);
        assert!(
            rel(v[0], -0.5) <= 1e-16 && rel(v[1], -1.5) <= 1e-16,
            "{v:?}"
        );
        assert!(v[2].is_nan() && v[3].is_nan());
    }
}
