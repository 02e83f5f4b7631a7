//! Semantic checks of a [`ModelSpec`]: declarations, names, shapes, cycles and
//! constant sample ranges. Everything a model author can get wrong is reported
//! here, at the offending token, with a sentence saying how to fix it; what
//! comes after (lowering, derivation, emission) may assume a checked model.

use std::collections::HashMap;

use super::builtins::{self, Builtin};
use super::error::{suggest, ModelError};
use super::spec::{BinOp, Decl, Expr, FunctionKind, Loc, ModelSpec, Name, Shape};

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
    fn describe(self) -> &'static str {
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

/// A state with its costate.
#[derive(Debug, Clone)]
pub struct StateDecl {
    pub name: Name,
    pub costate: Name,
    pub shape: Shape,
}

/// A `let` or a control law.
#[derive(Debug, Clone)]
pub struct Definition<'a> {
    pub name: Name,
    pub value: &'a Expr,
    pub shape: Shape,
}

/// A boundary or switching function.
#[derive(Debug, Clone)]
pub struct FunctionDecl<'a> {
    pub kind: FunctionKind,
    pub name: Name,
    pub value: &'a Expr,
}

/// A model whose names, shapes and dependencies are known to be consistent.
#[derive(Debug)]
pub struct Checked<'a> {
    pub spec: &'a ModelSpec,
    pub independent: Name,
    /// Parameters constant along an arc, in declaration order.
    pub params: Vec<(Name, Shape)>,
    /// Time-dependent inputs, in declaration order (after the constants in `p`).
    pub inputs: Vec<(Name, Shape)>,
    pub states: Vec<StateDecl>,
    pub lets: Vec<Definition<'a>>,
    pub controls: Vec<Definition<'a>>,
    /// Control indices, each after every control its law depends on.
    pub control_order: Vec<usize>,
    pub hamiltonian: &'a Expr,
    pub functions: Vec<FunctionDecl<'a>>,
    /// Sample ranges given by the author, by name.
    pub samples: HashMap<String, (f64, f64)>,
    pub names: HashMap<String, Entity>,
}

/// A control as declared: name, optional shape annotation, law.
type ControlDecl<'a> = (Name, Option<(Shape, Loc)>, &'a Expr);

/// Marker: the error has been pushed to the error list already.
#[derive(Clone, Copy)]
struct Reported;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Progress {
    Todo,
    Visiting,
    Done(Shape),
    Failed,
}

