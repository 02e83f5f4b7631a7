//! The `costate` command line. One module per command; each returns
//! `Result<(), CliError>` so that `main` is the only place that prints an error
//! and picks the exit code (user input never panics).

pub mod audit;
pub mod domains;
pub mod eval;
pub mod list;
pub mod map;
pub mod merge;
pub mod missions;
pub mod multistart;
pub mod plot;
pub mod propagate;
mod read;
pub mod solve;
pub mod sweep;
pub mod verify;

pub use read::read_bounded;

use clap::{Parser, Subcommand};

/// An error to report on standard error, with the process exit code.
#[derive(Debug)]
pub struct CliError {
    pub message: String,
    pub code: i32,
}

impl CliError {
    pub fn new(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 2,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// `clap` parses the command line: it gives `--help`, typed values and
/// clear usage errors with a non-zero exit for free, which hand-written parsing
/// would only approximate.
#[derive(Parser, Debug)]
#[command(
    name = "costate",
    version,
    about = "Indirect trajectory optimization: models, audits, shooting"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the models, one line each.
    List(list::Args),
    /// Evaluate a model's right-hand side, Jacobian and Hamiltonian at a point.
    Eval(eval::Args),
    /// Print a model's derived equations for an audit.
    Audit(audit::Args),
    /// Solve a mission's two-point boundary-value problem.
    Solve(solve::Args),
    /// List the shipped missions, one line each.
    Missions(missions::Args),
    /// Integrate a model from a point to a value of the independent variable.
    Propagate(propagate::Args),
    /// Plot de Veubeke's figures 2 and 3 (positive initial switching-function gradient).
    VeubekeDomains(domains::Args),
    /// Map a point of one model to another through a declared transformation.
    Map(map::Args),
    /// Solve a mission over a grid of settings (resumable, parallel, shardable).
    Sweep(sweep::Args),
    /// Join the results of a sweep's shards.
    Merge(merge::Args),
    /// Plot a figure of a sweep's results against a setting (SVG).
    Plot(plot::Args),
    /// Compare transcribed paper equations with a model's derived ones.
    Verify(verify::Args),
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::List(a) => list::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Audit(a) => audit::run(a),
        Command::Solve(a) => solve::run(a),
        Command::Missions(a) => missions::run(a),
        Command::Propagate(a) => propagate::run(a),
        Command::Map(a) => map::run(a),
        Command::VeubekeDomains(a) => domains::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Verify(a) => verify::run(a),
    }
}
