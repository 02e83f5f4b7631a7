//! DOP853 on two-body orbits: return after one period, first integrals,
//! backward integration, and events at periapsis and apoapsis.

mod common;

use common::kepler::{angular_momentum, energy, period};
use costate_runtime::integrate::{
    Direction, Dop853, Event, Flow, Observer, Options, StepView, Stop,
};

const GM: f64 = 1.0;

fn two_body(_t: f64, y: &[f64], dy: &mut [f64]) {
    let r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    let r3 = r2 * r2.sqrt();
    for i in 0..3 {
        dy[i] = y[3 + i];
        dy[3 + i] = -GM * y[i] / r3;
    }
}

/// Periapsis state of an inclined orbit with semi-major axis `a`, eccentricity `e`.
fn periapsis(a: f64, e: f64) -> [f64; 6] {
    let rp = a * (1.0 - e);
    let vp = (GM * (1.0 + e) / rp).sqrt();
    let inc = 0.3_f64;
    [rp, 0.0, 0.0, 0.0, vp * inc.cos(), vp * inc.sin()]
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn orbit_returns_after_one_period() {
    // The tolerance bounds the local error per step; over one revolution the
    // global error is up to a few hundred times larger (more for e = 0.9,
    // where periapsis passage amplifies it), which is what the bounds allow.
    for &(e, tol, bound) in &[
        (0.1, 1e-12, 1e-10),
        (0.5, 1e-12, 5e-10),
        (0.9, 1e-12, 1e-8),
        (0.9, 1e-14, 2e-10),
        (0.5, 1e-14, 1e-11),
    ] {
        let y0 = periapsis(1.0, e);
        let mut y = y0;
        let mut integ = Dop853::new(Options::new(tol, tol));
        let out = integ
            .integrate_to(&mut two_body, 0.0, period(GM, 1.0), &mut y)
            .unwrap();
        assert_eq!(out.stop, Stop::Reached);
        let err = max_abs_diff(&y, &y0);
        println!(
            "e = {e}: rtol {tol:e}: {} accepted, {} rejected, {} evaluations, return error {err:.3e}",
            out.stats.accepted, out.stats.rejected, out.stats.evaluations
        );
        assert!(err < bound, "e = {e}: return error {err:e}");
        assert!(out.stats.accepted > 10);
    }
}

#[test]
fn error_decreases_with_tolerance() {
    let y0 = periapsis(1.0, 0.5);
    let mut errs = Vec::new();
    for tol in [1e-6, 1e-9, 1e-12] {
        let mut y = y0;
        let mut integ = Dop853::new(Options::new(tol, tol));
        integ
            .integrate_to(&mut two_body, 0.0, period(GM, 1.0), &mut y)
            .unwrap();
        errs.push(max_abs_diff(&y, &y0));
    }
    println!("return errors at rtol 1e-6, 1e-9, 1e-12: {errs:?}");
    assert!(
        errs[0] > 10.0 * errs[1] && errs[1] > 10.0 * errs[2],
        "{errs:?}"
    );
    // Tolerance proportionality: the global error tracks the tolerance within
    // a few orders of magnitude.
    assert!(errs[0] < 1e-4 && errs[1] < 1e-7);
}

#[test]
fn energy_and_angular_momentum_conserved_over_ten_orbits() {
    let y0 = periapsis(1.0, 0.7);
    let (e0, h0) = (energy(GM, &y0), angular_momentum(&y0));
    let mut y = y0;
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut worst_e: f64 = 0.0;
    let mut worst_h: f64 = 0.0;
    struct Watch<'a> {
        e0: f64,
        h0: [f64; 3],
        worst_e: &'a mut f64,
        worst_h: &'a mut f64,
    }
    impl Observer for Watch<'_> {
        fn on_step(&mut self, step: &StepView<'_>) -> Flow {
            let e = energy(GM, step.y);
            let h = angular_momentum(step.y);
            *self.worst_e = self.worst_e.max((e - self.e0).abs());
            for (hi, h0i) in h.iter().zip(&self.h0) {
                *self.worst_h = self.worst_h.max((hi - h0i).abs());
            }
            Flow::Continue
        }
    }
    let mut watch = Watch {
        e0,
        h0,
        worst_e: &mut worst_e,
        worst_h: &mut worst_h,
    };
    let out = integ
        .integrate(
            &mut two_body,
            0.0,
            10.0 * period(GM, 1.0),
            &mut y,
            &mut [],
            &mut watch,
        )
        .unwrap();
    println!(
        "10 orbits e=0.7: {} steps, max |dE| {worst_e:.2e}, max |dh| {worst_h:.2e}",
        out.stats.accepted
    );
    assert!(worst_e < 1e-10, "energy drift {worst_e:e}");
    assert!(worst_h < 1e-10, "angular momentum drift {worst_h:e}");
}