/// Check a specification. All errors found are returned, not just the first.
pub fn check(spec: &ModelSpec) -> Result<Checked<'_>, Vec<ModelError>> {
    let mut errors = Vec::new();
    let mut names: HashMap<String, Entity> = HashMap::new();
    let mut independent: Option<(Name, Loc)> = None;
    let mut params = Vec::new();
    let mut inputs = Vec::new();
    let mut states = Vec::new();
    let mut lets: Vec<(Name, &Expr)> = Vec::new();
    let mut controls: Vec<ControlDecl> = Vec::new();
    let mut hamiltonian: Option<(Loc, &Expr)> = None;
    let mut functions = Vec::new();
    let mut sample_decls = Vec::new();
    // Lets and controls in declaration order, so errors come in source order.
    let mut definitions = Vec::new();

    for decl in &spec.decls {
        match decl {
            Decl::Independent { name, keyword } => {
                if let Some((_, first)) = &independent {
                    errors.push(
                        ModelError::new(*keyword, "the independent variable is declared twice; a model has exactly one `independent` line")
                            .note(*first, "first declared here"),
                    );
                    continue;
                }
                independent = Some((name.clone(), *keyword));
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Independent,
                    Shape::Scalar,
                    0,
                );
            }
            Decl::Param { name, shape } => {
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Param,
                    *shape,
                    params.len(),
                );
                params.push((name.clone(), *shape));
            }
            Decl::Input { name, shape } => {
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Input,
                    *shape,
                    inputs.len(),
                );
                inputs.push((name.clone(), *shape));
            }
            Decl::State {
                name,
                costate,
                shape,
            } => {
                let Some(costate) = costate else {
                    // Declared anyway, so that its uses do not add "cannot find" errors.
                    declare(
                        &mut names,
                        &mut errors,
                        name,
                        Role::State,
                        *shape,
                        states.len(),
                    );
                    errors.push(ModelError::new(
                        name.loc,
                        format!(
                            "state `{0}` has no costate: every state is paired with its costate, write `state {0} -> lam_{0};`",
                            name.text
                        ),
                    ));
                    continue;
                };
                if costate.text == name.text {
                    declare(
                        &mut names,
                        &mut errors,
                        name,
                        Role::State,
                        *shape,
                        states.len(),
                    );
                    errors.push(ModelError::new(
                        costate.loc,
                        format!(
                            "the costate of `{0}` needs a name of its own, for example `state {0} -> lam_{0};`",
                            name.text
                        ),
                    ));
                    continue;
                }
                let index = states.len();
                declare(&mut names, &mut errors, name, Role::State, *shape, index);
                declare(
                    &mut names,
                    &mut errors,
                    costate,
                    Role::Costate,
                    *shape,
                    index,
                );
                states.push(StateDecl {
                    name: name.clone(),
                    costate: costate.clone(),
                    shape: *shape,
                });
            }
            Decl::Let { name, value } => {
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Let,
                    Shape::Scalar,
                    lets.len(),
                );
                definitions.push((Role::Let, lets.len()));
                lets.push((name.clone(), value));
            }
            Decl::Control { name, shape, value } => {
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Control,
                    Shape::Scalar,
                    controls.len(),
                );
                definitions.push((Role::Control, controls.len()));
                controls.push((name.clone(), *shape, value));
            }
            Decl::Hamiltonian { keyword, value } => {
                if let Some((first, _)) = &hamiltonian {
                    errors.push(
                        ModelError::new(*keyword, "the Hamiltonian is defined twice; a model has exactly one `hamiltonian = ...;`")
                            .note(*first, "first defined here"),
                    );
                    continue;
                }
                hamiltonian = Some((*keyword, value));
            }
            Decl::Function { kind, name, value } => {
                declare(
                    &mut names,
                    &mut errors,
                    name,
                    Role::Function,
                    Shape::Scalar,
                    functions.len(),
                );
                functions.push(FunctionDecl {
                    kind: *kind,
                    name: name.clone(),
                    value,
                });
            }
            Decl::Sample(s) => sample_decls.push(s),
        }
    }

    let Some((independent, _)) = independent else {
        errors.push(ModelError::new(
            spec.header_loc,
            format!(
                "model `{}` has no independent variable: add `independent t;` (or the name the paper uses, such as `phi`)",
                spec.type_name
            ),
        ));
        return Err(errors);
    };
    if states.is_empty() && errors.is_empty() {
        errors.push(ModelError::new(
            spec.header_loc,
            format!(
                "model `{}` has no states: declare them with `state r -> lam_r;`",
                spec.type_name
            ),
        ));
    }
    let Some((_, hamiltonian)) = hamiltonian else {
        errors.push(ModelError::new(
            spec.header_loc,
            format!(
                "model `{}` has no Hamiltonian: add `hamiltonian = ...;` written in the states, costates, parameters and controls",
                spec.type_name
            ),
        ));
        return Err(errors);
    };

    // Shapes of lets and controls, found on demand so that definitions may come
    // in any order; the depth-first walk doubles as the cycle check.
    let mut checker = ShapeChecker {
        names: &mut names,
        lets: &lets,
        controls: &controls,
        let_progress: vec![Progress::Todo; lets.len()],
        control_progress: vec![Progress::Todo; controls.len()],
        stack: Vec::new(),
        control_order: Vec::new(),
        errors: &mut errors,
    };
    for &(role, i) in &definitions {
        let _ = checker.definition(role, i);
    }
    checker.stack.clear();
    if let Ok(shape) = checker.infer(hamiltonian) {
        if shape != Shape::Scalar {
            checker.errors.push(ModelError::new(
                hamiltonian.loc(),
                "the Hamiltonian must be a scalar, but this expression is a 3-vector: pair each vector costate with its rate using `dot(lambda, ...)`",
            ));
        }
    }
    for f in &functions {
        if let Ok(shape) = checker.infer(f.value) {
            if shape != Shape::Scalar {
                checker.errors.push(ModelError::new(
                    f.value.loc(),
                    format!(
                        "{} function `{}` must be a scalar, but this expression is a 3-vector: declare one function per component (`{}[0]`, ...) or use `norm`/`dot`",
                        match f.kind {
                            FunctionKind::Boundary => "boundary",
                            FunctionKind::Switching => "switching",
                        },
                        f.name.text,
                        f.name.text
                    ),
                ));
            }
        }
    }
    let control_order = std::mem::take(&mut checker.control_order);
    let let_shapes: Vec<Shape> = checker.let_progress.iter().map(|p| shape_of(*p)).collect();
    let control_shapes: Vec<Shape> = checker
        .control_progress
        .iter()
        .map(|p| shape_of(*p))
        .collect();

    let mut samples = HashMap::new();
    for s in sample_decls {
        let Some(entity) = names.get(&s.name.text) else {
            errors.push(undeclared(&s.name, &names));
            continue;
        };
        if matches!(entity.role, Role::Let | Role::Control | Role::Function) {
            errors.push(ModelError::new(
                s.name.loc,
                format!(
                    "`{}` is {}, which is computed, not sampled: sample ranges are for states, costates, parameters, inputs and the independent variable",
                    s.name.text,
                    entity.role.describe()
                ),
            ));
            continue;
        }
        let low = constant(&s.low, &names);
        let high = constant(&s.high, &names);
        match (low, high) {
            (Ok(low), Ok(high)) => {
                if !(low.is_finite() && high.is_finite() && low < high) {
                    errors.push(ModelError::new(
                        s.low.loc().to(s.high.loc()),
                        format!(
                            "the sample range of `{}` is empty or not finite ({low}..{high}): write `low..high` with low < high",
                            s.name.text
                        ),
                    ));
                } else if samples.insert(s.name.text.clone(), (low, high)).is_some() {
                    errors.push(ModelError::new(
                        s.name.loc,
                        format!("`{}` has two sample ranges; keep one", s.name.text),
                    ));
                }
            }
            (low, high) => errors.extend(low.err().into_iter().chain(high.err())),
        }
    }

    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(Checked {
        spec,
        independent,
        params,
        inputs,
        states,
        lets: lets
            .iter()
            .zip(let_shapes)
            .map(|((name, value), shape)| Definition {
                name: name.clone(),
                value,
                shape,
            })
            .collect(),
        controls: controls
            .iter()
            .zip(control_shapes)
            .map(|((name, _, value), shape)| Definition {
                name: name.clone(),
                value,
                shape,
            })
            .collect(),
        control_order,
        hamiltonian,
        functions,
        samples,
        names,
    })
}

