//! Constant sub-expressions that cannot be evaluated: `x/0`, `ln(0)`,
//! `sqrt(-1)`, `(-1)^0.5`, `exp(1000)`. Each is a compile error at the
//! innermost sub-expression whose value is not a finite number, since every
//! equation derived through it would be NaN or infinite at every point.

use super::builtins::Builtin;
use super::error::ModelError;
use super::spec::{BinOp, Expr};

/// Reports every non-finite constant sub-expression of `e`.
pub(super) fn check_constants(e: &Expr, errors: &mut Vec<ModelError>) {
    let _ = fold(e, errors);
}

/// The value of `e` if it is a finite constant; `None` if it depends on a name
/// or if a non-finite part was already reported.
fn fold(e: &Expr, errors: &mut Vec<ModelError>) -> Option<f64> {
    match e {
        Expr::Number { value, .. } => Some(*value),
        Expr::Name(_) => None,
        Expr::Neg { arg, .. } => fold(arg, errors).map(|v| -v),
        Expr::Binary { op, lhs, rhs, .. } => {
            let a = fold(lhs, errors);
            let b = fold(rhs, errors);
            if *op == BinOp::Div && b == Some(0.0) {
                errors.push(ModelError::new(
                    e.loc(),
                    format!("`{e}` divides by zero: the denominator is the constant 0"),
                ));
                return None;
            }
            let (a, b) = (a?, b?);
            let v = match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                BinOp::Pow => a.powf(b),
            };
            finite(e, v, errors, || match op {
                BinOp::Pow if a < 0.0 && b.fract() != 0.0 => {
                    "a negative number to a non-integer power has no real value".into()
                }
                BinOp::Pow if a == 0.0 && b < 0.0 => "zero to a negative power is infinite".into(),
                _ => "the result overflows an f64".into(),
            })
        }
        Expr::Call { func, args, .. } => {
            let values: Vec<Option<f64>> = args.iter().map(|a| fold(a, errors)).collect();
            let builtin = Builtin::lookup(&func.text)?;
            if builtin.result() != super::spec::Shape::Scalar
                || builtin.args().len() != values.len()
                || builtin
                    .args()
                    .iter()
                    .any(|s| *s != super::spec::Shape::Scalar)
            {
                return None;
            }
            let x: Vec<f64> = values.into_iter().collect::<Option<_>>()?;
            let v = match builtin {
                Builtin::Sqrt => x[0].sqrt(),
                Builtin::Exp => x[0].exp(),
                Builtin::Ln => x[0].ln(),
                Builtin::Sin => x[0].sin(),
                Builtin::Cos => x[0].cos(),
                Builtin::Tan => x[0].tan(),
                Builtin::Asin => x[0].asin(),
                Builtin::Acos => x[0].acos(),
                Builtin::Atan => x[0].atan(),
                Builtin::Atan2 => x[0].atan2(x[1]),
                Builtin::Sinh => x[0].sinh(),
                Builtin::Cosh => x[0].cosh(),
                Builtin::Tanh => x[0].tanh(),
                Builtin::Abs => x[0].abs(),
                Builtin::Sign => x[0].signum(),
                Builtin::Min => x[0].min(x[1]),
                Builtin::Max => x[0].max(x[1]),
                Builtin::Dot | Builtin::Cross | Builtin::Norm | Builtin::Unit => return None,
            };
            finite(e, v, errors, || match builtin {
                Builtin::Sqrt => "the square root of a negative number has no real value".into(),
                Builtin::Ln if x[0] == 0.0 => "the logarithm of zero is minus infinity".into(),
                Builtin::Ln => "the logarithm of a negative number has no real value".into(),
                Builtin::Asin | Builtin::Acos => {
                    format!("`{}` is defined on -1..1 only", builtin.name())
                }
                _ => "the result overflows an f64".into(),
            })
        }
        Expr::Vector { items, .. } => {
            for item in items {
                let _ = fold(item, errors);
            }
            None
        }
        Expr::Index { base, .. } => {
            let _ = fold(base, errors);
            None
        }
    }
}

fn finite(
    e: &Expr,
    v: f64,
    errors: &mut Vec<ModelError>,
    why: impl FnOnce() -> String,
) -> Option<f64> {
    if v.is_finite() {
        return Some(v);
    }
    errors.push(ModelError::new(
        e.loc(),
        format!("the constant `{e}` is {v}, not a finite number: {}", why()),
    ));
    None
}
