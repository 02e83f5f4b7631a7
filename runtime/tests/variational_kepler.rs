//! Variational propagation of the two-body problem with costates: the
//! integrated STM and parameter sensitivities against central differences of
//! whole trajectories, symplecticity, the input hook, and error control.

mod common;

use common::checks::{
    jacobian_vs_differences, relative_max_diff, significant_digits, symplectic_defect,
};
use common::kepler::{periapsis_state, period, Kepler};
use costate_runtime::integrate::{Dop853, Event, IntegrationError, Options, Stop};
use costate_runtime::variational::{Differences, Propagator, SensitivityControl};
use costate_runtime::Model;

const P: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
const LAM: [f64; 6] = [0.3, -0.2, 0.1, 0.5, 0.4, -0.6];

fn y0() -> [f64; 12] {
    periapsis_state(1.0, 1.0, 0.3, 0.4, LAM)
}

#[test]
fn fixture_jacobians_match_differences() {
    let y = y0();
    let p = [1.0, 0.01, -0.02, 0.03];
    let d = jacobian_vs_differences(&Kepler, 0.0, &y, &p);
    assert!(d < 1e-8, "Jacobian vs differences {d:e}");
}

#[test]
fn stm_matches_central_differences_of_trajectories() {
    let t1 = 0.6 * period(1.0, 1.0);
    // Sensitivities riding on the state's steps (not the default), so that
    // the state is bit for bit the differenced runs' central state.
    let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-13, 1e-13))
        .unwrap()
        .with_sensitivity_control(SensitivityControl::StateOnly);
    let mut y = y0();
    let mut phi = vec![0.0; 144];
    let out = prop
        .propagate_stm(0.0, t1, &mut y, &mut phi, &mut [])
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);

    let mut y_fd = [0.0; 12];
    let mut phi_fd = vec![0.0; 144];
    prop.finite_differences(
        0.0,
        t1,
        &y0(),
        None,
        &[],
        Differences::central(1e-5),
        &mut [],
        &mut y_fd,
        &mut phi_fd,
    )
    .unwrap();
    assert_eq!(
        y, y_fd,
        "the STM does not perturb the state's step sequence"
    );
    let digits = significant_digits(&phi, &phi_fd, 1e-3);
    let rel = relative_max_diff(&phi, &phi_fd);
    println!("Kepler STM vs central differences: {digits:.1} significant digits, max rel diff {rel:.2e}, {} steps", out.stats.accepted);
    assert!(rel < 1e-7, "relative difference {rel:e}");
    assert!(digits > 6.5, "only {digits} significant digits");

    // Fourth-order differences remove most of the O(h^2) truncation error.
    prop.finite_differences(
        0.0,
        t1,
        &y0(),
        None,
        &[],
        Differences::central4(2e-4),
        &mut [],
        &mut y_fd,
        &mut phi_fd,
    )
    .unwrap();
    let digits4 = significant_digits(&phi, &phi_fd, 1e-3);
    println!("Kepler STM vs fourth-order differences: {digits4:.1} digits");
    assert!(digits4 > 8.0, "only {digits4} significant digits");
}

#[test]
fn stm_is_symplectic() {
    // The canonical system of any Hamiltonian is symplectic in (x, lambda).
    let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = y0();
    let mut phi = vec![0.0; 144];
    prop.propagate_stm(0.0, 2.5 * period(1.0, 1.0), &mut y, &mut phi, &mut [])
        .unwrap();
    let scale = phi.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let defect = symplectic_defect(&phi, 12);
    println!("Kepler STM over 2.5 orbits: max |Phi| {scale:.1}, symplectic defect {defect:.2e}");
    assert!(scale > 10.0, "the STM should have grown (secular drift)");
    assert!(defect < 1e-9 * scale * scale, "defect {defect:e}");
}

