//! Integrated sensitivities across every kind of arc end and junction, against
//! central finite differences of whole trajectories.
//!
//! "Agree to six significant digits" is measured per column (unknown): the
//! largest difference between the integrated and the differenced total
//! derivatives of a boundary, divided by the largest entry of that column, must
//! be below 1e-6. Per-entry relative errors would be meaningless for entries
//! that are zero up to rounding.

#[path = "common/polar_coast_hand.rs"]
mod polar_coast_hand;
#[path = "common/polar_mass_hand.rs"]
mod polar_mass_hand;

use costate_runtime::integrate::{Direction, Options};
use costate_runtime::shooting::{
    Arc, End, EventClosures, EventFunction, Junction, Map, Point, Problem, Select, Source, Surface,
    Trajectory,
};
use costate_runtime::Model;
use polar_coast_hand::PolarCoastHand;
use polar_mass_hand::PolarMassHand;

const PM: PolarMassHand = PolarMassHand;
const PC: PolarCoastHand = PolarCoastHand;
const THRUST: [f64; 3] = [1.0, 0.1405, 0.0749];

fn options() -> Options {
    Options::new(1e-13, 1e-13)
}

/// `y0 = (r, theta, u, v, m) = (1, 0, 0, 1, 1)`, costates `(z0, 0, z1, z2, z3)`.
fn initial() -> costate_runtime::shooting::InitialState<'static> {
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

/// Compares every boundary's `Dy` and `dt` with central differences of shots.
fn assert_matches_differences(problem: &Problem<'_>, z: &[f64], rel: f64) -> f64 {
    let traj = problem.shoot(z, true).expect("nominal shot");
    let k = z.len();
    let mut worst = 0.0f64;
    let mut plus = Vec::new();
    let mut minus = Vec::new();
    for j in 0..k {
        let h = rel * z[j].abs().max(1.0);
        let mut zp = z.to_vec();
        zp[j] += h;
        plus.push(problem.shoot(&zp, false).expect("shot +h"));
        zp[j] = z[j] - h;
        minus.push(problem.shoot(&zp, false).expect("shot -h"));
        let hh = 2.0 * h;
        for (a, arc) in traj.arcs.iter().enumerate() {
            for (which, b) in [("start", &arc.start), ("end", &arc.end)] {
                let bp = pick(&plus[j], a, which);
                let bm = pick(&minus[j], a, which);
                let n = b.y.len();
                let fd: Vec<f64> = (0..n).map(|r| (bp.y[r] - bm.y[r]) / hh).collect();
                let an: Vec<f64> = (0..n).map(|r| b.dy[r * k + j]).collect();
                let size = an.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let err = an
                    .iter()
                    .zip(&fd)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                if size > 1e-12 {
                    let relerr = err / size;
                    worst = worst.max(relerr);
                    assert!(
                        relerr < 1e-6,
                        "arc {a} {which}, unknown {j}: integrated {an:?}\n differenced {fd:?}\n rel err {relerr:e}"
                    );
                } else {
                    assert!(
                        err < 1e-7,
                        "arc {a} {which}, unknown {j}: zero column vs {fd:?}"
                    );
                }
                let dt_fd = (bp.t - bm.t) / hh;
                assert!(
                    (b.dt[j] - dt_fd).abs() < 1e-6 * b.dt[j].abs().max(1e-3),
                    "arc {a} {which}, unknown {j}: dt {} vs {dt_fd}",
                    b.dt[j]
                );
            }
        }
    }
    worst
}

fn pick<'t>(t: &'t Trajectory, arc: usize, which: &str) -> &'t costate_runtime::shooting::Boundary {
    t.boundary(if which == "start" {
        Point::Start(arc)
    } else {
        Point::End(arc)
    })
    .unwrap()
}

