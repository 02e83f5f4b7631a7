//! The readable listing of an audit: every section of derived equations over
//! one set of temporaries, defined once for the whole listing, with names that
//! say what they are.
//!
//! What the listing does beyond [`Program::to_text`], all in the printing (the
//! emitted code is the program itself, unchanged):
//!
//! - one program for every section, so a temporary is defined once, not
//!   renumbered per section;
//! - a temporary equal to a model `let` or control law is named after it
//!   (`lam_hat[0]`, `f[2]`); `sqrt(v[0]^2 + v[1]^2 + v[2]^2)` of a declared
//!   vector `v` is `|v|`, and its integer powers are written `|v|^3`; a temporary that is a name or a power of one (`lam_x^2`) is
//!   written where it is used, and so is any other of at most 12 characters
//!   (`sin(theta)`, `z/u_theta`); the rest are `t1`, `t2`, ... in order of
//!   definition;
//! - sign twins share one temporary: `b - a` (also `(b - a)/d`, `(b - a)*c`)
//!   where `a - b` is a temporary is written `-t`;
//! - `sqrt(x)^(2k)` is written `x^k` (the square root of a real number is real
//!   only for `x >= 0`), `-(-x)` is `x`, `a + (a + b)` is `2*a + b`.

use std::collections::HashMap;

use crate::cse::Program;
use crate::ir::{ExprId, Func, Graph, Node, Op2};
use crate::print::Text;
use crate::render::{Piece, Prec, Style};

/// One section of a listing: a title, its outputs and their names.
pub struct Section {
    pub title: String,
    pub outputs: Vec<ExprId>,
    pub names: Vec<String>,
}

/// A printed listing and how many temporaries it defines.
pub struct Listing {
    pub text: String,
    pub temporaries: usize,
    /// How each temporary of the listing's program is written, by number (so
    /// that the LaTeX audit, [`crate::latex_listing`], uses the same names).
    pub temp_names: Vec<TempName>,
}

/// How the listing writes one temporary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TempName {
    /// Defined once under this name (`t3`, `|r|`, `lam_hat[0]`).
    Defined(String),
    /// Written out where it is used (a name, a power of one, a short definition).
    InPlace,
    /// The negation of the temporary with this number.
    Twin(usize),
}

/// Longest definition of an unnamed temporary that is written in place.
const INLINE_CHARS: usize = 12;

struct Printer<'a> {
    p: &'a Program,
    /// Name of each temporary, by temporary number.
    names: Vec<String>,
    /// `twin[k] = Some(j)`: temporary `k` is `-(temporary j)`.
    twin: Vec<Option<usize>>,
    /// `inline[k] = Some(prec)`: temporary `k` is short and written out where
    /// it is used (its name is its definition, binding like `prec`).
    inline: Vec<Option<Prec>>,
}

/// The three components of a declared vector `v`, if `sym` names `v[i]`.
fn component(name: &str) -> Option<(&str, usize)> {
    let (base, rest) = name.split_once('[')?;
    let i: usize = rest.strip_suffix(']')?.parse().ok()?;
    Some((base, i))
}

