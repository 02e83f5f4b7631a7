//! Junctions between different models through a mission file: 12 variables
//! (TN D-5117 phase 1, `launch_singular_planar`) to 18 (phase 2,
//! `launch_regular_planar`, which adds the attitude `f` and its adjoint
//! `sigma`) and back to 12 (phase 4, `launch_singular_free`), with a
//! time-dependent thrust acceleration given as an expression of `t`, an
//! unknown switching time and unknown initial `sigma`. The Newton Jacobian the
//! mission layer assembles (integrated partials, the derived junction
//! Jacobians, the B12 jumps at the switches) must equal central differences of
//! whole trajectories.

use costate_models::missions::Mission;
use costate_runtime::newton::System;
use costate_runtime::shooting::PartialsMode;

const FILE: &str = r#"
name = "three-phase-check"
title = "12 -> 18 -> 12 variables, for the junction test"
unknown = [
  { name = "mu0x", guess = 0.0003 }, { name = "mu0y", guess = 0.0001 },
  { name = "l0x", guess = 0.3 }, { name = "l0y", guess = 0.95 },
  { name = "t1", guess = 30.0, scale = 10.0 }, { name = "s0", guess = 0.2 },
]
target = [
  { name = "radius", expr = "norm(r) = 6700" },
  { name = "flight_path", expr = "dot(r, v) = 0" },
]
[settings]
gm = { default = 398600.4418, positive = true }
a0 = { default = 0.012, positive = true, doc = "thrust acceleration at t = 0, km/s^2" }
[start]
values = { r = "[6478, 0, 0]", v = "[0.3, 7.2, 0]", mu = "[mu0x, mu0y, 0]", lambda = "[l0x, l0y, 0]" }
[[arc]]
name = "singular-planar"
model = "launch_singular_planar"
params = { gm = "gm", n = "[0, 0, 1]", a = "a0/(1 - t/900)" }
end = { at = "t1" }
[[arc]]
name = "regular-planar"
model = "launch_regular_planar"
params = { gm = "gm", omega_max = "0.0279", n = "[0, 0, 1]", a = "a0/(1 - t/900)" }
end = { at = "60" }
junction = { f = "[lambda[0], lambda[1], 0]/sqrt(lambda[0]^2 + lambda[1]^2)", sigma = "[s0, -0.1, 0.05]" }
[[arc]]
name = "singular-free"
model = "launch_singular_free"
params = { gm = "gm", a = "a0/(1 - t/900)" }
end = { at = "90" }
[objective]
maximize = "dot(v, v)/2 - gm/norm(r)"
"#;

#[test]
fn newton_jacobian_through_junctions_of_different_models_matches_differences() {
    let m = Mission::from_toml("three-phase-check.toml", FILE).expect("the mission loads");
    let plan = m.mission.plan().unwrap();
    // 6 declared unknowns + 2 multipliers; 2 targets + 6 transversality conditions.
    assert_eq!(plan.unknowns.len(), 8);
    assert_eq!(plan.conditions.len(), 8);
    let mut z = vec![0.0; 8];
    z[..6].copy_from_slice(&plan.guess);
    z[6] = 0.4;
    z[7] = -0.2;
    let mut sys = plan.system(PartialsMode::Integrated);
    let traj = sys.problem.shoot(&z, false).unwrap();
    assert_eq!(traj.arcs[0].end.y.len(), 12);
    assert_eq!(traj.arcs[1].start.y.len(), 18);
    assert_eq!(traj.arcs[2].start.y.len(), 12);
    // The junction's values: f is the planar unit vector of lambda, sigma as declared.
    let s1 = &traj.arcs[1].start.y;
    let lam = &traj.arcs[0].end.y[9..12];
    let norm = (lam[0] * lam[0] + lam[1] * lam[1]).sqrt();
    assert!((s1[6] - lam[0] / norm).abs() < 1e-14 && s1[8] == 0.0);
    assert_eq!(&s1[15..18], &[z[5], -0.1, 0.05]);
    let k = 8;
    let mut r = vec![0.0; k];
    let mut ji = vec![0.0; k * k];
    sys.evaluate(&z, &mut r, Some(&mut ji)).unwrap();
    let mut jd = vec![0.0; k * k];
    sys.jacobian_by_differences(&z, 1e-6, &mut jd).unwrap();
    for i in 0..k {
        let row = (0..k).fold(0.0f64, |a, j| a.max(ji[i * k + j].abs()));
        for j in 0..k {
            let (a, b) = (ji[i * k + j], jd[i * k + j]);
            assert!(
                (a - b).abs() <= 1e-5 * row.max(1e-12),
                "d {} / d {}: integrated {a:e}, differences {b:e}",
                plan.conditions[i].name,
                plan.unknowns[j].name
            );
        }
    }
}
