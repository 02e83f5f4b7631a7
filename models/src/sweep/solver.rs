//! The sweep's only contact with the mission layer: make a mission by name,
//! apply a point's settings, warm-start it, solve it, and give back the solve
//! object of `costate solve --json`.
//!
//! A fresh mission is made for every attempt. That costs microseconds against
//! milliseconds of solving and makes each result a function of (settings, warm
//! start) alone: no state leaks from one point or line to the next, so threads
//! and interruptions cannot change a result, and `Box<dyn Mission>` never has
//! to cross a thread.

use std::panic::{catch_unwind, AssertUnwindSafe};

use serde_json::Value;

use crate::missions::{self, Mission, Outcome};

use super::grid::Grid;

fn make(mission: &str, settings: &[(&str, f64)]) -> Result<Box<dyn Mission>, String> {
    let mut m = missions::find(mission).ok_or_else(|| {
        format!(
            "unknown mission `{mission}` (known: {})",
            missions::MISSIONS.join(", ")
        )
    })?;
    for (n, v) in settings {
        m.set(n, *v).map_err(|e| format!("--set {n}={v}: {e}"))?;
    }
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

/// One attempt; a panic inside the mission is an unconverged result, not the
/// end of the sweep.
fn attempt(mission: &str, settings: &[(&str, f64)], warm: Option<&[(String, f64)]>) -> Outcome {
    let run = || -> Result<Outcome, String> {
        let mut m = make(mission, settings)?;
        if let Some(w) = warm {
            m.warm_start(w)
                .map_err(|e| format!("warm start refused: {e}"))?;
        }
        m.solve().map(|(outcome, _table)| outcome)
    };
    let failed = |why: String| Outcome {
        mission: missions::find(mission).map_or("?", |m| m.name()),
        converged: false,
        iterations: 0,
        residual_norm: f64::NAN,
        unknowns: Vec::new(),
        figures: Vec::new(),
        error: Some(why),
        report: String::new(),
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(Ok(o)) => o,
        Ok(Err(e)) => failed(e),
        Err(_) => failed("the solver panicked".into()),
    }
}

/// Solves one point: from `warm` when given, and if that does not converge,
/// again from the mission's default guess. Returns the solve object.
pub fn solve(mission: &str, settings: &[(&str, f64)], warm: Option<&[(String, f64)]>) -> Value {
    let first = attempt(mission, settings, warm);
    let outcome = if first.converged || warm.is_none() {
        first
    } else {
        attempt(mission, settings, None)
    };
    outcome.to_json()
}
