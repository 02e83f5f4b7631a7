//! Models in polar variables (planar): Bryson-Ho, de Veubeke section 1.

pub mod polar_mass;
pub mod polar_veubeke;