#[test]
fn parameter_and_direction_sensitivities_match_differences() {
    // Two seeded directions (a position and a costate direction) and the
    // parameters gm and a[1] (an input slot, held constant here since the
    // propagator has no input hook).
    let t1 = 4.0;
    let mut dirs = vec![0.0; 24];
    dirs[0] = 1.0; // r[0]
    dirs[12 + 9] = 0.6; // lam_v[0]
    dirs[12 + 10] = -0.8; // lam_v[1]
    let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = y0();
    let mut s = vec![0.0; 48];
    s[..24].copy_from_slice(&dirs);
    prop.propagate_sensitivities(0.0, t1, &mut y, &mut s, &[0, 2], &mut [], &mut ())
        .unwrap();
    let mut y_fd = [0.0; 12];
    let mut s_fd = vec![0.0; 48];
    prop.finite_differences(
        0.0,
        t1,
        &y0(),
        Some(&dirs),
        &[0, 2],
        Differences::central4(2e-4),
        &mut [],
        &mut y_fd,
        &mut s_fd,
    )
    .unwrap();
    for c in 0..4 {
        let d = significant_digits(&s[c * 12..(c + 1) * 12], &s_fd[c * 12..(c + 1) * 12], 1e-3);
        println!("column {c}: {d:.1} digits");
        assert!(d > 8.0, "column {c}: {d} digits");
    }
}

#[test]
fn sensitivity_error_control_takes_more_steps_and_still_agrees() {
    let t1 = 0.6 * period(1.0, 1.0);
    let run = |control: SensitivityControl| {
        let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-11, 1e-11))
            .unwrap()
            .with_sensitivity_control(control);
        let mut y = y0();
        let mut phi = vec![0.0; 144];
        let out = prop
            .propagate_stm(0.0, t1, &mut y, &mut phi, &mut [])
            .unwrap();
        (phi, out.stats.accepted)
    };
    let (phi_state, n_state) = run(SensitivityControl::StateOnly);
    let (phi_all, n_all) = run(SensitivityControl::Include {
        rtol: 1e-11,
        atol: 1e-11,
    });
    println!("steps: state-only {n_state}, with sensitivities {n_all}");
    assert!(n_all >= n_state);
    assert!(relative_max_diff(&phi_all, &phi_state) < 1e-8);
}

#[test]
fn input_hook_supplies_time_dependent_thrust() {
    // a(t) = 0.01 (cos t, sin t, 0) through the input slots p[1..4] must give
    // the same trajectory as integrating that acceleration directly.
    let accel = |t: f64| [0.01 * t.cos(), 0.01 * t.sin(), 0.0];
    let inputs = move |t: f64, p: &mut [f64]| p[1..4].copy_from_slice(&accel(t));
    let opts = Options::new(1e-12, 1e-12);
    let mut prop = Propagator::with_inputs(&Kepler, &P, inputs, opts.clone()).unwrap();
    let mut y = y0();
    prop.propagate(0.0, 5.0, &mut y, &mut [], &mut ()).unwrap();

    let mut direct = |t: f64, y: &[f64], dy: &mut [f64]| {
        let mut p = P;
        p[1..4].copy_from_slice(&accel(t));
        Kepler.rhs(t, y, &p, dy);
    };
    let mut y_direct = y0();
    Dop853::new(opts)
        .integrate_to(&mut direct, 0.0, 5.0, &mut y_direct)
        .unwrap();
    assert_eq!(y, y_direct);
    // And the thrust did something.
    let mut y_coast = y0();
    Propagator::new(&Kepler, &P, Options::new(1e-12, 1e-12))
        .unwrap()
        .propagate(0.0, 5.0, &mut y_coast, &mut [], &mut ())
        .unwrap();
    assert!((y[0] - y_coast[0]).abs() > 1e-3);
}

