//! Newton-Raphson on algebraic systems with known roots, and on systems that must
//! fail with a typed report.

use costate_runtime::newton::{solve, NewtonError, Options, Residual, System, Unknown};

/// A system given by closures, for tests.
struct Algebraic<F> {
    unknowns: Vec<Unknown>,
    residuals: Vec<Residual>,
    f: F,
    evaluations: usize,
}

impl<F> Algebraic<F>
where
    F: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String>,
{
    fn new(n: usize, f: F) -> Self {
        Algebraic {
            unknowns: (0..n).map(|i| Unknown::new(format!("x{i}"), 1.0)).collect(),
            residuals: (0..n)
                .map(|i| Residual::new(format!("r{i}"), 1.0))
                .collect(),
            f,
            evaluations: 0,
        }
    }
}

impl<F> System for Algebraic<F>
where
    F: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String>,
{
    type Error = String;
    fn unknowns(&self) -> &[Unknown] {
        &self.unknowns
    }
    fn residuals(&self) -> &[Residual] {
        &self.residuals
    }
    fn evaluate(&mut self, x: &[f64], r: &mut [f64], j: Option<&mut [f64]>) -> Result<(), String> {
        self.evaluations += 1;
        (self.f)(x, r, j)
    }
}

/// Rosenbrock's gradient-free form: R = (10 (y - x^2), 1 - x), root (1, 1).
fn rosenbrock(x: &[f64], r: &mut [f64], j: Option<&mut [f64]>) -> Result<(), String> {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
    if let Some(j) = j {
        j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0]);
    }
    Ok(())
}

#[test]
fn rosenbrock_converges_quadratically() {
    let mut s = Algebraic::new(2, rosenbrock);
    let rep = solve(&mut s, &[-1.2, 1.0], &Options::default());
    assert!(rep.converged(), "{rep}");
    assert!((rep.x[0] - 1.0).abs() < 1e-12 && (rep.x[1] - 1.0).abs() < 1e-12);
    assert!(rep.residual_norm < 1e-10);
    // The history is monotone in the residual norm (the line search guarantees it).
    for w in rep.iterations.windows(2) {
        assert!(w[1].residual_norm < w[0].residual_norm);
    }
    assert_eq!(rep.unknown("x1"), Some(rep.x[1]));
    let text = rep.to_string();
    assert!(text.contains("converged"), "{text}");
    assert_eq!(text.lines().count(), rep.iterations.len() + 2 + 2);
    assert!(text.contains("\n  r1 = "), "{text}");
}

#[test]
fn scaling_makes_badly_scaled_unknowns_converge_alike() {
    // x0 ~ 1e6 (seconds), x1 ~ 1e-3: root (2e6, 3e-3).
    let f = |x: &[f64], r: &mut [f64], j: Option<&mut [f64]>| {
        r[0] = (x[0] / 1e6).powi(2) - 4.0 + (x[1] / 1e-3 - 3.0);
        r[1] = (x[1] / 1e-3).powi(3) - 27.0;
        if let Some(j) = j {
            j.copy_from_slice(&[
                2.0 * x[0] / 1e12,
                1e3,
                0.0,
                3.0 * (x[1] / 1e-3).powi(2) * 1e3,
            ]);
        }
        Ok(())
    };
    let mut s = Algebraic::new(2, f);
    s.unknowns[0].scale = 1e6;
    s.unknowns[1].scale = 1e-3;
    let rep = solve(&mut s, &[1e6, 1e-3], &Options::default());
    assert!(rep.converged(), "{rep}");
    assert!((rep.x[0] / 2e6 - 1.0).abs() < 1e-10);
    assert!((rep.x[1] / 3e-3 - 1.0).abs() < 1e-10);
}

#[test]
fn damping_rescues_a_full_step_that_overshoots() {
    // atan(x) = 0 from x0 = 3: undamped Newton diverges (|x| grows each step).
    let f = |x: &[f64], r: &mut [f64], j: Option<&mut [f64]>| {
        r[0] = x[0].atan();
        if let Some(j) = j {
            j[0] = 1.0 / (1.0 + x[0] * x[0]);
        }
        Ok(())
    };
    let mut s = Algebraic::new(1, f);
    let rep = solve(&mut s, &[3.0], &Options::default());
    assert!(rep.converged(), "{rep}");
    assert!(rep.x[0].abs() < 1e-10);
    assert!(
        rep.iterations[0].damping < 1.0,
        "first step should be damped"
    );
}

