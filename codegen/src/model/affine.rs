//! Bounded controls that enter the Hamiltonian linearly, and the singular
//! and boundary arcs they allow, derived at expansion time.
//!
//! For `control u in low..high;` in a Hamiltonian `H = H0 + u H1`, the maximum
//! principle gives bang arcs (`u = high` where `H1 > 0`, `u = low` where
//! `H1 < 0`) and singular arcs where `H1` vanishes on an interval. Along the
//! flow of `H`, the derivative of a function `F(x, lambda)` is the Poisson
//! bracket `{F, H} = sum_i dF/dx_i dH/dlambda_i - dF/dlambda_i dH/dx_i`, so
//!
//! * `dH1/dt = {H1, H0}` (`{H1, H1} = 0`), written `h10`;
//! * `d^2 H1/dt^2 = {{H1, H0}, H0} + u {{H1, H0}, H1}`, written `h100 + u h101`.
//!
//! When `h101` is not identically zero the singular arc is of order one and
//! keeping `H1 = 0` requires `u_s = -h100 / h101`; the generalized
//! Legendre-Clebsch (Kelley) condition for a maximized H is `h101 >= 0`
//! along the arc (the function `glc`). When `h101` vanishes identically no
//! singular control of order one exists (the double integrator) and only the
//! bang model is generated.
//!
//! A state constraint `constraint c = c(x);` (meaning `c <= 0`) is of order
//! one when `u` appears in `dc/dt = {c, H0} + u {c, H1}`; on a boundary arc
//! `c = 0` the control is `u_b = -{c, H0} / {c, H1}`. The arc keeps `H1 = 0`
//! (the control is interior) with the constraint adjoined directly,
//! `H~ = H + eta c`: then `dH1/dt = h10 + eta {H1, c} = 0` gives
//! `eta = h10 / {c, H1}` (`{H1, c} = -{c, H1}` since `c` has no costates).
//! The costates are continuous at entry and exit; entry is where `c = 0`.
//! (The same formulation as the control-toolbox Goddard example, whose
//! `mu g` with `g = -c` is this `eta c`.)
//!
//! Everything is produced as ordinary declarations, so the whole pipeline
//! (checks, Jacobians, dual-number tests, audits) applies to it:
//!
//! * the **bang model** (the declared type and name): `u` is a parameter
//!   (each bang arc sets it to a bound), with the switching function `h1`
//!   and the boundary functions `h10`, `h100`, `h101`, `glc`;
//! * the **singular model** `<Type>Singular` / `<name>_singular`: `u` is the
//!   control law `u_s`;
//! * per constraint `c`, the **boundary model** `<Type>Boundary<C>` /
//!   `<name>_boundary_<c>`: `u = u_b`, `eta_<c> = h10 / {c, H1}`, and `eta c`
//!   added to H; it declares `constraint_<c>` and `multiplier_<c>` (the
//!   value of `eta`) as boundary functions.
//!
//! Derived expressions are written back as declarations with `let`s for the
//! subexpressions they share, so their size stays that of the graph.

use std::collections::HashMap;

use proc_macro2::{Ident, Span};

use super::derive::derive;
use super::error::ModelError;
use super::spec::{BinOp, Decl, Expr, FunctionKind, Loc, ModelSpec, Name, Shape};
use super::validate::validate as check;
use crate::{ExprId, Func, Graph, Node, Op2, Sym};

/// Whether the spec needs this expansion.
pub fn has_affine(spec: &ModelSpec) -> bool {
    spec.decls
        .iter()
        .any(|d| matches!(d, Decl::AffineControl { .. } | Decl::Constraint { .. }))
}

fn here() -> Loc {
    Loc::at(Span::call_site())
}

