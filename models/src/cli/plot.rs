//! `costate plot RESULTS --x SETTING --y FIGURE [--group SETTING]
//! [--where NAME=VALUE]... --out FILE.svg`: draws a figure (or an unknown) of
//! a sweep's converged points against one setting, one curve per value of
//! another. `RESULTS` is a `results.jsonl` or a sweep directory. Points with
//! other varying settings must be pinned with `--where`. Exit 2 on bad input.

use std::path::PathBuf;

use super::CliError;
use crate::sweep::{descriptor::RESULTS_FILE, plot, results};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A `results.jsonl`, or a sweep directory holding one.
    pub results: PathBuf,
    /// Setting on the horizontal axis.
    #[arg(long, value_name = "SETTING")]
    pub x: String,
    /// Figure (or unknown) on the vertical axis, e.g. `r_tf`.
    #[arg(long, value_name = "FIGURE")]
    pub y: String,
    /// One curve per value of this setting.
    #[arg(long, value_name = "SETTING")]
    pub group: Option<String>,
    /// Only points with this setting (repeatable), e.g. `--where mdot=0.0749`.
    #[arg(long = "where", value_name = "NAME=VALUE")]
    pub filters: Vec<String>,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE.svg")]
    pub out: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let path = if args.results.is_dir() {
        args.results.join(RESULTS_FILE)
    } else {
        args.results.clone()
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::new(format!("cannot read {}: {e}", path.display())))?;
    // A sweep still running may have a partial last line: plot what is complete.
    let complete = text.rfind('\n').map_or("", |i| &text[..=i]);
    let filters = args
        .filters
        .iter()
        .map(|f| {
            super::solve::parse_assignment(f)
                .map(|(n, v)| (n.to_string(), v))
                .map_err(|e| e.replace("--set", "--where"))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::new)?;
    let spec = plot::Spec {
        x: args.x,
        y: args.y,
        group: args.group,
        filters,
    };
    let (curves, skipped) = plot::curves(complete, &spec)
        .map_err(|e| CliError::new(format!("{}: {e}", path.display())))?;
    let title = format!("{} against {}", spec.y, spec.x);
    let svg = plot::svg(&curves, &spec, &title).map_err(CliError::new)?;
    results::atomic_write(&args.out, svg.as_bytes()).map_err(CliError::new)?;
    let n: usize = curves.iter().map(|c| c.points.len()).sum();
    println!(
        "wrote {}: {} curves, {n} points{}",
        args.out.display(),
        curves.len(),
        if skipped > 0 {
            format!(" ({skipped} unconverged left out)")
        } else {
            String::new()
        }
    );
    Ok(())
}
