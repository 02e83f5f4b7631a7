//! Derivatives of the control laws (and of the `let`s they use) as matrix
//! expressions, the way TN D-5117 prints its variations: `delta f` after
//! (B11), `delta omega` under (B4). The closed-loop Jacobian then takes them by
//! the chain rule, `d(f')/d(f) = [omega x] - [f x] d(omega)/d(f)` for (B4),
//! which is how a law with `unit(cross(f, sigma))`, `sqrt` or `sign` keeps a
//! block form: the polynomial algebra of the parent module cannot substitute
//! such a law into the rates.
//!
//! The rules are those of vector calculus: `d unit(w) = (I - w_hat w_hat^T)/|w| dw`,
//! `d(a x b) = -[b x] da + [a x] db`, `d(a . b) = b^T da + a^T db`,
//! `d|w| = w^T dw/|w|`, `d sqrt(s) = ds/(2 sqrt(s))`, and `sign` is piecewise
//! constant (its derivative is zero away from the switch, where the runtime
//! stops at the switching function). Products stay factored, as the paper
//! writes them: `(I - n n^T) d(lam_hat)/d(lambda)/sqrt(...)`.

use std::collections::BTreeMap;

use super::super::spec::{BinOp, Expr, Shape};
use super::super::validate::Checked;
use super::{name_text, tex};

/// A sub-expression of the model, printed as text and as LaTeX (ordered by its
/// text, so that equal sub-expressions collect into powers).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Sym {
    text: String,
    latex: String,
    /// Whether it needs no parentheses as a factor of a product.
    atomic: bool,
    /// `x` of `sqrt(x)`, so that `sqrt(x)^3` prints as the paper's `x^(3/2)`.
    radicand: Option<Box<Sym>>,
}

impl Sym {
    fn show(&self) -> String {
        let s = if tex() { &self.latex } else { &self.text };
        match (self.atomic, tex()) {
            (true, _) => s.clone(),
            (false, false) => format!("({s})"),
            (false, true) => format!("\\left({s}\\right)"),
        }
    }
}

/// One factor of a product of linear maps.
#[derive(Debug, Clone, PartialEq)]
enum Factor {
    Identity,
    /// `[q x]`, the matrix of `w -> q x w`.
    Skew(Sym),
    /// A vector, as a 3x1 matrix.
    Col(Sym),
    /// `v^T`.
    Row(Sym),
    /// `d(name)/d(var)`, printed as its own block.
    Ref(String, String),
    /// A parenthesised sum.
    Group(Lin),
}

/// A number times powers of scalar sub-expressions times a product of factors.
#[derive(Debug, Clone, PartialEq)]
struct Term {
    c: f64,
    scalars: BTreeMap<Sym, i32>,
    chain: Vec<Factor>,
}

/// A sum of terms; empty is zero.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Lin(Vec<Term>);

impl Lin {
    fn one() -> Lin {
        Lin(vec![Term {
            c: 1.0,
            scalars: BTreeMap::new(),
            chain: Vec::new(),
        }])
    }
    fn factor(f: Factor) -> Lin {
        Lin(vec![Term {
            c: 1.0,
            scalars: BTreeMap::new(),
            chain: vec![f],
        }])
    }
    pub(super) fn is_zero(&self) -> bool {
        self.0.is_empty()
    }
    fn add(mut self, o: Lin) -> Lin {
        for t in o.0 {
            match self
                .0
                .iter_mut()
                .find(|u| u.scalars == t.scalars && u.chain == t.chain)
            {
                Some(u) => u.c += t.c,
                None => self.0.push(t),
            }
        }
        self.0.retain(|t| t.c != 0.0);
        self
    }
    fn scale(mut self, k: f64) -> Lin {
        for t in &mut self.0 {
            t.c *= k;
        }
        self.0.retain(|t| t.c != 0.0);
        self
    }
    /// `self * s^e` for a scalar sub-expression `s`.
    fn times(mut self, s: &Sym, e: i32) -> Lin {
        for t in &mut self.0 {
            *t.scalars.entry(s.clone()).or_insert(0) += e;
            t.scalars.retain(|_, e| *e != 0);
        }
        self
    }
    /// `self` as one term: itself, or a group with the factor that ends every
    /// term taken out on the right (`(P - n n^T P)` -> `(I - n n^T) P`).
    fn into_term(self, shapes: &dyn Fn(&Factor) -> bool) -> Option<Term> {
        match self.0.len() {
            0 => None,
            1 => self.0.into_iter().next(),
            _ => {
                let last = self.0[0].chain.last().cloned();
                let common = last.filter(|l| self.0.iter().all(|t| t.chain.last() == Some(l)));
                let (inner, tail) = match common {
                    Some(l) => {
                        let inner = Lin(self
                            .0
                            .into_iter()
                            .map(|mut t| {
                                t.chain.pop();
                                if t.chain.is_empty() && shapes(&l) {
                                    t.chain.push(Factor::Identity);
                                }
                                t
                            })
                            .collect());
                        (inner, vec![l])
                    }
                    None => (self, Vec::new()),
                };
                let mut chain = vec![Factor::Group(inner)];
                chain.extend(tail);
                Some(Term {
                    c: 1.0,
                    scalars: BTreeMap::new(),
                    chain,
                })
            }
        }
    }
}

