//! `costate verify MODEL --against FILE [--points FILE]`: a paper's printed
//! equations, transcribed by a reviewer (format: `costate_codegen::model::transcription`),
//! against the generated model, at sample points.
//!
//! Each `NAME' = ...` is compared with the generated right-hand side of that
//! state or costate (or, for a boundary or switching function, its rate
//! `dt + grad . y'` from the generated gradient; for a control, the fourth-order
//! central difference of the generated law along the flow), `H = ...` with the
//! Hamiltonian (control law substituted), `NAME = ...` with the control law or
//! the function, `dH/dNAME = ...` with a central difference of the generated
//! Hamiltonian; `let` lines only name sub-expressions, `at NAME = ...` sets
//! `NAME` at every point (for equations a paper writes under a condition).
//! An equation whose right-hand side does not check against the model (a
//! misprinted name, a vector in a scalar equation) differs. A
//! control named in a transcribed equation takes the generated law's value
//! unless the transcription defines it with `let`. Points are drawn from the
//! model's `sample` ranges (fixed seed), or read from `--points FILE`: a JSON
//! array of points in the format of `costate eval`.
//!
//! Exit status: 0 when every equation agrees, 1 when one differs, 2 when the
//! file does not parse or names something the model does not have.

use std::collections::HashMap;
use std::fmt::Write;

use costate_codegen::model::lower::Value as Lowered;
use costate_codegen::model::namespace::{lower_expr, Namespace};
use costate_codegen::model::spec::Shape as DslShape;
use costate_codegen::model::transcription::{parse_transcription, Target, MAX_TRANSCRIPTION_BYTES};
use costate_codegen::{ExprId, Graph, SymKind};
use costate_runtime::{Model, Shape};
use serde_json::Value;

use super::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Registered model name (see `costate list`).
    pub model: String,
    /// The transcribed equations (`models/paper/*.txt`); `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    pub against: String,
    /// A JSON array of points in the format of `costate eval` (default: points
    /// drawn from the model's sample ranges).
    #[arg(long, value_name = "FILE")]
    pub points: Option<String>,
}

/// Largest relative difference (to the equation's largest value at the point)
/// counted as agreement: a few thousand roundoffs.
pub const TOLERANCE: f64 = 1e-9;

/// Points drawn from the sample ranges.
pub const SAMPLE_POINTS: usize = 16;

/// The comparison of one transcribed equation.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// `(B1) mu'`
    pub title: String,
    pub line: usize,
    /// Largest relative difference over the points and components.
    pub max_relative_difference: f64,
    /// Components (of a vector equation) that differ somewhere; `[0]` for a scalar.
    pub differing_components: Vec<usize>,
    pub components: usize,
    /// Why an equation that does not check differs (`cannot find ...`).
    pub note: Option<String>,
}

impl Outcome {
    fn invalid(title: String, line: usize, why: String) -> Self {
        Outcome {
            title,
            line,
            max_relative_difference: f64::INFINITY,
            differing_components: vec![0],
            components: 1,
            note: Some(format!("does not check against the model: {why}")),
        }
    }

    pub fn agrees(&self) -> bool {
        self.differing_components.is_empty()
    }
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = super::list::find(&args.model)?;
    let text = super::eval::read_input(&args.against, MAX_TRANSCRIPTION_BYTES as u64)?;
    let points = match &args.points {
        Some(path) => read_points(model, path)?,
        None => sample_points(model, SAMPLE_POINTS),
    };
    let outcomes = verify(model, &text, &points)
        .map_err(|e| CliError::new(format!("{}:{e}", args.against)))?;
    print!("{}", report(model, &args.against, points.len(), &outcomes));
    let differ = outcomes.iter().filter(|o| !o.agrees()).count();
    if differ > 0 {
        return Err(CliError {
            message: format!(
                "{differ} of {} transcribed equations differ from model {}",
                outcomes.len(),
                model.name()
            ),
            code: 1,
        });
    }
    Ok(())
}

