//! What a declared name is ([`Role`], [`Entity`]) and the "cannot find" error:
//! shared by the model validator ([`super::validate`]), the shape checker
//! (`shapes`) and namespaces outside a model ([`super::namespace`]),
//! so that none of them imports another.

use std::collections::HashMap;

use super::error::{suggest, ModelError};
use super::spec::{Loc, Name, Shape};

/// What a declared name is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Independent,
    Param,
    Input,
    State,
    Costate,
    Let,
    Control,
    Function,
}

impl Role {
    pub(super) fn describe(self) -> &'static str {
        match self {
            Role::Independent => "the independent variable",
            Role::Param => "a parameter",
            Role::Input => "a time-dependent input",
            Role::State => "a state",
            Role::Costate => "a costate",
            Role::Let => "a `let` definition",
            Role::Control => "a control",
            Role::Function => "a boundary or switching function",
        }
    }
}

/// A declared name: its role, shape, where it was declared and its index in the
/// list of its role (for a costate: the index of its state).
#[derive(Debug, Clone)]
pub struct Entity {
    pub role: Role,
    pub shape: Shape,
    pub loc: Loc,
    pub index: usize,
}

pub(super) fn undeclared(name: &Name, names: &HashMap<String, Entity>) -> ModelError {
    let mut message = format!("cannot find `{}` in this model", name.text);
    // Sorted, so that ties resolve the same way on every build.
    let mut known: Vec<&str> = names.keys().map(String::as_str).collect();
    known.sort_unstable();
    if let Some(s) = suggest(&name.text, known) {
        message.push_str(&format!("; did you mean `{s}`?"));
    } else {
        message.push_str(&format!(
            "; declare it, for example `param {0};`, `state {0} -> lam_{0};` or `let {0} = ...;`",
            name.text
        ));
    }
    ModelError::new(name.loc, message)
}
