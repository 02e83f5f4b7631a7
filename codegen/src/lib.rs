//! `costate-codegen`: symbolic IR, exact derivatives, simplification, CSE, emission, audit printers.

pub mod model;
