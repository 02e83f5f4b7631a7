//! Dual-number checks of any [`DualModel`]: what the `hamiltonian!` macro's
//! generated tests call, and what a hand-written model can call too.
//!
//! Each check evaluates the model at a few sample points drawn from [`Ranges`]
//! and compares what the model computes in closed form (`f64` code) with what
//! forward-mode dual numbers (`num_dual::Dual64`) give for the same quantity:
//!
//! - [`jacobian`]: `Model::jacobian` (and `rhs_and_jacobian`) against the dual
//!   Jacobian of `DualModel::rhs_dual`, and `rhs` against the value of `rhs_dual`;
//! - [`param_jacobian`]: `Model::param_jacobian` against the dual derivative of
//!   `rhs_dual` with respect to `p`;
//! - [`rhs_is_symplectic_gradient`]: `rhs` against `[dH/dlambda; -dH/dx]` of
//!   `hamiltonian_open_loop_dual` with the controls held at `control_values`
//!   (the canonical equations with controls held fixed, docs/design.md);
//! - [`hamiltonian`]: `hamiltonian`, `hamiltonian_dual` and the open-loop
//!   Hamiltonian at the control law agree;
//! - [`function_gradients`]: every boundary and switching function's value,
//!   gradient and partial derivative in the independent variable against duals;
//! - [`function_param_gradients`]: every function's `function_param_gradient`
//!   against the dual derivative of `function_dual` with respect to `p`.
//!
//! A failure is a [`Mismatch`] naming the model, the check, the entry (by the
//! model's slot names) and both values.

mod compare;
mod points;
mod transformation;

pub use compare::{close, Mismatch, ABS_FLOOR, REL_TOL};
pub use points::{sample_points, sample_values, Point, Ranges};
pub use transformation::{transformation_jacobians, transformation_round_trip};

use crate::model::DualModel;
use num_dual::Dual64;

/// Number of sample points each check evaluates.
pub const POINTS: usize = 5;

/// Seed of the sample points: fixed, so that a failure reproduces.
pub const SEED: u64 = 0x5EED_C057_A7E5;

fn lift(x: &[f64]) -> Vec<Dual64> {
    x.iter().map(|&v| Dual64::from_re(v)).collect()
}

/// Largest magnitude in a set of values (the scale of the absolute floor).
fn scale(values: &[f64]) -> f64 {
    values.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// Checks the closed-loop Jacobian (both `jacobian` and `rhs_and_jacobian`)
/// against dual numbers, and `rhs` against the real part of `rhs_dual`.
pub fn jacobian<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    let n = model.dim();
    let order = model.order();
    let mut dy = vec![0.0; n];
    let mut dy2 = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut jac2 = vec![0.0; n * n];
    let mut dual_jac = vec![0.0; n * n];
    let mut ddy = vec![Dual64::from_re(0.0); n];
    for point in sample_points(model, ranges, POINTS, SEED) {
        model.rhs(point.t, &point.y, &point.p, &mut dy);
        model.jacobian(point.t, &point.y, &point.p, &mut jac);
        model.rhs_and_jacobian(point.t, &point.y, &point.p, &mut dy2, &mut jac2);
        let t = Dual64::from_re(point.t);
        let p = lift(&point.p);
        for j in 0..n {
            let mut y = lift(&point.y);
            y[j] = y[j].derivative();
            model.rhs_dual(t, &y, &p, &mut ddy);
            for i in 0..n {
                dual_jac[i * n + j] = ddy[i].eps;
                if j == 0 {
                    compare::entry(
                        model,
                        "rhs",
                        &point,
                        || format!("rhs[{}] ({}')", i, order[i]),
                        dy[i],
                        ddy[i].re,
                        scale(&dy),
                    )?;
                }
            }
        }
        compare::entry_all(
            model,
            "rhs_and_jacobian rhs",
            &point,
            |i| format!("rhs[{}] ({}')", i, order[i]),
            &dy2,
            &dy,
        )?;
        let s = scale(&dual_jac);
        for i in 0..n {
            for j in 0..n {
                let k = i * n + j;
                let name = || format!("jacobian[{i}][{j}] (d {}' / d {})", order[i], order[j]);
                compare::entry(model, "jacobian", &point, name, jac[k], dual_jac[k], s)?;
                compare::entry(
                    model,
                    "rhs_and_jacobian jacobian",
                    &point,
                    name,
                    jac2[k],
                    dual_jac[k],
                    s,
                )?;
            }
        }
    }
    Ok(())
}

