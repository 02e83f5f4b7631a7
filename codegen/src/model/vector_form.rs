//! The canonical equations as the papers write them, for models declared with
//! 3-vectors: `mu' = gm lambda/|r|^3 - 3 gm (lambda . r) r/|r|^5`.
//!
//! A derivation at the vector level, beside the scalar one that the emitted
//! code comes from (and used only for the audit text). A vector expression is
//! a sum of scalar coefficients times vector leaves (declared vectors and
//! cross products of two of them); a scalar expression is a sum of monomials,
//! a number times powers of atoms (scalar names, `|v|`, `(u . w)`,
//! `(z . (p x q))`). The gradient of such a scalar with respect to a declared
//! vector `x` follows from `grad |x| = x/|x|`, `grad (x . w) = w`,
//! `grad (z . (x x q)) = q x z` and the product and power rules; like terms are
//! collected. Models whose Hamiltonian needs anything else (a component `v[0]`,
//! `sin`, a vector literal, a division by a sum) get no vector form: the scalar
//! listing stands alone. Control laws the algebra cannot substitute into the
//! rates (`sign`, `sqrt`, `unit(cross(f, sigma))`) enter the Jacobian blocks
//! by the chain rule (module `chain`).

use std::collections::BTreeMap;
use std::fmt::Write;

use super::spec::{BinOp, Expr, Shape};
use super::validate::Checked;
use crate::print::latex_name;

mod blocks;
mod chain;

/// A scalar factor.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Atom {
    Name(String),
    Norm(String),
    /// Sorted pair.
    Dot(String, String),
    /// `z . (p x q)`.
    Triple(String, String, String),
}

/// A number times powers of atoms.
type Monomial = BTreeMap<Atom, i32>;

/// A sum of monomials with their numeric coefficients.
#[derive(Debug, Clone, Default, PartialEq)]
struct Poly(Vec<(f64, Monomial)>);

/// A vector leaf.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Leaf {
    Name(String),
    Cross(String, String),
}

/// A sum of coefficients times leaves.
#[derive(Debug, Clone, Default)]
struct VSum(Vec<(Poly, Leaf)>);

impl Poly {
    fn constant(c: f64) -> Poly {
        if c == 0.0 {
            Poly::default()
        } else {
            Poly(vec![(c, Monomial::new())])
        }
    }
    fn atom(a: Atom) -> Poly {
        Poly(vec![(1.0, Monomial::from([(a, 1)]))])
    }
    fn add(mut self, o: &Poly) -> Poly {
        for (c, m) in &o.0 {
            match self.0.iter_mut().find(|(_, m2)| m2 == m) {
                Some(t) => t.0 += c,
                None => self.0.push((*c, m.clone())),
            }
        }
        self.0.retain(|(c, _)| *c != 0.0);
        self
    }
    fn scale(&self, k: f64) -> Poly {
        Poly(self.0.iter().map(|(c, m)| (c * k, m.clone())).collect()).add(&Poly::default())
    }
    fn mul(&self, o: &Poly) -> Poly {
        let mut out = Poly::default();
        for (c1, m1) in &self.0 {
            for (c2, m2) in &o.0 {
                let mut m = m1.clone();
                for (a, e) in m2 {
                    *m.entry(a.clone()).or_insert(0) += e;
                }
                m.retain(|_, e| *e != 0);
                out = out.add(&Poly(vec![(c1 * c2, m)]));
            }
        }
        out
    }
    /// `self^n` for a single monomial (any integer n) or n >= 0.
    fn powi(&self, n: i32) -> Option<Poly> {
        if let [(c, m)] = self.0.as_slice() {
            let m = m.iter().map(|(a, e)| (a.clone(), e * n)).collect();
            return Some(Poly(vec![(c.powi(n), m)]));
        }
        if n < 0 {
            return None;
        }
        let mut out = Poly::constant(1.0);
        for _ in 0..n {
            out = out.mul(self);
        }
        Some(out)
    }
}

impl VSum {
    fn add(mut self, o: &VSum) -> VSum {
        for (p, l) in &o.0 {
            match self.0.iter_mut().find(|(_, l2)| l2 == l) {
                Some(t) => t.0 = t.0.clone().add(p),
                None => self.0.push((p.clone(), l.clone())),
            }
        }
        self.0.retain(|(p, _)| !p.0.is_empty());
        self
    }
    fn scale(&self, s: &Poly) -> VSum {
        VSum(self.0.iter().map(|(p, l)| (p.mul(s), l.clone())).collect()).add(&VSum::default())
    }
}

