//! `costate solve (MISSION | --mission FILE) [--json] [--set NAME=VALUE]...
//! [--out DIR] [--partials integrated|differences] [--list-parameters]
//! [--continue NAME=FROM:TO] [--tolerance X] [--max-iterations N]
//! [--max-step X] [--no-continuation] [--starts N [--spread X] [--seed N]
//! [--jobs N]]`.
//!
//! Solves a mission's boundary-value problem by Newton-Raphson shooting and
//! prints the iteration report, the unknowns, the figures and where the
//! trajectory files went. With `--json` it prints instead exactly one JSON
//! object (the **contract** of `docs/cli.md`) and writes files only if `--out`
//! is given. Every `--set` is applied first and the whole setting validated
//! once. Files are written atomically; an unconverged solve writes
//! `trajectory-unconverged.*` and leaves an earlier `trajectory.*` alone. A run
//! that does not converge exits with status 1 (after printing its result); a
//! bad command line, mission file or setting exits with status 2, and so does
//! a result that cannot be written (after printing it).

use std::path::PathBuf;

use costate_runtime::shooting::PartialsMode;

use super::CliError;
use crate::missions::{self, Mission};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Shipped mission to solve (`costate missions` lists them).
    #[arg(
        required_unless_present = "mission_file",
        conflicts_with = "mission_file"
    )]
    pub mission: Option<String>,
    /// A mission file to load instead (TOML; see docs/missions.md).
    #[arg(long = "mission", value_name = "FILE")]
    pub mission_file: Option<PathBuf>,
    /// Print one JSON object on standard output instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Change a setting before solving (repeatable), e.g. `--set thrust=0.1`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Directory for the trajectory files (default `target/<mission>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// List the mission's settings, their values and ranges, and exit.
    #[arg(long)]
    pub list_parameters: bool,
    /// Newton Jacobian: `integrated` partials (variational equations, the
    /// default) or central `differences` of whole trajectories (for comparison).
    #[arg(long, value_enum, default_value_t = Partials::Integrated)]
    pub partials: Partials,
    /// Follow a path in one setting: solve at FROM, then step to TO.
    #[arg(long = "continue", value_name = "NAME=FROM:TO")]
    pub continue_: Option<String>,
    /// Do not continue from the mission's declared start when a direct solve fails.
    #[arg(long)]
    pub no_continuation: bool,
    /// Newton: converged when the scaled residual norm is below this.
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Newton: iteration limit.
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// Newton: largest scaled step (a trust bound; `inf` for none).
    #[arg(long)]
    pub max_step: Option<f64>,
    /// Multi-start: solve from N guesses (the declared one and N - 1
    /// perturbed ones) in parallel and report the distinct solutions, best
    /// first; the files and the JSON object are the best solution's.
    #[arg(long, value_name = "N", conflicts_with = "continue_")]
    pub starts: Option<usize>,
    /// Multi-start: each guess times 1 + X U(-1, 1).
    #[arg(long, value_name = "X", default_value_t = 0.5, requires = "starts")]
    pub spread: f64,
    /// Multi-start: seed of the guesses (the same seed gives the same guesses).
    #[arg(long, value_name = "N", default_value_t = 1, requires = "starts")]
    pub seed: u64,
    /// Multi-start: threads (default: the machine's cores).
    #[arg(long, value_name = "N", requires = "starts")]
    pub jobs: Option<usize>,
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
    let shown = costate_mission::scope::short(s);
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {shown}: expected NAME=VALUE"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("--set {shown}: empty parameter name"));
    }
    let v: f64 = value.trim().parse().map_err(|_| {
        format!(
            "--set {shown}: `{}` is not a number",
            costate_mission::scope::short(value.trim())
        )
    })?;
    if !v.is_finite() {
        return Err(format!("--set {shown}: value must be finite"));
    }
    Ok((name, v))
}

