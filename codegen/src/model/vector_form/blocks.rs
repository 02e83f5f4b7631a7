//! The closed-loop Jacobian of the vector form by blocks, `d(v')/d(lambda) = ...`:
//! the rates with the controls held fixed, then either the laws substituted
//! into them (when the polynomial algebra of the parent module covers the
//! laws) or the laws entering by the chain rule ([`super::chain`]); and the
//! laws' own derivatives `d(u)/d(y)`, which the papers print beside the
//! linearized equations.

use super::chain;
use super::*;

/// One printed block: the row, the variable, text and LaTeX.
pub(super) type Block = (String, String, String, String);

/// The Jacobian blocks of the audit.
pub(super) struct Blocks {
    /// `d(u)/d(y)` of the control laws and the `let`s they use, when nonzero.
    pub(super) laws: Vec<Block>,
    /// Controls whose law is piecewise constant (`sign`).
    pub(super) piecewise_constant: Vec<String>,
    /// `d(x')/d(y)`.
    pub(super) rows: Vec<Block>,
    /// Whether the rows take the laws by the chain rule (else substituted).
    pub(super) chained: bool,
}

/// The closed-loop Jacobian by blocks, `d(v')/d(lambda) = ...`: the rates with
/// the controls held fixed, then the laws substituted into the rates (not into
/// H, whose derivative would gain `dH/du du/dx`), differentiated by block. A
/// law the polynomial algebra cannot substitute (`sign`, `sqrt`,
/// `unit(cross(f, sigma))`) enters by the chain rule instead,
/// `d(x')/d(y) = [d(x')/d(y)]_u + d(x')/d(u) d(u)/d(y)`, as TN D-5117 writes
/// (B4) with `delta omega` and (B2) with the `delta f` of (B11).
pub(super) fn jacobian_blocks(m: &Checked) -> Option<Blocks> {
    let Value::S(h_open) = (Converter { m, closed: false }).value(m.hamiltonian)? else {
        return None;
    };
    let mut vars: Vec<(String, Shape)> = Vec::new();
    let mut open: Vec<(String, Value)> = Vec::new();
    for s in &m.states {
        vars.push((s.name.text.clone(), s.shape));
        open.push((
            s.name.text.clone(),
            match s.shape {
                Shape::Vector3 => Value::V(grad(&h_open, &s.costate.text)),
                Shape::Scalar => Value::S(derivative(&h_open, &s.costate.text)),
            },
        ));
    }
    for s in &m.states {
        vars.push((s.costate.text.clone(), s.shape));
        open.push((
            s.costate.text.clone(),
            match s.shape {
                Shape::Vector3 => {
                    Value::V(grad(&h_open, &s.name.text).scale(&Poly::constant(-1.0)))
                }
                Shape::Scalar => Value::S(derivative(&h_open, &s.name.text).scale(-1.0)),
            },
        ));
    }
    // The laws' own derivatives, printed in either case (the `delta f` of
    // (B11) and after it, the `delta omega` of (B4)).
    let mut chain = chain::Chain::new(m);
    let mut complete = true;
    for c in &m.controls {
        for (var, _) in &vars {
            complete &= chain.derivative(&Expr::Name(c.name.clone()), var).is_some();
        }
    }
    let substituted = substituted_rows(m, &open, &vars);
    if substituted.is_none() && !complete {
        return None;
    }
    let mut laws = Vec::new();
    let mut piecewise_constant = Vec::new();
    if complete {
        let defined = m
            .lets
            .iter()
            .chain(m.control_order.iter().map(|&i| &m.controls[i]));
        for d in defined {
            let mut any = false;
            for (var, _) in &vars {
                if let Some(l) = chain.blocks.get(&(d.name.text.clone(), var.clone())) {
                    if !l.is_zero() {
                        any = true;
                        laws.push((
                            d.name.text.clone(),
                            var.clone(),
                            chain::lin_text(l),
                            in_latex(|| chain::lin_text(l)),
                        ));
                    }
                }
            }
            let is_control = m.controls.iter().any(|c| c.name.text == d.name.text);
            if is_control && !any && chain.met_sign {
                piecewise_constant.push(d.name.text.clone());
            }
        }
    }
    let (rows, chained) = match substituted {
        Some(rows) => (rows, false),
        None => (chained_rows(m, &open, &vars, &chain), true),
    };
    Some(Blocks {
        laws,
        piecewise_constant,
        rows,
        chained,
    })
}

