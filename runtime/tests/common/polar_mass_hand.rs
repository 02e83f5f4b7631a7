//! A hand-written `polar_mass` model (Bryson & Ho, Applied Optimal Control §2.5),
//! the shooting tests' reference until the `hamiltonian!` one is compared with it.
//!
//! States `(r, theta, u, v, m)`, costates `(lam_r, lam_theta, lam_u, lam_v, lam_m)`,
//! parameters `(gm, thrust, mdot)`. With thrust angle `phi` from the radial direction,
//!
//! `H = lam_r u + lam_theta v/r + lam_u (v^2/r - gm/r^2 + T sin(phi)/m)
//!      + lam_v (-u v/r + T cos(phi)/m) - lam_m mdot`,
//!
//! maximized by `sin(phi) = lam_u/p`, `cos(phi) = lam_v/p`, `p = sqrt(lam_u^2 + lam_v^2)`.

#![allow(dead_code)]

use costate_runtime::{
    ControlInfo, FunctionInfo, FunctionKind, Model, ParamInfo, ParamKind, Shape, StateInfo,
};

pub struct PolarMassHand;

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
/// `radial_velocity = u` and `circular = v - sqrt(gm/r)`: the terminal
/// conditions of the max-radius transfer.
const FUNCTIONS: &[FunctionInfo] = &[
    FunctionInfo {
        name: "radial_velocity",
        kind: FunctionKind::Boundary,
    },
    FunctionInfo {
        name: "circular",
        kind: FunctionKind::Boundary,
    },
];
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

impl Model for PolarMassHand {
    fn name(&self) -> &'static str {
        "polar_mass"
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
        ORDER
    }
    fn param_order(&self) -> &'static [&'static str] {
        PARAM_ORDER
    }

    fn rhs(&self, _t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        let [r, _th, u, v, m, lr, lth, lu, lv, _lm] = y[..10] else {
            return;
        };
        let (gm, tr, mdot) = (p[0], p[1], p[2]);
        let pl = (lu * lu + lv * lv).sqrt();
        dy[0] = u;
        dy[1] = v / r;
        dy[2] = v * v / r - gm / (r * r) + tr / m * lu / pl;
        dy[3] = -u * v / r + tr / m * lv / pl;
        dy[4] = -mdot;
        dy[5] = lth * v / (r * r) + lu * (v * v / (r * r) - 2.0 * gm / (r * r * r))
            - lv * u * v / (r * r);
        dy[6] = 0.0;
        dy[7] = -lr + lv * v / r;
        dy[8] = -lth / r - 2.0 * lu * v / r + lv * u / r;
        dy[9] = tr * pl / (m * m);
    }

    fn jacobian(&self, _t: f64, y: &[f64], p: &[f64], j: &mut [f64]) {
        let [r, _th, u, v, m, _lr, lth, lu, lv, _lm] = y[..10] else {
            return;
        };
        let (gm, tr) = (p[0], p[1]);
        let pl = (lu * lu + lv * lv).sqrt();
        let p3 = pl * pl * pl;
        let (r2, r3, r4) = (r * r, r * r * r, r * r * r * r);
        j.fill(0.0);
        let mut set = |i: usize, k: usize, v: f64| j[i * 10 + k] = v;
        set(0, 2, 1.0);
        set(1, 0, -v / r2);
        set(1, 3, 1.0 / r);
        set(2, 0, -v * v / r2 + 2.0 * gm / r3);
        set(2, 3, 2.0 * v / r);
        set(2, 4, -tr * lu / (pl * m * m));
        set(2, 7, tr / m * lv * lv / p3);
        set(2, 8, -tr / m * lu * lv / p3);
        set(3, 0, u * v / r2);
        set(3, 2, -v / r);
        set(3, 3, -u / r);
        set(3, 4, -tr * lv / (pl * m * m));
        set(3, 7, -tr / m * lu * lv / p3);
        set(3, 8, tr / m * lu * lu / p3);
        set(
            5,
            0,
            -2.0 * lth * v / r3 + lu * (-2.0 * v * v / r3 + 6.0 * gm / r4) + 2.0 * lv * u * v / r3,
        );
        set(5, 2, -lv * v / r2);
        set(5, 3, lth / r2 + 2.0 * lu * v / r2 - lv * u / r2);
        set(5, 6, v / r2);
        set(5, 7, v * v / r2 - 2.0 * gm / r3);
        set(5, 8, -u * v / r2);
        set(7, 0, -lv * v / r2);
        set(7, 3, lv / r);
        set(7, 5, -1.0);
        set(7, 8, v / r);
        set(8, 0, lth / r2 + 2.0 * lu * v / r2 - lv * u / r2);
        set(8, 2, lv / r);
        set(8, 3, -2.0 * lu / r);
        set(8, 6, -1.0 / r);
        set(8, 7, -2.0 * v / r);
        set(8, 8, u / r);
        set(9, 4, -2.0 * tr * pl / (m * m * m));
        set(9, 7, tr * lu / (pl * m * m));
        set(9, 8, tr * lv / (pl * m * m));
    }

    fn param_jacobian(&self, _t: f64, y: &[f64], _p: &[f64], j: &mut [f64]) {
        let [r, _th, _u, _v, m, _lr, _lth, lu, lv, _lm] = y[..10] else {
            return;
        };
        let pl = (lu * lu + lv * lv).sqrt();
        j.fill(0.0);
        j[2 * 3] = -1.0 / (r * r);
        j[2 * 3 + 1] = lu / (pl * m);
        j[3 * 3 + 1] = lv / (pl * m);
        j[4 * 3 + 2] = -1.0;
        j[5 * 3] = -2.0 * lu / (r * r * r);
        j[9 * 3 + 1] = pl / (m * m);
    }

    fn hamiltonian(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        let [r, _th, u, v, m, lr, lth, lu, lv, lm] = y[..10] else {
            return f64::NAN;
        };
        let (gm, tr, mdot) = (p[0], p[1], p[2]);
        let pl = (lu * lu + lv * lv).sqrt();
        lr * u + lth * v / r + lu * (v * v / r - gm / (r * r)) - lv * u * v / r + tr * pl / m
            - lm * mdot
    }

    fn control_values(&self, _t: f64, y: &[f64], _p: &[f64], c: &mut [f64]) {
        c[0] = y[7].atan2(y[8]);
    }

    fn function(&self, k: usize, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        match k {
            0 => y[2],
            _ => y[3] - (p[0] / y[0]).sqrt(),
        }
    }

    fn function_gradient(&self, k: usize, _t: f64, y: &[f64], p: &[f64], g: &mut [f64]) -> f64 {
        g.fill(0.0);
        match k {
            0 => g[2] = 1.0,
            _ => {
                g[3] = 1.0;
                g[0] = 0.5 * p[0].sqrt() * y[0].powf(-1.5);
            }
        }
        0.0
    }
}
