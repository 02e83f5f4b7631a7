//! Textbook problems that exercise the mission layer: the double integrator's
//! bang-bang minimum time.

pub mod double_integrator;
