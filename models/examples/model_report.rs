//! Prints, for every model of the crate, the time its `hamiltonian!` expansion
//! took (measured by the macro itself) and the operation counts of its
//! right-hand side and Jacobian. With a model name, prints that model's audit.
//!
//! `cargo run -p costate-models --example model_report [--release] [MODEL]`

use costate_models::registry;

fn main() {
    if let Some(name) = std::env::args().nth(1) {
        match registry::find(&name).and_then(|m| m.audit_text()) {
            Some(text) => print!("{text}"),
            None => {
                eprintln!("model_report: no model named `{name}` (or it has no audit)");
                std::process::exit(2);
            }
        }
        return;
    }
    println!("| model | expansion (ms) | rhs ops | jacobian ops |");
    println!("|---|---|---|---|");
    macro_rules! row {
        ($($ty:path),* $(,)?) => {$({
            use $ty as M;
            println!(
                "| `{}` | {:.1} | {} | {} |",
                costate_models::runtime::Model::name(&M),
                M::EXPANSION_MICROS as f64 / 1000.0,
                M::RHS_OPS,
                M::JACOBIAN_OPS
            );
        })*};
    }
    use costate_models::{cartesian, orbital, polar};
    row!(
        polar::polar_mass::PolarMass,
        polar::polar_veubeke::PolarVeubeke,
        orbital::orbital_veubeke::OrbitalVeubeke,
        cartesian::launch_singular_planar::LaunchSingularPlanar,
        cartesian::launch_regular_planar::LaunchRegularPlanar,
        cartesian::launch_regular_free::LaunchRegularFree,
        cartesian::launch_singular_free::LaunchSingularFree,
        cartesian::space_tug::SpaceTug,
    );
}
