//! The sweep's only contact with the mission layer: make a mission by name,
//! apply a point's settings, warm-start it, solve it, and give back the solve
//! object of `costate solve --json`.
//!
//! A fresh mission is made for every attempt. That costs microseconds against
//! milliseconds of solving and makes each result a function of (settings, warm
//! start) alone: no state leaks from one point or line to the next, so threads
//! and interruptions cannot change a result, and `Mission` never has
//! to cross a thread.

use std::panic::{catch_unwind, AssertUnwindSafe};

use serde_json::{json, Value};

use crate::missions::{self, Mission};

use super::grid::Grid;

fn make(mission: &str, settings: &[(&str, f64)]) -> Result<Mission, String> {
    let mut m = missions::find(mission).ok_or_else(|| {
        format!(
            "unknown mission `{mission}` (known: {})",
            missions::MISSIONS.join(", ")
        )
    })?;
    let sets: Vec<(String, f64)> = settings.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    m.set_all(&sets).map_err(|e| {
        let shown: Vec<String> = settings.iter().map(|(n, v)| format!("{n}={v}")).collect();
        format!("--set {}: {e}", shown.join(" "))
    })?;
    // A sweep keeps the solve object only: no trajectory table.
    m.options.table = false;
    Ok(m)
}

/// Checks, before anything is solved, that the mission exists and accepts
/// every point of the grid (each setting name, and each combination of values:
/// a mission may refuse a combination such as a mass that runs out).
pub fn check(mission: &str, grid: &Grid) -> Result<(), String> {
    make(mission, &[])?;
    for p in 0..grid.len() {
        make(mission, &grid.settings(p))?;
    }
    Ok(())
}

/// One attempt: the solve object, or why none could be made (a setup the
/// mission refuses, or a panic inside it: an unconverged point, not the end
/// of the sweep).
fn attempt(
    mission: &str,
    settings: &[(&str, f64)],
    warm: Option<&[(String, f64)]>,
) -> Result<Value, String> {
    let run = || -> Result<Value, String> {
        let mut m = make(mission, settings)?;
        if let Some(w) = warm {
            m.warm_start(w)
                .map_err(|e| format!("warm start refused: {e}"))?;
        }
        m.solve().map(|(outcome, _table)| outcome.to_json())
    };
    catch_unwind(AssertUnwindSafe(run)).unwrap_or_else(|_| Err("the solver panicked".into()))
}

fn converged(v: &Value) -> bool {
    v["converged"] == true
}

/// The contract's shape for a point that could not even be attempted
/// (built here rather than through `Outcome` so that only `to_json`'s output,
/// not the struct, is relied on).
fn unattempted(mission: &str, why: String) -> Value {
    json!({
        "mission": mission,
        "converged": false,
        "iterations": 0,
        "residual_norm": null,
        "unknowns": {},
        "figures": {},
        "error": why,
    })
}

/// Solves one point: from `warm` when given, and if that does not converge,
/// again from the mission's default guess. Returns the solve object.
pub fn solve(mission: &str, settings: &[(&str, f64)], warm: Option<&[(String, f64)]>) -> Value {
    let first = attempt(mission, settings, warm);
    let outcome = match first {
        Ok(v) if converged(&v) || warm.is_none() => Ok(v),
        Err(e) if warm.is_none() => Err(e),
        _ => attempt(mission, settings, None),
    };
    outcome.unwrap_or_else(|why| unattempted(mission, why))
}