/// The printed terms of `d rate / d var`, the controls held fixed, projectors
/// folded (`a (I - f f^T)/|lambda|`).
fn block_terms(m: &Checked, rate: &Value, var: &str, shape: Shape) -> Vec<(bool, String)> {
    match (rate, shape) {
        (Value::V(v), Shape::Vector3) => msum_terms(&fold_projectors(jacobian(v, var), m)),
        (Value::V(v), Shape::Scalar) => vsum_terms(&vderivative(v, var)),
        (Value::S(p), Shape::Vector3) => {
            let g = vsum_text(&grad(p, var));
            match (g.as_str(), tex()) {
                ("0", _) => Vec::new(),
                (_, true) => vec![(false, format!("\\left({g}\\right)^{{T}}"))],
                (_, false) => vec![(false, format!("({g})^T"))],
            }
        }
        (Value::S(p), Shape::Scalar) => derivative(p, var)
            .0
            .iter()
            .map(|(c, mono)| term_text(*c, mono, None))
            .collect(),
    }
}

/// The rates with the laws substituted, differentiated by block.
fn substituted_rows(
    m: &Checked,
    open: &[(String, Value)],
    vars: &[(String, Shape)],
) -> Option<Vec<Block>> {
    let conv = Converter { m, closed: true };
    for c in &m.controls {
        conv.value(c.value)?;
    }
    let mut rates = Vec::new();
    for (row, v) in open {
        let closed = match v {
            Value::S(p) => Value::S(subst_poly(p, &conv)?),
            Value::V(s) => Value::V(subst_vsum(s, &conv)?),
        };
        rates.push((row.clone(), closed));
    }
    let mut out = Vec::new();
    for (row, rate) in &rates {
        for (var, shape) in vars {
            let terms = block_terms(m, rate, var, *shape);
            if !terms.is_empty() {
                let tex = in_latex(|| join_terms(block_terms(m, rate, var, *shape)));
                out.push((row.clone(), var.clone(), join_terms(terms), tex));
            }
        }
    }
    Some(out)
}

/// The rates with the controls held fixed, plus `d(x')/d(u) d(u)/d(y)` for
/// every control `u` whose law depends on `y`.
fn chained_rows(
    m: &Checked,
    open: &[(String, Value)],
    vars: &[(String, Shape)],
    chain: &chain::Chain,
) -> Vec<Block> {
    let terms = |rate: &Value, var: &str, shape: Shape| {
        let mut terms = block_terms(m, rate, var, shape);
        for c in &m.controls {
            let u = &c.name.text;
            let depends = chain
                .blocks
                .get(&(u.clone(), var.to_owned()))
                .is_some_and(|l| !l.is_zero());
            if depends {
                let r = chain::reference_text(u, var);
                terms.extend(chained_terms(m, rate, u, c.shape, &r));
            }
        }
        terms
    };
    let mut out = Vec::new();
    for (row, rate) in open {
        for (var, shape) in vars {
            let t = terms(rate, var, *shape);
            if !t.is_empty() {
                let tex = in_latex(|| join_terms(terms(rate, var, *shape)));
                out.push((row.clone(), var.clone(), join_terms(t), tex));
            }
        }
    }
    out
}

/// `d(rate)/d(u) R` for the printed reference `R` = `d(u)/d(y)`: one term keeps
/// its coefficient in front (`-[f x] d(omega)/d(f)`), a sum is parenthesised.
fn chained_terms(m: &Checked, rate: &Value, u: &str, shape: Shape, r: &str) -> Vec<(bool, String)> {
    let sep = if tex() { "\\," } else { " " };
    let single = |p: &Poly, leaf: String| match p.0.as_slice() {
        [(c, mono)] => Some(term_text(*c, mono, Some(&leaf))),
        _ => None,
    };
    let one = match (rate, shape) {
        (Value::V(v), Shape::Vector3) => {
            let j = fold_projectors(jacobian(v, u), m);
            match j.0.as_slice() {
                [] => return Vec::new(),
                [(p, MLeaf::Identity)] => single(p, r.to_owned()),
                [(p, leaf)] => single(p, format!("{}{sep}{r}", mleaf_text(leaf))),
                _ => None,
            }
        }
        (Value::V(v), Shape::Scalar) => {
            let d = vderivative(v, u);
            match d.0.as_slice() {
                [] => return Vec::new(),
                [(p, leaf)] => single(p, format!("{}{sep}{r}", leaf_text(leaf))),
                _ => None,
            }
        }
        (Value::S(p), Shape::Scalar) => {
            let d = derivative(p, u);
            match d.0.as_slice() {
                [] => return Vec::new(),
                [(c, mono)] => Some(term_text(*c, mono, Some(r))),
                _ => None,
            }
        }
        (Value::S(_), Shape::Vector3) => None,
    };
    if let Some(t) = one {
        return vec![t];
    }
    let outer = join_terms(block_terms(m, rate, u, shape));
    if outer == "0" {
        return Vec::new();
    }
    if tex() {
        vec![(false, format!("\\left({outer}\\right){sep}{r}"))]
    } else {
        vec![(false, format!("({outer}) {r}"))]
    }
}