/// A 3x3 matrix leaf.
#[derive(Debug, Clone, PartialEq, Eq)]
enum MLeaf {
    Identity,
    /// `a b^T`
    Outer(Leaf, Leaf),
    /// `[q x]`, the matrix of `w -> q x w`.
    Skew(String),
    /// `I - x x^T/|x|^2`, with the name of `unit(x)` if the model has one.
    Projector(String, Option<String>),
}

/// A sum of coefficients times matrix leaves.
#[derive(Debug, Clone, Default)]
struct MSum(Vec<(Poly, MLeaf)>);

impl MSum {
    fn add(mut self, o: &MSum) -> MSum {
        for (p, l) in &o.0 {
            match self.0.iter_mut().find(|(_, l2)| l2 == l) {
                Some(t) => t.0 = t.0.clone().add(p),
                None => self.0.push((p.clone(), l.clone())),
            }
        }
        self.0.retain(|(p, _)| !p.0.is_empty());
        self
    }
}

/// `d v / d x` of a vector with respect to the declared vector `x`.
fn jacobian(v: &VSum, x: &str) -> MSum {
    let mut out = MSum::default();
    for (p, leaf) in &v.0 {
        // leaf (grad p)^T
        for (g, gl) in &grad(p, x).0 {
            out = out.add(&MSum(vec![(
                g.clone(),
                MLeaf::Outer(leaf.clone(), gl.clone()),
            )]));
        }
        // p d(leaf)/dx
        let d = match leaf {
            Leaf::Name(n) if n == x => Some((p.clone(), MLeaf::Identity)),
            // d(x x q)/dx = -[q x], d(q x x)/dx = [q x]
            Leaf::Cross(a, q) if a == x => Some((p.scale(-1.0), MLeaf::Skew(q.clone()))),
            Leaf::Cross(q, b) if b == x => Some((p.clone(), MLeaf::Skew(q.clone()))),
            _ => None,
        };
        if let Some(t) = d {
            out = out.add(&MSum(vec![t]));
        }
    }
    out
}

/// `d v / d x` with respect to a scalar name.
fn vderivative(v: &VSum, x: &str) -> VSum {
    let mut out = VSum::default();
    for (p, leaf) in &v.0 {
        out = out.add(&VSum(vec![(derivative(p, x), leaf.clone())]));
    }
    out
}

fn leaf_text(l: &Leaf) -> String {
    match (l, tex()) {
        (Leaf::Name(n), _) => name_text(n),
        (Leaf::Cross(p, q), false) => format!("({p} x {q})"),
        (Leaf::Cross(p, q), true) => format!("({} \\times {})", name_text(p), name_text(q)),
    }
}

fn mleaf_text(leaf: &MLeaf) -> String {
    match leaf {
        MLeaf::Identity => "I".to_string(),
        MLeaf::Outer(a, b) if tex() => format!("{}\\, {}^{{T}}", leaf_text(a), leaf_text(b)),
        MLeaf::Outer(a, b) => format!("{} {}^T", leaf_text(a), leaf_text(b)),
        MLeaf::Skew(q) if tex() => format!("[{}]_{{\\times}}", name_text(q)),
        MLeaf::Skew(q) => format!("[{q} x]"),
        MLeaf::Projector(_, Some(hat)) if tex() => {
            format!("\\left(I - {0}\\, {0}^{{T}}\\right)", name_text(hat))
        }
        MLeaf::Projector(x, None) if tex() => format!(
            "\\left(I - \\frac{{{0}\\, {0}^{{T}}}}{{\\lvert {0}\\rvert^{{2}}}}\\right)",
            name_text(x)
        ),
        MLeaf::Projector(_, Some(hat)) => format!("(I - {hat} {hat}^T)"),
        MLeaf::Projector(x, None) => format!("(I - {x} {x}^T/|{x}|^2)"),
    }
}

