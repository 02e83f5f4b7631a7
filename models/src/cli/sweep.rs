//! `costate sweep MISSION --set NAME=V1,V2,... [--set ...] --out DIR
//! [--jobs N] [--shard I/N] [--quiet]`.
//!
//! Solves every point of the Cartesian product of the `--set` lists,
//! appending each finished point to `DIR/results.jsonl` (the `solve --json`
//! object plus `"settings"`). Rerunning the same command resumes. A list is
//! `V1,V2,...` or `START:STOP:COUNT`. Exit status 0 when every point is
//! recorded (unconverged points included: they are results with
//! `"converged": false`), 1 when the run stopped on an I/O error (rerun to
//! resume), 2 for a bad command line (nothing solved). See `docs/sweeps.md`.

use std::path::PathBuf;

use super::CliError;
use crate::sweep::{self, grid, shard::Shard};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mission to sweep (`max-radius`).
    pub mission: String,
    /// A swept setting (repeatable): `NAME=V1,V2,...` or `NAME=START:STOP:COUNT`.
    /// The last one with several values is the continuation direction.
    #[arg(long = "set", value_name = "NAME=LIST", required = true)]
    pub set: Vec<String>,
    /// Directory for `sweep.json` and `results.jsonl`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Lines solved in parallel (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Solve only shard I of N (line l when l % N == I % N; I from 0 to N).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let axes = args
        .set
        .iter()
        .map(|s| grid::parse_axis(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::new)?;
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(CliError::new)?;
    let jobs = match args.jobs {
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let opts = sweep::Options {
        mission: args.mission,
        axes,
        out: args.out,
        jobs,
        shard,
        progress: !args.quiet,
    };
    match sweep::run(&opts) {
        Ok(s) => {
            println!(
                "{}: {} points ({} solved now, {} already done), {} unconverged",
                s.results.display(),
                s.points,
                s.points - s.resumed,
                s.resumed,
                s.failed
            );
            Ok(())
        }
        Err(sweep::Error::Input(m)) => Err(CliError::new(m)),
        Err(sweep::Error::Run(m)) => Err(CliError {
            message: format!("{m} (rerun the same command to resume)"),
            code: 1,
        }),
    }
}
