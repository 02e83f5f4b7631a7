//! The model specification: what the `hamiltonian!` parser builds from the DSL
//! tokens, before any name is resolved. Every node keeps the source location of
//! its tokens so that [`super::validate`] can point an error at the offending token.

use proc_macro2::{Ident, Span};

/// The source range of a node: first and last token. `proc_macro2::Span::join`
/// is nightly-only, so ranges are kept as a pair and joined by the macro when it
/// builds its `syn::Error` (which accepts a start and an end span on stable).
#[derive(Debug, Clone, Copy)]
pub struct Loc {
    pub start: Span,
    pub end: Span,
}

impl Loc {
    /// A single-token location.
    pub fn at(span: Span) -> Self {
        Loc {
            start: span,
            end: span,
        }
    }

    /// The range from the start of `self` to the end of `other`.
    pub fn to(self, other: Loc) -> Self {
        Loc {
            start: self.start,
            end: other.end,
        }
    }
}

/// A name as written, with its location.
#[derive(Debug, Clone)]
pub struct Name {
    pub text: String,
    pub loc: Loc,
}

impl Name {
    pub fn new(text: impl Into<String>, span: Span) -> Self {
        Name {
            text: text.into(),
            loc: Loc::at(span),
        }
    }
}

/// Whether a quantity is a scalar or a 3-vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector3,
}

impl Shape {
    /// Scalar slots the quantity occupies.
    pub const fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector3 => 3,
        }
    }

    /// Always false (a shape has at least one slot).
    pub const fn is_empty(self) -> bool {
        false
    }

    /// "a scalar" / "a 3-vector", for error messages.
    pub const fn article(self) -> &'static str {
        match self {
            Shape::Scalar => "a scalar",
            Shape::Vector3 => "a 3-vector",
        }
    }
}

/// Boundary or switching function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FunctionKind {
    Boundary,
    Switching,
}

/// Binary operators of the expression language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `^`: power. An integer literal exponent becomes `powi`.
    Pow,
}