fn msum_terms(m: &MSum) -> Vec<(bool, String)> {
    let mut terms = Vec::new();
    for (p, leaf) in &m.0 {
        let l = mleaf_text(leaf);
        for (c, mono) in &p.0 {
            terms.push(term_text(*c, mono, Some(&l)));
        }
    }
    terms
}

/// Converts the model's expressions, `let`s inlined.
struct Converter<'a> {
    m: &'a Checked<'a>,
    /// Whether controls stand for their laws (closed loop) or for themselves.
    closed: bool,
}

enum Value {
    S(Poly),
    V(VSum),
}

impl Converter<'_> {
    fn shape_of(&self, name: &str) -> Option<Shape> {
        self.m.names.get(name).map(|e| e.shape)
    }

    fn let_value(&self, name: &str) -> Option<&Expr> {
        self.m
            .lets
            .iter()
            .find(|l| l.name.text == name)
            .map(|l| l.value)
    }

    fn leaf_name(&self, e: &Expr) -> Option<String> {
        let is_law = |n: &str| self.closed && self.m.controls.iter().any(|c| c.name.text == n);
        match e {
            Expr::Name(n) if self.let_value(&n.text).is_none() && !is_law(&n.text) => {
                Some(n.text.clone())
            }
            _ => None,
        }
    }

    fn value(&self, e: &Expr) -> Option<Value> {
        Some(match e {
            Expr::Number { value, .. } => Value::S(Poly::constant(*value)),
            Expr::Name(n) => {
                if let Some(v) = self.let_value(&n.text) {
                    return self.value(v);
                }
                if self.closed {
                    if let Some(c) = self.m.controls.iter().find(|c| c.name.text == n.text) {
                        return self.value(c.value);
                    }
                }
                match self.shape_of(&n.text)? {
                    Shape::Scalar => Value::S(Poly::atom(Atom::Name(n.text.clone()))),
                    Shape::Vector3 => Value::V(VSum(vec![(
                        Poly::constant(1.0),
                        Leaf::Name(n.text.clone()),
                    )])),
                }
            }
            Expr::Neg { arg, .. } => match self.value(arg)? {
                Value::S(p) => Value::S(p.scale(-1.0)),
                Value::V(v) => Value::V(v.scale(&Poly::constant(-1.0))),
            },
            Expr::Binary { op, lhs, rhs, .. } => {
                let (a, b) = (self.value(lhs)?, self.value(rhs)?);
                match (op, a, b) {
                    (BinOp::Add, Value::S(a), Value::S(b)) => Value::S(a.add(&b)),
                    (BinOp::Sub, Value::S(a), Value::S(b)) => Value::S(a.add(&b.scale(-1.0))),
                    (BinOp::Add, Value::V(a), Value::V(b)) => Value::V(a.add(&b)),
                    (BinOp::Sub, Value::V(a), Value::V(b)) => {
                        Value::V(a.add(&b.scale(&Poly::constant(-1.0))))
                    }
                    (BinOp::Mul, Value::S(a), Value::S(b)) => Value::S(a.mul(&b)),
                    (BinOp::Mul, Value::S(s), Value::V(v))
                    | (BinOp::Mul, Value::V(v), Value::S(s)) => Value::V(v.scale(&s)),
                    (BinOp::Div, Value::S(a), Value::S(b)) => Value::S(a.mul(&b.powi(-1)?)),
                    (BinOp::Div, Value::V(v), Value::S(b)) => Value::V(v.scale(&b.powi(-1)?)),
                    (BinOp::Pow, Value::S(a), Value::S(b)) => {
                        let [(n, m)] = b.0.as_slice() else {
                            return None;
                        };
                        if !m.is_empty() || n.fract() != 0.0 {
                            return None;
                        }
                        Value::S(a.powi(*n as i32)?)
                    }
                    _ => return None,
                }
            }
            Expr::Call { func, args, .. } => match (func.text.as_str(), args.as_slice()) {
                ("norm", [x]) => Value::S(Poly::atom(Atom::Norm(self.leaf_name(x)?))),
                ("unit", [x]) => {
                    let x = self.leaf_name(x)?;
                    Value::V(VSum(vec![(
                        Poly::atom(Atom::Norm(x.clone())).powi(-1)?,
                        Leaf::Name(x),
                    )]))
                }
                ("cross", [p, q]) => {
                    let (p, q) = (self.leaf_name(p)?, self.leaf_name(q)?);
                    Value::V(VSum(vec![(Poly::constant(1.0), Leaf::Cross(p, q))]))
                }
                ("dot", [u, w]) => {
                    let (Value::V(u), Value::V(w)) = (self.value(u)?, self.value(w)?) else {
                        return None;
                    };
                    let mut out = Poly::default();
                    for (a, lu) in &u.0 {
                        for (b, lw) in &w.0 {
                            let atom = match (lu, lw) {
                                (Leaf::Name(x), Leaf::Name(y)) if x == y => {
                                    out = out.add(
                                        &a.mul(b).mul(&Poly::atom(Atom::Norm(x.clone())).powi(2)?),
                                    );
                                    continue;
                                }
                                (Leaf::Name(x), Leaf::Name(y)) => {
                                    let (x, y) = if x <= y { (x, y) } else { (y, x) };
                                    Atom::Dot(x.clone(), y.clone())
                                }
                                (Leaf::Name(z), Leaf::Cross(p, q))
                                | (Leaf::Cross(p, q), Leaf::Name(z)) => {
                                    Atom::Triple(z.clone(), p.clone(), q.clone())
                                }
                                _ => return None,
                            };
                            out = out.add(&a.mul(b).mul(&Poly::atom(atom)));
                        }
                    }
                    Value::S(out)
                }
                _ => return None,
            },
            _ => return None,
        })
    }
}