fn declare(
    names: &mut HashMap<String, Entity>,
    errors: &mut Vec<ModelError>,
    name: &Name,
    role: Role,
    shape: Shape,
    index: usize,
) {
    if let Some(prev) = names.get(&name.text) {
        errors.push(duplicate(name, role, prev));
        return;
    }
    names.insert(
        name.text.clone(),
        Entity {
            role,
            shape,
            loc: name.loc,
            index,
        },
    );
}

fn shape_of(p: Progress) -> Shape {
    match p {
        Progress::Done(s) => s,
        _ => Shape::Scalar,
    }
}

fn duplicate(name: &Name, role: Role, prev: &Entity) -> ModelError {
    let message = match (role, prev.role) {
        (Role::State, Role::Costate) => format!(
            "`{}` is already a costate, so it cannot also be a state: a name is either a state or the costate of one; rename the state",
            name.text
        ),
        (Role::Costate, Role::State) => format!(
            "`{}` is already a state, so it cannot also be a costate: give the costate its own name (the papers use `lam_{}`, `mu`, `lambda`, `sigma`)",
            name.text, name.text
        ),
        _ => format!(
            "`{}` is declared twice (it is already {}); every name in a model must be unique, rename one of them",
            name.text,
            prev.role.describe()
        ),
    };
    ModelError::new(name.loc, message)
        .note(prev.loc, format!("`{}` first declared here", name.text))
}

fn undeclared(name: &Name, names: &HashMap<String, Entity>) -> ModelError {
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

/// Value of a constant expression (numbers and arithmetic only).
fn constant(e: &Expr, names: &HashMap<String, Entity>) -> Result<f64, ModelError> {
    Ok(match e {
        Expr::Number { value, .. } => *value,
        Expr::Neg { arg, .. } => -constant(arg, names)?,
        Expr::Binary { op, lhs, rhs, .. } => {
            let (a, b) = (constant(lhs, names)?, constant(rhs, names)?);
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                BinOp::Pow => a.powf(b),
            }
        }
        Expr::Name(n) => {
            let why = match names.get(&n.text).map(|e| e.role) {
                Some(Role::Input) => format!(
                    "`{}` is a time-dependent input, so it has no value when the model is compiled",
                    n.text
                ),
                Some(role) => format!("`{}` is {}, not a number", n.text, role.describe()),
                None => format!("`{}` is not a number", n.text),
            };
            return Err(ModelError::new(
                n.loc,
                format!("{why}: a sample range needs constant numbers, for example `0.5..1.5`"),
            ));
        }
        other => {
            return Err(ModelError::new(
                other.loc(),
                "a sample range needs constant numbers (literals and + - * / ^), for example `0.5..1.5`",
            ))
        }
    })
}

struct ShapeChecker<'s, 'a> {
    names: &'s mut HashMap<String, Entity>,
    lets: &'s [(Name, &'a Expr)],
    controls: &'s [ControlDecl<'a>],
    let_progress: Vec<Progress>,
    control_progress: Vec<Progress>,
    /// The definitions being checked, outermost first (for cycle messages).
    stack: Vec<String>,
    control_order: Vec<usize>,
    errors: &'s mut Vec<ModelError>,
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
    fn definition(&mut self, role: Role, i: usize) -> Result<Shape, Reported> {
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

    fn infer(&mut self, e: &Expr) -> Result<Shape, Reported> {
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