/// The printed table: one line per compared equation.
pub fn report(model: &dyn Model, file: &str, points: usize, outcomes: &[Outcome]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "verify {} against {file} at {points} point{} (agree: relative difference <= {TOLERANCE:e})",
        model.name(),
        if points == 1 { "" } else { "s" }
    );
    let width = outcomes.iter().map(|o| o.title.len()).max().unwrap_or(0);
    for o in outcomes {
        let verdict = if o.agrees() { "agree " } else { "DIFFER" };
        let _ = write!(
            out,
            "  {:<width$}  {verdict}  max rel. diff {:.1e}",
            o.title, o.max_relative_difference
        );
        if !o.agrees() && o.components > 1 {
            let list: Vec<String> = o
                .differing_components
                .iter()
                .map(|i| format!("[{i}]"))
                .collect();
            let _ = write!(out, "  components {} differ", list.join(", "));
        }
        let _ = write!(out, "  (line {})", o.line);
        if let Some(note) = &o.note {
            let _ = write!(out, "\n      {note}");
        }
        let _ = writeln!(out);
    }
    let agree = outcomes.iter().filter(|o| o.agrees()).count();
    let _ = writeln!(
        out,
        "{} equations: {agree} agree, {} differ",
        outcomes.len(),
        outcomes.len() - agree
    );
    out
}

/// One point: the independent variable, `y`, `p`.
pub type Point = (f64, Vec<f64>, Vec<f64>);

fn read_points(model: &dyn Model, path: &str) -> Result<Vec<Point>, CliError> {
    let text = super::eval::read_input(path, super::eval::MAX_POINT_BYTES)?;
    let value = super::eval::parse_point(&text).map_err(|e| {
        CliError::new(format!(
            "malformed JSON in {}: {e}",
            super::eval::quoted(path)
        ))
    })?;
    let items = match value {
        Value::Array(items) if !items.is_empty() => items,
        _ => {
            return Err(CliError::new(format!(
                "{}: expected a non-empty JSON array of points in the format of `costate eval`",
                super::eval::quoted(path)
            )))
        }
    };
    items
        .iter()
        .enumerate()
        .map(|(k, p)| {
            super::eval::point_values(model, p)
                .map_err(|e| CliError::new(format!("point {k}: {}", e.message)))
        })
        .collect()
}

/// `n` points drawn uniformly from the model's sample ranges with a fixed seed.
pub fn sample_points(model: &dyn Model, n: usize) -> Vec<Point> {
    let ranges = crate::registry::sample_ranges(model.name()).unwrap_or(&[]);
    let range = |name: &str, default: (f64, f64)| {
        ranges
            .iter()
            .find(|r| r.0 == name)
            .map_or(default, |r| (r.1, r.2))
    };
    // xorshift64*: reproducible without a dependency.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut draw = |(lo, hi): (f64, f64)| lo + (hi - lo) * uniform();
    let mut y_ranges = Vec::new();
    for s in model.states() {
        y_ranges.extend(std::iter::repeat_n(
            range(s.name, (0.5, 1.5)),
            s.shape.len(),
        ));
    }
    for s in model.states() {
        y_ranges.extend(std::iter::repeat_n(
            range(s.costate, (0.5, 1.5)),
            s.shape.len(),
        ));
    }
    let mut p_ranges = Vec::new();
    for q in model.parameters() {
        p_ranges.extend(std::iter::repeat_n(
            range(q.name, (0.5, 1.5)),
            q.shape.len(),
        ));
    }
    let t_range = range(model.independent(), (0.0, 1.0));
    (0..n)
        .map(|_| {
            let t = draw(t_range);
            let y = y_ranges.iter().map(|&r| draw(r)).collect();
            let p = p_ranges.iter().map(|&r| draw(r)).collect();
            (t, y, p)
        })
        .collect()
}

fn dsl_shape(s: Shape) -> DslShape {
    match s {
        Shape::Scalar => DslShape::Scalar,
        Shape::Vector3 => DslShape::Vector3,
    }
}

fn components(v: &Lowered) -> Vec<ExprId> {
    match v {
        Lowered::Scalar(e) => vec![*e],
        Lowered::Vector(v) => v.0.to_vec(),
    }
}

/// Where a scalar of the point lives.
#[derive(Debug, Clone, Copy)]
enum Slot {
    T,
    Y(usize),
    P(usize),
}

