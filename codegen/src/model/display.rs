//! An expression written back as DSL text (fully parenthesised where needed),
//! for error messages and the audit's "as declared" section.

use super::spec::{BinOp, Expr};

impl std::fmt::Display for Expr {
    /// The expression as it reads in the DSL (fully parenthesised where needed),
    /// for error messages and the audit.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fn prec(e: &Expr) -> u8 {
            match e {
                Expr::Binary {
                    op: BinOp::Add | BinOp::Sub,
                    ..
                } => 1,
                Expr::Binary {
                    op: BinOp::Mul | BinOp::Div,
                    ..
                } => 2,
                Expr::Neg { .. } => 3,
                Expr::Binary { op: BinOp::Pow, .. } => 4,
                _ => 5,
            }
        }
        fn wrap(f: &mut std::fmt::Formatter<'_>, e: &Expr, min: u8) -> std::fmt::Result {
            if prec(e) < min {
                write!(f, "({e})")
            } else {
                write!(f, "{e}")
            }
        }
        match self {
            Expr::Number { value, integer, .. } => {
                if *integer {
                    write!(f, "{value}")
                } else {
                    write!(f, "{value:?}")
                }
            }
            Expr::Name(n) => f.write_str(&n.text),
            Expr::Neg { arg, .. } => {
                f.write_str("-")?;
                wrap(f, arg, 4)
            }
            Expr::Binary { op, lhs, rhs, .. } => {
                let p = prec(self);
                let (l, r) = if *op == BinOp::Pow {
                    (p + 1, p)
                } else {
                    (p, p + 1)
                };
                wrap(f, lhs, l)?;
                if *op == BinOp::Pow {
                    f.write_str("^")?;
                } else {
                    write!(f, " {} ", op.symbol())?;
                }
                wrap(f, rhs, r)
            }
            Expr::Call { func, args, .. } => {
                write!(f, "{}(", func.text)?;
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{a}")?;
                }
                f.write_str(")")
            }
            Expr::Index { base, index, .. } => {
                wrap(f, base, 5)?;
                write!(f, "[{index}]")
            }
            Expr::Vector { items, .. } => {
                f.write_str("[")?;
                for (i, a) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{a}")?;
                }
                f.write_str("]")
            }
        }
    }
}
