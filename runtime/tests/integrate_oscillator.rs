//! DOP853 and RK4 against the harmonic oscillator's closed form; dense
//! output; event location against analytic crossings.

use std::f64::consts::PI;

use costate_runtime::integrate::{
    Dop853, Event, Flow, Observer, Options, Rk4, Sampler, StepView, Stop, Tol,
};

/// `x'' = -w^2 x` as `y = (x, x')`.
const W: f64 = 2.3;

fn oscillator(_t: f64, y: &[f64], dy: &mut [f64]) {
    dy[0] = y[1];
    dy[1] = -W * W * y[0];
}

/// Closed form from `y(0) = (1, 0.5)`.
fn exact(t: f64) -> [f64; 2] {
    let (a, b) = (1.0, 0.5 / W);
    [
        a * (W * t).cos() + b * (W * t).sin(),
        W * (-a * (W * t).sin() + b * (W * t).cos()),
    ]
}

#[test]
fn matches_closed_form_forward_and_backward() {
    for t1 in [10.0, -10.0] {
        let mut y = exact(0.0);
        let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
        let out = integ
            .integrate_to(&mut oscillator, 0.0, t1, &mut y)
            .unwrap();
        assert_eq!(out.t, t1);
        let ex = exact(t1);
        let err = (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs());
        assert!(err < 1e-10, "t1 = {t1}: error {err:e}");
    }
}

#[test]
fn vector_tolerances_are_respected_per_component() {
    // A loose tolerance on the velocity only still keeps the coupled error
    // bounded by the loose value; a tight one on both is far more accurate.
    let run = |rtol: Vec<f64>, atol: Vec<f64>| {
        let mut y = exact(0.0);
        let opts = Options::new(1.0, 1.0).with_tolerances(Tol::Vector(rtol), Tol::Vector(atol));
        let mut integ = Dop853::new(opts);
        let out = integ
            .integrate_to(&mut oscillator, 0.0, 5.0, &mut y)
            .unwrap();
        let ex = exact(5.0);
        (
            (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()),
            out.stats.accepted,
        )
    };
    let (tight, n_tight) = run(vec![1e-12, 1e-12], vec![1e-12, 1e-12]);
    let (loose, n_loose) = run(vec![1e-12, 1e-5], vec![1e-12, 1e-5]);
    assert!(tight < 1e-10);
    assert!(n_loose <= n_tight);
    assert!(loose < 1e-3);
}

#[test]
fn dense_output_matches_closed_form_inside_steps() {
    let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.025).collect();
    let mut values = vec![0.0; times.len() * 2];
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut sampler = Sampler::new(&times, &mut values);
    let out = integ
        .integrate(&mut oscillator, 0.0, 10.0, &mut y, &mut [], &mut sampler)
        .unwrap();
    assert_eq!(sampler.filled(), times.len());
    let mut worst: f64 = 0.0;
    for (i, &t) in times.iter().enumerate() {
        let ex = exact(t);
        worst = worst
            .max((values[2 * i] - ex[0]).abs())
            .max((values[2 * i + 1] - ex[1]).abs());
    }
    println!(
        "dense output: {} steps for {} samples, worst error {worst:.2e}",
        out.stats.accepted,
        times.len()
    );
    // Far more samples than steps, so most are interpolated.
    assert!(out.stats.accepted < times.len() / 3);
    assert!(worst < 1e-10, "dense output error {worst:e}");
}

#[test]
fn zero_crossings_located_to_1e_12() {
    // x(t) = A cos(w t - d) with tan d = b/a: zeros at t_k = (d + pi/2 + k pi)/w.
    let d = (0.5 / W).atan2(1.0);
    let zero = |k: i32| (d + PI / 2.0 + k as f64 * PI) / W;

    struct Log {
        hits: Vec<(usize, f64)>,
    }
    impl Observer for Log {
        fn on_event(&mut self, index: usize, t: f64, _y: &[f64]) -> Flow {
            self.hits.push((index, t));
            Flow::Continue
        }
    }
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-13, 1e-13));
    let mut events = [
        Event::new(|_t, y: &[f64]| y[0]).falling().terminal(false),
        Event::new(|_t, y: &[f64]| y[0]).rising().terminal(false),
    ];
    let mut log = Log { hits: Vec::new() };
    let out = integ
        .integrate(&mut oscillator, 0.0, 10.0, &mut y, &mut events, &mut log)
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);
    // Zeros in (0, 10): k = 0 .. while t_k < 10; x starts positive, so even
    // k are falling (event 0) and odd k rising (event 1).
    let expected: Vec<f64> = (0..).map(zero).take_while(|&t| t < 10.0).collect();
    assert_eq!(log.hits.len(), expected.len());
    let mut worst: f64 = 0.0;
    for (k, (&(index, t), &te)) in log.hits.iter().zip(&expected).enumerate() {
        assert_eq!(index, k % 2, "crossing {k} reported by the wrong event");
        worst = worst.max((t - te).abs());
    }
    println!("{} crossings, worst time error {worst:.2e}", expected.len());
    assert!(worst < 1e-12, "event time error {worst:e}");
}

