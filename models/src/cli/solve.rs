//! `costate solve MISSION [--json] [--set NAME=VALUE]... [--out DIR]
//! [--partials integrated|differences] [--list-parameters]`.
//!
//! Solves a mission's boundary-value problem by Newton-Raphson shooting and
//! prints the iteration report, the unknowns, the figures and where the
//! trajectory files went. With `--json` it prints instead exactly one JSON
//! object (the DESIGN.md **contract**: `mission`, `converged`, `iterations`,
//! `residual_norm`, `unknowns`, `figures`, and `error` when not converged) and
//! writes files only if `--out` is given. A run that does not converge exits
//! with status 1; a bad command line (unknown mission or parameter, a value that
//! is not a finite number or is out of range) exits with status 2.

use std::path::PathBuf;

use costate_runtime::shooting::PartialsMode;

use super::CliError;
use crate::missions::{self, Mission};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mission to solve (`max-radius`).
    pub mission: String,
    /// Print one JSON object on standard output instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Change a mission parameter before solving (repeatable), e.g. `--set thrust=0.1`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Directory for `trajectory.csv` and `trajectory.svg` (default `target/<mission>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// List the mission's parameters and their values, and exit.
    #[arg(long)]
    pub list_parameters: bool,
    /// Newton Jacobian: `integrated` partials (variational equations, the
    /// default) or central `differences` of whole trajectories (for comparison).
    #[arg(long, value_enum, default_value_t = Partials::Integrated)]
    pub partials: Partials,
}

/// How the Newton Jacobian is computed.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Partials {
    Integrated,
    Differences,
}

impl Partials {
    fn mode(self) -> PartialsMode {
        match self {
            Partials::Integrated => PartialsMode::Integrated,
            Partials::Differences => PartialsMode::CentralDifference {
                relative_step: 1e-6,
            },
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Partials::Integrated => "integrated partials",
            Partials::Differences => "central-difference partials (relative step 1e-6)",
        }
    }
}

/// Splits `NAME=VALUE` and parses the value as a finite number.
pub fn parse_assignment(s: &str) -> Result<(&str, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {s}: expected NAME=VALUE"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("--set {s}: empty parameter name"));
    }
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("--set {s}: `{}` is not a number", value.trim()))?;
    if !v.is_finite() {
        return Err(format!("--set {s}: value must be finite"));
    }
    Ok((name, v))
}

/// The mission with every `--set` applied.
pub fn configure(name: &str, sets: &[String]) -> Result<Box<dyn Mission>, CliError> {
    let mut mission = missions::find(name).ok_or_else(|| {
        CliError::new(format!(
            "unknown mission `{name}` (known: {})",
            missions::MISSIONS.join(", ")
        ))
    })?;
    for s in sets {
        let (n, v) = parse_assignment(s).map_err(CliError::new)?;
        mission.set(n, v).map_err(CliError::new)?;
    }
    Ok(mission)
}

pub fn run(args: Args) -> Result<(), CliError> {
    let mut mission = configure(&args.mission, &args.set)?;
    mission.set_partials(args.partials.mode());
    if args.list_parameters {
        for p in mission.parameters() {
            let v = p.value;
            let shown = if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
                format!("{v:e}")
            } else {
                format!("{v}")
            };
            println!("{:<8} {:>12}  {}", p.name, shown, p.doc);
        }
        return Ok(());
    }
    let (outcome, table) = mission.solve().map_err(CliError::new)?;
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("target").join(mission.name()));
    let write = !args.json || args.out.is_some();
    let written = match (&table, write) {
        (Some(t), true) => mission.write_outputs(t, &out_dir).map_err(CliError::new)?,
        _ => Vec::new(),
    };

    if args.json {
        println!("{}", outcome.to_json());
    } else {
        println!(
            "{}: Newton-Raphson with {}\n",
            outcome.mission,
            args.partials.describe()
        );
        println!("{}\n", outcome.report);
        println!("unknowns:");
        for (n, v) in &outcome.unknowns {
            println!("  {n:<10} = {v:.12}");
        }
        if let Some(r) = outcome.figure("r_tf") {
            println!("r(tf) = {r:.10}");
        }
        println!("figures:");
        for (n, v) in &outcome.figures {
            if *v == 0.0 || v.abs() >= 1e-3 {
                println!("  {n:<18} = {v:.10}");
            } else {
                println!("  {n:<18} = {v:.3e}");
            }
        }
        println!("residual norm = {:.3e}", outcome.residual_norm);
        for p in &written {
            println!("wrote {}", p.display());
        }
    }
    match outcome.error {
        None => Ok(()),
        Some(e) => Err(CliError {
            message: format!("{} did not converge: {e}", outcome.mission),
            code: 1,
        }),
    }
}
