//! `costate-models`: the papers' models, their missions and the `costate` command line.
pub use costate_runtime as runtime;
