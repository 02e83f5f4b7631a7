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
//! | `a t + b t = (a + b) t`, `a t - b t = (a - b) t` for numbers `a`, `b` and one monomial `t` (so `x + x = 2 x`) | rounding only; extends where `a t` overflows |
//! | `x - x = 0`, and `a t - a t = 0` | extends: `inf - inf` is NaN |
//! | `x + (-y) = x - y`, `(-x) + y = y - x`, `x - (-y) = x + y`, `(-x) - y = -(x + y)`, also for `-y` written `c y`, `c / y` or `(c z) / y` with `c < 0` | |
//! | `-(-x) = x`, `-(x - y) = y - x`, `-((p - q) + y) = (q - p) - y`, `-(c x) = (-c) x`, `-(c / x) = (-c) / x` | |
//! | `-(t (p - q)^k) = t (q - p)^k` for odd `k` | |
//! | **product normal form** (below): `c1 (c2 x) = (c1 c2) x`, `(x / 2) 4 = 2 x`, `(x/4) 2 = x / 2` | rounding only |
//! | `0 x = 0` | extends: `0 * inf` is NaN |
//! | `1 x = x`, `(-1) x = -x`, `x / 1 = x`, `x / (-1) = -x` | |
//! | `(-x) y = -(x y)`, `(-x) / y = -(x / y)`, `x / (-y) = -(x / y)` | |
//! | `x^m x^n = x^(m+n)` across a whole product (`x / y / y = x / y^2`, `(2 y) / y^2 = 2 / y`, `(x / y^2)(2 y) / y^2 = 2 x / y^3`; `x x = x^2`) | extends at `x = 0, inf` when `m`, `n` differ in sign (`0 * inf`), e.g. `x x^-1 = 1` |
//! | `x^m / x^n = x^(m-n)` (so `x / x = 1`) | extends at `x = 0, inf` when `m`, `n` have the same sign (`0/0`, `inf/inf`); identical for every other real `x` |
//! | `0 / x = 0` | extends: `0/0` is NaN |
//! | `x^0 = 1`, `x^1 = x`, `(x^m)^n = x^(m n)`, `(x y)^n = x^n y^n` when merging | `(x^m)^n = x^(mn)` holds for all real `x` incl. 0 and inf; kept only without `i32` overflow |
//! | `x^-n = 1 / x^n` | rounding only |
//! | `(-x)^n = x^n` (n even), `-(x^n)` (n odd) | |
//! | `sqrt(x)^(2k) = x^k`, also inside a product (`sqrt(x) sqrt(x) = x`), the powers of `sqrt(x)` summed first (`sqrt(x)^2 / sqrt(x) = sqrt(x)`) | extends: `sqrt` of a negative number is NaN |
//! | `x^a sqrt(x)^k = sqrt(x)^(k + 2a)` for odd `k`, inside a product (`x / sqrt(x) = sqrt(x)`, `x^2 / sqrt(x) = sqrt(x)^3`) | extends at `x = 0` when `a`, `k` differ in sign (`0/0`); `sqrt` of a negative number is NaN |
//! | `abs(x)^(2k) = x^(2k)` | |
//! | `x^c = x^n` (`powf` with an integer constant `c = n`), `x^0.5 = sqrt(x)` | identical for every `x` up to rounding |
//! | `sqrt(x^(2k)) = abs(x^k)` | never `x^k`: the sign is kept |
//! | `abs(-x) = abs(x)`; `abs(f) = f` for `f` = `abs(x)`, `x^(2k)`, `sqrt(x)`, `exp(x)`, `cosh(x)` | |
//! | `sign(sign x) = sign x` | |
//! | `f(-x) = -f(x)` for odd `f` = sin, tan, asin, atan, sinh, tanh; `f(-x) = f(x)` for even `f` = cos, cosh | |
//! | `min(x, x) = max(x, x) = x` | |
//! | operands of `+`, `min`, `max` in canonical order (a constant first, else by id); of `*` a constant first, then a product, else by id | so that `a + b` and `b + a` are one node |
//!
//! # Products and quotients
//!
//! `mul`, `div`, `powi` and `neg` read their operands as one product
//! `+-(cn / cd) * prod(base^k)`: constants go into the coefficient, negations
//! into the sign, powers and quotients into integer exponents, equal bases are
//! merged and bases sorted by id. A base is anything else (a symbol, a sum, a
//! function call). When that reading simplifies the expression (a rule of the
//! table fires) and building it adds no more operations to the graph than the
//! bases and constants it removed, the product is rebuilt as `c * num / den`
//! with factors in id order (`2*gm/r^3`); otherwise the node is kept as built,
//! because a product that is also a shared operand elsewhere (`lam_u / t0`
//! used in several Jacobian entries) would otherwise be recomputed in every
//! flattened copy. So equal products are one node when they were simplified,
//! not in general (`(x y) z` and `x (y z)` stay two nodes).