#[test]
fn terminal_event_returns_state_there() {
    // Stop when x'(t) = 0 from above; the state there is x = -A (first minimum).
    let amplitude = (1.0_f64 + (0.5 / W).powi(2)).sqrt();
    let d = (0.5 / W).atan2(1.0);
    let t_min = (d + PI) / W;
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-13, 1e-13));
    let mut events = [Event::new(|_t, y: &[f64]| y[1]).rising()];
    let out = integ
        .integrate(&mut oscillator, 0.0, 10.0, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    assert!((out.t - t_min).abs() < 1e-12, "{} vs {t_min}", out.t);
    assert!((y[0] + amplitude).abs() < 1e-12);
    assert!(y[1].abs() < 1e-11);
}

#[test]
fn time_event_and_earliest_of_several_terminal_events() {
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut events = [
        Event::new(|t, _y: &[f64]| t - 3.0),
        Event::new(|t, _y: &[f64]| t - 1.234_567_890_123),
        Event::new(|t, _y: &[f64]| t - 2.0),
    ];
    let out = integ
        .integrate(&mut oscillator, 0.0, 10.0, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 1 });
    assert!((out.t - 1.234_567_890_123).abs() < 1e-13);
    let ex = exact(out.t);
    assert!((y[0] - ex[0]).abs() < 1e-10);
}

#[test]
fn observer_can_stop() {
    struct StopAfter(usize);
    impl Observer for StopAfter {
        fn on_step(&mut self, _s: &StepView<'_>) -> Flow {
            self.0 -= 1;
            if self.0 == 0 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        }
    }
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-10, 1e-10));
    let out = integ
        .integrate(
            &mut oscillator,
            0.0,
            10.0,
            &mut y,
            &mut [],
            &mut StopAfter(3),
        )
        .unwrap();
    assert_eq!(out.stop, Stop::Observer);
    assert_eq!(out.stats.accepted, 3);
    let ex = exact(out.t);
    assert!(out.t > 0.0 && out.t < 10.0);
    assert!((y[0] - ex[0]).abs() < 1e-8);
}

#[test]
fn rk4_matches_closed_form_with_fourth_order_error() {
    let mut rk = Rk4::new();
    let err = |n: usize, rk: &mut Rk4| {
        let mut y = exact(0.0);
        rk.integrate(&mut oscillator, 0.0, 2.0, n, &mut y).unwrap();
        let ex = exact(2.0);
        (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs())
    };
    let (e1, e2) = (err(200, &mut rk), err(400, &mut rk));
    let order = (e1 / e2).log2();
    assert!((order - 4.0).abs() < 0.1, "RK4 order {order}");
    assert!(e2 < 1e-7);
}

#[test]
fn backward_events_are_reported_in_backward_time_order() {
    // From t = 10 back to 0, the zeros of x are met in decreasing order.
    let d = (0.5 / W).atan2(1.0);
    let zero = |k: i32| (d + PI / 2.0 + k as f64 * PI) / W;
    struct Log(Vec<(usize, f64)>);
    impl Observer for Log {
        fn on_event(&mut self, index: usize, t: f64, _y: &[f64]) -> Flow {
            self.0.push((index, t));
            Flow::Continue
        }
    }
    let mut y = exact(10.0);
    let mut integ = Dop853::new(Options::new(1e-13, 1e-13));
    // Large steps, so several crossings of different events share a step.
    integ.options.h_init = Some(2.0);
    let mut events = [
        Event::new(|_t, y: &[f64]| y[0]).terminal(false),
        Event::new(|t, _y: &[f64]| t - 4.321).terminal(false),
    ];
    let mut log = Log(Vec::new());
    let out = integ
        .integrate(&mut oscillator, 10.0, 0.0, &mut y, &mut events, &mut log)
        .unwrap();
    assert_eq!(out.stop, Stop::Reached);
    let mut expected: Vec<(usize, f64)> = (0..)
        .map(zero)
        .take_while(|&t| t < 10.0)
        .map(|t| (0, t))
        .collect();
    expected.push((1, 4.321));
    expected.sort_by(|a, b| b.1.total_cmp(&a.1));
    assert_eq!(log.0.len(), expected.len());
    for (got, want) in log.0.iter().zip(&expected) {
        assert_eq!(got.0, want.0);
        assert!((got.1 - want.1).abs() < 1e-12, "{got:?} vs {want:?}");
    }
    let ex = exact(0.0);
    assert!((y[0] - ex[0]).abs() < 1e-10);
}

