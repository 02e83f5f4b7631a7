//! Verner's 9(8) pair (`Method::Vern9`): observed convergence order 9 with
//! fixed steps, adaptive runs against the exact solution and DOP853, what it
//! refuses (events, dense output), and the four-lane integrator against the
//! one-wide one, lane by lane.

use costate_runtime::integrate::{
    Dop853, Event, Flow, IntegrationError, Method, Observer, Options, StepView, Stop, Vern9x4,
};
use costate_runtime::lanes::F64x4;

/// `y' = -2 t y^2`, `y(0) = 1`: `y = 1 / (1 + t^2)`; plus a rotation pair
/// driven by `cos t`, so the system is nonlinear, vector-valued and
/// non-autonomous (the tree conditions beyond the linear ones matter).
fn sys(t: f64, y: &[f64], dy: &mut [f64]) {
    dy[0] = -2.0 * t * y[0] * y[0];
    dy[1] = -y[2] * t.cos();
    dy[2] = y[1] * t.cos();
}

/// The same system over four lanes, written with the same operations in
/// the same order as `sys`, so each lane computes exactly what `sys` does.
fn sys4(t: F64x4, y: &[F64x4], dy: &mut [F64x4]) {
    let c = t.cos();
    dy[0] = F64x4::splat(-2.0) * t * y[0] * y[0];
    dy[1] = -y[2] * c;
    dy[2] = y[1] * c;
}

fn exact(t: f64) -> [f64; 3] {
    let s = t.sin();
    [1.0 / (1.0 + t * t), s.cos(), s.sin()]
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn vern9(rtol: f64, atol: f64) -> Options {
    Options::new(rtol, atol).with_method(Method::Vern9)
}

/// The Kepler problem with eccentricity 0.5, one period (2 pi): the exact
/// solution returns to the start.
fn kepler(_t: f64, y: &[f64], dy: &mut [f64]) {
    let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = -y[0] / r3;
    dy[3] = -y[1] / r3;
}

#[test]
fn fixed_steps_converge_with_order_nine() {
    let e0: f64 = 0.5;
    let start = [1.0 - e0, 0.0, 0.0, ((1.0 + e0) / (1.0 - e0)).sqrt()];
    let err = |steps: usize| {
        let mut y = start;
        let mut integ = Dop853::new(vern9(1e-10, 1e-10));
        let stats = integ
            .fixed_steps(
                &mut kepler,
                0.0,
                std::f64::consts::TAU,
                steps,
                &mut y,
                &mut (),
            )
            .unwrap();
        assert_eq!(stats.evaluations, 16 * steps);
        max_diff(&y, &start)
    };
    // 30, 60 and 120 steps keep the error (1e-6 to 3e-12) a thousand times
    // above rounding; at 160 steps (1.6e-13) the rounding of the stage sums
    // moved the observed order by 0.3.
    let e: Vec<f64> = [30, 60, 120].iter().map(|&n| err(n)).collect();
    let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("fixed-step errors {e:?}, observed orders {orders:?}");
    for p in &orders {
        assert!(*p > 8.5 && *p < 9.7, "observed order {p} (errors {e:?})");
    }
}

#[test]
fn adaptive_runs_meet_the_tolerance_and_agree_with_dop853() {
    let ex = exact(3.0);
    let mut last_err = f64::INFINITY;
    for tol in [1e-6, 1e-9, 1e-12] {
        let mut y = exact(0.0);
        let out = Dop853::new(vern9(tol, tol))
            .integrate(&mut sys, 0.0, 3.0, &mut y, &mut [], &mut ())
            .unwrap();
        assert_eq!(out.stop, Stop::Reached);
        assert_eq!(out.t, 3.0);
        let err = max_diff(&y, &ex);
        println!("tol {tol:e}: {:?}, err {err:e}", out.stats);
        assert!(err < 50.0 * tol, "tol {tol:e}: error {err:e}");
        assert!(err < last_err, "tighter tolerance, smaller error");
        last_err = err;
        assert_eq!(
            out.stats.evaluations,
            1 + 16 * out.stats.accepted + 15 * out.stats.rejected,
            "the start, the first-step heuristic, one per stage, stage 0 kept over rejections and not formed after the last step"
        );
    }
    let (mut a, mut b) = (exact(0.0), exact(0.0));
    Dop853::new(vern9(1e-13, 1e-13))
        .integrate_to(&mut sys, 0.0, 3.0, &mut a)
        .unwrap();
    Dop853::new(Options::new(1e-13, 1e-13))
        .integrate_to(&mut sys, 0.0, 3.0, &mut b)
        .unwrap();
    assert!(max_diff(&a, &b) < 2e-12, "{}", max_diff(&a, &b));
}

#[test]
fn backwards_integration_returns_to_the_start() {
    let mut y = exact(0.0);
    let mut integ = Dop853::new(vern9(1e-12, 1e-12));
    integ.integrate_to(&mut sys, 0.0, 3.0, &mut y).unwrap();
    let out = integ.integrate_to(&mut sys, 3.0, 0.0, &mut y).unwrap();
    assert_eq!(out.t, 0.0);
    assert!(max_diff(&y, &exact(0.0)) < 1e-10);
}

#[test]
fn events_and_dense_output_are_refused() {
    let mut y = exact(0.0);
    let mut integ = Dop853::new(vern9(1e-10, 1e-10));
    let mut events = [Event::new(|_t, y: &[f64]| y[1])];
    let err = integ
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut events, &mut ())
        .unwrap_err();
    assert!(matches!(err, IntegrationError::Unsupported { .. }), "{err}");

    struct Dense;
    impl Observer for Dense {
        fn wants_dense(&self) -> bool {
            true
        }
    }
    let err = integ
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut [], &mut Dense)
        .unwrap_err();
    assert!(matches!(err, IntegrationError::Unsupported { .. }), "{err}");
    assert_eq!(y, exact(0.0), "a refused call leaves the state alone");
}