use crate::ir::{ExprId, Func, Graph, Node, Op2};

impl Graph {
    /// Binary operation with the rules of the module docs.
    pub(crate) fn make_bin(&mut self, op: Op2, a: ExprId, b: ExprId) -> ExprId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(op.apply(x, y));
        }
        match op {
            Op2::Add | Op2::Sub => {
                let add = op == Op2::Add;
                if self.is_const(b, 0.0) {
                    return a;
                }
                if self.is_const(a, 0.0) {
                    return if add { b } else { self.make_neg(b) };
                }
                if let Some(e) = self.make_sum(add, a, b) {
                    return e;
                }
            }
            Op2::Mul => {
                let node = self.ordered_mul(a, b);
                return self.normal_product(&[(a, 1), (b, 1)], node);
            }
            Op2::Div => return self.normal_product(&[(a, 1), (b, -1)], Node::Bin(Op2::Div, a, b)),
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

    /// `a + b` or `a - b` with like terms collected and signs moved into the
    /// operation; `None` when no rule applies.
    fn make_sum(&mut self, add: bool, a: ExprId, b: ExprId) -> Option<ExprId> {
        let (pa, pb) = (self.product(&[(a, 1)])?, self.product(&[(b, 1)])?);
        if pa.factors == pb.factors && !pa.factors.is_empty() {
            let signed = |p: &Product, c: f64| if p.negative { -c } else { c };
            let mut r = pa.clone();
            let c = if pa.cd == pb.cd {
                let (x, y) = (signed(&pa, pa.cn), signed(&pb, pb.cn));
                if add {
                    x + y
                } else {
                    x - y
                }
            } else {
                let (x, y) = (signed(&pa, pa.cn / pa.cd), signed(&pb, pb.cn / pb.cd));
                r.cd = 1.0;
                if add {
                    x + y
                } else {
                    x - y
                }
            };
            r.cn = c.abs();
            r.negative = c < 0.0;
            return Some(self.build_product(r));
        }
        // a + (-c x) / y = a - (c x) / y: a negative coefficient nested in
        // the leading operand of a quotient
        if let Some(nb) = self.nested_minus(b) {
            let op = if add { Op2::Sub } else { Op2::Add };
            return Some(self.make_bin(op, a, nb));
        }
        let (neg_a, neg_b) = (self.leads_with_minus(a), self.leads_with_minus(b));
        if neg_b {
            let nb = self.make_neg(b);
            if !self.leads_with_minus(nb) {
                let op = if add { Op2::Sub } else { Op2::Add };
                return Some(self.make_bin(op, a, nb));
            }
        }
        if neg_a && !neg_b {
            let na = self.make_neg(a);
            if !self.leads_with_minus(na) {
                // (-x) + y = y - x, (-x) - y = -(x + y)
                return Some(if add {
                    self.make_bin(Op2::Sub, b, na)
                } else {
                    let s = self.make_bin(Op2::Add, na, b);
                    self.make_neg(s)
                });
            }
        }
        None
    }

    /// `-e` when `e` is a quotient `(c x) / y` (or `((c x) z) / y`, ...) with
    /// `c < 0`: the same node with `-c` in place of `c`.
    fn nested_minus(&mut self, e: ExprId) -> Option<ExprId> {
        fn walk(g: &mut Graph, e: ExprId, top: bool) -> Option<ExprId> {
            match g.node(e) {
                Node::Const(c) if c < 0.0 && !top => Some(g.constant(-c)),
                Node::Bin(op @ (Op2::Mul | Op2::Div), a, b) if top || op == Op2::Mul => {
                    if top && op == Op2::Mul {
                        return None;
                    }
                    let na = walk(g, a, false)?;
                    let node = if op == Op2::Mul {
                        g.ordered_mul(na, b)
                    } else {
                        Node::Bin(op, na, b)
                    };
                    Some(g.raw(node))
                }
                _ => None,
            }
        }
        match self.node(e) {
            Node::Bin(Op2::Div, a, _) if matches!(self.node(a), Node::Bin(Op2::Mul, ..)) => {
                walk(self, e, true)
            }
            _ => None,
        }
    }

    /// Whether `e` is written with a leading minus sign that [`Graph::make_neg`]
    /// removes: `-x`, a negative constant, `c x` or `c / x` with `c < 0`.
    fn leads_with_minus(&self, e: ExprId) -> bool {
        match self.node(e) {
            Node::Neg(_) => true,
            Node::Const(c) => c < 0.0,
            Node::Bin(Op2::Mul | Op2::Div, c, _) => self.as_const(c).is_some_and(|c| c < 0.0),
            _ => false,
        }
    }

    pub(crate) fn make_neg(&mut self, a: ExprId) -> ExprId {
        match self.node(a) {
            Node::Const(c) => self.constant(-c),
            Node::Neg(x) => x,
            Node::Bin(Op2::Sub, x, y) => self.make_bin(Op2::Sub, y, x),
            Node::Bin(Op2::Add, x, y) => {
                // -((p - q) + y) = (q - p) - y
                for (s, other) in [(x, y), (y, x)] {
                    if let Node::Bin(Op2::Sub, p, q) = self.node(s) {
                        let d = self.make_bin(Op2::Sub, q, p);
                        return self.make_bin(Op2::Sub, d, other);
                    }
                }
                self.raw(Node::Neg(a))
            }
            Node::Bin(Op2::Mul | Op2::Div, ..) | Node::Powi(..) => {
                match self.product(&[(a, 1)]) {
                    Some(mut p) if p.changed || self.has_flippable_difference(&p) => {
                        p.negative = !p.negative;
                        self.build_product(p)
                    }
                    _ => {
                        // -(c x) = (-c) x, -(c / x) = (-c) / x
                        if let Node::Bin(op @ (Op2::Mul | Op2::Div), c, x) = self.node(a) {
                            if let Some(c) = self.as_const(c) {
                                let c = self.constant(-c);
                                return self.raw(Node::Bin(op, c, x));
                            }
                        }
                        self.raw(Node::Neg(a))
                    }
                }
            }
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
        if let Some(c) = self.as_const(a) {
            return self.constant(c.powi(n));
        }
        if n < 0 && n != i32::MIN {
            // x^-n = 1 / x^n, the form quotients take
            let (one, p) = (self.constant(1.0), self.make_powi(a, -n));
            return self.make_bin(Op2::Div, one, p);
        }
        self.normal_product(&[(a, i64::from(n))], Node::Powi(a, n))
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

/// A product in normal form: `sign * (cn / cd) * prod(base^exp)`, bases sorted
/// by id, no base a constant, a product, a negation or a power, no exponent 0.
#[derive(Debug, Clone, PartialEq)]
struct Product {
    /// Numerator coefficient (from constant factors of numerators), positive.
    cn: f64,
    /// Denominator coefficient (from constant divisors), positive.
    cd: f64,
    negative: bool,
    factors: Vec<(ExprId, i64)>,
    /// Whether the normal form simplifies the expression it was read from (a
    /// rule fired: bases merged, constants combined, a negation or a neutral
    /// constant removed, a nested power or `sqrt`/`abs` collapsed). When not,
    /// the node is kept as built, so that shared subproducts stay shared.
    changed: bool,
    consts: u32,
    /// Whether a negation was read (it always moves out of the product).
    had_neg: bool,
    /// Number of base factors read before equal bases were merged.
    collected: usize,
}

/// Exponents beyond this are left unmerged (the original node is kept).
const MAX_EXP: i64 = i32::MAX as i64;

impl Graph {
    /// Decomposes `e^k` into `p` (multiplying it in). Returns `false` when an
    /// exponent would overflow.
    fn collect(&self, e: ExprId, k: i64, p: &mut Product) -> bool {
        if k.abs() > MAX_EXP {
            return false;
        }
        match self.node(e) {
            Node::Const(c) => {
                p.consts += 1;
                p.changed |= p.consts > 1 || c == 0.0 || c.abs() == 1.0 || !c.is_finite();
                let m = c.abs().powi(k.unsigned_abs() as i32);
                if k > 0 {
                    p.cn *= m;
                } else {
                    p.cd *= m;
                }
                if c.is_sign_negative() && k % 2 != 0 {
                    p.negative = !p.negative;
                }
                true
            }
            Node::Neg(x) => {
                p.changed = true;
                p.had_neg = true;
                if k % 2 != 0 {
                    p.negative = !p.negative;
                }
                self.collect(x, k, p)
            }
            Node::Bin(Op2::Mul, a, b) => self.collect(a, k, p) && self.collect(b, k, p),
            Node::Bin(Op2::Div, a, b) => self.collect(a, k, p) && self.collect(b, -k, p),
            Node::Powi(x, n) => {
                p.changed |= k.abs() != 1;
                self.collect(x, k * i64::from(n), p)
            }
            Node::Call(Func::Abs, x) if k % 2 == 0 => {
                p.changed = true;
                self.collect(x, k, p)
            }
            _ => {
                p.factors.push((e, k));
                true
            }
        }
    }

    /// `prod(parts)` as `c * num / den` in normal form, or `None` on exponent
    /// overflow.
    fn product(&self, parts: &[(ExprId, i64)]) -> Option<Product> {
        let mut p = Product {
            cn: 1.0,
            cd: 1.0,
            negative: false,
            factors: Vec::new(),
            changed: false,
            consts: 0,
            collected: 0,
            had_neg: false,
        };
        for &(e, k) in parts {
            if !self.collect(e, k, &mut p) {
                return None;
            }
        }
        let collected = p.factors.len();
        p.collected = collected;
        let mut merged = Self::merge(&mut p.factors);
        p.changed |= merged.len() < collected;
        // Powers of `sqrt(x)` are summed before they are read: `sqrt(x)^(2k)`
        // is `x^k`, and an odd power absorbs the powers of `x` beside it,
        // `x^a sqrt(x)^k = sqrt(x)^(k + 2a)`, so that `3 y x / sqrt(x)` and
        // `2 y sqrt(x)` are one monomial (the derivatives of `r^n` with
        // `r = sqrt(x)` come in both spellings).
        if merged
            .iter()
            .any(|&(b, k)| k % 2 == 0 && self.sqrt_of(b).is_some())
        {
            p.changed = true;
            for (b, k) in std::mem::take(&mut merged) {
                match self.sqrt_of(b) {
                    Some(x) if k % 2 == 0 => {
                        if !self.collect(x, k / 2, &mut p) {
                            return None;
                        }
                    }
                    _ => p.factors.push((b, k)),
                }
            }
            p.collected = p.collected.max(p.factors.len());
            merged = Self::merge(&mut p.factors);
        }
        let odd_roots: Vec<(usize, ExprId)> = merged
            .iter()
            .enumerate()
            .filter_map(|(i, &(b, _))| Some((i, self.sqrt_of(b)?)))
            .collect();
        for (i, x) in odd_roots {
            if let Some(j) = merged.iter().position(|f| f.0 == x && f.1 != 0) {
                let a = merged[j].1;
                merged[i].1 += 2 * a;
                merged[j].1 = 0;
                p.changed = true;
            }
        }
        merged.retain(|f| f.1 != 0);
        if merged.iter().any(|f| f.1.abs() > MAX_EXP) {
            return None;
        }
        p.factors = merged;
        // an exact integer ratio of the coefficients is kept as one number
        let (n, d) = (p.cn, p.cd);
        if d != 1.0 && n.is_finite() && d.is_finite() && d != 0.0 {
            let q = n / d;
            if q.fract() == 0.0 && q * d == n {
                (p.cn, p.cd) = (q, 1.0);
            } else if n != 0.0 {
                let r = d / n;
                if r.fract() == 0.0 && r * n == d {
                    (p.cn, p.cd) = (1.0, r);
                }
            }
        }
        Some(p)
    }

    /// `factors` sorted by base, equal bases merged, zero exponents dropped
    /// (drains `factors`).
    fn merge(factors: &mut Vec<(ExprId, i64)>) -> Vec<(ExprId, i64)> {
        factors.sort_by_key(|f| f.0);
        let mut merged: Vec<(ExprId, i64)> = Vec::with_capacity(factors.len());
        for (b, k) in factors.drain(..) {
            match merged.last_mut() {
                Some(last) if last.0 == b => last.1 += k,
                _ => merged.push((b, k)),
            }
        }
        merged.retain(|f| f.1 != 0);
        merged
    }

    /// `x` when `e` is `sqrt(x)`.
    fn sqrt_of(&self, e: ExprId) -> Option<ExprId> {
        match self.node(e) {
            Node::Call(Func::Sqrt, x) => Some(x),
            _ => None,
        }
    }

    /// Product of `base^exp` for the given (positive) exponents, left to right.
    fn raw_monomial(&mut self, coef: f64, factors: &[(ExprId, i64)]) -> Option<ExprId> {
        let mut acc = (coef != 1.0).then(|| self.constant(coef));
        for &(b, k) in factors {
            let f = if k == 1 {
                b
            } else {
                self.raw(Node::Powi(b, k as i32))
            };
            acc = Some(match acc {
                None => f,
                Some(a) => {
                    let n = self.ordered_mul(a, f);
                    self.raw(n)
                }
            });
        }
        acc
    }

    /// Interns a normal-form product as `c * num / den`. A negative product
    /// with a difference `p - q` among its odd-power bases is made positive
    /// by writing that base `q - p` instead.
    fn build_product(&mut self, mut p: Product) -> ExprId {
        if p.cn == 0.0 && p.cd != 0.0 && p.cd.is_finite() {
            return self.constant(0.0);
        }
        if p.negative {
            let flip = p
                .factors
                .iter()
                .position(|&(b, k)| k % 2 != 0 && matches!(self.node(b), Node::Bin(Op2::Sub, ..)));
            if let Some(i) = flip {
                let (b, k) = p.factors.remove(i);
                let Node::Bin(Op2::Sub, x, y) = self.node(b) else {
                    unreachable!()
                };
                let flipped = self.make_bin(Op2::Sub, y, x);
                let mut parts = p.factors.clone();
                parts.push((flipped, k));
                // -(rest * (x - y)^k) = rest * (y - x)^k for odd k: the signs cancel
                if let Some(mut q) = self.product(&parts) {
                    q.cn *= p.cn;
                    q.cd *= p.cd;
                    p = q;
                } else {
                    p.factors.insert(i, (b, k));
                }
            }
        }
        // the sign goes into a coefficient when there is one: `(-2) x`, `(-1) / x`
        let (mut cn, cd) = (p.cn, p.cd);
        let mut sign_done = !p.negative;
        if p.negative && (cn != 1.0 || p.factors.iter().all(|f| f.1 < 0)) {
            cn = -cn;
            sign_done = true;
        }
        let num: Vec<_> = p.factors.iter().filter(|f| f.1 > 0).copied().collect();
        let den: Vec<_> = p
            .factors
            .iter()
            .filter(|f| f.1 < 0)
            .map(|&(b, k)| (b, -k))
            .collect();
        let num = self
            .raw_monomial(cn, &num)
            .unwrap_or_else(|| self.constant(1.0));
        let e = match self.raw_monomial(cd, &den) {
            None => num,
            Some(d) => self.raw(Node::Bin(Op2::Div, num, d)),
        };
        if sign_done {
            e
        } else {
            self.raw(Node::Neg(e))
        }
    }

    /// `prod(parts)` through the normal form when that simplifies it, else
    /// `fallback` (the node as built).
    fn normal_product(&mut self, parts: &[(ExprId, i64)], fallback: Node) -> ExprId {
        match self.product(parts) {
            Some(p) if p.changed && self.worth_it(&p, &fallback) => self.build_product(p),
            Some(_) => self.pull_negations(fallback),
            None => self.raw(fallback),
        }
    }

    /// Whether building `p` adds no more operations to the graph than the node
    /// as built, plus one per base the merge removed (the operand that held it
    /// is then usually dead). Keeps the normal form from unsharing products.
    fn worth_it(&self, p: &Product, fallback: &Node) -> bool {
        let removed = p.collected - p.factors.len() + p.consts.saturating_sub(1) as usize;
        if p.cn == 0.0 || p.factors.len() <= 1 || removed > 0 && p.factors.len() <= 2 {
            return true;
        }
        let mut new = 0usize;
        let seen = |n: Node, new: &mut usize| {
            if !self.index_has(&n) {
                *new += 1;
            }
        };
        let chain = |coef: f64, fs: &mut dyn Iterator<Item = (ExprId, i64)>, new: &mut usize| {
            let mut any = coef != 1.0;
            let mut known = true;
            let mut acc: Option<ExprId> = None;
            if coef != 1.0 {
                acc = self.index_get(&Node::Const(coef));
                known = acc.is_some();
            }
            for (b, k) in fs {
                let f = if k == 1 {
                    Some(b)
                } else {
                    let n = Node::Powi(b, k as i32);
                    seen(n, new);
                    self.index_get(&n)
                };
                if any {
                    match (known, acc, f) {
                        (true, Some(a), Some(f)) => {
                            let n = self.ordered_mul(a, f);
                            seen(n, new);
                            acc = self.index_get(&n);
                            known = acc.is_some();
                        }
                        _ => {
                            *new += 1;
                            known = false;
                        }
                    }
                } else {
                    acc = f;
                    known = f.is_some();
                }
                any = true;
            }
            (any, known)
        };
        let (cn, cd) = (if p.negative { -p.cn } else { p.cn }, p.cd);
        let (has_num, _) = chain(
            cn,
            &mut p.factors.iter().filter(|f| f.1 > 0).copied(),
            &mut new,
        );
        let (has_den, _) = chain(
            cd,
            &mut p.factors.iter().filter(|f| f.1 < 0).map(|&(b, k)| (b, -k)),
            &mut new,
        );
        if has_num && has_den {
            new += 1;
        }
        let base = usize::from(!self.index_has(fallback));
        new <= base + removed
    }

    /// The node as built, with negations moved out of it: `(-x) y = -(x y)`,
    /// `(-x) / y = -(x / y)`, `x / (-y) = -(x / y)`, `(-x)^n = +-x^n`.
    fn pull_negations(&mut self, node: Node) -> ExprId {
        match node {
            Node::Bin(op @ (Op2::Mul | Op2::Div), a, b) => {
                match (self.node(a), self.node(b)) {
                    // 1 x = x, (-1) x = -x, x / 1 = x, x / (-1) = -x
                    (Node::Const(k), _) if op == Op2::Mul && k.abs() == 1.0 => {
                        if k > 0.0 {
                            b
                        } else {
                            self.make_neg(b)
                        }
                    }
                    (_, Node::Const(k)) if k.abs() == 1.0 => {
                        if k > 0.0 {
                            a
                        } else {
                            self.make_neg(a)
                        }
                    }
                    // c1 (c2 x) = (c1 c2) x
                    (Node::Const(k), Node::Bin(Op2::Mul, c, q)) if op == Op2::Mul => {
                        match self.as_const(c) {
                            Some(k2) => {
                                let kk = self.constant(k * k2);
                                self.make_bin(Op2::Mul, kk, q)
                            }
                            None => self.raw(node),
                        }
                    }
                    (Node::Neg(x), _) => {
                        let e = self.make_bin(op, x, b);
                        self.make_neg(e)
                    }
                    (_, Node::Neg(y)) => {
                        let e = self.make_bin(op, a, y);
                        self.make_neg(e)
                    }
                    _ => self.raw(node),
                }
            }
            Node::Powi(a, n) => match self.node(a) {
                Node::Neg(x) => {
                    let e = self.make_powi(x, n);
                    if n % 2 == 0 {
                        e
                    } else {
                        self.make_neg(e)
                    }
                }
                _ => self.raw(node),
            },
            _ => self.raw(node),
        }
    }

    /// `a * b` with the operands in canonical order: a constant first, then a
    /// product (so that `c * x * y` reads left to right), else by id.
    fn ordered_mul(&self, a: ExprId, b: ExprId) -> Node {
        let rank = |e: ExprId| match self.node(e) {
            Node::Const(_) => (0, e),
            Node::Bin(Op2::Mul, ..) => (1, e),
            _ => (2, e),
        };
        if rank(a) <= rank(b) {
            Node::Bin(Op2::Mul, a, b)
        } else {
            Node::Bin(Op2::Mul, b, a)
        }
    }

    /// Whether the normal form of a negated product would flip a difference.
    fn has_flippable_difference(&self, p: &Product) -> bool {
        p.factors
            .iter()
            .any(|&(b, k)| k % 2 != 0 && matches!(self.node(b), Node::Bin(Op2::Sub, ..)))
    }
}
