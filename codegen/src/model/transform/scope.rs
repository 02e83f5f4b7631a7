//! The two namespaces of a transformation and the lowering of its
//! definitions: the forward side is written in the old variables (plus the
//! new coordinates it defines), the inverse side in the new variables (plus
//! the old coordinates it defines). A name of the side's own variables always
//! means that variable; a defined name is usable by the other definitions of
//! the side when it is not one of them, in any order, without cycles.

use std::collections::{HashMap, HashSet};

use super::super::error::ModelError;
use super::super::lower::Value;
use super::super::namespace::{lower_expr, Namespace};
use super::super::spec::{Expr, Name, Shape};
use crate::{ExprId, Graph};

/// Every name an expression refers to.
pub(super) fn names_in(e: &Expr, out: &mut Vec<String>) {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Number { .. } => {}
            Expr::Name(n) => out.push(n.text.clone()),
            Expr::Neg { arg, .. } => stack.push(arg),
            Expr::Binary { lhs, rhs, .. } => {
                stack.push(lhs);
                stack.push(rhs);
            }
            Expr::Call { args, .. } | Expr::Vector { items: args, .. } => stack.extend(args),
            Expr::Index { base, .. } => stack.push(base),
        }
    }
}

/// Rewrites every name of `e` through `f`.
pub(super) fn rename(e: &mut Expr, f: &dyn Fn(&str) -> Option<String>) {
    match e {
        Expr::Number { .. } => {}
        Expr::Name(n) => {
            if let Some(t) = f(&n.text) {
                n.text = t;
            }
        }
        Expr::Neg { arg, .. } => rename(arg, f),
        Expr::Binary { lhs, rhs, .. } => {
            rename(lhs, f);
            rename(rhs, f);
        }
        Expr::Call { args, .. } | Expr::Vector { items: args, .. } => {
            args.iter_mut().for_each(|a| rename(a, f))
        }
        Expr::Index { base, .. } => rename(base, f),
    }
}

/// A side's variables (`env`, by name) and its definitions, lowered.
pub(super) struct Side {
    pub env: HashMap<String, Value>,
    /// The value of each definition and let, by name (definitions whose name
    /// is a variable of the side included).
    pub defined: HashMap<String, ExprId>,
}

/// Checks and lowers `items` (definitions and lets of one side) over the
/// variables `env`; `owner` completes "cannot find `x` in ...".
pub(super) fn lower_side(
    g: &mut Graph,
    env: HashMap<String, Value>,
    items: &[(&Name, &Expr)],
    owner: &str,
) -> Result<Side, Vec<ModelError>> {
    let mut errors = Vec::new();
    let mut ns = Namespace::new(owner);
    for name in env.keys() {
        ns.declare(name, Shape::Scalar);
    }
    let mut seen: HashMap<&str, &Name> = HashMap::new();
    for (n, _) in items {
        if let Some(first) = seen.insert(&n.text, n) {
            errors.push(
                ModelError::new(n.loc, format!("`{}` is defined twice", n.text))
                    .note(first.loc, "first defined here"),
            );
        }
        ns.declare(&n.text, Shape::Scalar);
    }
    for (_, e) in items {
        match ns.check(e) {
            Ok(Shape::Scalar) => {}
            Ok(Shape::Vector3) => errors.push(ModelError::new(
                e.loc(),
                "a transformation maps scalars: this expression is a 3-vector",
            )),
            Err(es) => errors.extend(es),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    // Definitions usable by name: those that are not a variable of the side.
    let usable: HashSet<&str> = items
        .iter()
        .map(|(n, _)| n.text.as_str())
        .filter(|n| !env.contains_key(*n))
        .collect();
    let mut scope = env.clone();
    let mut defined = HashMap::new();
    let mut pending: Vec<usize> = (0..items.len()).collect();
    while !pending.is_empty() {
        let before = pending.len();
        let mut still = Vec::new();
        for i in pending {
            let (n, e) = items[i];
            let mut used = Vec::new();
            names_in(e, &mut used);
            if used
                .iter()
                .any(|u| usable.contains(u.as_str()) && !scope.contains_key(u))
            {
                still.push(i);
                continue;
            }
            let v = match lower_expr(g, &scope, e) {
                Value::Scalar(v) => v,
                Value::Vector(v) => v.0[0],
            };
            defined.insert(n.text.clone(), v);
            if usable.contains(n.text.as_str()) {
                scope.insert(n.text.clone(), Value::Scalar(v));
            }
        }
        if still.len() == before {
            let (n, _) = items[still[0]];
            return Err(vec![ModelError::new(
                n.loc,
                format!(
                    "`{}` depends on itself through the other definitions of this side of the transformation",
                    n.text
                ),
            )]);
        }
        pending = still;
    }
    Ok(Side { env, defined })
}