#[test]
fn events_see_the_state_part_and_stop_with_sensitivities() {
    let rdotv = |_t: f64, z: &[f64]| z[0] * z[3] + z[1] * z[4] + z[2] * z[5];
    let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-13, 1e-13))
        .unwrap()
        .with_sensitivity_control(SensitivityControl::StateOnly);
    let mut y = y0();
    let mut phi = vec![0.0; 144];
    let mut events = [Event::new(rdotv).falling()];
    let out = prop
        .propagate_stm(0.0, 10.0, &mut y, &mut phi, &mut events)
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    let tp = period(1.0, 1.0);
    assert!((out.t - tp / 2.0).abs() < 1e-11, "apoapsis at {}", out.t);
    // State-only propagation takes the same steps and stops at the same time.
    let mut y2 = y0();
    let mut events = [Event::new(rdotv).falling()];
    let out2 = prop
        .propagate(0.0, 10.0, &mut y2, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.t, out2.t);
    assert_eq!(y, y2);
}

#[test]
fn shape_errors_are_typed() {
    assert!(matches!(
        Propagator::new(&Kepler, &[1.0], Options::default()),
        Err(IntegrationError::DimensionMismatch {
            expected: 4,
            got: 1
        })
    ));
    let mut prop = Propagator::new(&Kepler, &P, Options::default()).unwrap();
    let mut y = y0();
    assert!(prop
        .propagate_stm(0.0, 1.0, &mut y, &mut [0.0; 10], &mut [])
        .is_err());
    assert!(prop
        .propagate(0.0, 1.0, &mut y[..5], &mut [], &mut ())
        .is_err());
    let mut s = [0.0; 12];
    assert!(prop
        .propagate_sensitivities(0.0, 1.0, &mut y, &mut s, &[7], &mut [], &mut ())
        .is_err());
    assert!(Propagator::new(&Kepler, &P, Options::new(-1.0, 1.0)).is_err());
}

#[test]
fn backward_stm_inverts_forward_stm() {
    let t1 = 3.0;
    let mut prop = Propagator::new(&Kepler, &P, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = y0();
    let mut fwd = vec![0.0; 144];
    prop.propagate_stm(0.0, t1, &mut y, &mut fwd, &mut [])
        .unwrap();
    let mut back = vec![0.0; 144];
    prop.propagate_stm(t1, 0.0, &mut y, &mut back, &mut [])
        .unwrap();
    let start = y0();
    for i in 0..12 {
        assert!((y[i] - start[i]).abs() < 1e-11, "state {i} did not return");
    }
    // back * fwd = I (column-major products).
    let mut worst: f64 = 0.0;
    for c in 0..12 {
        for r in 0..12 {
            let v: f64 = (0..12).map(|k| back[k * 12 + r] * fwd[c * 12 + k]).sum();
            worst = worst.max((v - if r == c { 1.0 } else { 0.0 }).abs());
        }
    }
    assert!(worst < 1e-9, "back * fwd - I = {worst:e}");
}

#[test]
fn sensitivity_control_with_vector_state_tolerances() {
    use costate_runtime::integrate::Tol;
    let opts = Options::new(1.0, 1.0)
        .with_tolerances(Tol::Vector(vec![1e-12; 12]), Tol::Vector(vec![1e-12; 12]));
    let mut prop = Propagator::new(&Kepler, &P, opts)
        .unwrap()
        .with_sensitivity_control(SensitivityControl::Include {
            rtol: 1e-12,
            atol: 1e-12,
        });
    let mut y = y0();
    let mut phi = vec![0.0; 144];
    let out = prop
        .propagate_stm(0.0, 2.0, &mut y, &mut phi, &mut [])
        .unwrap();
    let mut y_fd = [0.0; 12];
    let mut phi_fd = vec![0.0; 144];
    prop.finite_differences(
        0.0,
        2.0,
        &y0(),
        None,
        &[],
        Differences::central4(2e-4),
        &mut [],
        &mut y_fd,
        &mut phi_fd,
    )
    .unwrap();
    let digits = significant_digits(&phi, &phi_fd, 1e-3);
    assert!(
        digits > 7.5,
        "{digits} digits after {} steps",
        out.stats.accepted
    );
    // The tolerance vectors survive the swap: a second call takes the same steps.
    let mut y2 = y0();
    let out2 = prop
        .propagate_stm(0.0, 2.0, &mut y2, &mut phi, &mut [])
        .unwrap();
    assert_eq!(out.stats, out2.stats);
}
