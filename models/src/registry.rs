//! Every model the command line knows, by name.

use costate_runtime::Model;

/// All registered models, in the order `costate list` prints them.
pub fn models() -> Vec<&'static dyn Model> {
    vec![
        &crate::polar::polar_mass::PolarMass,
        &crate::polar::polar_veubeke::PolarVeubeke,
        &crate::orbital::orbital_veubeke::OrbitalVeubeke,
        &crate::cartesian::launch_singular_planar::LaunchSingularPlanar,
        &crate::cartesian::launch_regular_planar::LaunchRegularPlanar,
        &crate::cartesian::launch_regular_free::LaunchRegularFree,
        &crate::cartesian::launch_singular_free::LaunchSingularFree,
        &crate::cartesian::space_tug::SpaceTug,
    ]
}

/// Look a model up by its registered name.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    models().into_iter().find(|m| m.name() == name)
}

/// The sample ranges (`name`, low, high) of a registered model, as declared
/// with `sample` (defaults for the other names), for `costate verify`.
pub fn sample_ranges(name: &str) -> Option<&'static [(&'static str, f64, f64)]> {
    use crate::cartesian::{
        launch_regular_free::LaunchRegularFree, launch_regular_planar::LaunchRegularPlanar,
        launch_singular_free::LaunchSingularFree, launch_singular_planar::LaunchSingularPlanar,
        space_tug::SpaceTug,
    };
    Some(match name {
        "polar_mass" => crate::polar::polar_mass::PolarMass::SAMPLE_RANGES,
        "polar_veubeke" => crate::polar::polar_veubeke::PolarVeubeke::SAMPLE_RANGES,
        "orbital_veubeke" => crate::orbital::orbital_veubeke::OrbitalVeubeke::SAMPLE_RANGES,
        "launch_singular_planar" => LaunchSingularPlanar::SAMPLE_RANGES,
        "launch_regular_planar" => LaunchRegularPlanar::SAMPLE_RANGES,
        "launch_regular_free" => LaunchRegularFree::SAMPLE_RANGES,
        "launch_singular_free" => LaunchSingularFree::SAMPLE_RANGES,
        "space_tug" => SpaceTug::SAMPLE_RANGES,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_registered_model_has_sample_ranges_for_its_names() {
        for m in super::models() {
            let ranges = super::sample_ranges(m.name()).unwrap_or_else(|| panic!("{}", m.name()));
            for s in m.states() {
                assert!(
                    ranges.iter().any(|r| r.0 == s.name),
                    "{} {}",
                    m.name(),
                    s.name
                );
                assert!(
                    ranges.iter().any(|r| r.0 == s.costate),
                    "{} {}",
                    m.name(),
                    s.costate
                );
            }
            assert!(ranges.iter().all(|r| r.1 < r.2));
        }
    }
}
