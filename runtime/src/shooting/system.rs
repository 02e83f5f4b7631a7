//! A shooting problem as a Newton system.

use super::{Condition, ConditionPartials, Problem, ShootingError, Trajectory};
use crate::newton::{Residual, System, Unknown};

/// Where the Newton Jacobian comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PartialsMode {
    /// Integrated partial derivatives: the variational equations propagated with
    /// the state and carried across every junction (TN D-5117 appendix B).
    Integrated,
    /// Central differences of whole trajectories, step `relative_step * scale_j`
    /// in unknown `j`: the comparison TN D-5117 found inadequate.
    CentralDifference { relative_step: f64 },
}

/// Unknowns, a problem and its boundary conditions: `R(z) = [c_i(t, y, z)]`
/// evaluated on the shot `problem.shoot(z)`.
pub struct ShootingSystem<'a> {
    pub problem: Problem<'a>,
    pub unknowns: Vec<Unknown>,
    pub conditions: Vec<Condition<'a>>,
    pub mode: PartialsMode,
    residuals: Vec<Residual>,
    /// Shots taken (for benchmarks and reports).
    pub shots: usize,
}

impl<'a> ShootingSystem<'a> {
    pub fn new(
        problem: Problem<'a>,
        unknowns: Vec<Unknown>,
        conditions: Vec<Condition<'a>>,
    ) -> Self {
        let residuals = conditions.iter().map(|c| c.residual.clone()).collect();
        ShootingSystem {
            problem,
            unknowns,
            conditions,
            mode: PartialsMode::Integrated,
            residuals,
            shots: 0,
        }
    }

    pub fn with_mode(mut self, mode: PartialsMode) -> Self {
        self.mode = mode;
        self
    }

    /// Residual values on a shot.
    pub fn residuals_on(
        &self,
        traj: &Trajectory,
        z: &[f64],
        r: &mut [f64],
    ) -> Result<(), ShootingError> {
        for (c, ri) in self.conditions.iter().zip(r.iter_mut()) {
            let b = traj.boundary(c.at).ok_or_else(|| {
                ShootingError::Setup(format!(
                    "condition `{}` refers to a missing arc",
                    c.residual.name
                ))
            })?;
            *ri = (c.f)(b.t, &b.y, z, None);
        }
        Ok(())
    }

    /// Residual Jacobian on a shot with sensitivities: `dc/dz = c_y Dy + c_t Dt + c_z`.
    pub fn jacobian_on(
        &self,
        traj: &Trajectory,
        z: &[f64],
        jac: &mut [f64],
    ) -> Result<(), ShootingError> {
        let k = z.len();
        for (i, c) in self.conditions.iter().enumerate() {
            let b = traj.boundary(c.at).ok_or_else(|| {
                ShootingError::Setup(format!(
                    "condition `{}` refers to a missing arc",
                    c.residual.name
                ))
            })?;
            let n = b.y.len();
            let mut cy = vec![0.0; n];
            let mut cz = vec![0.0; k];
            let mut d = ConditionPartials {
                y: &mut cy,
                z: &mut cz,
                t: 0.0,
            };
            (c.f)(b.t, &b.y, z, Some(&mut d));
            let ct = d.t;
            // Columns past the trajectory's (unknowns that only the
            // conditions use) have no Dy or Dt.
            let kt = traj.k;
            let row = &mut jac[i * k..(i + 1) * k];
            for (col, out) in row.iter_mut().enumerate() {
                let mut v = cz[col];
                if col < kt {
                    v += ct * b.dt[col];
                    for (r, cyr) in cy.iter().enumerate() {
                        v += cyr * b.dy[r * kt + col];
                    }
                }
                *out = v;
            }
        }
        Ok(())
    }

    /// The Jacobian by central differences of whole trajectories.
    pub fn jacobian_by_differences(
        &mut self,
        z: &[f64],
        relative_step: f64,
        jac: &mut [f64],
    ) -> Result<(), ShootingError> {
        let k = z.len();
        let m = self.conditions.len();
        let mut zp = z.to_vec();
        let mut rp = vec![0.0; m];
        let mut rm = vec![0.0; m];
        for j in 0..k {
            let h = relative_step * self.unknowns[j].scale.max(z[j].abs());
            zp[j] = z[j] + h;
            let tp = self.problem.shoot(&zp, false)?;
            self.residuals_on(&tp, &zp, &mut rp)?;
            zp[j] = z[j] - h;
            let tm = self.problem.shoot(&zp, false)?;
            self.residuals_on(&tm, &zp, &mut rm)?;
            zp[j] = z[j];
            self.shots += 2;
            for i in 0..m {
                jac[i * k + j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        Ok(())
    }
}

impl System for ShootingSystem<'_> {
    type Error = ShootingError;

    fn unknowns(&self) -> &[Unknown] {
        &self.unknowns
    }

    fn residuals(&self) -> &[Residual] {
        &self.residuals
    }

    fn evaluate(
        &mut self,
        z: &[f64],
        r: &mut [f64],
        jacobian: Option<&mut [f64]>,
    ) -> Result<(), ShootingError> {
        let integrated = jacobian.is_some() && self.mode == PartialsMode::Integrated;
        let traj = self.problem.shoot(z, integrated)?;
        self.shots += 1;
        self.residuals_on(&traj, z, r)?;
        match (jacobian, self.mode) {
            (None, _) => Ok(()),
            (Some(jac), PartialsMode::Integrated) => self.jacobian_on(&traj, z, jac),
            (Some(jac), PartialsMode::CentralDifference { relative_step }) => {
                self.jacobian_by_differences(z, relative_step, jac)
            }
        }
    }
}