impl BinOp {
    pub const fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// An expression of the DSL.
#[derive(Debug, Clone)]
pub enum Expr {
    /// A numeric literal. `integer` is set when it was written without a
    /// fractional part or exponent (so `x^2` can become `powi`).
    Number { value: f64, integer: bool, loc: Loc },
    /// A reference to a declared name.
    Name(Name),
    /// Unary minus; `loc` covers the operator and the operand.
    Neg { arg: Box<Expr>, loc: Loc },
    /// `lhs op rhs`; `op_loc` is the operator token.
    Binary {
        op: BinOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
        op_loc: Loc,
    },
    /// `func(args...)`; `loc` covers the name through the closing parenthesis.
    Call {
        func: Name,
        args: Vec<Expr>,
        loc: Loc,
    },
    /// `base[index]`; `index_loc` is the index literal.
    Index {
        base: Box<Expr>,
        index: u64,
        index_loc: Loc,
        loc: Loc,
    },
    /// `[a, b, c]`.
    Vector { items: Vec<Expr>, loc: Loc },
}

impl Expr {
    /// The whole expression's source range.
    pub fn loc(&self) -> Loc {
        match self {
            Expr::Number { loc, .. }
            | Expr::Neg { loc, .. }
            | Expr::Call { loc, .. }
            | Expr::Index { loc, .. }
            | Expr::Vector { loc, .. } => *loc,
            Expr::Name(n) => n.loc,
            Expr::Binary { lhs, rhs, .. } => lhs.loc().to(rhs.loc()),
        }
    }
}

/// A sample range `name in low..high` for the generated checks.
#[derive(Debug, Clone)]
pub struct Sample {
    pub name: Name,
    pub low: Expr,
    pub high: Expr,
}

/// One declaration of the model body, in source order.
#[derive(Debug, Clone)]
pub enum Decl {
    /// `independent t;`
    Independent { name: Name, keyword: Loc },
    /// `param gm, n: vec3;`
    Param { name: Name, shape: Shape },
    /// `input a;` (a time-dependent input supplied by the runtime)
    Input { name: Name, shape: Shape },
    /// `state r: vec3 -> mu;` (`costate` is `None` when the arrow is missing,
    /// reported by the checker so that the message can say how to fix it).
    State {
        name: Name,
        costate: Option<Name>,
        shape: Shape,
    },
    /// `let p = ...;`
    Let { name: Name, value: Expr },
    /// `control f: vec3 = ...;` (the shape annotation is optional).
    Control {
        name: Name,
        shape: Option<(Shape, Loc)>,
        value: Expr,
    },
    /// `hamiltonian = ...;`
    Hamiltonian { keyword: Loc, value: Expr },
    /// `boundary name = ...;` or `switching name = ...;`
    Function {
        kind: FunctionKind,
        name: Name,
        value: Expr,
    },
    /// `sample r in 0.8..1.6, m in 0.5..1.0;`
    Sample(Sample),
    /// `control u in 0..1;`: a scalar control with bounds and no law, in a
    /// Hamiltonian affine in it (see [`super::affine`]: the switching
    /// function, the Poisson brackets and the singular control are derived).
    AffineControl { name: Name, low: Expr, high: Expr },
    /// `constraint vmax = v - 0.1;`: a state constraint `value <= 0` (order
    /// one: the affine control appears in its time derivative).
    Constraint { name: Name, value: Expr },
    /// `export source;`: the macro also emits `<name>_source!`, through which
    /// another model can be declared as a transformation of this one.
    ExportSource { keyword: Loc },
    /// `transformation of source { ... }`: the model is a declared change of
    /// variables of another (see [`super::transform`]).
    Transformation(Box<Transformation>),
}

/// `lhs > rhs` or `lhs < rhs` in a transformation's `require` line.
#[derive(Debug, Clone)]
pub struct Requirement {
    pub lhs: Expr,
    /// `true` for `>`, `false` for `<`.
    pub greater: bool,
    pub rhs: Expr,
}

impl Requirement {
    /// The requirement as written, for the refusal message.
    pub fn text(&self) -> String {
        format!(
            "{} {} {}",
            self.lhs,
            if self.greater { ">" } else { "<" },
            self.rhs
        )
    }
}

/// One side of a transformation: definitions of the other side's
/// coordinates (`z = 1/(r*u_theta);`), lets, and domain requirements.
#[derive(Debug, Clone, Default)]
pub struct MapSide {
    pub definitions: Vec<(Name, Expr)>,
    pub lets: Vec<(Name, Expr)>,
    pub requires: Vec<Requirement>,
}

/// `transformation of polar_veubeke in crate::polar::polar_veubeke { ... }`.
#[derive(Debug, Clone)]
pub struct Transformation {
    pub keyword: Loc,
    /// The source model's registered name.
    pub source_name: Name,
    /// The module that declares the source (`in PATH`), when not in scope.
    pub path: Option<proc_macro2::TokenStream>,
    /// The source model, handed over by its `<name>_source!` macro.
    pub source: Option<Box<ModelSpec>>,
    /// `independent phi = c*ln(mu);`: the new independent variable in the old variables.
    pub independent: Option<(Name, Expr)>,
    /// `param xi = 1;`: source parameters fixed by the transformation.
    pub fixed: Vec<(Name, Expr)>,
    /// `state z -> lam_z, ...;`: the new states and their costates.
    pub states: Vec<(Name, Option<Name>)>,
    /// The new coordinates in the old variables.
    pub forward: MapSide,
    /// `inverse { ... }`: the old coordinates in the new variables.
    pub inverse: Option<(Loc, MapSide)>,
}

/// A whole model as parsed.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// Doc-comment lines (without the leading `///`), emitted on the type.
    pub doc: Vec<String>,
    /// The Rust type to generate.
    pub type_name: Ident,
    /// The registered model name (`polar_mass`).
    pub name: String,
    pub name_loc: Loc,
    pub decls: Vec<Decl>,
    /// Where to report "missing X" errors (the `model` line).
    pub header_loc: Loc,
}
