//! An event-ended arc whose surface moves with a parameter unknown takes the
//! generated model's exact `function_param_gradient`, not a difference of `g`.
//!
//! The arc is the registered (generated) `polar_mass` ending where its boundary
//! function `circular = v - sqrt(gm/r)` rises through zero, with `gm` a Newton
//! unknown: `gm` moves both the dynamics and the surface. A wrapper around the
//! model counts the evaluations of `function` at a perturbed `gm` (what the
//! central-difference fallback does) and can hide the parameter gradient.

use std::sync::atomic::{AtomicUsize, Ordering};

use costate_runtime::integrate::{Direction, Options};
use costate_runtime::shooting::{Arc, End, InitialState, Problem, Surface};
use costate_runtime::{ControlInfo, FunctionInfo, Model, ParamInfo, StateInfo};

/// Unknowns: costates `(lam_r, lam_u, lam_v, lam_m)` at `t = 0`, then `gm`.
const Z: [f64; 5] = [-1.0, 0.5, 1.2, 0.1, 1.1];
const GM: usize = 4;

/// Delegates to the generated model; `provide = false` hides its parameter
/// gradient (the trait default), so shooting must fall back to differencing.
struct Traced {
    inner: &'static dyn Model,
    provide: bool,
    /// The nominal `gm`; `function` calls at any other value are differences.
    gm: f64,
    perturbed: AtomicUsize,
    exact: AtomicUsize,
}

impl Traced {
    fn new(provide: bool, gm: f64) -> Self {
        Traced {
            inner: costate_models::registry::find("polar_mass").expect("polar_mass is registered"),
            provide,
            gm,
            perturbed: AtomicUsize::new(0),
            exact: AtomicUsize::new(0),
        }
    }
}

impl Model for Traced {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn independent(&self) -> &'static str {
        self.inner.independent()
    }
    fn states(&self) -> &'static [StateInfo] {
        self.inner.states()
    }
    fn parameters(&self) -> &'static [ParamInfo] {
        self.inner.parameters()
    }
    fn controls(&self) -> &'static [ControlInfo] {
        self.inner.controls()
    }
    fn functions(&self) -> &'static [FunctionInfo] {
        self.inner.functions()
    }
    fn order(&self) -> &'static [&'static str] {
        self.inner.order()
    }
    fn param_order(&self) -> &'static [&'static str] {
        self.inner.param_order()
    }
    fn rhs(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        self.inner.rhs(t, y, p, dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        self.inner.jacobian(t, y, p, jac)
    }
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.inner.rhs_and_jacobian(t, y, p, dy, jac)
    }
    fn param_jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        self.inner.param_jacobian(t, y, p, jac)
    }
    fn hamiltonian(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        self.inner.hamiltonian(t, y, p)
    }
    fn control_values(&self, t: f64, y: &[f64], p: &[f64], u: &mut [f64]) {
        self.inner.control_values(t, y, p, u)
    }
    fn function(&self, k: usize, t: f64, y: &[f64], p: &[f64]) -> f64 {
        if p[0] != self.gm {
            self.perturbed.fetch_add(1, Ordering::Relaxed);
        }
        self.inner.function(k, t, y, p)
    }
    fn function_gradient(&self, k: usize, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        self.inner.function_gradient(k, t, y, p, grad)
    }
    fn function_param_gradient(
        &self,
        k: usize,
        t: f64,
        y: &[f64],
        p: &[f64],
        grad: &mut [f64],
    ) -> bool {
        if !self.provide {
            return false;
        }
        let provided = self.inner.function_param_gradient(k, t, y, p, grad);
        if provided {
            self.exact.fetch_add(1, Ordering::Relaxed);
        }
        provided
    }
}

/// `y0 = (r, theta, u, v, m) = (1, 0, 0, 1, 1)`, costates `(z0, 0, z1, z2, z3)`.
fn initial() -> InitialState<'static> {
    Box::new(|z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
        y.copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, z[0], 0.0, z[1], z[2], z[3]]);
        if let Some(d) = d {
            let k = z.len();
            for (c, slot) in [5, 7, 8, 9].into_iter().enumerate() {
                d[slot * k + c] = 1.0;
            }
        }
    })
}

fn problem(model: &Traced) -> Problem<'_> {
    let circular = model.function_index("circular").expect("declared function");
    Problem::single(
        0.0,
        initial(),
        Arc::new(
            model,
            vec![Z[GM], 0.1405, 0.0749],
            End::Event {
                surface: Surface::Function(circular),
                direction: Direction::Rising,
                t_max: 10.0,
            },
        )
        .with_param_unknown(0, GM),
        Z.len(),
        Options::new(1e-13, 1e-13),
    )
}

#[test]
fn generated_parameter_gradient_replaces_the_difference_of_the_event_function() {
    let exact = Traced::new(true, Z[GM]);
    let traj = problem(&exact).shoot(&Z, true).unwrap();
    let end = &traj.arcs[0].end;
    let gm_end = end.y[3] - (Z[GM] / end.y[0]).sqrt();
    assert!(gm_end.abs() < 1e-10, "ends on the surface: g = {gm_end}");
    assert!(
        end.dt[GM].abs() > 1e-2,
        "gm moves the event: {}",
        end.dt[GM]
    );
    assert!(exact.exact.load(Ordering::Relaxed) > 0);
    assert_eq!(exact.perturbed.load(Ordering::Relaxed), 0);

    // Without the gradient the same shot differences g at gm +- h.
    let fallback = Traced::new(false, Z[GM]);
    let traj_fd = problem(&fallback).shoot(&Z, true).unwrap();
    assert_eq!(fallback.perturbed.load(Ordering::Relaxed), 2);
    assert_eq!(fallback.exact.load(Ordering::Relaxed), 0);
    let dt_fd = traj_fd.arcs[0].end.dt[GM];
    assert!(
        (end.dt[GM] - dt_fd).abs() < 1e-7 * dt_fd.abs(),
        "{} vs {dt_fd}",
        end.dt[GM]
    );

    // Both are the derivative of the end time: central differences of whole
    // shots in gm (each shot at its own nominal gm, so the exact path again).
    let h = 1e-5;
    let shot_end = |gm: f64| {
        let model = Traced::new(true, gm);
        let mut z = Z;
        z[GM] = gm;
        let t = problem(&model).shoot(&z, false).unwrap().arcs[0].end.t;
        assert_eq!(model.perturbed.load(Ordering::Relaxed), 0);
        t
    };
    let dt_shots = (shot_end(Z[GM] + h) - shot_end(Z[GM] - h)) / (2.0 * h);
    assert!(
        (end.dt[GM] - dt_shots).abs() < 1e-6 * dt_shots.abs(),
        "{} vs {dt_shots}",
        end.dt[GM]
    );
}