/// The model specs a bounded control expands to: bang, then singular (when
/// of order one), then one boundary model per state constraint.
pub fn expand(spec: &ModelSpec) -> Result<Vec<ModelSpec>, Vec<ModelError>> {
    let affine: Vec<(&Name, &Expr, &Expr)> = spec
        .decls
        .iter()
        .filter_map(|d| match d {
            Decl::AffineControl { name, low, high } => Some((name, low, high)),
            _ => None,
        })
        .collect();
    let constraints: Vec<(&Name, &Expr)> = spec
        .decls
        .iter()
        .filter_map(|d| match d {
            Decl::Constraint { name, value } => Some((name, value)),
            _ => None,
        })
        .collect();
    let (u, low, high) = match affine.as_slice() {
        [one] => *one,
        [] => {
            let loc = constraints.first().map_or(spec.header_loc, |c| c.0.loc);
            return Err(vec![ModelError::new(
                loc,
                "a state constraint needs a bounded control in the Hamiltonian (`control u in 0..1;`) to be kept on its boundary",
            )]);
        }
        [_, second, ..] => {
            return Err(vec![ModelError::new(
                second.0.loc,
                "one bounded control per model: the singular-arc derivation handles a single control entering H linearly",
            )])
        }
    };
    // The bang model's declarations: u a parameter (sampled between its
    // bounds by the generated checks unless the model says otherwise),
    // constraints as boundary functions.
    let mut base_decls: Vec<Decl> = Vec::new();
    let sampled = spec
        .decls
        .iter()
        .any(|d| matches!(d, Decl::Sample(s) if s.name.text == u.text));
    for d in &spec.decls {
        match d {
            Decl::AffineControl { name, .. } => base_decls.push(Decl::Param {
                name: name.clone(),
                shape: Shape::Scalar,
            }),
            Decl::Constraint { .. } => {}
            other => base_decls.push(other.clone()),
        }
    }
    if !sampled {
        base_decls.push(Decl::Sample(super::spec::Sample {
            name: u.clone(),
            low: low.clone(),
            high: high.clone(),
        }));
    }
    let base = ModelSpec {
        decls: base_decls.clone(),
        ..spec.clone()
    };
    let checked = check(&base)?;
    let mut d = derive(&checked);
    let n = d.lowered.y.len() / 2;
    let (xs, lams) = d.lowered.y.split_at(n);
    let (xs, lams) = (xs.to_vec(), lams.to_vec());
    let g = &mut d.lowered.g;
    let Some(u_sym) = g.sym(&u.text) else {
        return Err(vec![ModelError::new(
            u.loc,
            format!(
                "the bounded control `{}` does not appear in the model",
                u.text
            ),
        )]);
    };
    let h = d.hamiltonian;
    let h1 = g.derivative(h, u_sym);
    let curvature = g.derivative(h1, u_sym);
    if g.as_const(curvature) != Some(0.0) {
        return Err(vec![ModelError::new(
            u.loc,
            format!(
                "the Hamiltonian is not affine in the bounded control `{}` (d^2H/d{}^2 is not zero): a bounded control must enter H linearly; give a nonlinear control a law (`control {} = ...;`)",
                u.text, u.text, u.text
            ),
        )]);
    }
    let zero = g.constant(0.0);
    let h0 = g.substitute(h, &[(u_sym, zero)]);
    let bracket = |g: &mut Graph, f: ExprId, k: ExprId| -> ExprId {
        let mut acc = g.constant(0.0);
        for i in 0..n {
            let (fx, kl) = (g.derivative(f, xs[i]), g.derivative(k, lams[i]));
            let (fl, kx) = (g.derivative(f, lams[i]), g.derivative(k, xs[i]));
            let a = g.mul(fx, kl);
            let b = g.mul(fl, kx);
            let t = g.sub(a, b);
            acc = g.add(acc, t);
        }
        acc
    };
    let h10 = bracket(g, h1, h0);
    let h100 = bracket(g, h10, h0);
    let h101 = bracket(g, h10, h1);
    let order_one = g.as_const(h101) != Some(0.0);

    let mut w = Writer::new(g);
    let mut bang = base_decls.clone();
    for (c_name, c_expr) in &constraints {
        bang.push(Decl::Function {
            kind: FunctionKind::Boundary,
            name: Name::new(format!("constraint_{}", c_name.text), Span::call_site()),
            value: (*c_expr).clone(),
        });
    }
    let fns = [
        ("h1", h1, FunctionKind::Switching),
        ("h10", h10, FunctionKind::Boundary),
        ("h100", h100, FunctionKind::Boundary),
        ("h101", h101, FunctionKind::Boundary),
    ];
    let mut bang_fns = Vec::new();
    for (name, e, kind) in fns {
        let value = w.expr(e);
        bang_fns.push(Decl::Function {
            kind,
            name: Name::new(name, Span::call_site()),
            value,
        });
    }
    if order_one {
        let value = w.expr(h101);
        bang_fns.push(Decl::Function {
            kind: FunctionKind::Boundary,
            name: Name::new("glc", Span::call_site()),
            value,
        });
    }
    let mut specs = Vec::new();
    let lets = w.lets();
    bang.extend(lets.clone());
    bang.extend(bang_fns);
    specs.push(ModelSpec {
        decls: bang,
        ..spec.clone()
    });

    let with_law = |decls: &[Decl], u: &Name, law: Expr| -> Vec<Decl> {
        decls
            .iter()
            .filter(|d| !matches!(d, Decl::Sample(s) if s.name.text == u.text))
            .map(|d| match d {
                Decl::Param { name, .. } if name.text == u.text => Decl::Control {
                    name: name.clone(),
                    shape: None,
                    value: law.clone(),
                },
                other => other.clone(),
            })
            .collect()
    };
    let ident = |s: &str| Ident::new(s, spec.type_name.span());
    if order_one {
        let mut w = Writer::new(&mut d.lowered.g);
        let num = w.expr(h100);
        let den = w.expr(h101);
        let law = Expr::Neg {
            arg: Box::new(binary(BinOp::Div, num, den)),
            loc: here(),
        };
        let mut decls = with_law(&base_decls, u, law);
        decls.extend(w.lets());
        let mut doc = spec.doc.clone();
        doc.push(String::new());
        doc.push(format!(
            " Singular arcs of `{}`: `{}` = -h100/h101, the control that keeps the switching function h1 = 0 (generated from the bounded control).",
            spec.name, u.text
        ));
        specs.push(ModelSpec {
            doc,
            type_name: ident(&format!("{}Singular", spec.type_name)),
            name: format!("{}_singular", spec.name),
            decls,
            ..spec.clone()
        });
    }
    for (c_name, c_expr) in constraints {
        // c lowered in the bang model's graph: its brackets with H0 and H1.
        let mut b_decls = base_decls.clone();
        b_decls.push(Decl::Function {
            kind: FunctionKind::Boundary,
            name: Name::new(format!("constraint_{}", c_name.text), Span::call_site()),
            value: c_expr.clone(),
        });
        let b_spec = ModelSpec {
            decls: b_decls,
            ..spec.clone()
        };
        let cb = check(&b_spec)?;
        let mut db = derive(&cb);
        let c = *db
            .functions
            .last()
            .expect("the constraint was declared last");
        let gb = &mut db.lowered.g;
        if lams.iter().any(|&l| gb.depends_on(c, l)) {
            return Err(vec![ModelError::new(c_name.loc, format!("state constraint `{}` uses a costate: a state constraint is a function of the states", c_name.text))]);
        }
        let hb = db.hamiltonian;
        let h1b = gb.derivative(hb, u_sym_of(gb, &u.text));
        let zero = gb.constant(0.0);
        let h0b = gb.substitute(hb, &[(u_sym_of(gb, &u.text), zero)]);
        let c0 = bracket(gb, c, h0b);
        let c1 = bracket(gb, c, h1b);
        if gb.as_const(c1) == Some(0.0) {
            return Err(vec![ModelError::new(
                c_name.loc,
                format!(
                    "state constraint `{}` is not of order one: `{}` does not appear in its time derivative",
                    c_name.text, u.text
                ),
            )]);
        }
        let h10b = bracket(gb, h1b, h0b);
        let mut w = Writer::new(gb);
        let (c0e, c1e, h10e) = (w.expr(c0), w.expr(c1), w.expr(h10b));
        let law = Expr::Neg {
            arg: Box::new(binary(BinOp::Div, c0e, c1e.clone())),
            loc: here(),
        };
        let eta_name = format!("eta_{}", c_name.text);
        let eta = Name::new(eta_name.clone(), Span::call_site());
        let mut decls: Vec<Decl> = with_law(&base_decls, u, law)
            .into_iter()
            .map(|d| match d {
                Decl::Hamiltonian { keyword, value } => Decl::Hamiltonian {
                    keyword,
                    value: binary(
                        BinOp::Add,
                        value,
                        binary(BinOp::Mul, Expr::Name(eta.clone()), c_expr.clone()),
                    ),
                },
                other => other,
            })
            .collect();
        decls.push(Decl::Control {
            name: eta.clone(),
            shape: None,
            value: binary(BinOp::Div, h10e, c1e),
        });
        decls.push(Decl::Function {
            kind: FunctionKind::Boundary,
            name: Name::new(format!("constraint_{}", c_name.text), Span::call_site()),
            value: c_expr.clone(),
        });
        decls.push(Decl::Function {
            kind: FunctionKind::Boundary,
            name: Name::new(format!("multiplier_{}", c_name.text), Span::call_site()),
            value: Expr::Name(eta.clone()),
        });
        decls.extend(w.lets());
        let mut doc = spec.doc.clone();
        doc.push(String::new());
        doc.push(format!(
            " Boundary arcs of `{}` on the state constraint `{} = 0`: `{}` = -{{c, H0}}/{{c, H1}}, `{eta_name}` = h10/{{c, H1}} adjoined as `{eta_name} c` (generated from the bounded control).",
            spec.name, c_name.text, u.text
        ));
        let camel: String = c_name
            .text
            .split('_')
            .map(|w| {
                let mut c = w.chars();
                c.next().map_or(String::new(), |f| {
                    f.to_uppercase().collect::<String>() + c.as_str()
                })
            })
            .collect();
        specs.push(ModelSpec {
            doc,
            type_name: ident(&format!("{}Boundary{camel}", spec.type_name)),
            name: format!("{}_boundary_{}", spec.name, c_name.text),
            decls,
            ..spec.clone()
        });
    }
    Ok(specs)
}

