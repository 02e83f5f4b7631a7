//! The scalar constructors. Each one simplifies locally (see [`crate::simplify`])
//! and then interns the node, so the graph never holds `x + 0` or `--x`.

use crate::ir::{ExprId, Func, Graph, Op2};

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $f:ident),* $(,)?) => {
        $( $(#[$doc])* pub fn $name(&mut self, a: ExprId) -> ExprId { self.make_call(Func::$f, a) } )*
    };
}

impl Graph {
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Add, a, b)
    }
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Sub, a, b)
    }
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Mul, a, b)
    }
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Div, a, b)
    }
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        self.make_neg(a)
    }
    /// Integer power `a^n`.
    pub fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        self.make_powi(a, n)
    }
    /// Real power `a^b`; an integer constant `b` gives [`Graph::powi`].
    pub fn powf(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Powf, a, b)
    }
    /// `atan2(y, x)`, the angle of the point `(x, y)`.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        self.make_bin(Op2::Atan2, y, x)
    }
    pub fn min(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Min, a, b)
    }
    pub fn max(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(Op2::Max, a, b)
    }
    /// Sum of all terms (`0` for none).
    pub fn sum(&mut self, terms: &[ExprId]) -> ExprId {
        let zero = self.constant(0.0);
        terms.iter().fold(zero, |acc, &t| self.add(acc, t))
    }
    /// Applies a unary function by its enum value.
    pub fn call(&mut self, f: Func, a: ExprId) -> ExprId {
        self.make_call(f, a)
    }
    unary! {
        sqrt => Sqrt, exp => Exp, ln => Ln, sin => Sin, cos => Cos, tan => Tan,
        asin => Asin, acos => Acos, atan => Atan, sinh => Sinh, cosh => Cosh, tanh => Tanh,
        abs => Abs,
        /// `f64::signum` semantics: `sign(+0.0) = 1`.
        sign => Sign,
    }
}

impl Graph {
    /// Applies a binary operation by its enum value.
    pub fn bin(&mut self, op: Op2, a: ExprId, b: ExprId) -> ExprId {
        self.make_bin(op, a, b)
    }
}
