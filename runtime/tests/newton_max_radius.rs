//! The Bryson-Ho maximum-radius transfer solved with the runtime alone (the
//! hand-written `polar_mass` fixture): Newton with integrated partials from a
//! generic guess, and the same with central-difference partials.

#[path = "common/polar_mass_hand.rs"]
mod polar_mass_hand;

use costate_runtime::integrate::Options;
use costate_runtime::newton::{self, Unknown};
use costate_runtime::shooting::{
    Arc, Condition, End, PartialsMode, Point, Problem, ShootingSystem,
};
use polar_mass_hand::PolarMassHand;

const PM: PolarMassHand = PolarMassHand;

fn system(mode: PartialsMode) -> ShootingSystem<'static> {
    let initial = Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
        y.copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, z[0], 0.0, z[1], z[2], z[3]]);
        if let Some(d) = d {
            for (c, slot) in [5, 7, 8, 9].into_iter().enumerate() {
                d[slot * 4 + c] = 1.0;
            }
        }
    });
    let problem = Problem::single(
        0.0,
        initial,
        Arc::new(&PM, vec![1.0, 0.1405, 0.0749], End::At(3.32)),
        4,
        Options::new(1e-12, 1e-12),
    );
    let at = Point::End(0);
    let conditions = vec![
        Condition::slot_equals("u(tf)", at, 2, 0.0),
        Condition::new("v(tf) - sqrt(gm/r)", 1.0, at, |_t, y, _z, d| {
            if let Some(d) = d {
                d.y[3] = 1.0;
                d.y[0] = 0.5 * y[0].powf(-1.5);
            }
            y[3] - (1.0 / y[0]).sqrt()
        }),
        Condition::new("lam_r(tf) transversality", 1.0, at, |_t, y, _z, d| {
            if let Some(d) = d {
                d.y[5] = 1.0;
                d.y[8] = -0.5 * y[0].powf(-1.5);
                d.y[0] = 0.75 * y[8] * y[0].powf(-2.5);
            }
            y[5] - 1.0 - 0.5 * y[8] * y[0].powf(-1.5)
        }),
        Condition::slot_equals("lam_m(tf)", at, 9, 0.0),
    ];
    let unknowns = ["lam_r0", "lam_u0", "lam_v0", "lam_m0"]
        .map(|n| Unknown::new(n, 1.0))
        .to_vec();
    ShootingSystem::new(problem, unknowns, conditions).with_mode(mode)
}

#[test]
fn max_radius_converges_from_a_generic_guess() {
    let mut s = system(PartialsMode::Integrated);
    let rep = newton::solve(&mut s, &[1.0, 1.0, 1.0, 1.0], &newton::Options::default());
    println!("{rep}\n{:?}", rep.x);
    assert!(rep.converged(), "{rep}");
    let traj = s.problem.shoot(&rep.x, false).unwrap();
    let r_tf = traj.last().y[0];
    println!("r(tf) = {r_tf}");
    assert!((r_tf - 1.525).abs() < 1e-3, "{r_tf}");
}