#[test]
fn trial_points_that_fail_to_evaluate_are_backtracked_from() {
    // ln(x) - 1 = 0 is undefined for x <= 0; the full Newton step from x = 10 is
    // -10 (ln 10 - 1) = -13, which lands there.
    let f = |x: &[f64], r: &mut [f64], j: Option<&mut [f64]>| {
        if x[0] <= 0.0 {
            return Err("event never reached".to_string());
        }
        r[0] = x[0].ln() - 1.0;
        if let Some(j) = j {
            j[0] = 1.0 / x[0];
        }
        Ok(())
    };
    let mut s = Algebraic::new(1, f);
    let rep = solve(&mut s, &[10.0], &Options::default());
    assert!(rep.converged(), "{rep}");
    assert!((rep.x[0] - std::f64::consts::E).abs() < 1e-9);
    assert!(rep.iterations[0].damping <= 0.5);
}

#[test]
fn singular_jacobian_is_reported_with_the_history() {
    // R = (x + y - 2, 2x + 2y - 4.1): parallel lines, no root, singular J.
    let f = |x: &[f64], r: &mut [f64], j: Option<&mut [f64]>| {
        r[0] = x[0] + x[1] - 2.0;
        r[1] = 2.0 * x[0] + 2.0 * x[1] - 4.1;
        if let Some(j) = j {
            j.copy_from_slice(&[1.0, 1.0, 2.0, 2.0]);
        }
        Ok(())
    };
    let mut s = Algebraic::new(2, f);
    let rep = solve(&mut s, &[0.0, 0.0], &Options::default());
    assert!(!rep.converged());
    assert!(
        matches!(
            rep.outcome,
            Err(NewtonError::SingularJacobian { iteration: 0, .. })
        ),
        "{rep}"
    );
    assert!(rep.to_string().contains("singular Jacobian"));
    assert!(rep.residual_norm > 0.1);
}

#[test]
fn a_system_without_a_root_fails_in_the_line_search() {
    // x^2 + 1 = 0: Newton wanders, the residual cannot drop below 1.
    let f = |x: &[f64], r: &mut [f64], j: Option<&mut [f64]>| {
        r[0] = x[0] * x[0] + 1.0;
        if let Some(j) = j {
            j[0] = 2.0 * x[0];
        }
        Ok(())
    };
    let mut s = Algebraic::new(1, f);
    let rep = solve(&mut s, &[0.7], &Options::default());
    assert!(!rep.converged());
    match &rep.outcome {
        Err(NewtonError::LineSearchFailed { residual_norm, .. }) => assert!(*residual_norm >= 1.0),
        Err(NewtonError::SingularJacobian { .. }) => {}
        other => panic!("unexpected outcome {other:?}\n{rep}"),
    }
    assert!(!rep.iterations.is_empty());
}

#[test]
fn iteration_limit_is_reported() {
    let mut s = Algebraic::new(2, rosenbrock);
    let opts = Options {
        max_iterations: 1,
        ..Options::default()
    };
    let rep = solve(&mut s, &[-1.2, 1.0], &opts);
    assert!(
        matches!(
            rep.outcome,
            Err(NewtonError::IterationLimit { iterations: 1, .. })
        ),
        "{rep}"
    );
    assert_eq!(rep.iterations.len(), 2);
}

#[test]
fn non_finite_residuals_and_failed_first_evaluation_are_typed() {
    let f = |x: &[f64], r: &mut [f64], _j: Option<&mut [f64]>| {
        r[0] = (x[0] - 1.0).ln();
        Ok(())
    };
    let mut s = Algebraic::new(1, f);
    let rep = solve(&mut s, &[0.5], &Options::default());
    assert!(
        matches!(&rep.outcome, Err(NewtonError::NonFinite { name, .. }) if name == "r0"),
        "{rep}"
    );

    let g =
        |_x: &[f64], _r: &mut [f64], _j: Option<&mut [f64]>| Err("event never reached".to_string());
    let mut s = Algebraic::new(1, g);
    let rep = solve(&mut s, &[0.5], &Options::default());
    assert!(
        matches!(&rep.outcome, Err(NewtonError::Evaluation { iteration: 0, source }) if source == "event never reached"),
        "{rep}"
    );
    assert!(rep.to_string().contains("event never reached"));
}

