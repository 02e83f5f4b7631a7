//! The functions an expression may call, with their argument and result shapes.

use super::spec::Shape;

/// A callable function of the DSL.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Builtin {
    Sqrt,
    Exp,
    Ln,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Abs,
    Sign,
    Min,
    Max,
    Dot,
    Cross,
    Norm,
    Unit,
}

use Builtin::*;
use Shape::{Scalar as S, Vector3 as V};

/// Every builtin with its DSL name, in the order error messages list them.
pub const ALL: &[(&str, Builtin)] = &[
    ("sqrt", Sqrt),
    ("exp", Exp),
    ("ln", Ln),
    ("sin", Sin),
    ("cos", Cos),
    ("tan", Tan),
    ("asin", Asin),
    ("acos", Acos),
    ("atan", Atan),
    ("atan2", Atan2),
    ("sinh", Sinh),
    ("cosh", Cosh),
    ("tanh", Tanh),
    ("abs", Abs),
    ("sign", Sign),
    ("min", Min),
    ("max", Max),
    ("dot", Dot),
    ("cross", Cross),
    ("norm", Norm),
    ("unit", Unit),
];

impl Builtin {
    pub fn lookup(name: &str) -> Option<Builtin> {
        ALL.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
    }

    pub fn name(self) -> &'static str {
        ALL.iter().find(|(_, b)| *b == self).map_or("?", |(n, _)| n)
    }

    /// Argument shapes.
    pub fn args(self) -> &'static [Shape] {
        match self {
            Atan2 | Min | Max => &[S, S],
            Dot | Cross => &[V, V],
            Norm | Unit => &[V],
            _ => &[S],
        }
    }

    pub fn result(self) -> Shape {
        match self {
            Cross | Unit => V,
            _ => S,
        }
    }

    /// How a call is written, for arity messages.
    pub fn signature(self) -> &'static str {
        match self {
            Atan2 => "atan2(y, x)",
            Min => "min(a, b)",
            Max => "max(a, b)",
            Dot => "dot(u, v)",
            Cross => "cross(u, v)",
            Norm => "norm(v)",
            Unit => "unit(v)",
            _ => "f(x)",
        }
    }

    /// Extra advice when an argument has the wrong shape.
    pub fn shape_hint(self, given: Shape) -> &'static str {
        match (self, given) {
            (Sqrt | Abs, V) => "; for the length of a 3-vector write `norm(v)`",
            (Dot | Cross | Norm | Unit, S) => {
                "; a scalar has no direction, so use `*`, `abs` or `sign` instead"
            }
            (_, V) => "; apply it to a component (`v[0]`) or to a scalar such as `norm(v)`",
            _ => "",
        }
    }
}

/// The list of names, for "unknown function" messages.
pub fn names() -> String {
    ALL.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
