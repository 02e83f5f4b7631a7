//! Newton shooting through a junction and an event: a powered arc that ends at
//! an unknown switching time, a junction that drops the mass and its costate, and
//! a coast that ends at apoapsis (`u` falling through zero). The targets are
//! the apoapsis radius, speed and angle of a trajectory shot from known
//! unknowns, so a solution exists; Newton must find it again from a guess 10-20%
//! off, with the Jacobian from integrated partials through (B12), the junction
//! Jacobian and `dt = -dg/g'`.

#[path = "common/polar_coast_hand.rs"]
mod polar_coast_hand;
#[path = "common/polar_mass_hand.rs"]
mod polar_mass_hand;

use costate_runtime::integrate::{Direction, Options};
use costate_runtime::newton::{self, System, Unknown};
use costate_runtime::shooting::{
    Arc, Condition, End, PartialsMode, Point, Problem, Select, ShootingSystem, Source, Surface,
};

const PM: polar_mass_hand::PolarMassHand = polar_mass_hand::PolarMassHand;
const PC: polar_coast_hand::PolarCoastHand = polar_coast_hand::PolarCoastHand;

/// Unknowns `(lam_u0, lam_v0, t1)`; `lam_r0 = -0.5`, `lam_m0 = 0` fixed.
fn problem() -> Problem<'static> {
    let initial = Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
        y.copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, -0.5, 0.0, z[0], z[1], 0.0]);
        if let Some(d) = d {
            d[7 * 3] = 1.0;
            d[8 * 3 + 1] = 1.0;
        }
    });
    let mut p = Problem::single(
        0.0,
        initial,
        Arc::new(&PM, vec![1.0, 0.1405, 0.0749], End::Unknown(2)),
        3,
        Options::new(1e-12, 1e-12),
    );
    p.arcs.push(Arc::new(
        &PC,
        vec![1.0],
        End::Event {
            surface: Surface::Function(0),
            direction: Direction::Falling,
            t_max: 40.0,
        },
    ));
    let drop: Vec<Source> = [0, 1, 2, 3, 5, 6, 7, 8]
        .into_iter()
        .map(Source::Slot)
        .collect();
    p.junctions.push(Box::new(Select { sources: drop }));
    p
}

fn system(targets: [f64; 3], mode: PartialsMode) -> ShootingSystem<'static> {
    let at = Point::End(1);
    let conditions = vec![
        Condition::slot_equals("r at apoapsis", at, 0, targets[0]),
        Condition::slot_equals("v at apoapsis", at, 3, targets[1]),
        Condition::slot_equals("theta at apoapsis", at, 1, targets[2]),
    ];
    let unknowns = vec![
        Unknown::new("lam_u0", 1.0),
        Unknown::new("lam_v0", 1.0),
        Unknown::new("t1", 1.0),
    ];
    ShootingSystem::new(problem(), unknowns, conditions).with_mode(mode)
}

const TRUTH: [f64; 3] = [0.4, 1.0, 1.5];

fn targets() -> [f64; 3] {
    let traj = problem().shoot(&TRUTH, false).unwrap();
    let y = &traj.last().y;
    [y[0], y[3], y[1]]
}

#[test]
fn newton_recovers_the_switching_time_and_costates() {
    let tg = targets();
    assert!(tg[0] > 1.05, "apoapsis above the start: {tg:?}");
    let mut s = system(tg, PartialsMode::Integrated);
    let guess = [0.4 * 1.2, 1.0 * 0.85, 1.5 * 1.1];
    let rep = newton::solve(&mut s, &guess, &newton::Options::default());
    assert!(rep.converged(), "{rep}");
    for (x, t) in rep.x.iter().zip(TRUTH) {
        assert!((x - t).abs() < 1e-8, "{:?} vs {TRUTH:?}\n{rep}", rep.x);
    }
    assert!(rep.residual_norm < 1e-10);
    // Exact partials give quadratic convergence: the step before the last
    // reduces the residual norm by far more than a linear rate would.
    let n = rep.iterations.len();
    let norms: Vec<f64> = rep.iterations.iter().map(|i| i.residual_norm).collect();
    assert!(n >= 3, "{rep}");
    assert!(norms[n - 2] < 1e-2 * norms[n - 3], "{rep}");
}

#[test]
fn residual_jacobian_through_the_junction_matches_differences() {
    let tg = targets();
    let mut s = system(tg, PartialsMode::Integrated);
    let z = [0.45, 0.9, 1.6];
    let mut r = [0.0; 3];
    let mut ji = [0.0; 9];
    s.evaluate(&z, &mut r, Some(&mut ji)).unwrap();
    let mut jd = [0.0; 9];
    s.jacobian_by_differences(&z, 1e-6, &mut jd).unwrap();
    for c in 0..3 {
        let size = (0..3).fold(0.0f64, |m, i| m.max(ji[i * 3 + c].abs()));
        for i in 0..3 {
            let e = (ji[i * 3 + c] - jd[i * 3 + c]).abs();
            assert!(
                e < 1e-6 * size,
                "J[{i}][{c}] {} vs {}",
                ji[i * 3 + c],
                jd[i * 3 + c]
            );
        }
    }
}

#[test]
fn an_event_never_reached_is_a_typed_newton_failure() {
    use costate_runtime::newton::NewtonError;
    use costate_runtime::shooting::ShootingError;
    let mut s = system(targets(), PartialsMode::Integrated);
    // Too short a window for the coast to reach apoapsis.
    if let End::Event { t_max, .. } = &mut s.problem.arcs[1].end {
        *t_max = 1.6;
    }
    let rep = newton::solve(&mut s, &TRUTH, &newton::Options::default());
    assert!(!rep.converged());
    match &rep.outcome {
        Err(NewtonError::Evaluation {
            iteration: 0,
            source: ShootingError::EventNotReached { arc: 1, .. },
        }) => {}
        other => panic!("unexpected {other:?}"),
    }
    assert!(rep.to_string().contains("event never reached"), "{rep}");
}
