//! Semantic checks of a [`ModelSpec`]: declarations, names, shapes, cycles and
//! constant sample ranges. Everything a model author can get wrong is reported
//! here, at the offending token, with a sentence saying how to fix it; what
//! comes after (lowering, derivation, emission) may assume a checked model.

use std::collections::HashMap;

use super::constants::check_constants;
use super::error::ModelError;
use super::names::{undeclared, Entity, Role};
use super::shapes::{ControlDecl, Progress, ShapeChecker};
use super::spec::{BinOp, Decl, Expr, FunctionKind, Loc, ModelSpec, Name, Shape};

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

/// Check a specification. All errors found are returned, not just the first.
pub fn validate(spec: &ModelSpec) -> Result<Checked<'_>, Vec<ModelError>> {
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
            // Only the macro reads it (it emits the source macro).
            Decl::ExportSource { .. } => {}
            // Rewritten into an ordinary model by `transform` before checking.
            Decl::Transformation(t) => {
                errors.push(ModelError::new(
                    t.keyword,
                    "a transformation is expanded before this check; this is a bug of the generator",
                ));
            }
            // Rewritten into ordinary declarations by `affine` before checking.
            Decl::AffineControl { name, .. } | Decl::Constraint { name, .. } => {
                errors.push(ModelError::new(
                    name.loc,
                    "bounded controls and state constraints are expanded before this check; this is a bug of the generator",
                ));
            }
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

    for value in lets
        .iter()
        .map(|(_, v)| *v)
        .chain(controls.iter().map(|(_, _, v)| *v))
        .chain(std::iter::once(hamiltonian))
        .chain(functions.iter().map(|f| f.value))
    {
        check_constants(value, &mut errors);
    }
    if errors.is_empty() && !mentions_costate(hamiltonian, &lets, &names) {
        errors.push(ModelError::new(
            hamiltonian.loc(),
            "the Hamiltonian contains no costate, so the state equations `x' = dH/dlam` are all zero: write it as `lam_x*(rate of x) + ...`, each costate times its state's rate (through `let`s if you like)",
        ));
    }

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

/// Whether `h`, with the `let`s it uses expanded (the controls are held
/// fixed, as in the canonical equations), names a costate.
fn mentions_costate(h: &Expr, lets: &[(Name, &Expr)], names: &HashMap<String, Entity>) -> bool {
    let mut seen = std::collections::HashSet::new();
    let mut stack = vec![h];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Number { .. } => {}
            Expr::Name(n) => match names.get(&n.text) {
                Some(entity) if entity.role == Role::Costate => return true,
                Some(entity) if entity.role == Role::Let && seen.insert(entity.index) => {
                    if let Some((_, value)) = lets.get(entity.index) {
                        stack.push(value);
                    }
                }
                _ => {}
            },
            Expr::Neg { arg, .. } => stack.push(arg),
            Expr::Binary { lhs, rhs, .. } => {
                stack.push(rhs);
                stack.push(lhs);
            }
            Expr::Call { args, .. } | Expr::Vector { items: args, .. } => stack.extend(args.iter()),
            Expr::Index { base, .. } => stack.push(base),
        }
    }
    false
}
