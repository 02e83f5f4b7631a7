//! Expressions written outside a model, over names a model (or a mission)
//! declares: a mission's targets and objective, a transcribed paper equation.
//!
//! The same checks and the same lowering as inside `hamiltonian!`: a
//! [`Namespace`] says which names exist and their shapes, [`Namespace::check`]
//! reports undeclared names (with "did you mean") and shape mistakes as
//! [`ModelError`]s at the offending tokens, and [`lower_expr`] turns the
//! checked expression into graph nodes, where [`crate::Graph::derivative`] and
//! the interpreter take over.

use std::collections::HashMap;

use proc_macro2::Span;

use super::error::{suggest, ModelError};
use super::lower::{self, Value};
use super::names::{Entity, Role};
use super::shapes::{Progress, ShapeChecker};
use super::spec::{Expr, Loc, Shape};
use crate::Graph;

/// Names an expression may use, with their shapes.
#[derive(Debug, Clone, Default)]
pub struct Namespace {
    names: HashMap<String, Entity>,
    /// What the names belong to, for messages ("model `polar_mass`").
    owner: String,
}

impl Namespace {
    /// An empty namespace; `owner` completes "cannot find `x` in ...".
    pub fn new(owner: impl Into<String>) -> Self {
        Namespace {
            names: HashMap::new(),
            owner: owner.into(),
        }
    }

    /// Declares `name` (a later declaration of the same name replaces it).
    pub fn declare(&mut self, name: &str, shape: Shape) {
        let index = self.names.len();
        self.names.insert(
            name.to_owned(),
            Entity {
                role: Role::Param,
                shape,
                loc: Loc::at(Span::call_site()),
                index,
            },
        );
    }

    pub fn contains(&self, name: &str) -> bool {
        self.names.contains_key(name)
    }

    pub fn shape(&self, name: &str) -> Option<Shape> {
        self.names.get(name).map(|e| e.shape)
    }

    /// Declared names, sorted.
    pub fn names(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.names.keys().map(String::as_str).collect();
        v.sort_unstable();
        v
    }

    /// The shape of `e`, or every mistake in it. Runs on a deep stack
    /// ([`super::deep`]).
    pub fn check(&self, e: &Expr) -> Result<Shape, Vec<ModelError>> {
        super::deep::with_deep_stack(|| self.check_here(e))
    }

    fn check_here(&self, e: &Expr) -> Result<Shape, Vec<ModelError>> {
        let mut errors = Vec::new();
        self.undeclared(e, &mut errors);
        if !errors.is_empty() {
            return Err(errors);
        }
        let mut names = self.names.clone();
        let mut checker = ShapeChecker {
            names: &mut names,
            lets: &[],
            controls: &[],
            let_progress: Vec::<Progress>::new(),
            control_progress: Vec::new(),
            stack: Vec::new(),
            control_order: Vec::new(),
            errors: &mut errors,
        };
        match checker.infer(e) {
            Ok(shape) if errors.is_empty() => Ok(shape),
            _ => Err(errors),
        }
    }

    /// Undeclared names, reported before shapes so that the message speaks of
    /// the owner's names rather than of model declarations.
    fn undeclared(&self, e: &Expr, errors: &mut Vec<ModelError>) {
        let mut stack = vec![e];
        while let Some(e) = stack.pop() {
            match e {
                Expr::Number { .. } => {}
                Expr::Name(n) => {
                    if !self.names.contains_key(&n.text) {
                        let mut message = format!("cannot find `{}` in {}", n.text, self.owner);
                        match suggest(&n.text, self.names()) {
                            Some(s) => message.push_str(&format!("; did you mean `{s}`?")),
                            None => message
                                .push_str(&format!("; known names: {}", self.names().join(", "))),
                        }
                        errors.push(ModelError::new(n.loc, message));
                    }
                }
                Expr::Neg { arg, .. } => stack.push(arg),
                Expr::Binary { lhs, rhs, .. } => {
                    stack.push(rhs);
                    stack.push(lhs);
                }
                Expr::Call { args, .. } | Expr::Vector { items: args, .. } => {
                    stack.extend(args.iter().rev())
                }
                Expr::Index { base, .. } => stack.push(base),
            }
        }
    }
}

/// Lowers a [checked](Namespace::check) expression; `env` gives every name's
/// value (scalar or vector of graph nodes). Runs on a deep stack
/// ([`super::deep`]).
pub fn lower_expr(g: &mut Graph, env: &HashMap<String, Value>, e: &Expr) -> Value {
    super::deep::with_deep_stack(|| lower::lower_free(g, env, e))
}