/// `a b` of two terms: coefficients multiplied, chains joined and simplified.
fn mul_terms(a: Term, b: Term) -> Term {
    let mut scalars = a.scalars;
    for (s, e) in b.scalars {
        *scalars.entry(s).or_insert(0) += e;
    }
    scalars.retain(|_, e| *e != 0);
    let mut t = Term {
        c: a.c * b.c,
        scalars,
        chain: Vec::new(),
    };
    for f in a.chain.into_iter().chain(b.chain) {
        match (t.chain.last().cloned(), f) {
            (Some(Factor::Identity), f) => {
                t.chain.pop();
                t.chain.push(f);
            }
            (Some(_), Factor::Identity) => {}
            // v^T w = (v . w), a scalar
            (Some(Factor::Row(v)), Factor::Col(w)) => {
                let d = dot_sym(&v, &w);
                t.chain.pop();
                *t.scalars.entry(d).or_insert(0) += 1;
                t.scalars.retain(|_, e| *e != 0);
            }
            (_, Factor::Group(g)) if g.0.len() == 1 => {
                let inner = g.0.into_iter().next().expect("one term");
                let chain = std::mem::take(&mut t.chain);
                let head = Term {
                    c: t.c,
                    scalars: t.scalars,
                    chain,
                };
                t = mul_terms(head, inner);
            }
            (_, f) => t.chain.push(f),
        }
    }
    t
}

fn dot_sym(v: &Sym, w: &Sym) -> Sym {
    let (v, w) = if v <= w { (v, w) } else { (w, v) };
    Sym {
        text: format!("({} . {})", v.text, w.text),
        latex: format!("({} \\cdot {})", v.latex, w.latex),
        atomic: true,
        radicand: None,
    }
}

/// The derivatives of the model's `let`s and controls, and the rules above.
pub(super) struct Chain<'a> {
    m: &'a Checked<'a>,
    /// `d(name)/d(var)` of the lets and controls met so far (zero ones too).
    pub(super) blocks: BTreeMap<(String, String), Lin>,
    /// Whether a `sign` was differentiated (its derivative taken as zero).
    pub(super) met_sign: bool,
}

