//! A custom event surface that moves with a parameter unknown and provides its
//! exact `dg/dp` ([`EventFunction::param_gradient`]): the crossing uses it and
//! never evaluates `g` at a perturbed parameter, and the end time still moves
//! as central differences of whole shots say. (The generated-model path,
//! `Model::function_param_gradient`, is tested in
//! `models/tests/arcs_param_gradient.rs`.)

#[path = "common/polar_mass_hand.rs"]
mod polar_mass_hand;

use std::sync::atomic::{AtomicUsize, Ordering};

use costate_runtime::integrate::{Direction, Options};
use costate_runtime::shooting::{Arc, End, EventFunction, InitialState, Problem, Surface};
use polar_mass_hand::PolarMassHand;

const PM: PolarMassHand = PolarMassHand;
/// Costates `(lam_r, lam_u, lam_v, lam_m)` at `t = 0`, then the thrust.
const Z: [f64; 5] = [-1.0, 0.5, 1.2, 0.1, 0.1405];
const THRUST: usize = 4;

/// `g = r - (1 + 0.3 thrust)`: the target radius depends on the thrust
/// (`p[1]`), so a thrust unknown moves the surface as well as the dynamics.
struct RadiusOfThrust {
    /// The thrust of the nominal shot; `value` calls at any other are differences.
    thrust: f64,
    perturbed: AtomicUsize,
    exact: bool,
}

impl EventFunction for RadiusOfThrust {
    fn value(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        if p[1] != self.thrust {
            self.perturbed.fetch_add(1, Ordering::Relaxed);
        }
        y[0] - (1.0 + 0.3 * p[1])
    }
    fn gradient(&self, _t: f64, _y: &[f64], _p: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        g[0] = 1.0;
        0.0
    }
    fn param_gradient(&self, _t: f64, _y: &[f64], _p: &[f64], g: &mut [f64]) -> bool {
        g.fill(0.0);
        g[1] = -0.3;
        self.exact
    }
}

/// `y0 = (r, theta, u, v, m) = (1, 0, 0, 1, 1)`, costates `(z0, 0, z1, z2, z3)`.
fn initial() -> InitialState<'static> {
    Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
        y.copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, z[0], 0.0, z[1], z[2], z[3]]);
        if let Some(d) = d {
            let k = z.len();
            for (c, slot) in [5, 7, 8, 9].into_iter().enumerate() {
                d[slot * k + c] = 1.0;
            }
        }
    })
}

fn problem(g: &RadiusOfThrust) -> Problem<'_> {
    Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            vec![1.0, g.thrust, 0.0749],
            End::Event {
                surface: Surface::Custom(g),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        )
        .with_param_unknown(1, THRUST),
        Z.len(),
        Options::new(1e-13, 1e-13),
    )
}

fn surface(thrust: f64, exact: bool) -> RadiusOfThrust {
    RadiusOfThrust {
        thrust,
        perturbed: AtomicUsize::new(0),
        exact,
    }
}

#[test]
fn custom_surface_parameter_gradient_is_used_and_right() {
    let g = surface(Z[THRUST], true);
    let traj = problem(&g).shoot(&Z, true).unwrap();
    let end = &traj.arcs[0].end;
    assert!((end.y[0] - (1.0 + 0.3 * Z[THRUST])).abs() < 1e-10);
    assert_eq!(g.perturbed.load(Ordering::Relaxed), 0);

    // The surface term `-(dg/dp) / g' = 0.3 / r'` is the scale of this
    // derivative: the dynamics pull the end time the other way by nearly as
    // much, so `dt` is a small difference and is judged against that scale.
    let surface_term = 0.3 / end.f[0];
    assert!(surface_term > 10.0 * end.dt[THRUST].abs(), "{surface_term}");

    // A surface that declines is differenced (two evaluations off nominal) to
    // the same derivative, up to the rounding of the difference.
    let g_fd = surface(Z[THRUST], false);
    let dt_fd = problem(&g_fd).shoot(&Z, true).unwrap().arcs[0].end.dt[THRUST];
    assert_eq!(g_fd.perturbed.load(Ordering::Relaxed), 2);
    assert!(
        (end.dt[THRUST] - dt_fd).abs() < 1e-8 * surface_term,
        "{} vs {dt_fd}",
        end.dt[THRUST]
    );

    // Central differences of whole shots in the thrust (each its own nominal).
    let h = 1e-5;
    let end_time = |thrust: f64| {
        let g = surface(thrust, true);
        let mut z = Z;
        z[THRUST] = thrust;
        let t = problem(&g).shoot(&z, false).unwrap().arcs[0].end.t;
        t
    };
    let dt_shots = (end_time(Z[THRUST] + h) - end_time(Z[THRUST] - h)) / (2.0 * h);
    assert!(
        (end.dt[THRUST] - dt_shots).abs() < 1e-6 * surface_term,
        "{} vs {dt_shots} (surface term {surface_term})",
        end.dt[THRUST]
    );
}
