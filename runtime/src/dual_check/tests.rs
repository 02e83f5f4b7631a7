//! The checks must pass on a correct model and name the entry on a wrong one.

use super::*;
use crate::model::{
    ControlInfo, FunctionInfo, FunctionKind, Model, ParamInfo, ParamKind, Shape, StateInfo,
};
use num_dual::DualNum;

/// Which mistake the test model makes (one at a time).
#[derive(Clone, Copy, PartialEq)]
enum Bug {
    None,
    JacobianEntry,
    CostateSign,
    ParamJacobian,
    Hamiltonian,
    FunctionTimeDerivative,
    /// `d energy / d k` written as `2 x^2` instead of `x^2`.
    FunctionParamGradient,
    /// `function_param_gradient` left at the trait's default (`false`).
    NoParamGradient,
}

/// A controlled oscillator: H = lam_x v + lam_v (-k x + u) - u^2/2, u = lam_v,
/// so x' = v, v' = -k x + lam_v, lam_x' = k lam_v, lam_v' = -lam_x.
/// Functions: energy = k x^2 + v^2 (depends on the parameter), late = lam_v - t.
struct Oscillator(Bug);

const STATES: &[StateInfo] = &[
    StateInfo {
        name: "x",
        costate: "lam_x",
        shape: Shape::Scalar,
    },
    StateInfo {
        name: "v",
        costate: "lam_v",
        shape: Shape::Scalar,
    },
];
const PARAMS: &[ParamInfo] = &[ParamInfo {
    name: "k",
    shape: Shape::Scalar,
    kind: ParamKind::Constant,
}];
const CONTROLS: &[ControlInfo] = &[ControlInfo {
    name: "u",
    shape: Shape::Scalar,
}];
const FUNCTIONS: &[FunctionInfo] = &[
    FunctionInfo {
        name: "energy",
        kind: FunctionKind::Boundary,
    },
    FunctionInfo {
        name: "late",
        kind: FunctionKind::Switching,
    },
];

impl Model for Oscillator {
    fn name(&self) -> &'static str {
        "oscillator"
    }
    fn independent(&self) -> &'static str {
        "t"
    }
    fn states(&self) -> &'static [StateInfo] {
        STATES
    }
    fn parameters(&self) -> &'static [ParamInfo] {
        PARAMS
    }
    fn controls(&self) -> &'static [ControlInfo] {
        CONTROLS
    }
    fn functions(&self) -> &'static [FunctionInfo] {
        FUNCTIONS
    }
    fn order(&self) -> &'static [&'static str] {
        &["x", "v", "lam_x", "lam_v"]
    }
    fn param_order(&self) -> &'static [&'static str] {
        &["k"]
    }
    fn rhs(&self, _t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        let sign = if self.0 == Bug::CostateSign {
            -1.0
        } else {
            1.0
        };
        dy[0] = y[1];
        dy[1] = -p[0] * y[0] + y[3];
        dy[2] = sign * p[0] * y[3];
        dy[3] = -y[2];
    }
    fn jacobian(&self, _t: f64, _y: &[f64], p: &[f64], jac: &mut [f64]) {
        let sign = if self.0 == Bug::CostateSign {
            -1.0
        } else {
            1.0
        };
        jac.fill(0.0);
        jac[1] = 1.0;
        jac[4] = -p[0];
        jac[7] = if self.0 == Bug::JacobianEntry {
            1.0 + 1e-7
        } else {
            1.0
        };
        jac[11] = sign * p[0];
        jac[14] = -1.0;
    }
    fn param_jacobian(&self, _t: f64, y: &[f64], _p: &[f64], jac: &mut [f64]) {
        let sign = if self.0 == Bug::CostateSign {
            -1.0
        } else {
            1.0
        };
        jac.fill(0.0);
        jac[1] = if self.0 == Bug::ParamJacobian {
            y[0]
        } else {
            -y[0]
        };
        jac[2] = sign * y[3];
    }
    fn hamiltonian(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        let h = self.hamiltonian_open_loop_dual(t, y, p, &[y[3]]);
        if self.0 == Bug::Hamiltonian {
            h + 1e-6
        } else {
            h
        }
    }
    fn control_values(&self, _t: f64, y: &[f64], _p: &[f64], u: &mut [f64]) {
        u[0] = y[3];
    }
    fn function(&self, k: usize, t: f64, y: &[f64], p: &[f64]) -> f64 {
        self.function_dual(k, t, y, p)
    }
    fn function_gradient(&self, k: usize, _t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        grad.fill(0.0);
        if k == 0 {
            grad[0] = 2.0 * p[0] * y[0];
            grad[1] = 2.0 * y[1];
            0.0
        } else {
            grad[3] = 1.0;
            if self.0 == Bug::FunctionTimeDerivative {
                1.0
            } else {
                -1.0
            }
        }
    }
    fn function_param_gradient(
        &self,
        k: usize,
        _t: f64,
        y: &[f64],
        _p: &[f64],
        grad: &mut [f64],
    ) -> bool {
        if self.0 == Bug::NoParamGradient {
            return false;
        }
        let factor = if self.0 == Bug::FunctionParamGradient {
            2.0
        } else {
            1.0
        };
        grad[0] = if k == 0 { factor * y[0] * y[0] } else { 0.0 };
        true
    }
}

