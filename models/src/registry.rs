//! Every model the command line knows, by name.

use costate_runtime::Model;

/// All registered models, in the order `costate list` prints them.
pub fn models() -> Vec<&'static dyn Model> {
    vec![&crate::polar::polar_mass::PolarMass]
}

/// Look a model up by its registered name.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    models().into_iter().find(|m| m.name() == name)
}