/// Gradient of an atom with respect to the declared vector `x`.
fn grad_atom(a: &Atom, x: &str) -> VSum {
    let one = || Poly::constant(1.0);
    let leaf = |n: &str| Leaf::Name(n.to_owned());
    match a {
        Atom::Name(_) => VSum::default(),
        Atom::Norm(v) if v == x => VSum(vec![(
            Poly::atom(Atom::Norm(x.to_owned()))
                .powi(-1)
                .unwrap_or_default(),
            leaf(x),
        )]),
        Atom::Norm(_) => VSum::default(),
        Atom::Dot(u, w) => {
            let mut out = VSum::default();
            if u == x {
                out = out.add(&VSum(vec![(one(), leaf(w))]));
            }
            if w == x {
                out = out.add(&VSum(vec![(one(), leaf(u))]));
            }
            out
        }
        // z . (p x q) = p . (q x z) = q . (z x p)
        Atom::Triple(z, p, q) => {
            let mut out = VSum::default();
            if z == x {
                out = out.add(&VSum(vec![(one(), Leaf::Cross(p.clone(), q.clone()))]));
            }
            if p == x {
                out = out.add(&VSum(vec![(one(), Leaf::Cross(q.clone(), z.clone()))]));
            }
            if q == x {
                out = out.add(&VSum(vec![(one(), Leaf::Cross(z.clone(), p.clone()))]));
            }
            out
        }
    }
}

/// Gradient of a polynomial with respect to the declared vector `x`.
fn grad(p: &Poly, x: &str) -> VSum {
    let mut out = VSum::default();
    for (c, m) in &p.0 {
        for (a, e) in m {
            let g = grad_atom(a, x);
            if g.0.is_empty() {
                continue;
            }
            let mut rest = m.clone();
            *rest.entry(a.clone()).or_insert(0) -= 1;
            rest.retain(|_, e| *e != 0);
            out = out.add(&g.scale(&Poly(vec![(c * f64::from(*e), rest)])));
        }
    }
    out
}

/// Derivative with respect to the scalar name `x`.
fn derivative(p: &Poly, x: &str) -> Poly {
    let mut out = Poly::default();
    for (c, m) in &p.0 {
        let a = Atom::Name(x.to_owned());
        if let Some(&e) = m.get(&a) {
            let mut rest = m.clone();
            *rest.entry(a).or_insert(0) -= 1;
            rest.retain(|_, e| *e != 0);
            out = out.add(&Poly(vec![(c * f64::from(e), rest)]));
        }
    }
    out
}

