//! A checked model's expressions as graph nodes: every declared scalar becomes a
//! symbol, lets are inlined (hash-consing makes that free), controls stay
//! symbols so that the canonical equations can be formed with them held fixed.

use std::collections::HashMap;

use crate::{ExprId, Graph, Sym, SymKind, Vec3};

use super::builtins::Builtin;
use super::names::Role;
use super::spec::{BinOp, Expr, Shape};
use super::validate::Checked;

/// The value of an expression: a scalar node or a triple of them.
#[derive(Debug, Clone, Copy)]
pub enum Value {
    Scalar(ExprId),
    Vector(Vec3),
}

/// Symbols of a lowered model, in the layout of the runtime's `y`, `p`, `u`.
#[derive(Debug)]
pub struct Lowered {
    pub g: Graph,
    pub t: Sym,
    /// State scalars then costate scalars.
    pub y: Vec<Sym>,
    /// Parameter scalars then input scalars.
    pub p: Vec<Sym>,
    /// Control scalars, in declaration order.
    pub u: Vec<Sym>,
    /// Control laws (one per control scalar), possibly using other controls.
    pub laws: Vec<ExprId>,
    /// The Hamiltonian with controls as symbols.
    pub h: ExprId,
    /// Boundary and switching functions, controls as symbols.
    pub functions: Vec<ExprId>,
    /// The value of every `let` the model uses, by name (for the audit, which
    /// names temporaries after the model's own definitions).
    pub lets: Vec<(String, Value)>,
}

fn symbols(g: &mut Graph, name: &str, shape: Shape, kind: SymKind) -> (Value, Vec<Sym>) {
    match shape {
        Shape::Scalar => {
            let e = g.symbol(name, kind);
            (Value::Scalar(e), g.sym_of(e).into_iter().collect())
        }
        Shape::Vector3 => {
            let v = g.vector_symbol(name, kind);
            let syms = v.0.iter().filter_map(|&e| g.sym_of(e)).collect();
            (Value::Vector(v), syms)
        }
    }
}

/// Lowers a checked model.
pub fn lower(m: &Checked) -> Lowered {
    let mut g = Graph::new();
    let mut env: HashMap<String, Value> = HashMap::new();
    let t_expr = g.symbol(&m.independent.text, SymKind::Independent);
    env.insert(m.independent.text.clone(), Value::Scalar(t_expr));
    let t = g.sym_of(t_expr).expect("a symbol node");

    let (mut xs, mut lams) = (Vec::new(), Vec::new());
    for s in &m.states {
        let (v, syms) = symbols(&mut g, &s.name.text, s.shape, SymKind::State);
        env.insert(s.name.text.clone(), v);
        xs.extend(syms);
    }
    for s in &m.states {
        let (v, syms) = symbols(&mut g, &s.costate.text, s.shape, SymKind::Costate);
        env.insert(s.costate.text.clone(), v);
        lams.extend(syms);
    }
    let mut p = Vec::new();
    for (name, shape) in &m.params {
        let (v, syms) = symbols(&mut g, &name.text, *shape, SymKind::Param);
        env.insert(name.text.clone(), v);
        p.extend(syms);
    }
    for (name, shape) in &m.inputs {
        let (v, syms) = symbols(&mut g, &name.text, *shape, SymKind::Input);
        env.insert(name.text.clone(), v);
        p.extend(syms);
    }
    let mut u = Vec::new();
    for c in &m.controls {
        let (v, syms) = symbols(&mut g, &c.name.text, c.shape, SymKind::Control);
        env.insert(c.name.text.clone(), v);
        u.extend(syms);
    }

    let mut lw = Lowerer {
        g: &mut g,
        env,
        model: Some(m),
    };
    let mut laws = Vec::new();
    for c in &m.controls {
        match lw.expr(c.value) {
            Value::Scalar(e) => laws.push(e),
            Value::Vector(v) => laws.extend(v.0),
        }
    }
    let h = lw.scalar(m.hamiltonian);
    let functions = m.functions.iter().map(|f| lw.scalar(f.value)).collect();
    let lets = m
        .lets
        .iter()
        .filter_map(|d| lw.env.get(&d.name.text).map(|v| (d.name.text.clone(), *v)))
        .collect();
    xs.extend(lams);
    Lowered {
        g,
        t,
        y: xs,
        p,
        u,
        laws,
        h,
        functions,
        lets,
    }
}

struct Lowerer<'g, 'm, 'a> {
    g: &'g mut Graph,
    /// Values of declared names; lets are added when first used.
    env: HashMap<String, Value>,
    /// The model whose lets are inlined on first use; `None` for an expression
    /// outside a model, where `env` holds every name.
    model: Option<&'m Checked<'a>>,
}

/// Lowers an expression outside a model: `env` holds every name it uses
/// (see [`super::namespace`]).
pub(super) fn lower_free(g: &mut Graph, env: &HashMap<String, Value>, e: &Expr) -> Value {
    let mut lw = Lowerer {
        g,
        env: env.clone(),
        model: None,
    };
    lw.expr(e)
}

