//! `costate merge DIR... --out DIR`: joins the results of a sweep's shards
//! into one sorted `DIR/results.jsonl`, refusing directories of different
//! sweeps and malformed lines (exit 2). Missing points are reported; the
//! output is a sweep directory that the unsharded `costate sweep` command
//! completes. See `docs/sweeps.md`.

use std::path::PathBuf;

use super::CliError;
use crate::sweep::merge;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sweep directories (the `--out` of each shard).
    #[arg(required = true, value_name = "DIR")]
    pub inputs: Vec<PathBuf>,
    /// Directory for the merged `sweep.json` and `results.jsonl`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let s = merge::merge(&args.inputs, &args.out).map_err(CliError::new)?;
    for p in &s.partial {
        eprintln!(
            "costate: left out a partial last line of {} (a shard killed while writing)",
            p.display()
        );
    }
    if s.points < s.total {
        eprintln!(
            "costate: {} of {} points are missing (unfinished or absent shards); \
             the unsharded sweep command with --out {} solves them",
            s.total - s.points,
            s.total,
            args.out.display()
        );
    }
    println!(
        "{}: {} of {} points from {} directories",
        s.results.display(),
        s.points,
        s.total,
        s.inputs
    );
    Ok(())
}
