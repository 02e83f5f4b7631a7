//! Models in orbital parameters: de Veubeke sections 1 and 4.

pub mod orbital_veubeke;
pub mod orbital_veubeke_theta;