impl<'a> Chain<'a> {
    pub(super) fn new(m: &'a Checked<'a>) -> Chain<'a> {
        Chain {
            m,
            blocks: BTreeMap::new(),
            met_sign: false,
        }
    }

    fn definition(&self, name: &str) -> Option<&'a Expr> {
        self.m
            .lets
            .iter()
            .chain(&self.m.controls)
            .find(|d| d.name.text == name)
            .map(|d| d.value)
    }

    fn shape(&self, e: &Expr) -> Option<Shape> {
        Some(match e {
            Expr::Number { .. } => Shape::Scalar,
            Expr::Name(n) => self.m.names.get(&n.text)?.shape,
            Expr::Neg { arg, .. } => self.shape(arg)?,
            Expr::Binary { lhs, rhs, .. } => {
                if self.shape(lhs)? == Shape::Vector3 || self.shape(rhs)? == Shape::Vector3 {
                    Shape::Vector3
                } else {
                    Shape::Scalar
                }
            }
            Expr::Call { func, .. } => match func.text.as_str() {
                "cross" | "unit" => Shape::Vector3,
                _ => Shape::Scalar,
            },
            Expr::Index { .. } => Shape::Scalar,
            Expr::Vector { .. } => return None,
        })
    }

    /// Whether a factor maps into a 3-vector (so that, taken out of a group,
    /// it leaves the identity behind rather than the number 1).
    fn is_vector_valued(&self, f: &Factor) -> bool {
        match f {
            Factor::Identity | Factor::Skew(_) | Factor::Col(_) => true,
            Factor::Row(_) => false,
            Factor::Ref(n, _) => self.m.names.get(n).map(|e| e.shape) == Some(Shape::Vector3),
            Factor::Group(g) => {
                g.0.first()
                    .and_then(|t| t.chain.first())
                    .is_some_and(|f| self.is_vector_valued(f))
            }
        }
    }

    fn mul(&self, a: Lin, b: Lin) -> Lin {
        let shapes = |f: &Factor| self.is_vector_valued(f);
        // A sum times a number distributes; any other product stays factored.
        let pure_number =
            |l: &Lin| matches!(l.0.as_slice(), [t] if t.scalars.is_empty() && t.chain.is_empty());
        if pure_number(&a) {
            return b.scale(a.0[0].c);
        }
        if pure_number(&b) {
            return a.scale(b.0[0].c);
        }
        match (a.into_term(&shapes), b.into_term(&shapes)) {
            (Some(a), Some(b)) => Lin(vec![mul_terms(a, b)]),
            _ => Lin::default(),
        }
    }

    /// `d e / d var`, or `None` outside the rules.
    pub(super) fn derivative(&mut self, e: &Expr, var: &str) -> Option<Lin> {
        Some(match e {
            Expr::Number { .. } => Lin::default(),
            Expr::Name(n) if n.text == var => match self.shape(e)? {
                Shape::Vector3 => Lin::factor(Factor::Identity),
                Shape::Scalar => Lin::one(),
            },
            Expr::Name(n) => match self.definition(&n.text) {
                Some(value) => {
                    let key = (n.text.clone(), var.to_owned());
                    let d = match self.blocks.get(&key) {
                        Some(d) => d.clone(),
                        None => {
                            let d = self.derivative(value, var)?;
                            self.blocks.insert(key, d.clone());
                            d
                        }
                    };
                    if d.is_zero() {
                        Lin::default()
                    } else {
                        Lin::factor(Factor::Ref(n.text.clone(), var.to_owned()))
                    }
                }
                None => Lin::default(),
            },
            Expr::Neg { arg, .. } => self.derivative(arg, var)?.scale(-1.0),
            Expr::Binary { op, lhs, rhs, .. } => {
                let (da, db) = (self.derivative(lhs, var)?, self.derivative(rhs, var)?);
                let (sa, sb) = (self.shape(lhs)?, self.shape(rhs)?);
                match op {
                    BinOp::Add => da.add(db),
                    BinOp::Sub => da.add(db.scale(-1.0)),
                    BinOp::Mul => {
                        let left = self.times_value(lhs, sa, db)?;
                        let right = self.times_value(rhs, sb, da)?;
                        left.add(right)
                    }
                    BinOp::Div if sb == Shape::Scalar => {
                        let b = self.sym(rhs);
                        let first = self.over(da, rhs, &b, 1);
                        let second = self.times_value(lhs, sa, db)?;
                        first.add(self.over(second, rhs, &b, 2).scale(-1.0))
                    }
                    BinOp::Pow => {
                        let Expr::Number { value: n, .. } = rhs.as_ref() else {
                            return None;
                        };
                        if n.fract() != 0.0 || sa != Shape::Scalar {
                            return None;
                        }
                        let n = *n as i32;
                        match lhs.as_ref() {
                            Expr::Number { .. } => Lin::default(),
                            _ => da.times(&self.sym(lhs), n - 1).scale(f64::from(n)),
                        }
                    }
                    BinOp::Div => return None,
                }
            }
            Expr::Call { func, args, .. } => match (func.text.as_str(), args.as_slice()) {
                ("cross", [a, b]) => {
                    let (da, db) = (self.derivative(a, var)?, self.derivative(b, var)?);
                    let left = self
                        .mul(Lin::factor(Factor::Skew(self.sym(b))), da)
                        .scale(-1.0);
                    let right = self.mul(Lin::factor(Factor::Skew(self.sym(a))), db);
                    left.add(right)
                }
                ("dot", [a, b]) => {
                    let (da, db) = (self.derivative(a, var)?, self.derivative(b, var)?);
                    let left = self.mul(Lin::factor(Factor::Row(self.sym(b))), da);
                    let right = self.mul(Lin::factor(Factor::Row(self.sym(a))), db);
                    left.add(right)
                }
                ("norm", [w]) => {
                    let dw = self.derivative(w, var)?;
                    let n = self.sym(e);
                    self.mul(Lin::factor(Factor::Row(self.sym(w))), dw)
                        .times(&n, -1)
                }
                ("unit", [w]) => {
                    let dw = self.derivative(w, var)?;
                    if dw.is_zero() {
                        return Some(dw);
                    }
                    let hat = self.sym(e);
                    let projector = Lin::factor(Factor::Identity).add(Lin(vec![Term {
                        c: -1.0,
                        scalars: BTreeMap::new(),
                        chain: vec![Factor::Col(hat.clone()), Factor::Row(hat)],
                    }]));
                    let norm = self.norm_sym(w);
                    let p = Lin(vec![Term {
                        c: 1.0,
                        scalars: BTreeMap::from([(norm, -1)]),
                        chain: vec![Factor::Group(projector)],
                    }]);
                    self.mul(p, dw)
                }
                ("sqrt", [s]) => {
                    let ds = self.derivative(s, var)?;
                    ds.times(&self.sym(e), -1).scale(0.5)
                }
                ("sign", [s]) => {
                    self.derivative(s, var)?;
                    self.met_sign = true;
                    Lin::default()
                }
                _ => return None,
            },
            Expr::Index { .. } | Expr::Vector { .. } => return None,
        })
    }

    /// `value * d` for a factor `value` of a product: a scalar multiplies, a
    /// vector `v` stands on the left of the derivative of the scalar factor.
    fn times_value(&self, value: &Expr, shape: Shape, d: Lin) -> Option<Lin> {
        if d.is_zero() {
            return Some(d);
        }
        Some(match (shape, value) {
            (Shape::Scalar, Expr::Number { value: c, .. }) => d.scale(*c),
            (Shape::Scalar, _) => self.mul_scalar_first(value, d),
            (Shape::Vector3, _) => self.mul(Lin::factor(Factor::Col(self.sym(value))), d),
        })
    }

    /// A scalar factor that multiplies each term: sums stay factored (`s (A + B)`).
    fn mul_scalar_first(&self, value: &Expr, d: Lin) -> Lin {
        let s = self.sym(value);
        if d.0.len() == 1 {
            return d.times(&s, 1);
        }
        self.mul(Lin::one().times(&s, 1), d)
    }

    /// `d / value^k`, with a number divided out directly.
    fn over(&self, d: Lin, value: &Expr, s: &Sym, k: i32) -> Lin {
        match value {
            Expr::Number { value: c, .. } => d.scale(c.powi(-k)),
            _ if d.0.len() == 1 => d.times(s, -k),
            _ => self.mul(Lin::one().times(s, -k), d),
        }
    }

    fn norm_sym(&self, w: &Expr) -> Sym {
        let inner = self.printed(w, false);
        let inner_tex = self.printed(w, true);
        Sym {
            text: format!("|{}|", strip_parens(&inner.0)),
            latex: format!("\\lvert {}\\rvert", strip_parens(&inner_tex.0)),
            atomic: true,
            radicand: None,
        }
    }

    fn sym(&self, e: &Expr) -> Sym {
        let (text, prec) = self.printed(e, false);
        let (latex, _) = self.printed(e, true);
        let radicand = match e {
            Expr::Call { func, args, .. } if func.text == "sqrt" && args.len() == 1 => {
                Some(Box::new(self.sym(&args[0])))
            }
            _ => None,
        };
        Sym {
            text,
            latex,
            atomic: prec >= 4,
            radicand,
        }
    }

    /// `e` in the audit's notation, a sub-expression that is the value of a
    /// `let` or a control written as its name; with its precedence (1 a sum,
    /// 2 a product, 3 a negation, 4 a power, 5 an atom).
    fn printed(&self, e: &Expr, latex: bool) -> (String, u8) {
        self.printed_as(e, latex, true)
    }

    /// A control law in the audit's notation, `omega = omega_max unit(f x sigma)`
    /// (text, LaTeX): the law itself, its sub-expressions named.
    pub(super) fn law_text(&self, e: &Expr) -> (String, String) {
        (
            self.printed_as(e, false, false).0,
            self.printed_as(e, true, false).0,
        )
    }

    fn printed_as(&self, e: &Expr, latex: bool, named: bool) -> (String, u8) {
        let shown = e.to_string();
        let named_as = self
            .m
            .lets
            .iter()
            .chain(&self.m.controls)
            // A `let` that only renames (`let x = r`) would rename every `r`.
            .find(|d| !matches!(d.value, Expr::Name(_)) && d.value.to_string() == shown)
            .filter(|_| named);
        if let Some(d) = named_as {
            return (self.name(&d.name.text, latex), 5);
        }
        let wrap = |(s, p): (String, u8), min: u8| {
            if p < min {
                if latex {
                    format!("\\left({s}\\right)")
                } else {
                    format!("({s})")
                }
            } else {
                s
            }
        };
        match e {
            Expr::Number { value, .. } => (format!("{value}"), 5),
            Expr::Name(n) => (self.name(&n.text, latex), 5),
            Expr::Neg { arg, .. } => (format!("-{}", wrap(self.printed(arg, latex), 3)), 3),
            Expr::Binary { op, lhs, rhs, .. } => {
                let (l, r) = (self.printed(lhs, latex), self.printed(rhs, latex));
                match op {
                    BinOp::Add => (format!("{} + {}", l.0, wrap(r, 2)), 1),
                    BinOp::Sub => (format!("{} - {}", l.0, wrap(r, 2)), 1),
                    BinOp::Mul => {
                        let sep = if latex { "\\," } else { " " };
                        (format!("{}{sep}{}", wrap(l, 2), wrap(r, 3)), 2)
                    }
                    BinOp::Div if latex => (format!("\\frac{{{}}}{{{}}}", l.0, r.0), 5),
                    BinOp::Div => (format!("{}/{}", wrap(l, 2), wrap(r, 4)), 2),
                    BinOp::Pow if latex => (format!("{}^{{{}}}", wrap(l, 5), r.0), 4),
                    BinOp::Pow => (format!("{}^{}", wrap(l, 5), wrap(r, 5)), 4),
                }
            }
            Expr::Call { func, args, .. } => {
                let a: Vec<String> = args.iter().map(|x| self.printed(x, latex).0).collect();
                let s = match (func.text.as_str(), a.as_slice(), latex) {
                    ("dot", [u, w], false) => format!("({u} . {w})"),
                    ("dot", [u, w], true) => format!("({u} \\cdot {w})"),
                    ("cross", [u, w], false) => format!("({u} x {w})"),
                    ("cross", [u, w], true) => format!("({u} \\times {w})"),
                    ("norm", [u], false) => format!("|{}|", strip_parens(u)),
                    ("norm", [u], true) => format!("\\lvert {}\\rvert", strip_parens(u)),
                    ("unit", [u], false) => format!("unit({})", strip_parens(u)),
                    ("unit", [u], true) => format!("\\widehat{{{}}}", strip_parens(u)),
                    ("sqrt", [u], false) => format!("sqrt({})", strip_parens(u)),
                    ("sqrt", [u], true) => format!("\\sqrt{{{}}}", strip_parens(u)),
                    (f, [u], false) => format!("{f}({})", strip_parens(u)),
                    (f, [u], true) => format!("\\operatorname{{{f}}}({})", strip_parens(u)),
                    (f, _, false) => format!("{f}({})", a.join(", ")),
                    (f, _, true) => format!("\\operatorname{{{f}}}({})", a.join(", ")),
                };
                (s, 5)
            }
            Expr::Index { base, index, .. } => {
                let b = wrap(self.printed(base, latex), 5);
                if latex {
                    (format!("{b}_{{{index}}}"), 5)
                } else {
                    (format!("{b}[{index}]"), 5)
                }
            }
            Expr::Vector { .. } => (shown, 5),
        }
    }

    fn name(&self, n: &str, latex: bool) -> String {
        if latex {
            crate::print::latex_name(n)
        } else {
            n.to_owned()
        }
    }
}

