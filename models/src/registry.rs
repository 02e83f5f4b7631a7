//! Every model the command line knows, by name.

use costate_runtime::shooting::Flow;
use costate_runtime::Model;

/// All registered models, in the order `costate list` prints them.
pub fn models() -> Vec<&'static dyn Model> {
    vec![
        &crate::polar::polar_mass::PolarMass,
        &crate::polar::polar_veubeke::PolarVeubeke,
        &crate::orbital::orbital_veubeke::OrbitalVeubeke,
        &crate::orbital::orbital_veubeke_theta::OrbitalVeubekeTheta,
        &crate::cartesian::launch_singular_planar::LaunchSingularPlanar,
        &crate::cartesian::launch_regular_planar::LaunchRegularPlanar,
        &crate::cartesian::launch_regular_free::LaunchRegularFree,
        &crate::cartesian::launch_singular_free::LaunchSingularFree,
        &crate::cartesian::space_tug::SpaceTug,
        &crate::cartesian::cartesian_mass::CartesianMass,
        &crate::cartesian::planar_thrust::PlanarThrust,
        &crate::classic::double_integrator::DoubleIntegrator,
        &crate::classic::goddard::Goddard,
        &crate::classic::goddard::GoddardSingular,
        &crate::classic::goddard::GoddardBoundaryVmax,
        &crate::classic::turnpike::Turnpike,
        &crate::classic::turnpike::TurnpikeSingular,
        &crate::classic::dubins::Dubins,
        &crate::classic::dubins::DubinsSingular,
    ]
}

/// The declared transformations between registered models (generated with
/// the models declared as `transformation of ...`).
pub fn transformations() -> Vec<&'static dyn costate_runtime::Transformation> {
    vec![
        &crate::orbital::orbital_veubeke::OrbitalVeubekeMap,
        &crate::orbital::orbital_veubeke_theta::OrbitalVeubekeThetaMap,
    ]
}

/// Look a model up by its registered name.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    models().into_iter().find(|m| m.name() == name)
}

/// Every closed-form arc flow a mission may name (`flow = "..."` on an arc).
pub fn flows() -> Vec<&'static dyn Flow> {
    vec![&crate::kepler_flow::KEPLER_POLAR]
}

/// Look a flow up by its name.
pub fn find_flow(name: &str) -> Option<&'static dyn Flow> {
    flows().into_iter().find(|f| f.name() == name)
}

/// The sample ranges of a registered model (`Model::sample_ranges`).
pub fn sample_ranges(name: &str) -> Option<&'static [(&'static str, f64, f64)]> {
    find(name).map(|m| m.sample_ranges())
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