/// Checks `param_jacobian` against the dual derivative of `rhs_dual` in `p`.
// Row-major `i * np + j` indexing of three arrays reads better as index loops.
#[allow(clippy::needless_range_loop)]
pub fn param_jacobian<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    let n = model.dim();
    let np = model.n_params();
    let order = model.order();
    let porder = model.param_order();
    let mut jac = vec![0.0; n * np];
    let mut dual_jac = vec![0.0; n * np];
    let mut ddy = vec![Dual64::from_re(0.0); n];
    for point in sample_points(model, ranges, POINTS, SEED) {
        model.param_jacobian(point.t, &point.y, &point.p, &mut jac);
        let t = Dual64::from_re(point.t);
        let y = lift(&point.y);
        for j in 0..np {
            let mut p = lift(&point.p);
            p[j] = p[j].derivative();
            model.rhs_dual(t, &y, &p, &mut ddy);
            for i in 0..n {
                dual_jac[i * np + j] = ddy[i].eps;
            }
        }
        let s = scale(&dual_jac);
        for i in 0..n {
            for j in 0..np {
                let k = i * np + j;
                let name = || {
                    format!(
                        "param_jacobian[{i}][{j}] (d {}' / d {})",
                        order[i], porder[j]
                    )
                };
                compare::entry(
                    model,
                    "param_jacobian",
                    &point,
                    name,
                    jac[k],
                    dual_jac[k],
                    s,
                )?;
            }
        }
    }
    Ok(())
}

/// Gradient of the open-loop Hamiltonian in `y`, controls held at `u`.
fn open_loop_gradient<M: DualModel>(model: &M, point: &Point, u: &[f64]) -> Vec<f64> {
    let t = Dual64::from_re(point.t);
    let p = lift(&point.p);
    let u = lift(u);
    (0..point.y.len())
        .map(|j| {
            let mut y = lift(&point.y);
            y[j] = y[j].derivative();
            model.hamiltonian_open_loop_dual(t, &y, &p, &u).eps
        })
        .collect()
}

/// Checks that `rhs` is the symplectic gradient `[dH/dlambda; -dH/dx]` of the
/// open-loop Hamiltonian with the controls held at `control_values`.
pub fn rhs_is_symplectic_gradient<M: DualModel>(
    model: &M,
    ranges: &Ranges,
) -> Result<(), Mismatch> {
    let n = model.dim();
    let half = n / 2;
    let order = model.order();
    let mut dy = vec![0.0; n];
    let mut u = vec![0.0; model.n_controls()];
    for point in sample_points(model, ranges, POINTS, SEED) {
        model.rhs(point.t, &point.y, &point.p, &mut dy);
        model.control_values(point.t, &point.y, &point.p, &mut u);
        let grad = open_loop_gradient(model, &point, &u);
        let expected: Vec<f64> = (0..n)
            .map(|i| {
                if i < half {
                    grad[half + i]
                } else {
                    -grad[i - half]
                }
            })
            .collect();
        compare::entry_all(
            model,
            "rhs is symplectic gradient of H",
            &point,
            |i| {
                if i < half {
                    format!("rhs[{i}] ({}') vs dH/d{}", order[i], order[half + i])
                } else {
                    format!("rhs[{i}] ({}') vs -dH/d{}", order[i], order[i - half])
                }
            },
            &dy,
            &expected,
        )?;
    }
    Ok(())
}

/// Checks that `hamiltonian`, the real part of `hamiltonian_dual` and the
/// open-loop Hamiltonian at `control_values` are one value.
pub fn hamiltonian<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    let mut u = vec![0.0; model.n_controls()];
    for point in sample_points(model, ranges, POINTS, SEED) {
        let h = model.hamiltonian(point.t, &point.y, &point.p);
        model.control_values(point.t, &point.y, &point.p, &mut u);
        let t = Dual64::from_re(point.t);
        let (y, p) = (lift(&point.y), lift(&point.p));
        let closed = model.hamiltonian_dual(t, &y, &p).re;
        let open = model.hamiltonian_open_loop_dual(t, &y, &p, &lift(&u)).re;
        let s = h.abs().max(closed.abs());
        compare::entry(
            model,
            "hamiltonian",
            &point,
            || "H vs hamiltonian_dual".into(),
            h,
            closed,
            s,
        )?;
        compare::entry(
            model,
            "hamiltonian",
            &point,
            || "H vs open-loop H at control_values".into(),
            h,
            open,
            s,
        )?;
    }
    Ok(())
}

