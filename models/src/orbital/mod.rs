//! Models in orbital parameters: de Veubeke section 4.

pub mod orbital_veubeke;
