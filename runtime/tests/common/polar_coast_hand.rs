//! A hand-written unpowered polar model: states `(r, theta, u, v)` with costates
//! `(lam_r, lam_theta, lam_u, lam_v)`, parameter `gm`. It has no mass, so joining
//! it to `polar_mass` drops or adds `m` and `lam_m`: the junction kinds TN D-5117
//! uses when it adds `f` and `sigma` in phase 2.

#![allow(dead_code)]

use costate_runtime::{FunctionInfo, FunctionKind, Model, ParamInfo, ParamKind, Shape, StateInfo};

pub struct PolarCoastHand;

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
];
const PARAMS: &[ParamInfo] = &[ParamInfo {
    name: "gm",
    shape: Shape::Scalar,
    kind: ParamKind::Constant,
}];
const FUNCTIONS: &[FunctionInfo] = &[FunctionInfo {
    name: "radial_velocity",
    kind: FunctionKind::Boundary,
}];
const ORDER: &[&str] = &[
    "r",
    "theta",
    "u",
    "v",
    "lam_r",
    "lam_theta",
    "lam_u",
    "lam_v",
];

impl Model for PolarCoastHand {
    fn name(&self) -> &'static str {
        "polar_coast_hand"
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
    fn controls(&self) -> &'static [costate_runtime::ControlInfo] {
        &[]
    }
    fn functions(&self) -> &'static [FunctionInfo] {
        FUNCTIONS
    }
    fn order(&self) -> &'static [&'static str] {
        ORDER
    }
    fn param_order(&self) -> &'static [&'static str] {
        &["gm"]
    }

    fn rhs(&self, _t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        let [r, _th, u, v, lr, lth, lu, lv] = y[..8] else {
            return;
        };
        let gm = p[0];
        dy[0] = u;
        dy[1] = v / r;
        dy[2] = v * v / r - gm / (r * r);
        dy[3] = -u * v / r;
        dy[4] = lth * v / (r * r) + lu * (v * v / (r * r) - 2.0 * gm / (r * r * r))
            - lv * u * v / (r * r);
        dy[5] = 0.0;
        dy[6] = -lr + lv * v / r;
        dy[7] = -lth / r - 2.0 * lu * v / r + lv * u / r;
    }

    fn jacobian(&self, _t: f64, y: &[f64], p: &[f64], j: &mut [f64]) {
        let [r, _th, u, v, _lr, lth, lu, lv] = y[..8] else {
            return;
        };
        let gm = p[0];
        let (r2, r3, r4) = (r * r, r * r * r, r * r * r * r);
        j.fill(0.0);
        let mut set = |i: usize, k: usize, v: f64| j[i * 8 + k] = v;
        set(0, 2, 1.0);
        set(1, 0, -v / r2);
        set(1, 3, 1.0 / r);
        set(2, 0, -v * v / r2 + 2.0 * gm / r3);
        set(2, 3, 2.0 * v / r);
        set(3, 0, u * v / r2);
        set(3, 2, -v / r);
        set(3, 3, -u / r);
        set(
            4,
            0,
            -2.0 * lth * v / r3 + lu * (-2.0 * v * v / r3 + 6.0 * gm / r4) + 2.0 * lv * u * v / r3,
        );
        set(4, 2, -lv * v / r2);
        set(4, 3, lth / r2 + 2.0 * lu * v / r2 - lv * u / r2);
        set(4, 5, v / r2);
        set(4, 6, v * v / r2 - 2.0 * gm / r3);
        set(4, 7, -u * v / r2);
        set(6, 0, -lv * v / r2);
        set(6, 3, lv / r);
        set(6, 4, -1.0);
        set(6, 7, v / r);
        set(7, 0, lth / r2 + 2.0 * lu * v / r2 - lv * u / r2);
        set(7, 2, lv / r);
        set(7, 3, -2.0 * lu / r);
        set(7, 5, -1.0 / r);
        set(7, 6, -2.0 * v / r);
        set(7, 7, u / r);
    }

    fn param_jacobian(&self, _t: f64, y: &[f64], _p: &[f64], j: &mut [f64]) {
        j.fill(0.0);
        j[2] = -1.0 / (y[0] * y[0]);
        j[4] = -2.0 * y[6] / (y[0] * y[0] * y[0]);
    }

    fn hamiltonian(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        let [r, _th, u, v, lr, lth, lu, lv] = y[..8] else {
            return f64::NAN;
        };
        lr * u + lth * v / r + lu * (v * v / r - p[0] / (r * r)) - lv * u * v / r
    }

    fn control_values(&self, _t: f64, _y: &[f64], _p: &[f64], _c: &mut [f64]) {}

    fn function(&self, _k: usize, _t: f64, y: &[f64], _p: &[f64]) -> f64 {
        y[2]
    }

    fn function_gradient(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        g[2] = 1.0;
        0.0
    }
}