#[test]
fn backward_integration_retraces_forward() {
    let y0 = periapsis(1.3, 0.4);
    let t1 = 7.5;
    let mut y = y0;
    let mut integ = Dop853::new(Options::new(1e-13, 1e-13));
    let fwd = integ.integrate_to(&mut two_body, 0.0, t1, &mut y).unwrap();
    assert_eq!(fwd.t, t1);
    let back = integ.integrate_to(&mut two_body, t1, 0.0, &mut y).unwrap();
    assert_eq!(back.t, 0.0);
    let err = max_abs_diff(&y, &y0);
    assert!(err < 1e-10, "forward-backward error {err:e}");
}

#[test]
fn apoapsis_and_periapsis_events_at_half_periods() {
    // r . v is zero at periapsis (rising through zero) and apoapsis (falling).
    let y0 = periapsis(1.0, 0.6);
    let tp = period(GM, 1.0);
    let rdotv = |_t: f64, y: &[f64]| y[0] * y[3] + y[1] * y[4] + y[2] * y[5];
    // At rtol 1e-14 the numerical orbit is close enough to the analytic one
    // that the located times can be compared with T/2 and T to 1e-12.
    let mut integ = Dop853::new(Options::new(1e-14, 1e-14));

    let mut y = y0;
    let mut events = [Event::new(rdotv).direction(Direction::Falling)];
    let out = integ
        .integrate(&mut two_body, 0.0, 2.0 * tp, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    println!(
        "apoapsis located at {:.15}, expected {:.15}, error {:.2e}",
        out.t,
        tp / 2.0,
        (out.t - tp / 2.0).abs()
    );
    assert!(
        (out.t - tp / 2.0).abs() < 1e-12,
        "apoapsis at {} vs {}",
        out.t,
        tp / 2.0
    );
    // The state there is the apoapsis: radius a (1 + e).
    let r = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
    assert!((r - 1.6).abs() < 1e-11);

    // Starting on the event surface (r . v = 0 at periapsis) does not trigger;
    // the next rising crossing is the next periapsis.
    let mut y = y0;
    let mut events = [Event::new(rdotv).rising()];
    let out = integ
        .integrate(&mut two_body, 0.0, 2.0 * tp, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    assert!(
        (out.t - tp).abs() < 1e-12,
        "periapsis at {} vs {}",
        out.t,
        tp
    );

    // Backwards: the previous apoapsis is at -T/2.
    let mut y = y0;
    let mut events = [Event::new(rdotv)];
    let out = integ
        .integrate(&mut two_body, 0.0, -2.0 * tp, &mut y, &mut events, &mut ())
        .unwrap();
    assert!(
        (out.t + tp / 2.0).abs() < 1e-12,
        "backward apoapsis at {}",
        out.t
    );
}

#[test]
fn step_count_grows_like_the_eighth_root_of_the_tolerance() {
    // For an order-8 controller, the number of steps scales as tol^(-1/8):
    // four decades of tolerance cost a factor 10^(1/2) ~ 3.2 in steps.
    let steps = |tol: f64| {
        let mut y = periapsis(1.0, 0.3);
        let mut integ = Dop853::new(Options::new(tol, tol));
        let out = integ
            .integrate_to(&mut two_body, 0.0, 3.0 * period(GM, 1.0), &mut y)
            .unwrap();
        out.stats.accepted as f64
    };
    let ratio = steps(1e-13) / steps(1e-9);
    assert!(ratio > 2.4 && ratio < 4.2, "step ratio {ratio}");
}