/// Checks every declared function's value, gradient in `y` and partial
/// derivative in the independent variable against dual numbers.
pub fn function_gradients<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    let n = model.dim();
    let order = model.order();
    let mut grad = vec![0.0; n];
    for point in sample_points(model, ranges, POINTS, SEED) {
        let p = lift(&point.p);
        for (k, info) in model.functions().iter().enumerate() {
            let value = model.function(k, point.t, &point.y, &point.p);
            let dt = model.function_gradient(k, point.t, &point.y, &point.p, &mut grad);
            let t = Dual64::from_re(point.t);
            let y = lift(&point.y);
            let dual_value = model.function_dual(k, t, &y, &p).re;
            let dual_dt = model.function_dual(k, t.derivative(), &y, &p).eps;
            let dual_grad: Vec<f64> = (0..n)
                .map(|j| {
                    let mut y = lift(&point.y);
                    y[j] = y[j].derivative();
                    model.function_dual(k, t, &y, &p).eps
                })
                .collect();
            let s = scale(&dual_grad).max(dual_dt.abs());
            let check = "function gradients";
            compare::entry(
                model,
                check,
                &point,
                || format!("{} value", info.name),
                value,
                dual_value,
                value.abs(),
            )?;
            compare::entry(
                model,
                check,
                &point,
                || format!("d {} / d {}", info.name, model.independent()),
                dt,
                dual_dt,
                s,
            )?;
            for j in 0..n {
                compare::entry(
                    model,
                    check,
                    &point,
                    || format!("d {} / d {}", info.name, order[j]),
                    grad[j],
                    dual_grad[j],
                    s,
                )?;
            }
        }
    }
    Ok(())
}

/// Checks every declared function's gradient in `p` (`function_param_gradient`)
/// against the dual derivative of `function_dual` in each parameter slot.
///
/// A model that returns `false` (does not provide the gradient) for a function
/// fails this check: call it for models that claim the gradient, as the
/// generated checks do; [`all`] skips it for models that provide none.
pub fn function_param_gradients<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    let (n, np) = (model.dim(), model.n_params());
    let porder = model.param_order();
    let mut grad = vec![0.0; np];
    let mut gy = vec![0.0; n];
    let check = "function parameter gradients";
    for point in sample_points(model, ranges, POINTS, SEED) {
        let t = Dual64::from_re(point.t);
        let y = lift(&point.y);
        for (k, info) in model.functions().iter().enumerate() {
            let dual_grad: Vec<f64> = (0..np)
                .map(|j| {
                    let mut p = lift(&point.p);
                    p[j] = p[j].derivative();
                    model.function_dual(k, t, &y, &p).eps
                })
                .collect();
            // NaN marks entries the model did not write.
            grad.fill(f64::NAN);
            if !model.function_param_gradient(k, point.t, &point.y, &point.p, &mut grad) {
                return Err(Mismatch {
                    model: model.name(),
                    check,
                    entry: format!(
                        "d {} / d p (function_param_gradient returned false)",
                        info.name
                    ),
                    value: f64::NAN,
                    expected: dual_grad.first().copied().unwrap_or(0.0),
                    point: point.label.clone(),
                });
            }
            // The same scale as `function_gradients`: a parameter entry that is
            // zero in closed form is judged against the whole gradient.
            let dt = model.function_gradient(k, point.t, &point.y, &point.p, &mut gy);
            let s = scale(&dual_grad).max(scale(&gy)).max(dt.abs());
            for j in 0..np {
                compare::entry(
                    model,
                    check,
                    &point,
                    || format!("d {} / d {}", info.name, porder[j]),
                    grad[j],
                    dual_grad[j],
                    s,
                )?;
            }
        }
    }
    Ok(())
}

/// Whether `model` provides `function_param_gradient` (asked for every declared
/// function at one sample point).
fn provides_param_gradients<M: DualModel>(model: &M, ranges: &Ranges) -> bool {
    let mut grad = vec![0.0; model.n_params()];
    let Some(point) = sample_points(model, ranges, 1, SEED).into_iter().next() else {
        return false;
    };
    !model.functions().is_empty()
        && (0..model.functions().len())
            .all(|k| model.function_param_gradient(k, point.t, &point.y, &point.p, &mut grad))
}

/// Runs every check, returning the first failure (the parameter gradients of
/// the functions only when the model provides them).
pub fn all<M: DualModel>(model: &M, ranges: &Ranges) -> Result<(), Mismatch> {
    jacobian(model, ranges)?;
    param_jacobian(model, ranges)?;
    rhs_is_symplectic_gradient(model, ranges)?;
    hamiltonian(model, ranges)?;
    function_gradients(model, ranges)?;
    if provides_param_gradients(model, ranges) {
        function_param_gradients(model, ranges)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
