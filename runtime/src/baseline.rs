//! A model seen through the trait's default `jacobian_times`.
//!
//! Generated models override [`Model::jacobian_times`] with a product that
//! touches only the structurally nonzero Jacobian entries. Benchmarks need the
//! dense product as an in-process baseline, and tests need it as the reference
//! the generated product must equal; both wrap the model in
//! [`DenseJacobianTimes`], which forwards every method except that one.

use crate::{ControlInfo, FunctionInfo, Model, ParamInfo, StateInfo};

/// `model` with [`Model::jacobian_times`] left at the trait's dense default.
#[derive(Clone, Copy)]
pub struct DenseJacobianTimes<'a>(pub &'a dyn Model);

impl Model for DenseJacobianTimes<'_> {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn description(&self) -> &'static str {
        self.0.description()
    }
    fn independent(&self) -> &'static str {
        self.0.independent()
    }
    fn states(&self) -> &'static [StateInfo] {
        self.0.states()
    }
    fn parameters(&self) -> &'static [ParamInfo] {
        self.0.parameters()
    }
    fn controls(&self) -> &'static [ControlInfo] {
        self.0.controls()
    }
    fn functions(&self) -> &'static [FunctionInfo] {
        self.0.functions()
    }
    fn order(&self) -> &'static [&'static str] {
        self.0.order()
    }
    fn param_order(&self) -> &'static [&'static str] {
        self.0.param_order()
    }
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn n_params(&self) -> usize {
        self.0.n_params()
    }
    fn rhs(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, y, p, dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        self.0.jacobian(t, y, p, jac)
    }
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.0.rhs_and_jacobian(t, y, p, dy, jac)
    }
    fn param_jacobian(&self, t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) {
        self.0.param_jacobian(t, y, p, jac)
    }
    fn hamiltonian(&self, t: f64, y: &[f64], p: &[f64]) -> f64 {
        self.0.hamiltonian(t, y, p)
    }
    fn control_values(&self, t: f64, y: &[f64], p: &[f64], u: &mut [f64]) {
        self.0.control_values(t, y, p, u)
    }
    fn function(&self, k: usize, t: f64, y: &[f64], p: &[f64]) -> f64 {
        self.0.function(k, t, y, p)
    }
    fn function_gradient(&self, k: usize, t: f64, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
        self.0.function_gradient(k, t, y, p, grad)
    }
    fn function_param_gradient(
        &self,
        k: usize,
        t: f64,
        y: &[f64],
        p: &[f64],
        grad: &mut [f64],
    ) -> bool {
        self.0.function_param_gradient(k, t, y, p, grad)
    }
    fn audit_text(&self) -> Option<&'static str> {
        self.0.audit_text()
    }
    fn audit_latex(&self) -> Option<&'static str> {
        self.0.audit_latex()
    }
}
