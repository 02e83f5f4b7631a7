//! Textbook problems that exercise the mission layer and the derived singular
//! arcs: the double integrator's bang-bang minimum time, the Goddard rocket,
//! the turnpike.

pub mod double_integrator;
pub mod goddard;
pub mod turnpike;
