//! The Bryson-Ho maximum-radius transfer in polar coordinates, written by
//! hand as an independent reference for the generated `polar_mass` model.
//!
//! States `r, theta, u, v, m` (costates `lam_r, lam_theta, lam_u, lam_v,
//! lam_m`), parameters `p = [gm, thrust, mdot]`. The thrust angle `phi`
//! maximizes `H` (Bryson and Ho, section 2.5): `sin phi = lam_u / |lam_uv|`,
//! `cos phi = lam_v / |lam_uv|`, so with the law substituted
//!
//! `H = lam_r u + lam_theta v / r + lam_u (v^2/r - gm/r^2) - lam_v u v / r
//!      + thrust |lam_uv| / m - lam_m mdot`,
//!
//! and the closed-loop canonical equations below are `[dH/dlam; -dH/dx]`.

use super::dual_jacobian::{self, GenericRhs};
use costate_runtime::num_dual::DualNum;
use costate_runtime::{ControlInfo, FunctionInfo, Model, ParamInfo, ParamKind, Shape, StateInfo};

#[derive(Debug, Clone, Copy, Default)]
pub struct Polar;

const STATES: &[StateInfo] = &[
    StateInfo {
        name: "r",
        costate: "lam_r",
        shape: Shape::Scalar,
    },
    StateInfo {
        name: "theta",
        costate: "lam_theta",
        shape: Shape::Scalar,
    },
    StateInfo {
        name: "u",
        costate: "lam_u",
        shape: Shape::Scalar,
    },
    StateInfo {
        name: "v",
        costate: "lam_v",
        shape: Shape::Scalar,
    },
    StateInfo {
        name: "m",
        costate: "lam_m",
        shape: Shape::Scalar,
    },
];
const PARAMS: &[ParamInfo] = &[
    ParamInfo {
        name: "gm",
        shape: Shape::Scalar,
        kind: ParamKind::Constant,
    },
    ParamInfo {
        name: "thrust",
        shape: Shape::Scalar,
        kind: ParamKind::Constant,
    },
    ParamInfo {
        name: "mdot",
        shape: Shape::Scalar,
        kind: ParamKind::Constant,
    },
];
const CONTROLS: &[ControlInfo] = &[ControlInfo {
    name: "phi",
    shape: Shape::Scalar,
}];
const ORDER: &[&str] = &[
    "r",
    "theta",
    "u",
    "v",
    "m",
    "lam_r",
    "lam_theta",
    "lam_u",
    "lam_v",
    "lam_m",
];
const PARAM_ORDER: &[&str] = &["gm", "thrust", "mdot"];

impl GenericRhs for Polar {
    fn rhs_generic<D: DualNum<Primitive = f64> + Copy>(
        &self,
        _t: D,
        y: &[D],
        p: &[D],
        dy: &mut [D],
    ) {
        let (r, u, v, m) = (y[0], y[2], y[3], y[4]);
        let (lr, lt, lu, lv) = (y[5], y[6], y[7], y[8]);
        let (gm, thrust, mdot) = (p[0], p[1], p[2]);
        let q = (lu * lu + lv * lv).sqrt();
        let a = thrust / m;
        dy[0] = u;
        dy[1] = v / r;
        dy[2] = v * v / r - gm / (r * r) + a * lu / q;
        dy[3] = -u * v / r + a * lv / q;
        dy[4] = -mdot;
        dy[5] = lt * v / (r * r) + lu * (v * v / (r * r) - gm * 2.0 / (r * r * r))
            - lv * u * v / (r * r);
        dy[6] = D::from(0.0);
        dy[7] = -(lr - lv * v / r);
        dy[8] = -(lt / r + lu * v * 2.0 / r - lv * u / r);
        dy[9] = thrust * q / (m * m);
    }
}

impl Model for Polar {
    fn name(&self) -> &'static str {
        "polar_fixture"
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
        &[]
    }
    fn order(&self) -> &'static [&'static str] {
        ORDER
    }
    fn param_order(&self) -> &'static [&'static str] {
        PARAM_ORDER
    }
    fn rhs(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        self.rhs_generic(t, y, p, dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        dual_jacobian::jacobian(self, t, y, p, jac)
    }
    fn param_jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        dual_jacobian::param_jacobian(self, t, y, p, jac)
    }
    fn hamiltonian(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        let (r, u, v, m) = (y[0], y[2], y[3], y[4]);
        let (lr, lt, lu, lv, lm) = (y[5], y[6], y[7], y[8], y[9]);
        let (gm, thrust, mdot) = (p[0], p[1], p[2]);
        lr * u + lt * v / r + lu * (v * v / r - gm / (r * r)) - lv * u * v / r
            + thrust * lu.hypot(lv) / m
            - lm * mdot
    }
    fn control_values(&self, _t: f64, y: &[f64], _p: &[f64], u: &mut [f64]) {
        u[0] = y[7].atan2(y[8]);
    }
    fn function(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64]) -> f64 {
        0.0
    }
    fn function_gradient(
        &self,
        _k: usize,
        _t: f64,
        _y: &[f64],
        _p: &[f64],
        grad: &mut [f64],
    ) -> f64 {
        grad.fill(0.0);
        0.0
    }
}

/// Bryson-Ho data in normalized units: `gm = 1`, thrust 0.1405, mass flow 0.0749.
pub const PARAMS_BRYSON_HO: [f64; 3] = [1.0, 0.1405, 0.0749];

/// Initial state `r = 1, theta = 0, u = 0, v = 1, m = 1` with the given costates.
pub fn initial_state(lam: [f64; 5]) -> [f64; 10] {
    let mut y = [0.0; 10];
    y[0] = 1.0;
    y[3] = 1.0;
    y[4] = 1.0;
    y[5..].copy_from_slice(&lam);
    y
}
