//! `costate-models`: the papers' models, their missions and the `costate` command line.
//!
//! Folders follow the data flow: the models (one file each, written with
//! `hamiltonian!`), `registry` (models by name), `missions` (boundary-value
//! problems assembled from models), `cli` (the `costate` program's commands).

pub mod cartesian;
pub mod classic;
pub mod cli;
pub mod coast;
pub mod domains;
pub mod kepler_flow;
pub mod missions;
pub mod orbital;
pub mod polar;
pub mod registry;
pub mod sweep;
pub mod transform;

/// The tutorial (`docs/tutorial.md`), included here so that `cargo test` compiles and runs its examples.
#[doc = include_str!("../../docs/tutorial.md")]
pub mod tutorial {}

pub use costate_runtime as runtime;