#[test]
fn observers_see_every_accepted_step_and_can_stop() {
    struct Count {
        steps: usize,
        t_last: f64,
        stop_after: usize,
    }
    impl Observer for Count {
        fn on_step(&mut self, step: &StepView<'_>) -> Flow {
            assert!(step.dense.is_none());
            assert_eq!(step.t_old, self.t_last, "steps are contiguous");
            self.t_last = step.t;
            self.steps += 1;
            if self.steps == self.stop_after {
                Flow::Stop
            } else {
                Flow::Continue
            }
        }
    }
    let mut y = exact(0.0);
    let mut obs = Count {
        steps: 0,
        t_last: 0.0,
        stop_after: usize::MAX,
    };
    let out = Dop853::new(vern9(1e-10, 1e-10))
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut [], &mut obs)
        .unwrap();
    assert_eq!(obs.steps, out.stats.accepted);
    assert_eq!(obs.t_last, 3.0);

    let mut y = exact(0.0);
    let mut obs = Count {
        steps: 0,
        t_last: 0.0,
        stop_after: 3,
    };
    let out = Dop853::new(vern9(1e-10, 1e-10))
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut [], &mut obs)
        .unwrap();
    assert_eq!(out.stop, Stop::Observer);
    assert_eq!(out.t, obs.t_last);
    assert!(out.t < 3.0);
}

/// Four initial states of different sizes (so the lanes take different
/// step sequences), in lanes.
fn four_starts() -> [[f64; 3]; 4] {
    [
        [1.0, 1.0, 0.0],
        [3.0, 0.5, 0.2],
        [0.2, -2.0, 1.0],
        [8.0, 0.1, -0.3],
    ]
}

fn to_lanes(starts: &[[f64; 3]; 4]) -> Vec<F64x4> {
    (0..3)
        .map(|i| F64x4(std::array::from_fn(|l| starts[l][i])))
        .collect()
}

#[test]
fn each_lane_takes_exactly_the_steps_of_the_one_wide_integrator() {
    for (t0, t1, tol) in [(0.0, 3.0, 1e-12), (0.0, 3.0, 1e-7), (0.0, -2.0, 1e-10)] {
        let starts = four_starts();
        let mut y4 = to_lanes(&starts);
        let results = Vern9x4::new(vern9(tol, tol)).integrate(&mut sys4, t0, t1, &mut y4, 4);
        let mut accepted = Vec::new();
        for (l, start) in starts.iter().enumerate() {
            let mut y = *start;
            let scalar = Dop853::new(vern9(tol, tol))
                .integrate_to(&mut sys, t0, t1, &mut y)
                .unwrap();
            let lane = results[l].clone().unwrap();
            assert_eq!(lane.t, t1);
            assert_eq!(lane.stats.accepted, scalar.stats.accepted, "lane {l}");
            assert_eq!(lane.stats.rejected, scalar.stats.rejected, "lane {l}");
            for i in 0..3 {
                assert_eq!(y4[i].0[l], y[i], "lane {l}, component {i}, tol {tol:e}");
            }
            accepted.push(lane.stats.accepted);
        }
        println!("accepted steps by lane: {accepted:?}");
        assert!(
            accepted.iter().any(|&a| a != accepted[0]),
            "the lanes should not all take the same steps: {accepted:?}"
        );
    }
}

#[test]
fn inactive_and_failing_lanes_leave_the_others_alone() {
    let mut starts = four_starts();
    starts[1][0] = f64::NAN;
    let mut y4 = to_lanes(&starts);
    let results = Vern9x4::new(vern9(1e-10, 1e-10)).integrate(&mut sys4, 0.0, 3.0, &mut y4, 3);
    assert_eq!(results[1], Err(IntegrationError::NonFiniteInput));
    for l in [0, 2] {
        let mut y = starts[l];
        Dop853::new(vern9(1e-10, 1e-10))
            .integrate_to(&mut sys, 0.0, 3.0, &mut y)
            .unwrap();
        assert_eq!(results[l].as_ref().unwrap().t, 3.0);
        for i in 0..3 {
            assert_eq!(y4[i].0[l], y[i]);
        }
    }
    // Lane 3 was not active: untouched.
    for i in 0..3 {
        assert_eq!(y4[i].0[3], starts[3][i]);
    }
}

#[test]
fn a_lane_that_hits_the_step_limit_fails_alone() {
    let starts = four_starts();
    let mut y4 = to_lanes(&starts);
    // Lane 3 (the largest start) needs the most steps: find a limit the
    // others meet and it does not.
    let steps: Vec<usize> = starts
        .iter()
        .map(|s| {
            let mut y = *s;
            Dop853::new(vern9(1e-12, 1e-12))
                .integrate_to(&mut sys, 0.0, 3.0, &mut y)
                .unwrap()
                .stats
                .steps()
        })
        .collect();
    let most = *steps.iter().max().unwrap();
    let others = steps.iter().filter(|&&s| s < most).max().copied().unwrap();
    let options = vern9(1e-12, 1e-12).with_max_steps(others);
    let results = Vern9x4::new(options).integrate(&mut sys4, 0.0, 3.0, &mut y4, 4);
    for (l, s) in steps.iter().enumerate() {
        if *s == most {
            assert!(
                matches!(results[l], Err(IntegrationError::MaxSteps { .. })),
                "{:?}",
                results[l]
            );
        } else {
            assert_eq!(results[l].as_ref().unwrap().t, 3.0, "lane {l}");
        }
    }
}
