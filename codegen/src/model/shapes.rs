//! Shapes of expressions, found on demand so that definitions may come in any
//! order; the depth-first walk over lets and controls doubles as the cycle check.

use std::collections::HashMap;

use super::builtins::{self, Builtin};
use super::error::{suggest, ModelError};
use super::names::{undeclared, Entity, Role};
use super::spec::{BinOp, Expr, Loc, Name, Shape};

/// A control as declared: name, optional shape annotation, law.
pub(super) type ControlDecl<'a> = (Name, Option<(Shape, Loc)>, &'a Expr);

/// Marker: the error has been pushed to the error list already.
#[derive(Clone, Copy)]
pub(super) struct Reported;

#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Progress {
    Todo,
    Visiting,
    Done(Shape),
    Failed,
}

pub(super) struct ShapeChecker<'s, 'a> {
    pub(super) names: &'s mut HashMap<String, Entity>,
    pub(super) lets: &'s [(Name, &'a Expr)],
    pub(super) controls: &'s [ControlDecl<'a>],
    pub(super) let_progress: Vec<Progress>,
    pub(super) control_progress: Vec<Progress>,
    /// The definitions being checked, outermost first (for cycle messages).
    pub(super) stack: Vec<String>,
    pub(super) control_order: Vec<usize>,
    pub(super) errors: &'s mut Vec<ModelError>,
}

impl ShapeChecker<'_, '_> {
    fn fail(&mut self, e: ModelError) -> Reported {
        self.errors.push(e);
        Reported
    }

    fn progress(&mut self, role: Role, i: usize) -> &mut Progress {
        if role == Role::Let {
            &mut self.let_progress[i]
        } else {
            &mut self.control_progress[i]
        }
    }

    /// Shape of let or control `i`, checking its definition on first use.
    pub(super) fn definition(&mut self, role: Role, i: usize) -> Result<Shape, Reported> {
        match *self.progress(role, i) {
            Progress::Done(s) => return Ok(s),
            Progress::Failed | Progress::Visiting => return Err(Reported),
            Progress::Todo => {}
        }
        *self.progress(role, i) = Progress::Visiting;
        let (name, value) = if role == Role::Let {
            (self.lets[i].0.clone(), self.lets[i].1)
        } else {
            (self.controls[i].0.clone(), self.controls[i].2)
        };
        self.stack.push(name.text.clone());
        let mut result = self.infer(value);
        self.stack.pop();
        if role == Role::Control {
            if let (Ok(shape), Some((declared, loc))) = (result, self.controls[i].1) {
                if shape != declared {
                    result = Err(self.fail(ModelError::new(
                        loc,
                        format!(
                            "control `{}` is declared {} but its law is {}: change the annotation or the law",
                            name.text,
                            declared.article(),
                            shape.article()
                        ),
                    )));
                }
            }
        }
        *self.progress(role, i) = match result {
            Ok(s) => Progress::Done(s),
            Err(_) => Progress::Failed,
        };
        if let Ok(s) = result {
            if let Some(e) = self.names.get_mut(&name.text) {
                e.shape = s;
            }
            if role == Role::Control {
                self.control_order.push(i);
            }
        }
        result
    }

    pub(super) fn infer(&mut self, e: &Expr) -> Result<Shape, Reported> {
        match e {
            Expr::Number { .. } => Ok(Shape::Scalar),
            Expr::Name(n) => self.name(n),
            Expr::Neg { arg, .. } => self.infer(arg),
            Expr::Binary {
                op,
                lhs,
                rhs,
                op_loc,
            } => {
                let a = self.infer(lhs);
                let b = self.infer(rhs);
                let (a, b) = (a?, b?);
                self.binary(*op, a, b, lhs, rhs, *op_loc)
            }
            Expr::Call { func, args, loc } => {
                let Some(f) = Builtin::lookup(&func.text) else {
                    let mut message = format!("unknown function `{}`", func.text);
                    let hint = match func.text.as_str() {
                        "log" => Some("ln"),
                        "pow" | "powi" | "powf" => Some("^"),
                        "length" | "mag" | "magnitude" => Some("norm"),
                        "normalize" | "hat" => Some("unit"),
                        "sgn" | "signum" => Some("sign"),
                        "arctan2" => Some("atan2"),
                        other => suggest(other, builtins::ALL.iter().map(|(n, _)| *n)),
                    };
                    if let Some(h) = hint {
                        message.push_str(&format!("; did you mean `{h}`?"));
                    }
                    message.push_str(&format!(" The functions are: {}", builtins::names()));
                    return Err(self.fail(ModelError::new(func.loc, message)));
                };
                let expected = f.args();
                if args.len() != expected.len() {
                    return Err(self.fail(ModelError::new(
                        *loc,
                        format!(
                            "`{}` takes {} argument{} (`{}`), but {} {} given",
                            func.text,
                            expected.len(),
                            if expected.len() == 1 { "" } else { "s" },
                            f.signature(),
                            args.len(),
                            if args.len() == 1 { "was" } else { "were" }
                        ),
                    )));
                }
                let mut ok = true;
                for (arg, want) in args.iter().zip(expected) {
                    match self.infer(arg) {
                        Ok(got) if got != *want => {
                            self.errors.push(ModelError::new(
                                arg.loc(),
                                format!(
                                    "`{}` takes {}, but `{arg}` is {}{}",
                                    func.text,
                                    if expected.len() == 1 {
                                        want.article().to_string()
                                    } else {
                                        format!("{}s", want.article().trim_start_matches("a "))
                                    },
                                    got.article(),
                                    f.shape_hint(got)
                                ),
                            ));
                            ok = false;
                        }
                        Ok(_) => {}
                        Err(_) => ok = false,
                    }
                }
                if ok {
                    Ok(f.result())
                } else {
                    Err(Reported)
                }
            }
            Expr::Index {
                base,
                index,
                index_loc,
                ..
            } => {
                let shape = self.infer(base)?;
                if shape != Shape::Vector3 {
                    return Err(self.fail(ModelError::new(
                        base.loc(),
                        format!("`{base}` is a scalar, so it has no components: only 3-vectors can be indexed"),
                    )));
                }
                if *index > 2 {
                    return Err(self.fail(ModelError::new(
                        *index_loc,
                        format!("component index {index} is out of range: a 3-vector has components 0, 1 and 2"),
                    )));
                }
                Ok(Shape::Scalar)
            }
            Expr::Vector { items, loc } => {
                if items.len() != 3 {
                    return Err(self.fail(ModelError::new(
                        *loc,
                        format!(
                            "a vector literal needs exactly 3 components, but this one has {}",
                            items.len()
                        ),
                    )));
                }
                let mut ok = true;
                for item in items {
                    match self.infer(item) {
                        Ok(Shape::Scalar) => {}
                        Ok(Shape::Vector3) => {
                            self.errors.push(ModelError::new(
                                item.loc(),
                                format!("the components of a vector literal must be scalars, but `{item}` is a 3-vector"),
                            ));
                            ok = false;
                        }
                        Err(_) => ok = false,
                    }
                }
                if ok {
                    Ok(Shape::Vector3)
                } else {
                    Err(Reported)
                }
            }
        }
    }