#[test]
fn fixture_jacobians_match_differences_of_the_rhs() {
    for (model, y, p) in [
        (
            &PM as &dyn Model,
            vec![1.1, 0.3, 0.05, 0.9, 0.8, -1.2, 0.0, 0.7, 1.3, 0.2],
            THRUST.to_vec(),
        ),
        (
            &PC as &dyn Model,
            vec![1.1, 0.3, 0.05, 0.9, -1.2, 0.1, 0.7, 1.3],
            vec![1.0],
        ),
    ] {
        let n = model.dim();
        let mut jac = vec![0.0; n * n];
        model.jacobian(0.0, &y, &p, &mut jac);
        for c in 0..n {
            let h = 1e-6;
            let (mut yp, mut ym) = (y.clone(), y.clone());
            yp[c] += h;
            ym[c] -= h;
            let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
            model.rhs(0.0, &yp, &p, &mut fp);
            model.rhs(0.0, &ym, &p, &mut fm);
            for r in 0..n {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                assert!(
                    (jac[r * n + c] - fd).abs() < 1e-8,
                    "{} J[{r}][{c}] {} vs {fd}",
                    model.name(),
                    jac[r * n + c]
                );
            }
        }
        // The state equations are the costate gradient of H (a check of the fixture).
        let mut f = vec![0.0; n];
        model.rhs(0.0, &y, &p, &mut f);
        let m = n / 2;
        for i in 0..n {
            let h = 1e-6;
            let (mut yp, mut ym) = (y.clone(), y.clone());
            yp[i] += h;
            ym[i] -= h;
            let dh =
                (model.hamiltonian(0.0, &yp, &p) - model.hamiltonian(0.0, &ym, &p)) / (2.0 * h);
            let expect = if i < m { -f[i + m] } else { f[i - m] };
            assert!(
                (dh - expect).abs() < 1e-8,
                "{} dH/dy[{i}] {dh} vs {expect}",
                model.name()
            );
        }
    }
}

#[test]
fn fixed_end_arc() {
    let problem = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::At(3.32)),
        4,
        options(),
    );
    let worst = assert_matches_differences(&problem, &[-1.0, 0.5, 1.2, 0.1], 1e-5);
    assert!(worst < 1e-6);
}

/// Two powered arcs with different thrust, joined at an unknown switching time:
/// the right-hand side jumps there, so (B12) is what makes the partials right.
#[test]
fn unknown_switching_time() {
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)),
        5,
        options(),
    );
    problem
        .arcs
        .push(Arc::new(&PM, vec![1.0, 0.05, 0.02], End::At(3.0)));
    problem.junctions.push(Box::new(Select::identity(10)));
    let z = [-1.0, 0.5, 1.2, 0.1, 1.4];
    assert_matches_differences(&problem, &z, 1e-5);
    // Without the jump term the partials with respect to the switching time
    // would be S(t1) unchanged; check that the jump really is exercised.
    let traj = problem.shoot(&z, true).unwrap();
    let (a, b) = (&traj.arcs[0].end, &traj.arcs[1].start);
    let jump: f64 = (0..10).map(|r| (a.f[r] - b.f[r]).abs()).sum();
    assert!(
        jump > 1e-3,
        "right-hand side should be discontinuous: {jump}"
    );
}

struct RadiusAbove(f64);
impl EventFunction for RadiusAbove {
    fn value(&self, _t: f64, y: &[f64], _p: &[f64]) -> f64 {
        y[0] - self.0
    }
    fn gradient(&self, _t: f64, _y: &[f64], _p: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        g[0] = 1.0;
        0.0
    }
}

/// A powered arc that ends when r reaches 1.05 (a closure-style event), then a
/// coast at lower thrust that ends where u falls through zero (a declared
/// model function): `dt = -dg/g'` twice.
#[test]
fn event_ended_arcs() {
    let g = RadiusAbove(1.05);
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            THRUST.to_vec(),
            End::Event {
                surface: Surface::Custom(&g),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        ),
        4,
        options(),
    );
    problem.arcs.push(Arc::new(
        &PM,
        vec![1.0, 0.0, 0.0],
        End::Event {
            surface: Surface::Function(0),
            direction: Direction::Falling,
            t_max: 20.0,
        },
    ));
    problem.junctions.push(Box::new(Select::identity(10)));
    let z = [-1.0, 0.5, 1.2, 0.1];
    let traj = problem.shoot(&z, true).unwrap();
    assert!((traj.arcs[0].end.y[0] - 1.05).abs() < 1e-12);
    assert!(traj.arcs[1].end.y[2].abs() < 1e-12);
    assert!(traj.arcs[1].end.dt.iter().any(|d| d.abs() > 1e-3));
    assert_matches_differences(&problem, &z, 1e-5);
}

