//! `costate-runtime`: what consumes the generated models.
//!
//! The data flow is one way: the `hamiltonian!` macro emits types implementing
//! [`Model`] (and [`DualModel`]); this crate integrates them, propagates their
//! variational equations across arcs and junctions, and solves the two-point
//! boundary-value problem by Newton-Raphson shooting. It knows nothing of how a
//! model was derived.

pub mod baseline;
pub mod dual_check;
pub mod ensemble;
pub mod integrate;
pub mod lanes;
pub mod model;
pub mod newton;
pub mod shooting;
pub mod transformation;
pub mod variational;

pub use model::{
    ControlInfo, DualModel, FunctionInfo, FunctionKind, Model, ParamInfo, ParamKind, Shape,
    StateInfo,
};
pub use transformation::{DualTransformation, Transformation};

/// Re-exported so that generated code and generated checks need no direct dependency.
pub use num_dual;
