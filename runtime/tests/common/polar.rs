//! The Bryson-Ho maximum-radius data shared by the variational tests and the
//! integration benchmark. The model itself is the one hand-written fixture of
//! `polar_mass` ([`PolarMassHand`], with its Jacobian and parameter Jacobian
//! written out by hand), so that the shooting tests, the variational tests and
//! the generated-model comparison in `costate-models` all check against the
//! same independent reference.

// Test binaries that include `common` without touching the polar data would
// otherwise warn that the re-export is unused.
#[allow(unused_imports)]
pub use super::polar_mass_hand::PolarMassHand as Polar;

/// Bryson-Ho data in normalized units: `gm = 1`, thrust 0.1405, mass flow 0.0749.
pub const PARAMS_BRYSON_HO: [f64; 3] = [1.0, 0.1405, 0.0749];

/// Initial state `r = 1, theta = 0, u = 0, v = 1, m = 1` with the given costates.
pub fn initial_state(lam: [f64; 5]) -> [f64; 10] {
    let mut y = [0.0; 10];
    y[0] = 1.0;
    y[3] = 1.0;
    y[4] = 1.0;
    y[5..].copy_from_slice(&lam);
    y
}