/// Drop (m, lam_m) into a coast model at an unknown time, coast until u falls
/// through zero, then add them back (m from an unknown, lam_m fixed) for a final
/// powered arc to a fixed time.
#[test]
fn junctions_that_drop_and_add_states() {
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)),
        6,
        options(),
    );
    problem.arcs.push(Arc::new(
        &PC,
        vec![1.0],
        End::Event {
            surface: Surface::Function(0),
            direction: Direction::Falling,
            t_max: 30.0,
        },
    ));
    problem
        .arcs
        .push(Arc::new(&PM, THRUST.to_vec(), End::At(4.5)));
    let drop: Vec<Source> = [0, 1, 2, 3, 5, 6, 7, 8]
        .into_iter()
        .map(Source::Slot)
        .collect();
    let mut add: Vec<Source> = (0..4).map(Source::Slot).collect();
    add.push(Source::Unknown(5));
    add.extend((4..8).map(Source::Slot));
    add.push(Source::Value(0.3));
    problem.junctions.push(Box::new(Select { sources: drop }));
    problem.junctions.push(Box::new(Select { sources: add }));
    let z = [-1.0, 0.5, 1.2, 0.1, 1.0, 0.9];
    let traj = problem.shoot(&z, true).unwrap();
    assert_eq!(traj.arcs[1].start.y.len(), 8);
    assert_eq!(traj.arcs[2].start.y.len(), 10);
    assert!(
        traj.arcs[1].end.t < 4.5,
        "coast must end before the fixed final time"
    );
    assert_matches_differences(&problem, &z, 1e-5);
}

/// A nonlinear junction that depends on the time and on an unknown multiplier:
/// `lam_u+ = lam_u- + nu r-` (a costate jump) and `theta+ = theta- + 0.2 t`.
#[test]
fn nonlinear_junction_with_costate_jump() {
    let map = Map {
        output_dim: 10,
        value: Box::new(|t, y, z, out| {
            out.copy_from_slice(y);
            out[7] = y[7] + z[4] * y[0];
            out[1] = y[1] + 0.2 * t;
        }),
        jacobian: Box::new(|_t, y, z, jy, jt, jz| {
            for i in 0..10 {
                jy[i * 10 + i] = 1.0;
            }
            jy[7 * 10] = z[4];
            jt[1] = 0.2;
            jz[7 * 5 + 4] = y[0];
        }),
    };
    assert_eq!(map.output_dim(10), 10);
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::Unknown(3)),
        5,
        options(),
    );
    // Here z3 is the switching time and lam_m0 is fixed by the initial state closure.
    problem.initial = Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
        y.copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, z[0], 0.0, z[1], z[2], 0.1]);
        if let Some(d) = d {
            for (c, slot) in [5, 7, 8].into_iter().enumerate() {
                d[slot * 5 + c] = 1.0;
            }
        }
    });
    problem
        .arcs
        .push(Arc::new(&PM, THRUST.to_vec(), End::At(3.0)));
    problem.junctions.push(Box::new(map));
    assert_matches_differences(&problem, &[-1.0, 0.5, 1.2, 1.3, 0.4], 1e-5);
}

#[test]
fn event_never_reached_and_negative_duration_are_errors() {
    use costate_runtime::shooting::ShootingError;
    let g = RadiusAbove(50.0);
    let problem = Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            THRUST.to_vec(),
            End::Event {
                surface: Surface::Custom(&g),
                direction: Direction::Rising,
                t_max: 2.0,
            },
        ),
        4,
        options(),
    );
    let e = problem.shoot(&[-1.0, 0.5, 1.2, 0.1], true).unwrap_err();
    assert!(
        matches!(e, ShootingError::EventNotReached { arc: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("never reached"));

    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)),
        5,
        options(),
    );
    problem
        .arcs
        .push(Arc::new(&PM, THRUST.to_vec(), End::At(1.0)));
    problem.junctions.push(Box::new(Select::identity(10)));
    let e = problem
        .shoot(&[-1.0, 0.5, 1.2, 0.1, 2.0], false)
        .unwrap_err();
    assert!(
        matches!(e, ShootingError::NegativeDuration { arc: 1, .. }),
        "{e}"
    );
    let e = problem.shoot(&[-1.0, 0.5, 1.2, 0.1], false).unwrap_err();
    assert!(matches!(e, ShootingError::Setup(_)), "{e}");
}

