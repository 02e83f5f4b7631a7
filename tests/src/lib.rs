//! Cross-crate tests live in `tests/tests/`; shared helpers here.

/// Hand-written reference implementations of the papers' printed equations.
pub mod de_veubeke;
pub mod model_point;
pub mod point;
pub mod polar_cartesian;
pub mod tm_x67886;
pub mod tn_d5117;
pub mod vec3;

/// Models kept as references for generated ones.
pub mod fixtures {
    pub mod orbital_veubeke_hand;
}