fn u_sym_of(g: &Graph, name: &str) -> Sym {
    g.sym(name)
        .expect("the control is a parameter of the bang model")
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    Expr::Binary {
        op,
        lhs: Box::new(lhs),
        rhs: Box::new(rhs),
        op_loc: here(),
    }
}

/// Graph nodes back to declarations: a node used more than once becomes a
/// `let`, so the written expression is as large as the graph, not its tree.
pub(super) struct Writer<'g> {
    /// Prefix of the shared subexpressions' names.
    prefix: &'static str,
    g: &'g Graph,
    done: HashMap<ExprId, Expr>,
    lets: Vec<Decl>,
    uses: HashMap<ExprId, usize>,
    /// Lets already handed out (numbering continues after them).
    taken: usize,
}

impl<'g> Writer<'g> {
    pub(super) fn new(g: &'g mut Graph) -> Self {
        Self::with_prefix(g, "br")
    }

    /// Shared subexpressions are named `prefix0`, `prefix1`, ...
    pub(super) fn with_prefix(g: &'g Graph, prefix: &'static str) -> Self {
        Writer {
            prefix,
            g,
            done: HashMap::new(),
            lets: Vec::new(),
            uses: HashMap::new(),
            taken: 0,
        }
    }

    pub(super) fn lets(&mut self) -> Vec<Decl> {
        self.taken += self.lets.len();
        std::mem::take(&mut self.lets)
    }