#[test]
fn event_exactly_at_the_end_point_stops_there() {
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut events = [Event::new(|t, _y: &[f64]| t - 2.5).rising()];
    let out = integ
        .integrate(&mut oscillator, 0.0, 2.5, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    assert_eq!(out.t, 2.5);
    let ex = exact(2.5);
    assert!((y[0] - ex[0]).abs() < 1e-10);
}

#[test]
fn step_bound_and_backward_sampling() {
    struct Widths(f64);
    impl Observer for Widths {
        fn on_step(&mut self, step: &StepView<'_>) -> Flow {
            self.0 = self.0.max((step.t - step.t_old).abs());
            Flow::Continue
        }
    }
    let mut y = exact(6.0);
    let mut integ = Dop853::new(Options::new(1e-9, 1e-9).with_h_max(0.05));
    let mut widths = Widths(0.0);
    integ
        .integrate(&mut oscillator, 6.0, 0.0, &mut y, &mut [], &mut widths)
        .unwrap();
    assert!(widths.0 <= 0.05 + 1e-15, "widest step {}", widths.0);

    // Sampling backwards: times in decreasing order.
    let times = [5.9, 4.0, 2.5, 0.3, 0.0];
    let mut values = [0.0; 10];
    let mut y = exact(6.0);
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut sampler = Sampler::new(&times, &mut values);
    integ
        .integrate(&mut oscillator, 6.0, 0.0, &mut y, &mut [], &mut sampler)
        .unwrap();
    assert_eq!(sampler.filled(), times.len());
    for (i, &t) in times.iter().enumerate() {
        let ex = exact(t);
        assert!((values[2 * i] - ex[0]).abs() < 1e-10, "sample at {t}");
        assert!((values[2 * i + 1] - ex[1]).abs() < 1e-10, "sample at {t}");
    }
}

#[test]
fn event_on_an_exact_interpolant_is_located_to_rounding() {
    // y = (t, t^2) is reproduced exactly by the integrator and its
    // interpolant, so the located times are limited only by rounding.
    let mut sys = |t: f64, _y: &[f64], dy: &mut [f64]| {
        dy[0] = 1.0;
        dy[1] = 2.0 * t;
    };
    let mut y = [0.0, 0.0];
    let mut integ = Dop853::new(Options::new(1e-10, 1e-10).with_h_init(0.9));
    let target = 0.7_f64;
    let mut events = [Event::new(move |_t, y: &[f64]| y[1] - target * target)];
    let out = integ
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut events, &mut ())
        .unwrap();
    assert_eq!(out.stop, Stop::Event { index: 0 });
    assert!(
        (out.t - target).abs() < 4.0 * f64::EPSILON,
        "{} vs {target}",
        out.t
    );
    assert!((y[0] - target).abs() < 4.0 * f64::EPSILON);
}

#[test]
fn events_cost_nothing_on_steps_without_a_crossing() {
    // The interpolant is built only on a step where some g changed sign, so a
    // never-crossing event leaves the evaluation count unchanged, and a single
    // crossing adds exactly the three dense-output stages.
    let run = |events: &mut [Event<'_>]| {
        let mut y = exact(0.0);
        let mut integ = Dop853::new(Options::new(1e-11, 1e-11));
        integ
            .integrate(&mut oscillator, 0.0, 1.0, &mut y, events, &mut ())
            .unwrap()
            .stats
    };
    let plain = run(&mut []);
    let never = run(&mut [Event::new(|_t, y: &[f64]| y[0] - 100.0)]);
    assert_eq!(plain, never);
    let once = run(&mut [Event::new(|t, _y: &[f64]| t - 0.5).terminal(false)]);
    assert_eq!(once.accepted, plain.accepted);
    assert_eq!(once.evaluations, plain.evaluations + 3);
}
