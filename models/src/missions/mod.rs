//! Boundary-value problems assembled from models: what `costate solve` runs.
//!
//! Every mission has named parameters (changed with `--set NAME=VALUE`), solves
//! to an [`Outcome`] whose JSON form is the `costate solve --json` **contract**
//! of DESIGN.md, and writes its trajectory as CSV plus an SVG plot.

pub mod max_radius;
mod outcome;
pub mod plot;
pub mod table;

pub use outcome::Outcome;
pub use table::Table;

use std::path::{Path, PathBuf};

/// A mission parameter that `--set` may change.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: &'static str,
    pub value: f64,
    pub doc: &'static str,
}

/// A solvable mission.
pub trait Mission {
    /// Name on the command line (`max-radius`).
    fn name(&self) -> &'static str;
    /// The parameters `--set` accepts, with their current values.
    fn parameters(&self) -> Vec<Parameter>;
    /// Changes one parameter; an unknown name or an out-of-range value is an error.
    fn set(&mut self, name: &str, value: f64) -> Result<(), String>;
    /// Chooses how the Newton Jacobian is computed (integrated partials by default).
    fn set_partials(&mut self, mode: costate_runtime::shooting::PartialsMode);
    /// Solves the boundary-value problem. `Err` only for a setup that cannot be
    /// attempted (a missing model); a failed iteration is an unconverged outcome.
    fn solve(&self) -> Result<(Outcome, Option<Table>), String>;
    /// Writes the trajectory table as CSV and an SVG plot into `dir`.
    fn write_outputs(&self, table: &Table, dir: &Path) -> Result<Vec<PathBuf>, String>;
    /// Uses `unknowns` (a neighbouring solution, as in `Outcome::unknowns`) as
    /// the initial guess. By convention every unknown's guess is a setting of
    /// the unknown's name, so the default sets each one.
    fn warm_start(&mut self, unknowns: &[(String, f64)]) -> Result<(), String> {
        for (name, value) in unknowns {
            self.set(name, *value)?;
        }
        Ok(())
    }
}

/// Names of the missions `costate solve` knows.
pub const MISSIONS: &[&str] = &["max-radius"];

/// The mission called `name`, with default parameters.
pub fn find(name: &str) -> Option<Box<dyn Mission>> {
    match name {
        "max-radius" => Some(Box::new(max_radius::MaxRadius::from_registry())),
        _ => None,
    }
}