    fn children(n: Node) -> Vec<ExprId> {
        match n {
            Node::Const(_) | Node::Sym(_) => vec![],
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => vec![a],
            Node::Bin(_, a, b) => vec![a, b],
        }
    }

    pub(super) fn expr(&mut self, root: ExprId) -> Expr {
        let order = self.g.reachable(&[root]);
        for &e in &order {
            for c in Self::children(self.g.node(e)) {
                *self.uses.entry(c).or_insert(0) += 1;
            }
        }
        for &e in &order {
            if self.done.contains_key(&e) {
                continue;
            }
            let get = |s: &Self, c: ExprId| s.done[&c].clone();
            let x = match self.g.node(e) {
                Node::Const(c) if c < 0.0 => Expr::Neg {
                    arg: Box::new(number(-c)),
                    loc: here(),
                },
                Node::Const(c) => number(c),
                Node::Sym(s) => symbol(self.g.sym_name(s)),
                Node::Neg(a) => Expr::Neg {
                    arg: Box::new(get(self, a)),
                    loc: here(),
                },
                Node::Powi(a, k) => binary(
                    BinOp::Pow,
                    get(self, a),
                    if k < 0 {
                        Expr::Neg {
                            arg: Box::new(integer(-k)),
                            loc: here(),
                        }
                    } else {
                        integer(k)
                    },
                ),
                Node::Call(f, a) => call(func_name(f), vec![get(self, a)]),
                Node::Bin(op, a, b) => {
                    let (a, b) = (get(self, a), get(self, b));
                    match op {
                        Op2::Add => binary(BinOp::Add, a, b),
                        Op2::Sub => binary(BinOp::Sub, a, b),
                        Op2::Mul => binary(BinOp::Mul, a, b),
                        Op2::Div => binary(BinOp::Div, a, b),
                        // A real exponent: keep `powf` (the lowering turns
                        // only integer literals into `powi`).
                        Op2::Powf => binary(BinOp::Pow, a, b),
                        Op2::Atan2 => call("atan2", vec![a, b]),
                        Op2::Min => call("min", vec![a, b]),
                        Op2::Max => call("max", vec![a, b]),
                    }
                }
            };
            let shared = self.uses.get(&e).copied().unwrap_or(0) > 1
                && !matches!(self.g.node(e), Node::Const(_) | Node::Sym(_));
            let x = if shared {
                let name = Name::new(
                    format!("{}{}", self.prefix, self.lets.len() + self.taken),
                    Span::call_site(),
                );
                self.lets.push(Decl::Let {
                    name: name.clone(),
                    value: x,
                });
                Expr::Name(name)
            } else {
                x
            };
            self.done.insert(e, x);
        }
        self.done[&root].clone()
    }
}

fn number(v: f64) -> Expr {
    Expr::Number {
        value: v,
        integer: v.fract() == 0.0 && v.abs() < 1e15,
        loc: here(),
    }
}

fn integer(k: i32) -> Expr {
    Expr::Number {
        value: f64::from(k),
        integer: true,
        loc: here(),
    }
}

fn call(f: &str, args: Vec<Expr>) -> Expr {
    Expr::Call {
        func: Name::new(f, Span::call_site()),
        args,
        loc: here(),
    }
}

fn func_name(f: Func) -> &'static str {
    f.name()
}

/// A symbol's name as an expression: `r[0]` is a component of `r`.
fn symbol(name: &str) -> Expr {
    if let Some((base, rest)) = name.split_once('[') {
        if let Some(i) = rest.strip_suffix(']').and_then(|i| i.parse::<u64>().ok()) {
            return Expr::Index {
                base: Box::new(Expr::Name(Name::new(base, Span::call_site()))),
                index: i,
                index_loc: here(),
                loc: here(),
            };
        }
    }
    Expr::Name(Name::new(name, Span::call_site()))
}