    fn name(&mut self, n: &Name) -> Result<Shape, Reported> {
        let Some(entity) = self.names.get(&n.text).cloned() else {
            let e = undeclared(n, self.names);
            return Err(self.fail(e));
        };
        match entity.role {
            Role::Let | Role::Control => {
                let progress = if entity.role == Role::Let {
                    self.let_progress[entity.index]
                } else {
                    self.control_progress[entity.index]
                };
                if progress == Progress::Visiting {
                    let start = self.stack.iter().position(|s| *s == n.text).unwrap_or(0);
                    let mut path: Vec<&str> = self.stack[start..].iter().map(String::as_str).collect();
                    path.push(&n.text);
                    let first = path[0].to_string();
                    let kind = match self.names.get(&first).map(|e| e.role) {
                        Some(Role::Control) => "control law",
                        _ => "`let` definition",
                    };
                    return Err(self.fail(ModelError::new(
                        n.loc,
                        format!(
                            "the {kind} of `{first}` depends on itself ({}): write it in terms of states, costates, parameters and inputs only",
                            path.join(" -> ")
                        ),
                    )));
                }
                self.definition(entity.role, entity.index)
            }
            Role::Function => Err(self.fail(ModelError::new(
                n.loc,
                format!(
                    "`{}` is a boundary or switching function, which expressions cannot use: move its expression into a `let` and use that",
                    n.text
                ),
            ))),
            _ => Ok(entity.shape),
        }
    }

    fn binary(
        &mut self,
        op: BinOp,
        a: Shape,
        b: Shape,
        lhs: &Expr,
        rhs: &Expr,
        op_loc: Loc,
    ) -> Result<Shape, Reported> {
        use Shape::{Scalar as S, Vector3 as V};
        let message = match (op, a, b) {
            (BinOp::Add | BinOp::Sub, S, S) | (BinOp::Mul | BinOp::Div | BinOp::Pow, S, S) => return Ok(S),
            (BinOp::Add | BinOp::Sub, V, V) | (BinOp::Mul, S, V) | (BinOp::Mul, V, S) | (BinOp::Div, V, S) => return Ok(V),
            (BinOp::Add | BinOp::Sub, _, _) => format!(
                "cannot {} {} and {} (`{lhs}` {} `{rhs}`): both sides of `{}` must have the same shape; take a component (`v[0]`) or `norm(v)` of the vector side",
                if op == BinOp::Add { "add" } else { "subtract" },
                a.article(),
                b.article(),
                op.symbol(),
                op.symbol()
            ),
            (BinOp::Mul, V, V) => format!(
                "cannot multiply two 3-vectors with `*`: write `dot({lhs}, {rhs})` for the scalar product or `cross({lhs}, {rhs})` for the vector product"
            ),
            (BinOp::Div, _, V) => format!("cannot divide by the 3-vector `{rhs}`: divide by a scalar such as `norm({rhs})`"),
            (BinOp::Pow, V, _) => format!(
                "`^` needs a scalar base, but `{lhs}` is a 3-vector: for its squared length write `dot({lhs}, {lhs})`, for its length `norm({lhs})`"
            ),
            (BinOp::Pow, _, _) => format!("the exponent `{rhs}` must be a scalar, but it is a 3-vector"),
        };
        Err(self.fail(ModelError::new(op_loc, message)))
    }
}
