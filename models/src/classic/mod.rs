//! Textbook problems that exercise the mission layer and the derived singular
//! arcs: the double integrator's bang-bang minimum time, the Goddard rocket,
//! the turnpike, the Dubins car.

pub mod double_integrator;
pub mod dubins;
pub mod goddard;
pub mod turnpike;