/// `c I/|x| - c x x^T/|x|^3` -> `c (I - f f^T)/|x|` where the model names
/// `f = unit(x)`: the derivative of unit(x) as the papers write it (the
/// phase-4 `delta f` of TN D-5117 after (B11)).
fn fold_projectors(mut j: MSum, m: &Checked) -> MSum {
    loop {
        let found = j.0.iter().enumerate().find_map(|(i, (q, leaf))| {
            let MLeaf::Outer(Leaf::Name(x), Leaf::Name(y)) = leaf else {
                return None;
            };
            if x != y {
                return None;
            }
            let target = q
                .mul(&Poly::atom(Atom::Norm(x.clone())).powi(2)?)
                .scale(-1.0);
            let k = j.0.iter().position(|(p, l)| {
                *l == MLeaf::Identity && p.clone().add(&target.scale(-1.0)).0.is_empty()
            })?;
            Some((i, k, x.clone()))
        });
        let Some((i, k, x)) = found else {
            return j;
        };
        let unit = format!("unit({x})");
        let hat = m
            .lets
            .iter()
            .chain(&m.controls)
            .find(|d| d.value.to_string() == unit)
            .map(|d| d.name.text.clone());
        j.0[k].1 = MLeaf::Projector(x, hat);
        j.0.remove(i);
    }
}

/// The value of control `name` under its law, if `name` is a control.
fn law(conv: &Converter, name: &str) -> Option<Option<Value>> {
    let c = conv.m.controls.iter().find(|c| c.name.text == name)?;
    Some(conv.value(c.value))
}

/// A named leaf, or the law of the control it names.
fn leaf_value(conv: &Converter, n: &str) -> Option<VSum> {
    match law(conv, n) {
        Some(Some(Value::V(v))) => Some(v),
        Some(_) => None,
        None => Some(VSum(vec![(Poly::constant(1.0), Leaf::Name(n.to_owned()))])),
    }
}

fn subst_monomial(c: f64, m: &Monomial, conv: &Converter) -> Option<Poly> {
    let mut out = Poly::constant(c);
    for (a, e) in m {
        let factor = match a {
            Atom::Name(n) => match law(conv, n) {
                Some(Some(Value::S(p))) => p,
                Some(_) => return None,
                None => Poly::atom(a.clone()),
            },
            Atom::Norm(v) => match law(conv, v) {
                Some(_) => return None,
                None => Poly::atom(a.clone()),
            },
            Atom::Dot(u, w) => {
                if law(conv, u).is_none() && law(conv, w).is_none() {
                    Poly::atom(a.clone())
                } else {
                    dot(&leaf_value(conv, u)?, &leaf_value(conv, w)?)?
                }
            }
            Atom::Triple(z, p, q) => {
                if [z, p, q].iter().any(|n| law(conv, n).is_some()) {
                    return None;
                }
                Poly::atom(a.clone())
            }
        };
        out = out.mul(&factor.powi(*e)?);
    }
    Some(out)
}

fn subst_poly(p: &Poly, conv: &Converter) -> Option<Poly> {
    let mut out = Poly::default();
    for (c, m) in &p.0 {
        out = out.add(&subst_monomial(*c, m, conv)?);
    }
    Some(out)
}

fn subst_vsum(v: &VSum, conv: &Converter) -> Option<VSum> {
    let mut out = VSum::default();
    for (p, leaf) in &v.0 {
        let p = subst_poly(p, conv)?;
        let l = match leaf {
            Leaf::Name(n) => leaf_value(conv, n)?,
            Leaf::Cross(a, b) => {
                if law(conv, a).is_some() || law(conv, b).is_some() {
                    return None;
                }
                VSum(vec![(Poly::constant(1.0), leaf.clone())])
            }
        };
        out = out.add(&l.scale(&p));
    }
    Some(out)
}

/// `u . w` of two vector sums of named leaves.
fn dot(u: &VSum, w: &VSum) -> Option<Poly> {
    let mut out = Poly::default();
    for (a, lu) in &u.0 {
        for (b, lw) in &w.0 {
            let atom = match (lu, lw) {
                // x . x = |x|^2
                (Leaf::Name(x), Leaf::Name(y)) if x == y => {
                    out = out.add(&a.mul(b).mul(&Poly::atom(Atom::Norm(x.clone())).powi(2)?));
                    continue;
                }
                (Leaf::Name(x), Leaf::Name(y)) => {
                    let (x, y) = if x <= y { (x, y) } else { (y, x) };
                    Atom::Dot(x.clone(), y.clone())
                }
                _ => return None,
            };
            out = out.add(&a.mul(b).mul(&Poly::atom(atom)));
        }
    }
    Some(out)
}