impl DualModel for Oscillator {
    fn rhs_dual<D: DualNum<Primitive = f64> + Copy>(&self, _t: D, y: &[D], p: &[D], dy: &mut [D]) {
        let sign = if self.0 == Bug::CostateSign {
            -1.0
        } else {
            1.0
        };
        dy[0] = y[1];
        dy[1] = -p[0] * y[0] + y[3];
        dy[2] = p[0] * y[3] * sign;
        dy[3] = -y[2];
    }
    fn hamiltonian_open_loop_dual<D: DualNum<Primitive = f64> + Copy>(
        &self,
        _t: D,
        y: &[D],
        p: &[D],
        u: &[D],
    ) -> D {
        y[2] * y[1] + y[3] * (-p[0] * y[0] + u[0]) - u[0] * u[0] * 0.5
    }
    fn hamiltonian_dual<D: DualNum<Primitive = f64> + Copy>(&self, t: D, y: &[D], p: &[D]) -> D {
        self.hamiltonian_open_loop_dual(t, y, p, &[y[3]])
    }
    fn function_dual<D: DualNum<Primitive = f64> + Copy>(
        &self,
        k: usize,
        t: D,
        y: &[D],
        p: &[D],
    ) -> D {
        if k == 0 {
            p[0] * y[0] * y[0] + y[1] * y[1]
        } else {
            y[3] - t
        }
    }
}

const RANGES: Ranges<'static> = Ranges {
    independent: (0.0, 2.0),
    y: &[(-1.0, 1.0), (-1.0, 1.0), (0.5, 1.5), (0.5, 1.5)],
    p: &[(1.0, 4.0)],
};

#[test]
fn a_correct_model_passes_every_check() {
    all(&Oscillator(Bug::None), &RANGES).unwrap();
}

#[test]
fn a_wrong_jacobian_entry_is_named() {
    let e = jacobian(&Oscillator(Bug::JacobianEntry), &RANGES).unwrap_err();
    assert_eq!(e.model, "oscillator");
    assert_eq!(e.entry, "jacobian[1][3] (d v' / d lam_v)");
    assert_eq!(e.value, 1.0 + 1e-7);
    assert_eq!(e.expected, 1.0);
    let text = e.to_string();
    assert!(
        text.contains("oscillator") && text.contains("lam_v") && text.contains("1.0000001e0"),
        "{text}"
    );
}

#[test]
fn a_costate_equation_with_the_wrong_sign_is_not_a_symplectic_gradient() {
    // Consistent Jacobian (it is the derivative of the wrong rhs) ...
    jacobian(&Oscillator(Bug::CostateSign), &RANGES).unwrap();
    // ... but the rhs is not -dH/dx.
    let e = rhs_is_symplectic_gradient(&Oscillator(Bug::CostateSign), &RANGES).unwrap_err();
    assert_eq!(e.entry, "rhs[2] (lam_x') vs -dH/dx");
    assert!((e.value + e.expected).abs() < 1e-12 && e.value != 0.0);
}

#[test]
fn other_mistakes_are_caught_by_their_check() {
    let e = param_jacobian(&Oscillator(Bug::ParamJacobian), &RANGES).unwrap_err();
    assert_eq!(e.entry, "param_jacobian[1][0] (d v' / d k)");
    let e = hamiltonian(&Oscillator(Bug::Hamiltonian), &RANGES).unwrap_err();
    assert_eq!(e.entry, "H vs hamiltonian_dual");
    let e = function_gradients(&Oscillator(Bug::FunctionTimeDerivative), &RANGES).unwrap_err();
    assert_eq!(e.entry, "d late / d t");
    assert_eq!((e.value, e.expected), (1.0, -1.0));
}

#[test]
fn a_wrong_parameter_gradient_of_a_function_is_named() {
    let e = function_param_gradients(&Oscillator(Bug::FunctionParamGradient), &RANGES).unwrap_err();
    assert_eq!(e.model, "oscillator");
    assert_eq!(e.check, "function parameter gradients");
    assert_eq!(e.entry, "d energy / d k");
    // 2 x^2 against x^2, at a sample point where x != 0.
    assert!(e.expected > 0.0 && (e.value - 2.0 * e.expected).abs() < 1e-12 * e.value);
    // The other checks do not see it (the y-gradient and value are right), and
    // `all` does, since the model claims to provide the gradient.
    function_gradients(&Oscillator(Bug::FunctionParamGradient), &RANGES).unwrap();
    let e = all(&Oscillator(Bug::FunctionParamGradient), &RANGES).unwrap_err();
    assert_eq!(e.entry, "d energy / d k");
}

#[test]
fn a_missing_parameter_gradient_fails_its_check_but_not_all() {
    let e = function_param_gradients(&Oscillator(Bug::NoParamGradient), &RANGES).unwrap_err();
    assert!(e.entry.contains("returned false"), "{e}");
    all(&Oscillator(Bug::NoParamGradient), &RANGES).unwrap();
}

#[test]
fn tolerance_is_relative_with_a_floor() {
    assert!(close(1.0, 1.0 + 5e-11, 1.0));
    assert!(!close(1.0, 1.0 + 5e-10, 1.0));
    assert!(close(0.0, 1e-17, 1.0));
    assert!(!close(0.0, 1e-9, 1.0));
    assert!(!close(f64::NAN, f64::NAN, 1.0));
}

#[test]
fn sample_points_are_reproducible_and_in_range() {
    let a = sample_points(&Oscillator(Bug::None), &RANGES, 3, SEED);
    let b = sample_points(&Oscillator(Bug::None), &RANGES, 3, SEED);
    assert_eq!(a[2].y, b[2].y);
    for pt in &a {
        assert!((0.0..2.0).contains(&pt.t));
        assert!((1.0..4.0).contains(&pt.p[0]));
        assert!((0.5..1.5).contains(&pt.y[3]));
    }
    assert!(a[0].label.starts_with("t = ") && a[0].label.contains("lam_v = "));
}
