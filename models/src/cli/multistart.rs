//! `costate solve MISSION --starts N [--spread X] [--seed N] [--jobs N]`: the
//! mission solved from N guesses in parallel (`costate_mission::multistart`).
//!
//! The report lists the distinct solutions, best first by the objective, with
//! how many starts found each; the files and the JSON object (the `solve`
//! contract plus a `"multistart"` member) are the best solution's. When no
//! start converges, the single solve of the declared guess (with its
//! continuation) is the result, so the output is what `solve` alone gives.
//! The figures are the mission's own: a twin's `payload_unlimited` is not
//! solved for each start.

use costate_mission::multistart::{validate, StartsOptions};
use costate_mission::Outcome;
use costate_mission::Table;

use super::solve::Args;
use super::CliError;
use crate::missions::{self, Mission};

pub fn solve(
    args: &Args,
    mission: &Mission,
    starts: usize,
) -> Result<(Outcome, Option<Table>, serde_json::Value), CliError> {
    let o = StartsOptions {
        starts,
        spread: args.spread,
        seed: args.seed,
        jobs: args
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
    };
    validate(&o).map_err(CliError::new)?;
    let (file, text) = (
        mission.mission.source.file.clone(),
        mission.mission.source.text.clone(),
    );
    let shipped = args.mission.clone().filter(|_| args.mission_file.is_none());
    let load = || -> Result<costate_mission::Mission, String> {
        match &shipped {
            Some(name) => missions::load(name).map(|m| m.mission),
            None => Mission::from_toml(&file, &text)
                .map(|m| m.mission)
                .map_err(|e| e.to_string()),
        }
    };
    let mut opts = mission.options.clone();
    opts.progress = None;
    let found = mission
        .mission
        .solve_starts(load, &o, &opts)
        .map_err(CliError::new)?;
    let summary = found.to_json(&o);
    if !args.json {
        println!(
            "multi-start: {} starts (guesses x (1 + {} U(-1, 1)), seed {}, {} threads): {} converged, {} distinct solutions",
            found.starts.len(),
            o.spread,
            o.seed,
            o.jobs,
            found.converged(),
            found.solutions.len()
        );
        for (k, d) in found.solutions.iter().enumerate() {
            println!(
                "  solution {}: found by {} starts (first: start {}), objective {:.10}",
                k + 1,
                d.count,
                d.first,
                d.objective
            );
        }
        println!();
    }
    Ok(match found.solutions.into_iter().next() {
        Some(best) => (best.solution.outcome, best.solution.table, summary),
        None => {
            let (out, table) = mission.solve().map_err(CliError::new)?;
            (out, table, summary)
        }
    })
}
