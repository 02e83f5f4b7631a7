//! Two-body (Kepler) motion with costates and an optional thrust
//! acceleration input, with its exact Jacobian written by hand.
//!
//! `H = lam_r . v + lam_v . (-gm r / |r|^3 + a(t))`, states `r`, `v`
//! (costates `lam_r`, `lam_v`), parameters `p = [gm, a[0], a[1], a[2]]` with
//! `a` a time-dependent input. With `G = d(-gm r/|r|^3)/dr =
//! gm (3 r r^T / |r|^5 - I / |r|^3)` the canonical equations are
//! `r' = v`, `v' = -gm r/|r|^3 + a`, `lam_r' = -G lam_v`, `lam_v' = -lam_r`.

use costate_runtime::{
    ControlInfo, FunctionInfo, FunctionKind, Model, ParamInfo, ParamKind, Shape, StateInfo,
};

#[derive(Debug, Clone, Copy, Default)]
pub struct Kepler;

const STATES: &[StateInfo] = &[
    StateInfo {
        name: "r",
        costate: "lam_r",
        shape: Shape::Vector3,
    },
    StateInfo {
        name: "v",
        costate: "lam_v",
        shape: Shape::Vector3,
    },
];
const PARAMS: &[ParamInfo] = &[
    ParamInfo {
        name: "gm",
        shape: Shape::Scalar,
        kind: ParamKind::Constant,
    },
    ParamInfo {
        name: "a",
        shape: Shape::Vector3,
        kind: ParamKind::Input,
    },
];
const FUNCTIONS: &[FunctionInfo] = &[
    FunctionInfo {
        name: "radius",
        kind: FunctionKind::Boundary,
    },
    FunctionInfo {
        name: "energy",
        kind: FunctionKind::Boundary,
    },
];
const ORDER: &[&str] = &[
    "r[0]", "r[1]", "r[2]", "v[0]", "v[1]", "v[2]", "lam_r[0]", "lam_r[1]", "lam_r[2]", "lam_v[0]",
    "lam_v[1]", "lam_v[2]",
];
const PARAM_ORDER: &[&str] = &["gm", "a[0]", "a[1]", "a[2]"];

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `G = gm (3 r r^T / |r|^5 - I / |r|^3)`, the gravity-gradient matrix.
pub fn gravity_gradient(gm: f64, r: &[f64]) -> [[f64; 3]; 3] {
    let r2 = dot(r, r);
    let rn = r2.sqrt();
    let r3 = r2 * rn;
    let r5 = r3 * r2;
    let mut g = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            g[i][j] = gm * (3.0 * r[i] * r[j] / r5 - if i == j { 1.0 / r3 } else { 0.0 });
        }
    }
    g
}

