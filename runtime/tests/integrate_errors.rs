//! Failures are typed errors, never panics.

use costate_runtime::integrate::{Dop853, Event, IntegrationError, Options, Tol};

fn decay(_t: f64, y: &[f64], dy: &mut [f64]) {
    dy[0] = -y[0];
}

#[test]
fn blow_up_is_reported_not_panicked() {
    // y' = y^2, y(0) = 1 blows up at t = 1.
    let mut y = [1.0];
    let mut integ = Dop853::new(Options::new(1e-10, 1e-10));
    let err = integ
        .integrate_to(
            &mut |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0],
            0.0,
            2.0,
            &mut y,
        )
        .unwrap_err();
    match err {
        IntegrationError::StepTooSmall { t, .. }
        | IntegrationError::NonFinite { t }
        | IntegrationError::MaxSteps { t, .. } => {
            assert!(t > 0.99 && t < 1.0 + 1e-9, "stopped at {t}")
        }
        other => panic!("unexpected error {other:?}"),
    }
}

#[test]
fn nan_from_rhs_is_typed() {
    // sqrt of a negative number once t passes 0.5.
    let mut y = [1.0];
    let mut integ = Dop853::new(Options::new(1e-10, 1e-10));
    let err = integ
        .integrate_to(
            &mut |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = (0.5 - t).sqrt(),
            0.0,
            1.0,
            &mut y,
        )
        .unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFinite { t } | IntegrationError::StepTooSmall { t, .. } if (t - 0.5).abs() < 1e-6),
        "{err:?}"
    );
    // The state is the last accepted one, finite.
    assert!(y[0].is_finite());
}

#[test]
fn step_limit() {
    let mut y = [1.0];
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12).with_max_steps(5));
    let err = integ
        .integrate_to(&mut decay, 0.0, 100.0, &mut y)
        .unwrap_err();
    assert!(
        matches!(err, IntegrationError::MaxSteps { steps: 5, .. }),
        "{err:?}"
    );
}

#[test]
fn bad_inputs() {
    let mut integ = Dop853::new(Options::new(-1.0, 1e-10));
    assert!(matches!(
        integ.integrate_to(&mut decay, 0.0, 1.0, &mut [1.0]),
        Err(IntegrationError::InvalidTolerance { .. })
    ));
    let mut integ =
        Dop853::new(Options::new(1e-8, 1e-8).with_tolerances(Tol::Vector(vec![1e-8]), 1e-8));
    assert!(matches!(
        integ.integrate_to(&mut decay, 0.0, 1.0, &mut [1.0, 2.0]),
        Err(IntegrationError::InvalidTolerance { .. })
    ));
    let mut integ = Dop853::new(Options::new(1e-8, 1e-8));
    assert_eq!(
        integ.integrate_to(&mut decay, 0.0, f64::NAN, &mut [1.0]),
        Err(IntegrationError::NonFiniteInput)
    );
    assert_eq!(
        integ.integrate_to(&mut decay, 0.0, 1.0, &mut [f64::INFINITY]),
        Err(IntegrationError::NonFiniteInput)
    );
    let mut events = [Event::new(|_t, _y: &[f64]| f64::NAN)];
    assert!(matches!(
        integ.integrate(&mut decay, 0.0, 1.0, &mut [1.0], &mut events, &mut ()),
        Err(IntegrationError::NonFiniteEvent { index: 0, .. })
    ));
}

#[test]
fn zero_length_interval_is_a_no_op() {
    let mut y = [3.0];
    let mut integ = Dop853::default();
    let out = integ.integrate_to(&mut decay, 1.0, 1.0, &mut y).unwrap();
    assert_eq!(out.t, 1.0);
    assert_eq!(y[0], 3.0);
    assert_eq!(out.stats.evaluations, 0);
}
