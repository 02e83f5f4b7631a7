//! `costate propagate MODEL --point FILE --to X [--rtol R] [--atol A] [--json]
//! [--out DIR]`: integrates the closed-loop canonical system of a model from
//! a point (the `costate eval` input format) to the value `X` of the
//! independent variable, and prints the final point in the same format plus
//! `steps`, so that the output can be evaluated or propagated again. `--out`
//! writes the trajectory as CSV (atomically).

use std::path::PathBuf;

use costate_runtime::integrate::Options;
use costate_runtime::model::Shape;
use costate_runtime::shooting::{Arc, End, Problem, Recorder};
use costate_runtime::Model;
use serde_json::{json, Map, Value};

use super::CliError;
use crate::missions::{output, Table};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Registered model name (see `costate list`).
    pub model: String,
    /// JSON file with the start point (`t`, `state`, `costate`, `params`); `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    pub point: String,
    /// Value of the independent variable to integrate to (at or after the point's).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub to: f64,
    /// Relative tolerance of DOP853.
    #[arg(long, default_value_t = 1e-12)]
    pub rtol: f64,
    /// Absolute tolerance (default: the relative one).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Print JSON only (the same object; without it a summary line follows on stderr).
    #[arg(long)]
    pub json: bool,
    /// Write `trajectory.csv` into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = super::list::find(&args.model)?;
    let atol = args.atol.unwrap_or(args.rtol);
    if !(args.rtol.is_finite() && (1e-15..=1e-2).contains(&args.rtol)) {
        return Err(CliError::new(format!(
            "--rtol {}: must be in [1e-15, 1e-2]",
            args.rtol
        )));
    }
    if !(atol.is_finite() && atol > 0.0) {
        return Err(CliError::new(format!(
            "--atol {atol}: must be positive (a zero atol fails on any component that is exactly zero)"
        )));
    }
    if !args.to.is_finite() {
        return Err(CliError::new("--to must be a finite number"));
    }
    let text = super::eval::read_point(&args.point)?;
    let point = super::eval::parse_point(&text)
        .map_err(|e| CliError::new(format!("malformed JSON in {}: {e}", args.point)))?;
    let (t0, y0, p) = super::eval::point_values(model, &point)?;
    if args.to < t0 {
        return Err(CliError::new(format!(
            "--to {} is before the point's {} = {t0}: propagate forward only",
            args.to,
            model.independent()
        )));
    }
    let initial = Box::new(move |_z: &[f64], y: &mut [f64], _d: Option<&mut [f64]>| {
        y.copy_from_slice(&y0);
    });
    let arc = Arc::new(model, p.clone(), End::At(args.to));
    let problem = Problem::single(t0, initial, arc, 0, Options::new(args.rtol, atol));
    let mut rec = Recorder::new(if args.out.is_some() { 4 } else { 1 });
    let traj = problem
        .shoot_observed(&[], false, &mut rec)
        .map_err(|e| CliError {
            message: format!("the integration failed: {e}"),
            code: 1,
        })?;
    let end = traj.last();
    let mut out = point_json(model, end.t, &end.y, &p);
    out["steps"] = json!(traj.steps());
    println!("{out}");
    if let Some(dir) = &args.out {
        let mut columns = vec![model.independent().to_string()];
        columns.extend(model.order().iter().map(|s| s.to_string()));
        let rows = rec
            .samples
            .iter()
            .map(|s| std::iter::once(s.t).chain(s.y.iter().copied()).collect())
            .collect();
        let table = Table { columns, rows };
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::new(format!("cannot create {}: {e}", dir.display())))?;
        let path = dir.join("trajectory.csv");
        output::write_atomic(&path, table.to_csv().as_bytes()).map_err(CliError::new)?;
        if !args.json {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// A point in the `costate eval` input format.
pub fn point_json(model: &dyn Model, t: f64, y: &[f64], p: &[f64]) -> Value {
    let n = model.n_states();
    let value = |v: &[f64], shape: Shape| match shape {
        Shape::Scalar => json!(v[0]),
        Shape::Vector3 => json!([v[0], v[1], v[2]]),
    };
    let (mut state, mut costate, mut params) = (Map::new(), Map::new(), Map::new());
    let mut off = 0;
    for s in model.states() {
        let len = s.shape.len();
        state.insert(s.name.into(), value(&y[off..off + len], s.shape));
        costate.insert(s.costate.into(), value(&y[n + off..n + off + len], s.shape));
        off += len;
    }
    for q in model.parameters() {
        let k = model.param_slot(q.name).unwrap_or(0);
        params.insert(q.name.into(), value(&p[k..k + q.shape.len()], q.shape));
    }
    json!({"t": t, "state": state, "costate": costate, "params": params})
}