impl Printer<'_> {
    /// How the name of temporary `k` binds: like its definition if that is
    /// written in place, as a unary minus for a negated name, else as an atom.
    fn prec_of(&self, k: usize) -> Prec {
        match self.inline[k] {
            Some(p) => p,
            None if self.names[k].starts_with('-') => Prec::Unary,
            None => Prec::Atom,
        }
    }

    fn node(&self, e: ExprId) -> Node {
        self.p.nodes[e.index()]
    }

    /// `Some(v)` if local node `e` is `sqrt(v[0]^2 + v[1]^2 + v[2]^2)`.
    fn norm_of(&self, e: ExprId) -> Option<String> {
        let Node::Call(Func::Sqrt, a) = self.node(e) else {
            return None;
        };
        let mut terms = Vec::new();
        let mut stack = vec![a];
        while let Some(x) = stack.pop() {
            match self.node(x) {
                Node::Bin(Op2::Add, l, r) => {
                    stack.push(l);
                    stack.push(r);
                }
                other => terms.push(other),
            }
        }
        if terms.len() != 3 {
            return None;
        }
        let mut base = None;
        let mut seen = [false; 3];
        for t in terms {
            let Node::Powi(s, 2) = t else { return None };
            let Node::Sym(s) = self.node(s) else {
                return None;
            };
            let (b, i) = component(self.p.sym_name(s))?;
            if base.is_some_and(|x| x != b) || i > 2 || seen[i] {
                return None;
            }
            base = Some(b);
            seen[i] = true;
        }
        base.map(str::to_owned)
    }

    /// Renders local node `e`; temporaries other than `top` by name.
    fn render(&self, e: ExprId, top: bool) -> Piece<String> {
        let text = Text(self.p);
        if let (Some(k), false) = (self.p.temp[e.index()], top) {
            return match self.twin[k] {
                Some(j) => {
                    let negated = Piece::new(self.names[j].clone(), self.prec_of(j));
                    match strip_minus(&negated) {
                        Some(bare) => bare,
                        None => text.neg(negated),
                    }
                }
                None => Piece::new(self.names[k].clone(), self.prec_of(k)),
            };
        }
        match self.node(e) {
            Node::Const(c) => Piece {
                konst: Some(c),
                ..text.constant(c)
            },
            Node::Sym(s) => text.sym(s),
            Node::Neg(a) => {
                let inner = self.render(a, false);
                // -(-x) is x.
                if inner.prec == Prec::Unary {
                    if let Some(rest) = inner.out.strip_prefix('-') {
                        return Piece::new(rest.to_owned(), Prec::Power);
                    }
                }
                text.neg(inner)
            }
            Node::Powi(a, n) => {
                // sqrt(x)^(2k) is x^k.
                if let (Node::Call(Func::Sqrt, x), true) = (self.node(a), n % 2 == 0) {
                    let x = self.render(x, false);
                    return if n == 2 { x } else { text.powi(x, n / 2) };
                }
                text.powi(self.render(a, false), n)
            }
            Node::Call(f, a) => text.call(f, self.render(a, false)),
            Node::Bin(op, a, b) => {
                // a + (a + b) is 2*a + b.
                if op == Op2::Add {
                    if let Node::Bin(Op2::Add, a2, b2) = self.node(b) {
                        if a2 == a && self.p.temp[b.index()].is_none() {
                            let two = text.bin(Op2::Mul, text.constant(2.0), self.render(a, false));
                            return text.bin(Op2::Add, two, self.render(b2, false));
                        }
                    }
                }
                signed_bin(&text, op, self.render(a, false), self.render(b, false))
            }
        }
    }
}

/// How loosely text binds: by its operators outside parentheses.
fn top_level_prec(text: &str) -> Prec {
    let (mut depth, mut prec) = (0i32, Prec::Power);
    let bytes = text.as_bytes();
    for (i, &c) in bytes.iter().enumerate() {
        match c {
            b'(' => depth += 1,
            b')' => depth -= 1,
            b' ' if depth == 0 && matches!(bytes.get(i + 1), Some(b'+' | b'-')) => {
                return Prec::Sum
            }
            b'*' | b'/' if depth == 0 => prec = Prec::Product,
            _ => {}
        }
    }
    prec
}

/// `x` without its leading minus, if it is a negation.
fn strip_minus(p: &Piece<String>) -> Option<Piece<String>> {
    if p.prec != Prec::Unary {
        return None;
    }
    let rest = p.out.strip_prefix('-')?;
    // `-(a*b)` leaves `a*b`, which binds like a product at least; anything else
    // that `neg` left unparenthesised binds like a power.
    if let Some(inner) = rest.strip_prefix('(').and_then(|r| r.strip_suffix(')')) {
        let mut depth = 0i32;
        let balanced = inner.chars().all(|c| {
            depth += match c {
                '(' => 1,
                ')' => -1,
                _ => 0,
            };
            depth >= 0
        });
        if balanced && depth == 0 {
            return Some(Piece::new(inner.to_owned(), top_level_prec(inner)));
        }
    }
    Some(Piece::new(rest.to_owned(), top_level_prec(rest)))
}

/// A binary operation with signs moved out: `a*-b` is `-(a*b)`, `a - -b` is
/// `a + b`, `a + -b` is `a - b`.
fn signed_bin(text: &Text, op: Op2, a: Piece<String>, b: Piece<String>) -> Piece<String> {
    match op {
        Op2::Mul | Op2::Div => {
            let (a, na) = match strip_minus(&a) {
                Some(x) if a.konst.is_none() => (x, true),
                _ => (a, false),
            };
            let (b, nb) = match strip_minus(&b) {
                Some(x) if b.konst.is_none() => (x, true),
                _ => (b, false),
            };
            let out = text.bin(op, a, b);
            if na != nb {
                text.neg(out)
            } else {
                out
            }
        }
        Op2::Add | Op2::Sub => match strip_minus(&b) {
            Some(x) if b.konst.is_none() => {
                let flipped = if op == Op2::Add { Op2::Sub } else { Op2::Add };
                text.bin(flipped, a, x)
            }
            _ => text.bin(op, a, b),
        },
        _ => text.bin(op, a, b),
    }
}

