//! Convergence orders of DOP853 with fixed steps: 8 for the solution, 7 for
//! the dense output (local error h^8), measured on a nonlinear problem with a
//! known solution. A single wrong digit in the tableau drops these.

use costate_runtime::integrate::{Dop853, Flow, Observer, Options, StepView};

/// `y' = -2 t y^2`, `y(0) = 1`: `y = 1 / (1 + t^2)`; plus a linear rotation
/// component pair so the system is vector-valued and non-autonomous.
fn sys(t: f64, y: &[f64], dy: &mut [f64]) {
    dy[0] = -2.0 * t * y[0] * y[0];
    dy[1] = -y[2] * t.cos();
    dy[2] = y[1] * t.cos();
}

fn exact(t: f64) -> [f64; 3] {
    let s = t.sin();
    [1.0 / (1.0 + t * t), s.cos(), s.sin()]
}

fn global_error(steps: usize) -> f64 {
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::default());
    integ
        .fixed_steps(&mut sys, 0.0, 3.0, steps, &mut y, &mut ())
        .unwrap();
    let ex = exact(3.0);
    y.iter()
        .zip(ex)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn solution_converges_with_order_eight() {
    let e: Vec<f64> = [6, 12, 24].iter().map(|&n| global_error(n)).collect();
    let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("fixed-step errors {e:?}, observed orders {orders:?}");
    for p in &orders {
        assert!(*p > 7.5 && *p < 9.5, "observed order {p} (errors {e:?})");
    }
}

struct DenseError {
    worst: f64,
}

impl Observer for DenseError {
    fn wants_dense(&self) -> bool {
        true
    }
    fn on_step(&mut self, step: &StepView<'_>) -> Flow {
        let dense = step.dense.unwrap();
        // Error of the interpolant relative to the local solution through
        // y_old: measured against the exact solution, minus the global error
        // already present at the step start (small next to h^8 here).
        for frac in [0.2, 0.5, 0.7] {
            let t = step.t_old + frac * (step.t - step.t_old);
            let ex = exact(t);
            for (i, e) in ex.iter().enumerate() {
                self.worst = self.worst.max((dense.component(i, t) - e).abs());
            }
        }
        Flow::Continue
    }
}

#[test]
fn dense_output_converges_with_order_seven_or_better() {
    let run = |steps: usize| {
        let mut y = exact(0.0);
        let mut integ = Dop853::new(Options::default());
        let mut obs = DenseError { worst: 0.0 };
        integ
            .fixed_steps(&mut sys, 0.0, 3.0, steps, &mut y, &mut obs)
            .unwrap();
        obs.worst
    };
    let (e1, e2) = (run(10), run(20));
    let order = (e1 / e2).log2();
    println!("dense errors {e1:e} {e2:e}, observed order {order}");
    assert!(order > 6.8, "dense output order {order}");
}

#[test]
fn dense_output_interpolates_step_ends_exactly() {
    struct Ends {
        worst: f64,
    }
    impl Observer for Ends {
        fn wants_dense(&self) -> bool {
            true
        }
        fn on_step(&mut self, step: &StepView<'_>) -> Flow {
            let d = step.dense.unwrap();
            for i in 0..3 {
                self.worst = self
                    .worst
                    .max((d.component(i, step.t_old) - step.y_old[i]).abs());
                self.worst = self.worst.max((d.component(i, step.t) - step.y[i]).abs());
            }
            Flow::Continue
        }
    }
    let mut y = exact(0.0);
    let mut integ = Dop853::new(Options::new(1e-9, 1e-9));
    let mut ends = Ends { worst: 0.0 };
    integ
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut [], &mut ends)
        .unwrap();
    assert!(ends.worst < 1e-15, "{}", ends.worst);
}