/// A parameter that is a Newton unknown (the thrust of the first arc, which
/// ends on an event, so the surface crossing moves with it too), then a
/// second arc whose end time is an unknown.
#[test]
fn parameter_unknowns() {
    let g = RadiusAbove(1.05);
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            THRUST.to_vec(),
            End::Event {
                surface: Surface::Custom(&g),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        )
        .with_param_unknown(1, 4),
        6,
        options(),
    );
    problem
        .arcs
        .push(Arc::new(&PM, vec![1.0, 0.05, 0.02], End::Unknown(5)).with_param_unknown(2, 4));
    problem.junctions.push(Box::new(Select::identity(10)));
    let z = [-1.0, 0.5, 1.2, 0.1, 0.12, 2.5];
    let traj = problem.shoot(&z, true).unwrap();
    assert!(
        traj.arcs[0].end.dt[4].abs() > 1e-2,
        "thrust must move the event"
    );
    assert_matches_differences(&problem, &z, 1e-5);
}

/// Time-dependent inputs: the thrust follows `T(t) = 0.1405 (1 + 0.5 sin 2t)`
/// through the input hook, on an arc that ends on an event and one that ends at
/// an unknown time.
#[test]
fn time_dependent_inputs() {
    let thrust = |t: f64, p: &mut [f64]| p[1] = 0.1405 * (1.0 + 0.5 * (2.0 * t).sin());
    let g = RadiusAbove(1.05);
    let mut problem = Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            THRUST.to_vec(),
            End::Event {
                surface: Surface::Custom(&g),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        )
        .with_inputs(&thrust),
        5,
        options(),
    );
    problem
        .arcs
        .push(Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)).with_inputs(&thrust));
    problem.junctions.push(Box::new(Select::identity(10)));
    let z = [-1.0, 0.5, 1.2, 0.1, 2.5];
    let with = problem.shoot(&z, false).unwrap();
    let mut constant = Problem::single(
        0.0,
        initial(),
        Arc::new(&PM, THRUST.to_vec(), End::At(1.0)),
        5,
        options(),
    );
    constant.arcs[0].end = problem.arcs[0].end;
    let without = constant.shoot(&z, false).unwrap();
    assert!(
        (with.arcs[0].end.t - without.arcs[0].end.t).abs() > 1e-3,
        "the input must matter"
    );
    assert_matches_differences(&problem, &z, 1e-5);
}

/// Orbital energy `v.v/2 - gm/r` as an event (given by two closures): the
/// energy cut-off of TN D-5117, whose `delta t_f = -delta H / H'` in (B14) is
/// the generic `dt = -dg/g'`.
#[test]
fn energy_cut_off_as_in_b14() {
    let e = EventClosures(
        |_t: f64, y: &[f64], _p: &[f64]| 0.5 * (y[2] * y[2] + y[3] * y[3]) - 1.0 / y[0] + 0.48,
        |_t: f64, y: &[f64], _p: &[f64], g: &mut [f64]| {
            g[0] = 1.0 / (y[0] * y[0]);
            g[2] = y[2];
            g[3] = y[3];
            0.0
        },
    );
    let problem = Problem::single(
        0.0,
        initial(),
        Arc::new(
            &PM,
            THRUST.to_vec(),
            End::Event {
                surface: Surface::Custom(&e),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        ),
        4,
        options(),
    );
    let z = [-1.0, 0.5, 1.2, 0.1];
    let traj = problem.shoot(&z, true).unwrap();
    let yf = &traj.last().y;
    assert!((0.5 * (yf[2] * yf[2] + yf[3] * yf[3]) - 1.0 / yf[0] + 0.48).abs() < 1e-12);
    assert_matches_differences(&problem, &z, 1e-5);
}

/// With the sensitivities in the step-size control the integrator takes more
/// steps at the same tolerance, and the partials still match the differences.
#[test]
fn sensitivities_under_error_control() {
    let two_arcs = |control: bool| {
        let mut p = Problem::single(
            0.0,
            initial(),
            Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)),
            5,
            options(),
        );
        p.arcs
            .push(Arc::new(&PM, vec![1.0, 0.05, 0.02], End::At(3.0)));
        p.junctions.push(Box::new(Select::identity(10)));
        p.control_sensitivities = control;
        p
    };
    let z = [-1.0, 0.5, 1.2, 0.1, 1.4];
    let state_only = two_arcs(false).shoot(&z, true).unwrap().steps();
    let controlled = two_arcs(true);
    let steps = controlled.shoot(&z, true).unwrap().steps();
    assert!(steps > state_only, "{steps} vs {state_only}");
    assert_matches_differences(&controlled, &z, 1e-5);
}

