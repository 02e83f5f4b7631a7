//! The one traversal behind every printer: statements of a [`Program`], each
//! an expression tree of inlined single-use nodes over temporaries, leaves and
//! operators, spelled by a [`Style`] that only decides syntax and parentheses.

use crate::cse::Program;
use crate::ir::{ExprId, Func, Node, Op2, Sym};

/// Binding strength of a rendered piece, loosest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Prec {
    Sum,
    Product,
    Unary,
    Power,
    Atom,
}

/// A rendered operand: its text, how tightly it binds, and its value if it is
/// a constant (so that a style can pick a mixed scalar-constant operation).
pub(crate) struct Piece<T> {
    pub out: T,
    pub prec: Prec,
    pub konst: Option<f64>,
}

impl<T> Piece<T> {
    pub fn new(out: T, prec: Prec) -> Self {
        Piece {
            out,
            prec,
            konst: None,
        }
    }
}

/// The syntax of one output language.
pub(crate) trait Style {
    type Out;
    fn constant(&self, c: f64) -> Piece<Self::Out>;
    fn sym(&self, s: Sym) -> Piece<Self::Out>;
    fn temp(&self, k: usize) -> Piece<Self::Out>;
    fn neg(&self, a: Piece<Self::Out>) -> Piece<Self::Out>;
    fn powi(&self, a: Piece<Self::Out>, n: i32) -> Piece<Self::Out>;
    fn call(&self, f: Func, a: Piece<Self::Out>) -> Piece<Self::Out>;
    fn bin(&self, op: Op2, a: Piece<Self::Out>, b: Piece<Self::Out>) -> Piece<Self::Out>;
}

impl Program {
    /// Renders local node `e`; temporaries other than `top` are referenced by name.
    pub(crate) fn render<S: Style>(&self, s: &S, e: ExprId, top: bool) -> Piece<S::Out> {
        if let (Some(k), false) = (self.temp[e.index()], top) {
            return s.temp(k);
        }
        match self.nodes[e.index()] {
            Node::Const(c) => Piece {
                konst: Some(c),
                ..s.constant(c)
            },
            Node::Sym(sym) => s.sym(sym),
            Node::Neg(a) => s.neg(self.render(s, a, false)),
            Node::Powi(a, n) => s.powi(self.render(s, a, false), n),
            Node::Call(f, a) => s.call(f, self.render(s, a, false)),
            Node::Bin(op, a, b) => s.bin(op, self.render(s, a, false), self.render(s, b, false)),
        }
    }

    /// Every temporary's definition in order, then every output's value.
    pub(crate) fn statements<S: Style>(&self, s: &S) -> Statements<S::Out> {
        Statements {
            temps: self
                .temps()
                .map(|(k, e)| (k, self.render(s, e, true).out))
                .collect(),
            outputs: self
                .outputs
                .iter()
                .map(|&e| self.render(s, e, false).out)
                .collect(),
        }
    }
}

/// A rendered program: `(temporary number, definition)` in order, then the outputs.
pub(crate) struct Statements<T> {
    pub temps: Vec<(usize, T)>,
    pub outputs: Vec<T>,
}
