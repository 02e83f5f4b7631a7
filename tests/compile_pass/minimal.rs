//! The macro works in a crate that depends on `costate-runtime` and nothing
//! else of costate: generated code names the runtime by path only.
use costate_macros::hamiltonian;
use costate_runtime::Model;

hamiltonian! {
    /// A particle under a constant control force.
    model Particle = "particle";
    independent t;
    param k;
    state x -> lam_x, v -> lam_v;
    control u = lam_v;
    hamiltonian = lam_x * v + lam_v * (u - k * x) - u^2 / 2;
}

fn main() {
    let mut dy = [0.0; 4];
    Particle.rhs(0.0, &[1.0, 2.0, 3.0, 4.0], &[0.5], &mut dy);
    assert_eq!(dy, [2.0, 3.5, 2.0, -3.0]);
}