/// A [`Flow`] that is the model's own integration (its Jacobian the
/// integrated state transition matrix): the shooting's handling of a mapped
/// arc (`S(t1) = Phi S(t0)`, the end time through `F dt`, junctions after it)
/// must then give the integrated arc's boundaries and sensitivities.
struct IntegratedFlow(&'static PolarMassHand);

impl costate_runtime::shooting::Flow for IntegratedFlow {
    fn name(&self) -> &str {
        "integrated"
    }
    fn check(&self, _model: &dyn Model, _p: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn map(
        &self,
        t0: f64,
        y0: &[f64],
        t1: f64,
        p: &[f64],
        y1: &mut [f64],
        jac: Option<&mut [f64]>,
    ) -> Result<(), String> {
        let n = y0.len();
        let init: costate_runtime::shooting::InitialState<'_> =
            Box::new(move |z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
                y.copy_from_slice(z);
                if let Some(d) = d {
                    for i in 0..n {
                        d[i * n + i] = 1.0;
                    }
                }
            });
        let prob = Problem::single(
            t0,
            init,
            Arc::new(self.0, p.to_vec(), End::At(t1)),
            n,
            options(),
        );
        let traj = prob.shoot(y0, jac.is_some()).map_err(|e| e.to_string())?;
        y1.copy_from_slice(&traj.last().y);
        if let Some(j) = jac {
            j.copy_from_slice(&traj.last().dy);
        }
        Ok(())
    }
}

static PM_STATIC: PolarMassHand = PolarMassHand;
static INTEGRATED: IntegratedFlow = IntegratedFlow(&PM_STATIC);

#[test]
fn arcs_mapped_by_a_flow() {
    let build = |mapped: bool| {
        let mut problem = Problem::single(
            0.0,
            initial(),
            Arc::new(&PM, THRUST.to_vec(), End::Unknown(4)),
            6,
            options(),
        );
        let mut coast = Arc::new(&PM, vec![1.0, 0.05, 0.02], End::Unknown(5));
        if mapped {
            coast = coast.with_flow(&INTEGRATED);
        }
        problem.arcs.push(coast);
        problem
            .arcs
            .push(Arc::new(&PM, THRUST.to_vec(), End::At(3.5)));
        problem.junctions.push(Box::new(Select::identity(10)));
        problem.junctions.push(Box::new(Select::identity(10)));
        problem
    };
    let z = [-1.0, 0.5, 1.2, 0.1, 1.4, 2.6];
    let (mapped, integrated) = (build(true), build(false));
    let (tm, ti) = (
        mapped.shoot(&z, true).unwrap(),
        integrated.shoot(&z, true).unwrap(),
    );
    assert_eq!(tm.arcs[1].steps, 0);
    for a in 0..3 {
        for (bm, bi) in [
            (&tm.arcs[a].start, &ti.arcs[a].start),
            (&tm.arcs[a].end, &ti.arcs[a].end),
        ] {
            for (x, y) in bm.y.iter().zip(&bi.y).chain(bm.dy.iter().zip(&bi.dy)) {
                assert!(
                    (x - y).abs() < 1e-9 * (1.0 + y.abs()),
                    "arc {a}: {x} vs {y}"
                );
            }
        }
    }
    assert_matches_differences(&mapped, &z, 1e-5);
    // A mapped arc ends at a time.
    let mut bad = build(true);
    bad.arcs[1].end = End::Event {
        surface: Surface::Function(0),
        direction: Direction::Either,
        t_max: 10.0,
    };
    assert!(matches!(
        bad.shoot(&z, false),
        Err(costate_runtime::shooting::ShootingError::Setup(m)) if m.contains("not on an event")
    ));
}
