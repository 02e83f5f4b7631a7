//! Variational propagation of the nonlinear Bryson-Ho polar model (thrust
//! angle from the costates): STM and parameter sensitivities against central
//! differences, symplecticity, and constancy of H.

mod common;

use common::checks::{
    jacobian_vs_differences, relative_max_diff, significant_digits, symplectic_defect,
};
use common::polar::{initial_state, Polar, PARAMS_BRYSON_HO};
use costate_runtime::integrate::{Flow, Observer, Options, StepView};
use costate_runtime::variational::{Differences, Propagator, SensitivityControl};
use costate_runtime::Model;

const TF: f64 = 3.32;
/// An arbitrary costate guess (not the optimum): the point is a nonlinear,
/// thrusting trajectory.
const LAM: [f64; 5] = [-0.4, 0.2, 0.8, 1.1, -0.3];

#[test]
fn fixture_jacobians_match_differences() {
    let y = initial_state(LAM);
    let d = jacobian_vs_differences(&Polar, 0.0, &y, &PARAMS_BRYSON_HO);
    assert!(d < 1e-8, "{d:e}");
}

#[test]
fn stm_matches_central_differences() {
    let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = initial_state(LAM);
    let mut phi = vec![0.0; 100];
    let out = prop
        .propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
        .unwrap();
    let mut y_fd = [0.0; 10];
    let mut phi_fd = vec![0.0; 100];
    prop.finite_differences(
        0.0,
        TF,
        &initial_state(LAM),
        None,
        &[],
        Differences::central(1e-5),
        &mut [],
        &mut y_fd,
        &mut phi_fd,
    )
    .unwrap();
    let digits = significant_digits(&phi, &phi_fd, 1e-3);
    println!(
        "polar STM vs differences: {digits:.1} digits, {} steps",
        out.stats.accepted
    );
    assert!(digits > 7.0, "{digits} digits");

    // Fourth-order differences remove the O(h^2) truncation error that
    // limits the comparison above.
    prop.finite_differences(
        0.0,
        TF,
        &initial_state(LAM),
        None,
        &[],
        Differences::central4(3e-4),
        &mut [],
        &mut y_fd,
        &mut phi_fd,
    )
    .unwrap();
    let digits4 = significant_digits(&phi, &phi_fd, 1e-3);
    println!("polar STM vs fourth-order differences: {digits4:.1} digits");
    assert!(digits4 > 8.5, "{digits4} digits");
}

#[test]
fn thrust_and_mass_flow_sensitivities_match_differences() {
    let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = initial_state(LAM);
    let mut s = vec![0.0; 20];
    prop.propagate_sensitivities(0.0, TF, &mut y, &mut s, &[1, 2], &mut [], &mut ())
        .unwrap();
    let mut y_fd = [0.0; 10];
    let mut s_fd = vec![0.0; 20];
    prop.finite_differences(
        0.0,
        TF,
        &initial_state(LAM),
        Some(&[]),
        &[1, 2],
        Differences::central(1e-5),
        &mut [],
        &mut y_fd,
        &mut s_fd,
    )
    .unwrap();
    for c in 0..2 {
        let d = significant_digits(&s[c * 10..(c + 1) * 10], &s_fd[c * 10..(c + 1) * 10], 1e-3);
        println!("parameter column {c}: {d:.1} digits");
        assert!(d > 7.0, "parameter column {c}: {d} digits");
    }
    // dr(tf)/dthrust > 0: more thrust, larger orbit.
    assert!(s[0] > 0.1);
}

#[test]
fn stm_is_symplectic() {
    let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = initial_state(LAM);
    let mut phi = vec![0.0; 100];
    prop.propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
        .unwrap();
    let scale = phi.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let defect = symplectic_defect(&phi, 10);
    println!("polar STM: max |Phi| {scale:.2}, symplectic defect {defect:.2e}");
    assert!(defect < 1e-10 * scale * scale, "{defect:e}");
}

#[test]
fn hamiltonian_is_constant_along_the_arc() {
    struct H {
        h0: f64,
        worst: f64,
    }
    impl Observer for H {
        fn on_step(&mut self, step: &StepView<'_>) -> Flow {
            let h = Polar.hamiltonian(step.t, step.y, &PARAMS_BRYSON_HO);
            self.worst = self.worst.max((h - self.h0).abs());
            Flow::Continue
        }
    }
    let y0 = initial_state(LAM);
    let h0 = Polar.hamiltonian(0.0, &y0, &PARAMS_BRYSON_HO);
    let mut obs = H { h0, worst: 0.0 };
    let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-13, 1e-13)).unwrap();
    let mut y = y0;
    prop.propagate(0.0, TF, &mut y, &mut [], &mut obs).unwrap();
    println!("H0 = {h0}, max |H - H0| = {:.2e}", obs.worst);
    assert!(obs.worst < 1e-11, "{:e}", obs.worst);
}

#[test]
fn sensitivity_error_control_improves_a_loose_stm() {
    // At rtol 1e-7 the steps chosen for y alone leave the STM less accurate
    // than when its entries are error-controlled as well.
    let reference = {
        let mut prop =
            Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-14, 1e-14)).unwrap();
        let mut y = initial_state(LAM);
        let mut phi = vec![0.0; 100];
        prop.propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
            .unwrap();
        phi
    };
    let run = |control: SensitivityControl| {
        let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-7, 1e-7))
            .unwrap()
            .with_sensitivity_control(control);
        let mut y = initial_state(LAM);
        let mut phi = vec![0.0; 100];
        let out = prop
            .propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
            .unwrap();
        (relative_max_diff(&phi, &reference), out.stats.accepted)
    };
    let (err_state, n_state) = run(SensitivityControl::StateOnly);
    let (err_all, n_all) = run(SensitivityControl::Include {
        rtol: 1e-7,
        atol: 1e-7,
    });
    println!("rtol 1e-7: STM error {err_state:.1e} in {n_state} steps (state only), {err_all:.1e} in {n_all} steps (with sensitivities)");
    assert!(n_all > n_state);
    assert!(err_all < err_state, "{err_all:e} vs {err_state:e}");
}