#[test]
fn bad_setup_is_an_error_not_a_panic() {
    let mut s = Algebraic::new(2, rosenbrock);
    let rep = solve(&mut s, &[1.0], &Options::default());
    assert!(matches!(rep.outcome, Err(NewtonError::BadSetup(_))));
    let rep = solve(&mut s, &[f64::NAN, 1.0], &Options::default());
    assert!(matches!(rep.outcome, Err(NewtonError::BadSetup(_))));
    s.unknowns[0].scale = 0.0;
    let rep = solve(&mut s, &[1.0, 1.0], &Options::default());
    assert!(matches!(rep.outcome, Err(NewtonError::BadSetup(_))));
    assert_eq!(s.evaluations, 0);
}

/// A residual function with its optional Jacobian.
type Residuals = fn(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String>;

/// Evaluations with a Jacobian, without one, and the first unknown of each.
type Log = std::cell::RefCell<(usize, usize, Vec<f64>)>;

/// A residual closure (what [`Algebraic`] evaluates).
trait Evaluate: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String> {}
impl<F: FnMut(&[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), String>> Evaluate for F {}

/// Counts evaluations with and without the Jacobian, and records the points.
fn counting(f: Residuals, log: &Log) -> impl Evaluate + '_ {
    move |x, r, j| {
        let mut l = log.borrow_mut();
        if j.is_some() {
            l.0 += 1;
        } else {
            l.1 += 1;
        }
        l.2.push(x[0]);
        f(x, r, j)
    }
}

/// R = (x0^2 - 2, x1 - x0): full Newton steps from (1.5, 1) converge.
fn sqrt2(x: &[f64], r: &mut [f64], j: Option<&mut [f64]>) -> Result<(), String> {
    r[0] = x[0] * x[0] - 2.0;
    r[1] = x[1] - x[0];
    if let Some(j) = j {
        j.copy_from_slice(&[2.0 * x[0], 0.0, -1.0, 1.0]);
    }
    Ok(())
}

/// R = atan(x): Newton's full steps diverge from |x| > 1.39, so the line
/// search must damp the first steps, and the later ones are full.
fn atan(x: &[f64], r: &mut [f64], j: Option<&mut [f64]>) -> Result<(), String> {
    r[0] = x[0].atan();
    if let Some(j) = j {
        j[0] = 1.0 / (1.0 + x[0] * x[0]);
    }
    Ok(())
}

#[test]
fn after_a_full_step_the_next_trial_point_is_shot_once_with_its_jacobian() {
    // Full steps from the start: every trial after the first full step is
    // evaluated with its Jacobian, so only the first trial goes without one
    // and only its point is shot twice.
    let log = std::cell::RefCell::new((0, 0, Vec::new()));
    let mut s = Algebraic::new(2, counting(sqrt2, &log));
    let rep = solve(&mut s, &[1.5, 1.0], &Options::default());
    assert!(rep.converged(), "{rep}");
    let (with_j, without_j, _) = log.borrow().clone();
    let steps = rep.steps();
    assert!(rep
        .iterations
        .iter()
        .all(|i| i.step_norm == 0.0 || i.damping == 1.0));
    assert_eq!(
        with_j + without_j,
        steps + 2,
        "one evaluation per point but one"
    );
    assert_eq!(without_j, 1, "only the first trial is residual-only");
}

#[test]
fn a_rejected_trial_with_its_jacobian_falls_back_to_the_line_search() {
    // From x = 1.5 the first full step overshoots (rejected, damped); once
    // full steps are accepted their trials carry the Jacobian. The root and
    // the damped history are those of the plain line search.
    let log = std::cell::RefCell::new((0, 0, Vec::new()));
    let mut s = Algebraic::new(1, counting(atan, &log));
    let rep = solve(&mut s, &[1.5], &Options::default());
    assert!(rep.converged(), "{rep}");
    assert!(rep.x[0].abs() < 1e-10);
    assert!(rep.iterations[0].damping < 1.0, "{rep}");
    let full = rep.iterations.iter().filter(|i| i.damping == 1.0).count();
    assert!(full >= 2, "{rep}");
    let (with_j, _, points) = log.borrow().clone();
    // Every accepted point gets one Jacobian (no speculative one is wasted
    // here); a point evaluated twice in a row was a residual-only trial
    // first, which happens only where the step before was damped.
    assert_eq!(with_j, rep.steps() + 1, "{rep}");
    let reshot = points.windows(2).filter(|w| w[0] == w[1]).count();
    let after_damped = rep
        .iterations
        .windows(2)
        .filter(|w| w[0].damping < 1.0 && w[1].step_norm > 0.0)
        .count();
    assert!(
        reshot >= 1 && reshot <= after_damped + 1,
        "{reshot} re-shot, {rep}"
    );
    assert!(reshot < rep.steps(), "{reshot} of {} steps", rep.steps());
}