thread_local! {
    /// Whether the printers below write LaTeX (set by [`in_latex`]).
    static TEX: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn tex() -> bool {
    TEX.with(|t| t.get())
}

/// Runs `f` with the printers writing LaTeX.
fn in_latex<R>(f: impl FnOnce() -> R) -> R {
    TEX.with(|t| t.set(true));
    let r = f();
    TEX.with(|t| t.set(false));
    r
}

fn name_text(n: &str) -> String {
    if tex() {
        latex_name(n)
    } else {
        n.to_owned()
    }
}

fn atom_text(a: &Atom) -> String {
    let n = |x: &str| name_text(x);
    match (a, tex()) {
        (Atom::Name(x), _) => n(x),
        (Atom::Norm(v), false) => format!("|{v}|"),
        (Atom::Norm(v), true) => format!("\\lvert {}\\rvert", n(v)),
        (Atom::Dot(u, w), false) => format!("({u} . {w})"),
        (Atom::Dot(u, w), true) => format!("({} \\cdot {})", n(u), n(w)),
        (Atom::Triple(z, p, q), false) => format!("({z} . ({p} x {q}))"),
        (Atom::Triple(z, p, q), true) => {
            format!("({} \\cdot ({} \\times {}))", n(z), n(p), n(q))
        }
    }
}

fn power_text(a: &Atom, e: i32) -> String {
    if e == 1 {
        atom_text(a)
    } else if tex() {
        format!("{}^{{{e}}}", atom_text(a))
    } else {
        format!("{}^{e}", atom_text(a))
    }
}

/// `c a b v/(d e)` for one term; `vector` is the leaf, if any. Returns the
/// sign separately.
fn term_text(c: f64, m: &Monomial, vector: Option<&str>) -> (bool, String) {
    let negative = c < 0.0;
    let mut num: Vec<String> = Vec::new();
    let a = c.abs();
    if a != 1.0 || (m.values().all(|e| *e < 0) && vector.is_none()) {
        num.push(format!("{a}"));
    }
    for (atom, e) in m.iter().filter(|(_, e)| **e > 0) {
        num.push(power_text(atom, *e));
    }
    if let Some(v) = vector {
        num.push(v.to_owned());
    }
    let den: Vec<String> = m
        .iter()
        .filter(|(_, e)| **e < 0)
        .map(|(atom, e)| power_text(atom, -e))
        .collect();
    let mut s = num.join(if tex() { "\\," } else { " " });
    if s.is_empty() {
        s = "1".into();
    }
    if tex() && !den.is_empty() {
        s = format!("\\frac{{{s}}}{{{}}}", den.join("\\,"));
    } else if !den.is_empty() {
        s = if den.len() == 1 {
            format!("{s}/{}", den[0])
        } else {
            format!("{s}/({})", den.join(" "))
        };
    }
    (negative, s)
}

fn join_terms(terms: Vec<(bool, String)>) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let mut s = String::new();
    for (k, (neg, t)) in terms.into_iter().enumerate() {
        match (k, neg) {
            (0, true) => s += &format!("-{t}"),
            (0, false) => s += &t,
            (_, true) => s += &format!(" - {t}"),
            (_, false) => s += &format!(" + {t}"),
        }
    }
    s
}

fn poly_text(p: &Poly) -> String {
    join_terms(p.0.iter().map(|(c, m)| term_text(*c, m, None)).collect())
}

fn vsum_terms(v: &VSum) -> Vec<(bool, String)> {
    let mut terms = Vec::new();
    for (p, leaf) in &v.0 {
        let l = leaf_text(leaf);
        for (c, m) in &p.0 {
            terms.push(term_text(*c, m, Some(&l)));
        }
    }
    terms
}

fn vsum_text(v: &VSum) -> String {
    join_terms(vsum_terms(v))
}

/// The vector-form sections of the audit, as text and as LaTeX.
pub struct VectorForm {
    pub text: String,
    /// `align*` blocks (canonical equations, then the Jacobian blocks if any).
    pub latex: String,
}