/// `(a x b)` -> `a x b` inside bars and hats.
fn strip_parens(s: &str) -> &str {
    match s.strip_prefix('(').and_then(|s| s.strip_suffix(')')) {
        Some(inner) if balanced(inner) => inner,
        _ => s,
    }
}

fn balanced(s: &str) -> bool {
    let mut depth = 0i32;
    for c in s.chars() {
        depth += match c {
            '(' => 1,
            ')' => -1,
            _ => 0,
        };
        if depth < 0 {
            return false;
        }
    }
    depth == 0
}

/// A number as `p/q` with a small denominator, for `1/2` rather than `0.5`.
fn rational(c: f64) -> (f64, u32) {
    (1..=12)
        .map(|q| (c * f64::from(q), q))
        .find(|(p, _)| (p - p.round()).abs() < 1e-12)
        .map(|(p, q)| (p.round(), q))
        .unwrap_or((c, 1))
}

fn factor_text(f: &Factor) -> String {
    match (f, tex()) {
        (Factor::Identity, _) => "I".into(),
        (Factor::Skew(q), false) => format!("[{} x]", q.text),
        (Factor::Skew(q), true) => format!("[{}]_{{\\times}}", q.latex),
        (Factor::Col(v), _) => v.show(),
        (Factor::Row(v), false) => format!("{}^T", v.show()),
        (Factor::Row(v), true) => format!("{}^{{T}}", v.show()),
        (Factor::Ref(n, x), false) => format!("d({n})/d({x})"),
        (Factor::Ref(n, x), true) => format!(
            "\\frac{{\\partial {}}}{{\\partial {}}}",
            name_text(n),
            name_text(x)
        ),
        (Factor::Group(g), false) => format!("({})", lin_text(g)),
        (Factor::Group(g), true) => format!("\\left({}\\right)", lin_text(g)),
    }
}