impl Model for Kepler {
    fn name(&self) -> &'static str {
        "kepler_fixture"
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
        &[]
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
        let gm = p[0];
        let (r, v, lr, lv) = (&y[0..3], &y[3..6], &y[6..9], &y[9..12]);
        let r2 = dot(r, r);
        let r3 = r2 * r2.sqrt();
        let g = gravity_gradient(gm, r);
        for i in 0..3 {
            dy[i] = v[i];
            dy[3 + i] = -gm * r[i] / r3 + p[1 + i];
            dy[6 + i] = -(g[i][0] * lv[0] + g[i][1] * lv[1] + g[i][2] * lv[2]);
            dy[9 + i] = -lr[i];
        }
    }

    fn jacobian(&self, _t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        let gm = p[0];
        let (r, lv) = (&y[0..3], &y[9..12]);
        let r2 = dot(r, r);
        let r5 = r2 * r2 * r2.sqrt();
        let g = gravity_gradient(gm, r);
        let rl = dot(r, lv);
        jac.fill(0.0);
        let n = 12;
        for i in 0..3 {
            jac[i * n + 3 + i] = 1.0;
            jac[(9 + i) * n + 6 + i] = -1.0;
            for k in 0..3 {
                jac[(3 + i) * n + k] = g[i][k];
                jac[(6 + i) * n + 9 + k] = -g[i][k];
                // d(G lam_v)_i / dr_k = 3 gm / r^5 (lv_i r_k + d_ik (r.lv) + r_i lv_k
                //                                  - 5 r_i r_k (r.lv) / r^2)
                let t = 3.0 * gm / r5
                    * (lv[i] * r[k] + if i == k { rl } else { 0.0 } + r[i] * lv[k]
                        - 5.0 * r[i] * r[k] * rl / r2);
                jac[(6 + i) * n + k] = -t;
            }
        }
    }

    fn param_jacobian(&self, _t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        let gm = p[0];
        let (r, lv) = (&y[0..3], &y[9..12]);
        let r2 = dot(r, r);
        let r3 = r2 * r2.sqrt();
        let g = gravity_gradient(1.0, r);
        let np = 4;
        jac.fill(0.0);
        let _ = gm;
        for i in 0..3 {
            jac[(3 + i) * np] = -r[i] / r3;
            jac[(3 + i) * np + 1 + i] = 1.0;
            jac[(6 + i) * np] = -(g[i][0] * lv[0] + g[i][1] * lv[1] + g[i][2] * lv[2]);
        }
    }

    fn hamiltonian(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        let mut dy = [0.0; 12];
        self.rhs(t, y, p, &mut dy);
        dot(&y[6..9], &dy[0..3]) + dot(&y[9..12], &dy[3..6])
    }

    fn control_values(&self, _t: f64, _y: &[f64], _p: &[f64], _u: &mut [f64]) {}

    fn function(&self, k: usize, _t: f64, y: &[f64], p: &[f64]) -> f64 {
        let (r, v) = (&y[0..3], &y[3..6]);
        match k {
            0 => dot(r, r).sqrt(),
            _ => 0.5 * dot(v, v) - p[0] / dot(r, r).sqrt(),
        }
    }

    fn function_gradient(&self, k: usize, _t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        let (r, v) = (&y[0..3], &y[3..6]);
        let rn = dot(r, r).sqrt();
        grad.fill(0.0);
        for i in 0..3 {
            if k == 0 {
                grad[i] = r[i] / rn;
            } else {
                grad[i] = p[0] * r[i] / (rn * rn * rn);
                grad[3 + i] = v[i];
            }
        }
        0.0
    }
}

/// Energy `|v|^2/2 - gm/|r|`.
pub fn energy(gm: f64, y: &[f64]) -> f64 {
    0.5 * dot(&y[3..6], &y[3..6]) - gm / dot(&y[0..3], &y[0..3]).sqrt()
}

/// Angular momentum `r x v`.
pub fn angular_momentum(y: &[f64]) -> [f64; 3] {
    let (r, v) = (&y[0..3], &y[3..6]);
    [
        r[1] * v[2] - r[2] * v[1],
        r[2] * v[0] - r[0] * v[2],
        r[0] * v[1] - r[1] * v[0],
    ]
}

/// State of an orbit of semi-major axis `a`, eccentricity `e`, inclined by
/// `inc`, at periapsis, with `gm`; costates set to `lam` (any values).
pub fn periapsis_state(gm: f64, a: f64, e: f64, inc: f64, lam: [f64; 6]) -> [f64; 12] {
    let rp = a * (1.0 - e);
    let vp = (gm * (1.0 + e) / rp).sqrt();
    let mut y = [0.0; 12];
    y[0] = rp;
    y[4] = vp * inc.cos();
    y[5] = vp * inc.sin();
    y[6..12].copy_from_slice(&lam);
    y
}

/// Orbital period `2 pi sqrt(a^3 / gm)`.
pub fn period(gm: f64, a: f64) -> f64 {
    2.0 * std::f64::consts::PI * (a * a * a / gm).sqrt()
}