impl Lowerer<'_, '_, '_> {
    fn scalar(&mut self, e: &Expr) -> ExprId {
        match self.expr(e) {
            Value::Scalar(s) => s,
            // The checker rejects vectors where scalars are required.
            Value::Vector(v) => v.0[0],
        }
    }

    fn vector(&mut self, e: &Expr) -> Vec3 {
        match self.expr(e) {
            Value::Vector(v) => v,
            Value::Scalar(s) => Vec3([s, s, s]),
        }
    }

    fn expr(&mut self, e: &Expr) -> Value {
        let g = &mut *self.g;
        match e {
            Expr::Number { value, .. } => Value::Scalar(g.constant(*value)),
            Expr::Name(n) => {
                if let Some(v) = self.env.get(&n.text) {
                    return *v;
                }
                // Only lets are missing from `env` (the checker resolved every name).
                let Some(model) = self.model else {
                    return Value::Scalar(self.g.constant(f64::NAN));
                };
                let entity = &model.names[&n.text];
                debug_assert_eq!(entity.role, Role::Let);
                let def = &model.lets[entity.index];
                let v = self.expr(def.value);
                self.env.insert(n.text.clone(), v);
                v
            }
            Expr::Neg { arg, .. } => match self.expr(arg) {
                Value::Scalar(a) => Value::Scalar(self.g.neg(a)),
                Value::Vector(a) => Value::Vector(self.g.vneg(a)),
            },
            Expr::Binary { op, lhs, rhs, .. } => {
                if *op == BinOp::Pow {
                    if let Some(n) = integer_exponent(rhs) {
                        let base = self.scalar(lhs);
                        return Value::Scalar(self.g.powi(base, n));
                    }
                }
                let a = self.expr(lhs);
                let b = self.expr(rhs);
                let g = &mut *self.g;
                use Value::{Scalar as S, Vector as V};
                match (op, a, b) {
                    (BinOp::Add, S(a), S(b)) => S(g.add(a, b)),
                    (BinOp::Add, V(a), V(b)) => V(g.vadd(a, b)),
                    (BinOp::Sub, S(a), S(b)) => S(g.sub(a, b)),
                    (BinOp::Sub, V(a), V(b)) => V(g.vsub(a, b)),
                    (BinOp::Mul, S(a), S(b)) => S(g.mul(a, b)),
                    (BinOp::Mul, S(a), V(b)) | (BinOp::Mul, V(b), S(a)) => V(g.scale(a, b)),
                    (BinOp::Div, S(a), S(b)) => S(g.div(a, b)),
                    (BinOp::Div, V(a), S(b)) => V(Vec3(a.0.map(|x| g.div(x, b)))),
                    (BinOp::Pow, S(a), S(b)) => S(g.powf(a, b)),
                    // Shape errors were reported by the checker.
                    (_, S(a), _) | (_, V(Vec3([a, _, _])), _) => S(a),
                }
            }
            Expr::Call { func, args, .. } => {
                let f = Builtin::lookup(&func.text).expect("checked");
                let vals: Vec<Value> = args.iter().map(|a| self.expr(a)).collect();
                let s = |k: usize| match vals[k] {
                    Value::Scalar(x) => x,
                    Value::Vector(v) => v.0[0],
                };
                let v = |k: usize| match vals[k] {
                    Value::Vector(x) => x,
                    Value::Scalar(x) => Vec3([x, x, x]),
                };
                let g = &mut *self.g;
                use Builtin::*;
                match f {
                    Sqrt => Value::Scalar(g.sqrt(s(0))),
                    Exp => Value::Scalar(g.exp(s(0))),
                    Ln => Value::Scalar(g.ln(s(0))),
                    Sin => Value::Scalar(g.sin(s(0))),
                    Cos => Value::Scalar(g.cos(s(0))),
                    Tan => Value::Scalar(g.tan(s(0))),
                    Asin => Value::Scalar(g.asin(s(0))),
                    Acos => Value::Scalar(g.acos(s(0))),
                    Atan => Value::Scalar(g.atan(s(0))),
                    Atan2 => Value::Scalar(g.atan2(s(0), s(1))),
                    Sinh => Value::Scalar(g.sinh(s(0))),
                    Cosh => Value::Scalar(g.cosh(s(0))),
                    Tanh => Value::Scalar(g.tanh(s(0))),
                    Abs => Value::Scalar(g.abs(s(0))),
                    Sign => Value::Scalar(g.sign(s(0))),
                    Min => Value::Scalar(g.min(s(0), s(1))),
                    Max => Value::Scalar(g.max(s(0), s(1))),
                    Dot => Value::Scalar(g.dot(v(0), v(1))),
                    Cross => Value::Vector(g.cross(v(0), v(1))),
                    Norm => Value::Scalar(g.norm(v(0))),
                    Unit => Value::Vector(g.unit(v(0))),
                }
            }
            Expr::Index { base, index, .. } => {
                let v = self.vector(base);
                Value::Scalar(v.0[(*index as usize).min(2)])
            }
            Expr::Vector { items, .. } => {
                let c: Vec<ExprId> = items.iter().map(|i| self.scalar(i)).collect();
                Value::Vector(Vec3([c[0], c[1], c[2]]))
            }
        }
    }
}

/// `Some(n)` when the exponent is an integer literal (possibly negated) that fits `i32`.
fn integer_exponent(e: &Expr) -> Option<i32> {
    match e {
        Expr::Number {
            value,
            integer: true,
            ..
        } if value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX) => Some(*value as i32),
        Expr::Neg { arg, .. } => integer_exponent(arg).map(|n| -n),
        _ => None,
    }
}