fn power(s: &Sym, e: i32) -> String {
    if let (Some(x), true) = (&s.radicand, e % 2 == 1 && e > 1) {
        let inner = if tex() { &x.latex } else { &x.text };
        return match tex() {
            false => format!("({inner})^({e}/2)"),
            true => format!("\\left({inner}\\right)^{{{e}/2}}"),
        };
    }
    match (e, tex()) {
        (1, _) => s.show(),
        (_, false) => format!("{}^{e}", s.show()),
        (_, true) => format!("{}^{{{e}}}", s.show()),
    }
}

/// One term, with its sign apart.
fn term_text(t: &Term) -> (bool, String) {
    let (p, q) = rational(t.c.abs());
    let sep = if tex() { "\\," } else { " " };
    let mut num: Vec<String> = Vec::new();
    if p != 1.0 || (t.chain.is_empty() && t.scalars.values().all(|e| *e < 0)) {
        num.push(format!("{p}"));
    }
    num.extend(
        t.scalars
            .iter()
            .filter(|(_, e)| **e > 0)
            .map(|(s, e)| power(s, *e)),
    );
    num.extend(t.chain.iter().map(factor_text));
    let mut den: Vec<String> = Vec::new();
    if q != 1 {
        den.push(q.to_string());
    }
    den.extend(
        t.scalars
            .iter()
            .filter(|(_, e)| **e < 0)
            .map(|(s, e)| power(s, -e)),
    );
    let num = num.join(sep);
    let s = match (den.len(), tex()) {
        (0, _) => num,
        (_, true) => format!("\\frac{{{num}}}{{{}}}", den.join(sep)),
        (1, false) => format!("{num}/{}", den[0]),
        (_, false) => format!("{num}/({})", den.join(" ")),
    };
    (t.c < 0.0, s)
}

/// A block: a sum whose terms all end with the same `d(u)/d(y)` is written
/// with it factored out, `(...) d(lam_hat)/d(lambda)` as in (B11).
pub(super) fn lin_text(l: &Lin) -> String {
    let last = l.0.first().and_then(|t| t.chain.last());
    if let Some(r @ Factor::Ref(..)) = last {
        if l.0.len() > 1 && l.0.iter().all(|t| t.chain.last() == Some(r)) {
            let inner = Lin(l
                .0
                .iter()
                .map(|t| {
                    let mut t = t.clone();
                    t.chain.pop();
                    t
                })
                .collect());
            let r = factor_text(r);
            return match tex() {
                false => format!("({}) {r}", lin_text(&inner)),
                true => format!("\\left({}\\right)\\, {r}", lin_text(&inner)),
            };
        }
    }
    super::join_terms(l.0.iter().map(term_text).collect())
}

/// `d(name)/d(var)` as a factor, for the chain terms of the Jacobian blocks.
pub(super) fn reference_text(name: &str, var: &str) -> String {
    factor_text(&Factor::Ref(name.to_owned(), var.to_owned()))
}
