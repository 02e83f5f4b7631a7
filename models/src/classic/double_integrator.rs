//! # `double_integrator`: minimum time for x'' = u, |u| <= 1
//!
//! States `x` (position) and `v` (velocity), costates `lam_x`, `lam_v`;
//! `H = lam_x v + lam_v u`. H is linear in the bounded control, so the
//! maximum principle gives `u = sign(lam_v)`: bang-bang, switching where the
//! switching function `lam_v` crosses zero. The control enters as the
//! parameter `u` (`+1` or `-1` on each declared arc), so that each arc's
//! right-hand side is smooth and the switch is an event of the mission
//! (`models/missions/double-integrator.toml`) whose sensitivity jump
//! (TN D-5117 (B12)) sees the two different laws on either side.

use costate_macros::hamiltonian;

hamiltonian! {
    /// Double integrator x'' = u with the control as a parameter (+1 or -1 on
    /// a bang arc); switching function `lam_v` (u = sign(lam_v) maximizes H).
    model DoubleIntegrator = "double_integrator";
    independent t;
    param u;
    state x -> lam_x, v -> lam_v;
    hamiltonian = lam_x*v + lam_v*u;
    switching switch = lam_v;
    sample u in -1.0..1.0;
}