/// The section of the audit, or `None` for a model without a vector state or
/// whose Hamiltonian is outside what this derivation handles.
pub fn vector_form(m: &Checked) -> Option<VectorForm> {
    if !m.states.iter().any(|s| s.shape == Shape::Vector3) {
        return None;
    }
    let conv = Converter { m, closed: false };
    let Value::S(h) = conv.value(m.hamiltonian)? else {
        return None;
    };
    let rows = |var: &str, shape: Shape, sign: f64| match shape {
        Shape::Vector3 => vsum_text(&grad(&h, var).scale(&Poly::constant(sign))),
        Shape::Scalar => poly_text(&derivative(&h, var).scale(sign)),
    };
    // (rate of, with respect to, sign)
    let mut eqs: Vec<(&str, &str, Shape, f64)> = Vec::new();
    for s in &m.states {
        eqs.push((&s.name.text, &s.costate.text, s.shape, 1.0));
    }
    for s in &m.states {
        eqs.push((&s.costate.text, &s.name.text, s.shape, -1.0));
    }
    let mut text = String::from(
        "Canonical equations in vector form, controls held fixed (x' = dH/dlambda, lambda' = -dH/dx):\n",
    );
    let mut latex = String::from("\\begin{align*}\n");
    for (name, var, shape, sign) in &eqs {
        let _ = writeln!(text, "  {name}' = {}", rows(var, *shape, *sign));
        let rhs = in_latex(|| rows(var, *shape, *sign));
        let _ = writeln!(latex, "\\dot{{{}}} &= {rhs} \\\\", latex_name(name));
    }
    latex.push_str("\\end{align*}\n");
    // The control laws that the vector derivation covers, e.g. (B4) f = lambda-hat.
    let laws: Vec<(String, String, String)> = m
        .controls
        .iter()
        .filter_map(|c| {
            let law = |conv: &Converter| match conv.value(c.value)? {
                Value::V(v) => Some(vsum_text(&v)),
                Value::S(p) => Some(poly_text(&p)),
            };
            let closed = Converter { m, closed: true };
            let Some(plain) = law(&closed) else {
                // Outside the polynomial algebra (`sign`, `sqrt`, a unit
                // vector of a cross product): the law as declared, in the
                // same notation.
                let (plain, tex) = chain::Chain::new(m).law_text(c.value);
                return Some((c.name.text.clone(), plain, tex));
            };
            let tex = in_latex(|| law(&closed))?;
            Some((c.name.text.clone(), plain, tex))
        })
        .collect();
    if !laws.is_empty() {
        text.push_str("  control laws:\n");
        latex.push_str("Control laws:\n\\begin{align*}\n");
        for (name, plain, tex) in &laws {
            let _ = writeln!(text, "  {name} = {plain}");
            let _ = writeln!(latex, "{} &= {tex} \\\\", latex_name(name));
        }
        latex.push_str("\\end{align*}\n");
    }
    let _ = writeln!(
        text,
        "  (|v| is the norm of v, unit(v) = v/|v|, (u . w) the dot product, (p x q) the cross product)"
    );
    if let Some(blocks) = blocks::jacobian_blocks(m) {
        if blocks.chained {
            text.push_str("\nClosed-loop Jacobian by blocks, the control laws entering by the chain rule through d(u)/d(y) (I the identity, a b^T an outer product, [q x] the matrix of w -> q x w):\n");
        } else {
            text.push_str("\nClosed-loop Jacobian by blocks, control laws substituted (I the identity, a b^T an outer product, [q x] the matrix of w -> q x w):\n");
        }
        latex.push_str(
            "Closed-loop Jacobian by blocks ($[q]_\\times w = q \\times w$):\n\\begin{align*}\n",
        );
        for (row, var, plain, tex) in &blocks.laws {
            let _ = writeln!(text, "  d({row})/d({var}) = {plain}");
            let _ = writeln!(
                latex,
                "\\frac{{\\partial {}}}{{\\partial {}}} &= {tex} \\\\",
                latex_name(row),
                latex_name(var)
            );
        }
        for control in &blocks.piecewise_constant {
            let _ = writeln!(
                text,
                "  d({control})/d(y) = 0 for every y (sign is piecewise constant; a switching function marks its jumps)"
            );
            let _ = writeln!(
                latex,
                "\\frac{{\\partial {}}}{{\\partial y}} &= 0 \\quad \\text{{(sign is piecewise constant)}} \\\\",
                latex_name(control)
            );
        }
        for (row, var, plain, tex) in &blocks.rows {
            let _ = writeln!(text, "  d({row}')/d({var}) = {plain}");
            let _ = writeln!(
                latex,
                "\\frac{{\\partial \\dot{{{}}}}}{{\\partial {}}} &= {tex} \\\\",
                latex_name(row),
                latex_name(var)
            );
        }
        latex.push_str("\\end{align*}\n");
    }
    Some(VectorForm { text, latex })
}
