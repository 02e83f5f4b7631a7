//! Hand-written [`Model`](costate_runtime::Model) fixtures shared by the
//! integration and variational tests (and free for other runtime tests).
//! Each test binary uses a subset, hence the `dead_code` allowance.
#![allow(dead_code)]

pub mod checks;
pub mod kepler;
pub mod polar;
pub mod polar_mass_hand;