/// The listing of `sections` over the graph `g`; `named` gives the names of
/// nodes that are a model's `let`s and control laws.
pub fn listing(g: &Graph, sections: &[Section], named: &HashMap<ExprId, String>) -> Listing {
    let all: Vec<ExprId> = sections.iter().flat_map(|s| s.outputs.clone()).collect();
    let p = Program::new(g, &all);
    let temps: Vec<(usize, ExprId)> = p.temps().collect();
    let n = p.len_temps();
    let mut printer = Printer {
        p: &p,
        names: vec![String::new(); n],
        twin: vec![None; n],
        inline: vec![None; n],
    };
    // Sign twins: a temporary whose negation is an earlier temporary.
    let index: HashMap<Node, ExprId> = p
        .nodes
        .iter()
        .enumerate()
        .map(|(i, &nd)| (nd, ExprId(i as u32)))
        .collect();
    let swapped = |e: ExprId| match p.nodes[e.index()] {
        Node::Bin(Op2::Sub, a, b) => index.get(&Node::Bin(Op2::Sub, b, a)).copied(),
        _ => None,
    };
    for &(k, e) in &temps {
        let twin = match p.nodes[e.index()] {
            // `t = -u` with u a temporary: written `-u` where used.
            Node::Neg(a) => Some(a),
            Node::Bin(Op2::Sub, a, b) => index.get(&Node::Bin(Op2::Sub, b, a)).copied(),
            Node::Bin(op @ (Op2::Div | Op2::Mul), a, d) => swapped(a)
                .and_then(|a2| index.get(&Node::Bin(op, a2, d)).copied())
                .or_else(|| {
                    if op == Op2::Mul {
                        swapped(d).and_then(|d2| index.get(&Node::Bin(op, a, d2)).copied())
                    } else {
                        None
                    }
                }),
            _ => None,
        };
        if let Some(j) = twin.and_then(|t| p.temp[t.index()]) {
            if j < k && printer.twin[j].is_none() {
                printer.twin[k] = Some(j);
            }
        }
    }
    // Names: the model's own, then norms and their powers, then t1, t2, ...
    let symbol_names: std::collections::HashSet<&str> =
        p.syms.iter().map(|(s, _)| s.as_str()).collect();
    let mut used: std::collections::HashSet<String> = std::collections::HashSet::new();
    let mut counter = 0;
    for &(k, e) in &temps {
        if printer.twin[k].is_some() {
            continue;
        }
        let mut name = named.get(&p.origin[e.index()]).cloned();
        if name.is_none() {
            if let Some(v) = printer.norm_of(e) {
                name = Some(format!("|{v}|"));
            } else if let Node::Powi(a, m) = p.nodes[e.index()] {
                // `|r|^3`: the name is the definition, written where used.
                if let Some(v) = printer.norm_of(a).filter(|_| m > 1) {
                    name = Some(format!("|{v}|^{m}"));
                }
            }
        }
        // A control's own name is allowed although it is a symbol: the law is
        // what the symbol stands for.
        let is_control = |n: &str| {
            p.syms
                .iter()
                .any(|(s, k)| s == n && *k == crate::SymKind::Control)
        };
        // Unnamed temporaries are numbered when they are printed, so that the
        // numbers run without gaps.
        if let Some(n) = name
            .filter(|n| !used.contains(n) && (!symbol_names.contains(n.as_str()) || is_control(n)))
        {
            used.insert(n.clone());
            printer.names[k] = n;
        }
    }
    let mut next_number = || loop {
        counter += 1;
        let t = format!("t{counter}");
        if !used.contains(&t) && !symbol_names.contains(t.as_str()) {
            break t;
        }
    };

    let mut text = String::from("Temporaries (defined once, used by the sections below):\n");
    let mut defined = 0;
    let mut temp_names = vec![TempName::InPlace; n];
    let is_name = |s: &str| {
        s.chars()
            .all(|c| c.is_alphanumeric() || "_[]|^".contains(c))
    };
    for &(k, e) in &temps {
        if let Some(j) = printer.twin[k] {
            temp_names[k] = TempName::Twin(j);
            continue;
        }
        let definition = printer.render(e, true).out;
        // `t5 = t3` (after `sqrt(t3)^2` became `t3`), `t1 = lam_x^2`,
        // `t2 = -mu[0]`: a name, a power of one or its negation is written
        // where it is used (a negation binds as a unary minus).
        let bare = definition.strip_prefix('-').unwrap_or(&definition);
        if definition != printer.names[k] && is_name(bare) {
            printer.names[k] = definition;
            continue;
        }
        // A short unnamed temporary (`sin(theta)`, `z/u_theta`) reads better
        // in place than as a name to look up.
        if printer.names[k].is_empty() && definition.chars().count() <= INLINE_CHARS {
            printer.inline[k] = Some(printer.render(e, true).prec);
            printer.names[k] = definition;
            continue;
        }
        if printer.names[k].is_empty() {
            printer.names[k] = next_number();
        }
        // `|lambda|^2 = |lambda|^2` says nothing: the name is the definition.
        if definition == printer.names[k] {
            continue;
        }
        defined += 1;
        temp_names[k] = TempName::Defined(printer.names[k].clone());
        text += &format!("  {} = {definition}\n", printer.names[k]);
    }
    let mut i = 0;
    for s in sections {
        text += &format!("\n{}\n", s.title);
        for (j, _) in s.outputs.iter().enumerate() {
            let name = s.names.get(j).cloned().unwrap_or(format!("out[{j}]"));
            let mut out = printer.render(p.outputs[i], false).out;
            // A control law named after its control: show the law itself.
            if out == name {
                out = printer.render(p.outputs[i], true).out;
            }
            text += &format!("  {name} = {out}\n");
            i += 1;
        }
    }
    Listing {
        text,
        temporaries: defined,
        temp_names,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SymKind;

    #[test]
    fn temporaries_are_named_shared_and_simplified_in_print() {
        let mut g = Graph::new();
        let r = g.vector_symbol("r", SymKind::State);
        let gm = g.symbol("gm", SymKind::Param);
        let x = g.symbol("x", SymKind::State);
        let y = g.symbol("y", SymKind::State);
        let n = g.norm(r);
        let n3 = g.powi(n, 3);
        let a = g.div(r.at(0), n3);
        let b = g.div(r.at(1), n3);
        // Sign twins, each used twice.
        let d1 = g.sub(gm, a);
        let d2 = g.sub(a, gm);
        let t1 = g.div(d1, n);
        let t2 = g.div(d2, n);
        let u1 = g.mul(t1, x);
        let u2 = g.mul(t1, y);
        let v1 = g.mul(t2, x);
        let v2 = g.mul(t2, y);
        let s = g.sqrt(x);
        let s2 = g.powi(s, 2);
        let named = HashMap::from([(b, "q".to_string())]);
        let sections = [
            Section {
                title: "First:".into(),
                outputs: vec![u1, v1, b],
                names: vec!["u1".into(), "v1".into(), "b".into()],
            },
            Section {
                title: "Second:".into(),
                outputs: vec![u2, v2, s2, b],
                names: vec!["u2".into(), "v2".into(), "s2".into(), "b2".into()],
            },
        ];
        let l = listing(&g, &sections, &named);
        let text = &l.text;
        // Norms by name and powers of them written out, the `let` name kept.
        assert!(text.contains("  |r| = sqrt("), "{text}");
        assert!(text.contains("|r|^3"), "{text}");
        assert!(text.contains("  q = r[1]/|r|^3"), "{text}");
        // One definition per temporary for both sections.
        assert_eq!(text.matches("  |r| = ").count(), 1, "{text}");
        // The twin (a - gm)/|r| is the negation of (gm - a)/|r|.
        let t = text
            .lines()
            .find(|l| l.contains("= (gm - "))
            .and_then(|l| l.trim().split(" = ").next())
            .unwrap_or_else(|| panic!("{text}"));
        let (p1, p2) = (format!("{t}*x"), format!("x*{t}"));
        assert!(
            text.contains(&format!("u1 = {p1}\n")) || text.contains(&format!("u1 = {p2}\n")),
            "{text}"
        );
        assert!(
            text.contains(&format!("v1 = -({p1})")) || text.contains(&format!("v1 = -({p2})")),
            "{text}"
        );
        assert!(text.contains("  b2 = q\n"), "{text}");
        assert!(
            !text.contains("(a - gm)") && !text.contains("- gm)"),
            "{text}"
        );
        // sqrt(x)^2 is x.
        assert!(text.contains("  s2 = x\n"), "{text}");
        assert!(
            l.temporaries >= 3
                && l.temporaries < Program::new(&g, &[u1, v1, b, u2, v2, s2]).len_temps() + 1
        );
    }
}