/// The generated quantity an equation is compared with.
#[derive(Debug, Clone, Copy)]
enum Reference {
    /// `y'` components `[slot, slot + len)`.
    Rhs(usize, usize),
    Hamiltonian,
    /// Control values `[slot, slot + len)`.
    Control(usize, usize),
    /// Boundary or switching function `k`.
    Function(usize),
    /// Rate along the flow of control values `[slot, slot + len)`.
    ControlRate(usize, usize),
    /// Rate along the flow of function `k`, from its generated gradient.
    FunctionRate(usize),
    /// Partial derivative of H in one scalar.
    Partial(Slot),
}

impl Reference {
    /// Whether the generated value is a finite difference of generated code.
    fn differenced(self) -> bool {
        matches!(self, Reference::ControlRate(..) | Reference::Partial(_))
    }
}

/// Agreement tolerance for quantities that are finite differences of the
/// generated code (rates of controls, partials of H): a
/// fourth-order central difference with steps near 1e-3 is good to about 1e-11
/// on the sample ranges.
pub const DIFFERENCED_TOLERANCE: f64 = 1e-7;

/// Fourth-order central difference of `f` at 0 with step `h`.
fn derivative(f: &dyn Fn(f64) -> Vec<f64>, h: f64) -> Vec<f64> {
    let (a, b, c, d) = (f(2.0 * h), f(h), f(-h), f(-2.0 * h));
    (0..a.len())
        .map(|i| (-a[i] + 8.0 * b[i] - 8.0 * c[i] + d[i]) / (12.0 * h))
        .collect()
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The generated value of `r` at `(t, y, p)`, and the size below which a
/// difference is roundoff: for a finite difference, the size of the quantity
/// differenced (the rate of a constant of the motion is 0 to about 1e-13 of
/// the constant), otherwise 0.
fn generated(model: &dyn Model, r: Reference, t: f64, y: &[f64], p: &[f64]) -> (Vec<f64>, f64) {
    let floor = match r {
        Reference::ControlRate(slot, len) => {
            let mut u = vec![0.0; model.n_controls()];
            model.control_values(t, y, p, &mut u);
            inf_norm(&u[slot..slot + len])
        }
        Reference::FunctionRate(k) => function_rate(model, k, t, y, p).1,
        Reference::Partial(_) => model.hamiltonian(t, y, p).abs(),
        _ => 0.0,
    };
    (generated_value(model, r, t, y, p), floor)
}

fn generated_value(model: &dyn Model, r: Reference, t: f64, y: &[f64], p: &[f64]) -> Vec<f64> {
    let controls = |t: f64, y: &[f64]| {
        let mut u = vec![0.0; model.n_controls()];
        model.control_values(t, y, p, &mut u);
        u
    };
    let rhs = |t: f64, y: &[f64]| {
        let mut dy = vec![0.0; model.dim()];
        model.rhs(t, y, p, &mut dy);
        dy
    };
    // Along the flow: (t + s, y + s y').
    let along = |q: &dyn Fn(f64, &[f64]) -> Vec<f64>| {
        let dy = rhs(t, y);
        let h = 1e-3 / inf_norm(&dy).max(1.0);
        derivative(
            &|s: f64| {
                let ys: Vec<f64> = y.iter().zip(&dy).map(|(a, b)| a + s * b).collect();
                q(t + s, &ys)
            },
            h,
        )
    };
    match r {
        Reference::Rhs(slot, len) => rhs(t, y)[slot..slot + len].to_vec(),
        Reference::Hamiltonian => vec![model.hamiltonian(t, y, p)],
        Reference::Control(slot, len) => controls(t, y)[slot..slot + len].to_vec(),
        Reference::Function(k) => vec![model.function(k, t, y, p)],
        Reference::ControlRate(slot, len) => {
            along(&|t, y| controls(t, y)[slot..slot + len].to_vec())
        }
        Reference::FunctionRate(k) => vec![function_rate(model, k, t, y, p).0],
        Reference::Partial(slot) => {
            let x = match slot {
                Slot::T => t,
                Slot::Y(i) => y[i],
                Slot::P(i) => p[i],
            };
            let h = 1e-3 * x.abs().max(1.0);
            derivative(
                &|s: f64| {
                    let (mut ts, mut ys, mut ps) = (t, y.to_vec(), p.to_vec());
                    match slot {
                        Slot::T => ts += s,
                        Slot::Y(i) => ys[i] += s,
                        Slot::P(i) => ps[i] += s,
                    }
                    vec![model.hamiltonian(ts, &ys, &ps)]
                },
                h,
            )
        }
    }
}

/// The rate of function `k` along the flow from its generated gradient,
/// `dt + grad . y'`, and the sum of the sizes of its terms (the scale at which
/// a rate that cancels to zero, such as that of a first integral, is roundoff).
fn function_rate(model: &dyn Model, k: usize, t: f64, y: &[f64], p: &[f64]) -> (f64, f64) {
    let mut dy = vec![0.0; model.dim()];
    model.rhs(t, y, p, &mut dy);
    let mut grad = vec![0.0; model.dim()];
    let dt = model.function_gradient(k, t, y, p, &mut grad);
    let terms = grad.iter().zip(&dy).map(|(g, d)| g * d);
    let rate = dt + terms.clone().sum::<f64>();
    let size = dt.abs() + terms.map(f64::abs).sum::<f64>();
    (rate, size)
}

/// A declared scalar or vector of the point: its first slot and shape.
fn find_slot(model: &dyn Model, name: &str) -> Option<(Slot, Shape)> {
    if name == model.independent() {
        return Some((Slot::T, Shape::Scalar));
    }
    for s in model.states() {
        if s.name == name || s.costate == name {
            return model.slot(name).map(|i| (Slot::Y(i), s.shape));
        }
    }
    model
        .parameters()
        .iter()
        .find(|q| q.name == name)
        .and_then(|q| model.param_slot(name).map(|i| (Slot::P(i), q.shape)))
}

/// Offset and shape of control `name` in `control_values`.
fn control_slot(model: &dyn Model, name: &str) -> Option<(usize, Shape)> {
    let mut offset = 0;
    for c in model.controls() {
        if c.name == name {
            return Some((offset, c.shape));
        }
        offset += c.shape.len();
    }
    None
}

/// Values of the model's symbols at a point, by symbol name (`r[0]`, `m`).
fn values_by_name(model: &dyn Model, u_names: &[String], point: &Point) -> HashMap<String, f64> {
    let (t, y, p) = point;
    let mut u = vec![0.0; model.n_controls()];
    model.control_values(*t, y, p, &mut u);
    let mut by_name = HashMap::new();
    by_name.insert(model.independent().to_string(), *t);
    for (name, v) in model.order().iter().zip(y) {
        by_name.insert(name.to_string(), *v);
    }
    for (name, v) in model.param_order().iter().zip(p) {
        by_name.insert(name.to_string(), *v);
    }
    for (name, v) in u_names.iter().zip(&u) {
        by_name.insert(name.clone(), *v);
    }
    by_name
}

/// Compares every equation of `text` with `model` at `points`. `Err` is a
/// located message (`LINE:COLUMN: ...`) for a file that does not parse or
/// names something the model does not have.
///
/// Runs on a deep stack (`costate_codegen::model::deep`): a transcription may
/// be as long and as deeply nested as a model.
pub fn verify(model: &dyn Model, text: &str, points: &[Point]) -> Result<Vec<Outcome>, String> {
    costate_codegen::model::deep::with_deep_stack(|| verify_here(model, text, points))
}

fn verify_here(model: &dyn Model, text: &str, points: &[Point]) -> Result<Vec<Outcome>, String> {
    let statements = parse_transcription(text).map_err(|e| e.to_string())?;
    let mut ns = Namespace::new(format!("model {}", model.name()));
    let mut g = Graph::new();
    let mut env: HashMap<String, Lowered> = HashMap::new();
    let mut declare = |ns: &mut Namespace, g: &mut Graph, name: &str, shape: Shape, kind| {
        ns.declare(name, dsl_shape(shape));
        let v = match shape {
            Shape::Scalar => Lowered::Scalar(g.symbol(name, kind)),
            Shape::Vector3 => Lowered::Vector(g.vector_symbol(name, kind)),
        };
        env.insert(name.to_string(), v);
    };
    declare(
        &mut ns,
        &mut g,
        model.independent(),
        Shape::Scalar,
        SymKind::Independent,
    );
    for s in model.states() {
        declare(&mut ns, &mut g, s.name, s.shape, SymKind::State);
        declare(&mut ns, &mut g, s.costate, s.shape, SymKind::Costate);
    }
    for q in model.parameters() {
        declare(&mut ns, &mut g, q.name, q.shape, SymKind::Param);
    }
    for c in model.controls() {
        declare(&mut ns, &mut g, c.name, c.shape, SymKind::Control);
    }
    let u_names: Vec<String> = model
        .controls()
        .iter()
        .flat_map(|c| match c.shape {
            Shape::Scalar => vec![c.name.to_string()],
            Shape::Vector3 => (0..3).map(|i| format!("{}[{i}]", c.name)).collect(),
        })
        .collect();
    let function_names: Vec<&str> = model.functions().iter().map(|f| f.name).collect();

    let mut fixes: Vec<(Slot, ExprId)> = Vec::new();
    // Statements that do not check, with the number of equations before them.
    let mut invalid = Vec::new();
    let mut equations: Vec<(&_, Reference, Vec<ExprId>)> = Vec::new();
    for st in &statements {
        // An equation whose right-hand side does not check (an unknown name,
        // a scalar added to a vector) differs from the model: that is how a
        // misprinted subscript or a lost dot shows. The message says where.
        let shape = match ns.check(&st.value) {
            Ok(shape) => shape,
            Err(errors) => {
                let why = errors
                    .iter()
                    .map(|e| {
                        let (line, column) = st.locate(e.loc.start);
                        format!("{line}:{}: {}", column + 1, e.message)
                    })
                    .collect::<Vec<_>>()
                    .join("; ");
                invalid.push((equations.len(), st, why));
                continue;
            }
        };
        let at = |message: String| format!("{}:{}: {message}", st.line, st.column + 1);
        let expect_shape = |want: Shape, what: &str| -> Result<(), String> {
            if dsl_shape(want) == shape {
                return Ok(());
            }
            Err(at(format!(
                "{what} is {} but the transcribed expression is {}",
                describe(dsl_shape(want)),
                describe(shape)
            )))
        };
        let lowered = lower_expr(&mut g, &env, &st.value);
        let unknown = |name: &str, what: &str| {
            let names: Vec<&str> = model
                .states()
                .iter()
                .flat_map(|s| [s.name, s.costate])
                .chain(model.controls().iter().map(|c| c.name))
                .chain(function_names.iter().copied())
                .collect();
            at(format!(
                "`{name}` is not {what} of model {} (its states, costates, controls and functions: {})",
                model.name(),
                names.join(", ")
            ))
        };
        let reference = match &st.target {
            Target::Let(name) => {
                ns.declare(name, shape);
                env.insert(name.clone(), lowered);
                continue;
            }
            Target::At(name) => {
                let Some((slot, sh)) = find_slot(model, name) else {
                    return Err(unknown(name, "a variable"));
                };
                if sh != Shape::Scalar {
                    return Err(at(format!("`at` fixes a scalar; write `at {name}[0] = ...` is not supported, fix a scalar variable")));
                }
                expect_shape(Shape::Scalar, &format!("`{name}`"))?;
                fixes.push((slot, components(&lowered)[0]));
                continue;
            }
            Target::Rate(name) => {
                if let Some((Slot::Y(i), sh)) = find_slot(model, name) {
                    expect_shape(sh, &format!("`{name}`"))?;
                    Reference::Rhs(i, sh.len())
                } else if let Some((i, sh)) = control_slot(model, name) {
                    expect_shape(sh, &format!("control `{name}`"))?;
                    Reference::ControlRate(i, sh.len())
                } else if let Some(k) = model.function_index(name) {
                    expect_shape(Shape::Scalar, &format!("function `{name}`"))?;
                    Reference::FunctionRate(k)
                } else {
                    return Err(unknown(name, "a state, costate, control or function"));
                }
            }
            Target::Hamiltonian => {
                expect_shape(Shape::Scalar, "the Hamiltonian")?;
                Reference::Hamiltonian
            }
            Target::Control(name) => {
                if let Some((i, sh)) = control_slot(model, name) {
                    expect_shape(sh, &format!("control `{name}`"))?;
                    Reference::Control(i, sh.len())
                } else if let Some(k) = model.function_index(name) {
                    expect_shape(Shape::Scalar, &format!("function `{name}`"))?;
                    Reference::Function(k)
                } else {
                    return Err(unknown(
                        name,
                        "a control or function (write `NAME' = ...` for a rate, `let NAME = ...` for a definition)",
                    ));
                }
            }
            Target::Partial(name) => match find_slot(model, name) {
                Some((slot, Shape::Scalar)) => {
                    expect_shape(Shape::Scalar, "a partial derivative of H")?;
                    Reference::Partial(slot)
                }
                Some(_) => {
                    return Err(at(format!(
                        "`dH/d{name}`: partial derivatives are taken with respect to scalars"
                    )))
                }
                None => return Err(unknown(name, "a scalar variable")),
            },
        };
        equations.push((st, reference, components(&lowered)));
    }
    if equations.is_empty() && invalid.is_empty() {
        return Err("1:1: the file has no equation to compare (`NAME' = ...;`, `H = ...;` or `NAME = ...;`)".into());
    }

    // The points, with the `at` values applied in order.
    let mut fixed: Vec<Point> = Vec::with_capacity(points.len());
    for point in points {
        let mut point = point.clone();
        for &(slot, e) in &fixes {
            let by_name = values_by_name(model, &u_names, &point);
            let v = g.eval(e, &|s| {
                by_name.get(g.sym_name(s)).copied().unwrap_or(f64::NAN)
            });
            match slot {
                Slot::T => point.0 = v,
                Slot::Y(i) => point.1[i] = v,
                Slot::P(i) => point.2[i] = v,
            }
        }
        fixed.push(point);
    }
    let values: Vec<HashMap<String, f64>> = fixed
        .iter()
        .map(|p| values_by_name(model, &u_names, p))
        .collect();

    let mut outcomes = Vec::new();
    let mut invalid = invalid.into_iter().peekable();
    for (k, (st, reference, exprs)) in equations.into_iter().enumerate() {
        while let Some((_, st, why)) = invalid.next_if(|(before, _, _)| *before == k) {
            outcomes.push(Outcome::invalid(st.title(), st.line, why));
        }
        let tolerance = if reference.differenced() {
            DIFFERENCED_TOLERANCE
        } else {
            TOLERANCE
        };
        let mut worst: f64 = 0.0;
        let mut differing = vec![false; exprs.len()];
        for ((t, y, p), by_name) in fixed.iter().zip(&values) {
            let env =
                |s: costate_codegen::Sym| by_name.get(g.sym_name(s)).copied().unwrap_or(f64::NAN);
            let transcribed: Vec<f64> = exprs.iter().map(|&e| g.eval(e, &env)).collect();
            let (reference, floor) = generated(model, reference, *t, y, p);
            // Relative to the largest component of either side at this point,
            // so that components that vanish exactly compare by roundoff.
            let scale = inf_norm(&transcribed).max(inf_norm(&reference)).max(floor);
            for (i, (a, b)) in transcribed.iter().zip(&reference).enumerate() {
                let rel = if a == b {
                    0.0
                } else if a.is_finite() && b.is_finite() && scale > 0.0 {
                    (a - b).abs() / scale
                } else {
                    f64::INFINITY
                };
                worst = worst.max(rel);
                if rel > tolerance || rel.is_nan() {
                    differing[i] = true;
                }
            }
        }
        outcomes.push(Outcome {
            title: st.title(),
            line: st.line,
            max_relative_difference: worst,
            differing_components: (0..exprs.len()).filter(|&i| differing[i]).collect(),
            components: exprs.len(),
            note: None,
        });
    }
    for (_, st, why) in invalid {
        outcomes.push(Outcome::invalid(st.title(), st.line, why));
    }
    Ok(outcomes)
}

fn describe(s: DslShape) -> &'static str {
    match s {
        DslShape::Scalar => "a scalar",
        DslShape::Vector3 => "a 3-vector",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> &'static dyn Model {
        crate::registry::find("launch_singular_free").unwrap()
    }

    #[test]
    fn right_and_wrong_equations_are_told_apart() {
        let points = sample_points(model(), 8);
        let text = "let f = unit(lambda);\n\
                    (B1) v' = -gm*r/norm(r)^3 + a*f;\n\
                    (3b) mu' = gm*lambda/norm(r)^3 - 3*gm*dot(lambda, r)*r/norm(r)^5;\n\
                    (wrong) mu' = gm*lambda/norm(r)^3 - 3*gm*dot(lambda, r)*[r[0], r[1], 0]/norm(r)^5;\n\
                    H = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v);\n\
                    f = lambda/norm(lambda);\n";
        let o = verify(model(), text, &points).unwrap();
        assert_eq!(o.len(), 5);
        assert!(
            o[0].agrees() && o[1].agrees() && o[3].agrees() && o[4].agrees(),
            "{o:?}"
        );
        assert_eq!(o[2].differing_components, vec![2]);
        assert_eq!(o[2].title, "(wrong) mu'");
        assert!(o[2].max_relative_difference > 1e-3);
    }

    /// Rates of controls and functions along the flow and partials of H are
    /// finite differences of the generated code: right ones agree, a wrong
    /// sign differs.
    #[test]
    fn rates_and_partials_are_compared_by_differences() {
        let points = sample_points(model(), 4);
        let text = "(lambda-hat rate) f' = -mu/norm(lambda) + f*dot(f, mu)/norm(lambda);\n\
                    (wrong) f' = mu/norm(lambda) + f*dot(f, mu)/norm(lambda);\n\
                    radius' = dot(r, v)/norm(r);\n\
                    dH/dgm = -dot(lambda, r)/norm(r)^3;\n\
                    at a = 0; H = dot(lambda, -gm*r/norm(r)^3) + dot(mu, v);\n";
        let o = verify(model(), text, &points).unwrap();
        let agree: Vec<bool> = o.iter().map(Outcome::agrees).collect();
        assert_eq!(agree, [true, false, true, true, true], "{o:?}");
    }

    /// A transcription as long and as deep as the largest models compiles
    /// does not crash the command.
    #[test]
    fn long_and_deep_transcriptions_are_compared() {
        let points = sample_points(model(), 2);
        let sum = vec!["mu/20000"; 20_000].join(" + ");
        let deep = format!("{}-mu{}", "(".repeat(5000), ")".repeat(5000));
        let text = format!("lambda' = -({sum});\nlambda' = {deep};\nlambda' = {deep} + mu;");
        let o = verify(model(), &text, &points).unwrap();
        let agree: Vec<bool> = o.iter().map(Outcome::agrees).collect();
        assert_eq!(agree, [true, true, false], "{o:?}");
    }

    #[test]
    fn mistakes_in_the_file_are_located() {
        let points = sample_points(model(), 2);
        let e = verify(model(), "x' = 1;", &points).unwrap_err();
        assert!(
            e.starts_with("1:1:") && e.contains("is not a state, costate, control or function"),
            "{e}"
        );
        // A right-hand side that does not check is an equation that differs,
        // with the located reason.
        let o = verify(
            model(),
            "\nv' = norm(lamda)*r;\nlet q = r + 1;\nr' = q;",
            &points,
        )
        .unwrap();
        assert_eq!(o.len(), 3);
        assert!(o.iter().all(|o| !o.agrees()));
        let note = o[0].note.as_deref().unwrap();
        assert!(
            note.contains("2:11:") && note.contains("did you mean `lambda`"),
            "{note}"
        );
        assert!(
            o[1].title == "let q" && o[2].note.as_deref().unwrap().contains("`q`"),
            "{o:?}"
        );
        let e = verify(model(), "v' = norm(r);", &points).unwrap_err();
        assert!(e.contains("3-vector"), "{e}");
        let e = verify(model(), "let a2 = 1;", &points).unwrap_err();
        assert!(e.contains("no equation"), "{e}");
    }
}