/// `NAME=FROM:TO`.
fn parse_continuation(s: &str) -> Result<(String, f64, f64), String> {
    let shown = costate_mission::scope::short(s);
    let bad = || format!("--continue {shown}: expected NAME=FROM:TO with finite numbers");
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    let (a, b) = range.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite()) || name.trim().is_empty() {
        return Err(bad());
    }
    Ok((name.trim().to_string(), a, b))
}

/// The mission (shipped or from a file) with every `--set` applied together.
pub fn configure(args: &Args) -> Result<Mission, CliError> {
    let mut mission = match (&args.mission, &args.mission_file) {
        (_, Some(path)) => Mission::from_file(path).map_err(CliError::new)?,
        (Some(name), None) => missions::load(name).map_err(CliError::new)?,
        (None, None) => return Err(CliError::new("name a mission or give --mission FILE")),
    };
    let mut sets = Vec::new();
    for s in &args.set {
        let (n, v) = parse_assignment(s).map_err(CliError::new)?;
        sets.push((n.to_string(), v));
    }
    mission.set_all(&sets).map_err(CliError::new)?;
    let o = &mut mission.options;
    o.partials = args.partials.mode();
    o.newton = mission.mission.newton_options();
    if let Some(t) = args.tolerance {
        o.newton.tolerance = t;
    }
    if let Some(m) = args.max_iterations {
        o.newton.max_iterations = m;
    }
    if let Some(m) = args.max_step {
        o.newton.max_step = m;
    }
    costate_mission::solve::validate_newton(&o.newton).map_err(CliError::new)?;
    o.auto_continue = !args.no_continuation;
    if let Some(c) = &args.continue_ {
        let (name, from, to) = parse_continuation(c).map_err(CliError::new)?;
        // The end of the path is the setting solved for.
        mission
            .set_all(&[(name.clone(), to)])
            .map_err(CliError::new)?;
        mission.options.continuation = Some((name, from, to));
    }
    if !args.json {
        mission.options.progress = Some(|line| eprintln!("{line}"));
    }
    Ok(mission)
}

pub fn run(args: Args) -> Result<(), CliError> {
    let mission = configure(&args)?;
    if args.list_parameters {
        for p in mission.parameters() {
            let v = p.value;
            let shown = if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
                format!("{v:e}")
            } else {
                format!("{v}")
            };
            println!(
                "{:<12} {:>12} {:<8} {:<20} {}",
                p.name, shown, p.unit, p.range, p.doc
            );
        }
        return Ok(());
    }
    let (outcome, table, starts) = match args.starts {
        Some(n) => {
            let (o, t, summary) = super::multistart::solve(&args, &mission, n)?;
            (o, t, Some(summary))
        }
        None => {
            let (o, t) = mission.solve().map_err(CliError::new)?;
            (o, t, None)
        }
    };
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("target").join(mission.name()));
    let write = !args.json || args.out.is_some();
    let stem = if outcome.converged {
        "trajectory"
    } else {
        "trajectory-unconverged"
    };
    let written = match (&table, write) {
        (Some(t), true) => mission.write_outputs(t, &out_dir, stem),
        _ => Ok(Vec::new()),
    };

    if args.json {
        let mut j = outcome.to_json();
        if let Some(m) = starts {
            j["multistart"] = m;
        }
        println!("{j}");
    } else {
        println!(
            "{}: Newton-Raphson with {}\n",
            outcome.mission,
            args.partials.describe()
        );
        println!("{}\n", outcome.report);
        println!("unknowns:");
        for (n, v) in outcome.unknowns.iter().chain(&outcome.multipliers) {
            println!("  {n:<14} = {v:.12}");
        }
        if let Some((name, path)) = &outcome.continuation {
            println!("continuation in {name}: {} steps", path.len());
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
        if let Ok(w) = &written {
            for p in w {
                println!("wrote {}", p.display());
            }
        }
    }
    if let Err(e) = written {
        return Err(CliError::new(format!("the result was not saved: {e}")));
    }
    match outcome.error {
        None => Ok(()),
        Some(e) => Err(CliError {
            message: format!("{} did not converge: {e}", outcome.mission),
            code: 1,
        }),
    }
}
