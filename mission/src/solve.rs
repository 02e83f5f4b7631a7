//! Solving a mission: Newton-Raphson from the declared guesses (multipliers
//! by least squares), continuation along a setting when a direct solve fails,
//! and the figures and trajectory table of the result.

use costate_runtime::newton::{self, Options};
use costate_runtime::shooting::{PartialsMode, Point, Recorder};

use crate::outcome::PathStep;
use crate::plan::Plan;
use crate::{Errors, Mission, Outcome, Table};

/// How to solve.
#[derive(Clone)]
pub struct SolveOptions {
    pub newton: Options,
    pub partials: PartialsMode,
    /// Explicit continuation: `(setting, from, to)`.
    pub continuation: Option<(String, f64, f64)>,
    /// Continue from the mission's declared start when a direct solve fails.
    pub auto_continue: bool,
    /// Build the trajectory table.
    pub table: bool,
    /// Called with one line per continuation step.
    pub progress: Option<fn(&str)>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            newton: Options::default(),
            partials: PartialsMode::Integrated,
            continuation: None,
            auto_continue: true,
            table: true,
            progress: None,
        }
    }
}

/// A solve's result: the outcome, the table, and every unknown (multipliers
/// included) for warm starts.
#[derive(Debug, Clone)]
pub struct Solution {
    pub outcome: Outcome,
    pub table: Option<Table>,
    pub z: Vec<f64>,
}

/// Checks Newton options a user may set (a tolerance of zero or NaN would
/// only ever end in a line-search failure, a zero step cap in no progress).
pub fn validate_newton(o: &Options) -> Result<(), String> {
    if !(o.tolerance.is_finite() && o.tolerance > 0.0) {
        return Err(format!(
            "Newton tolerance = {}: must be a positive number",
            o.tolerance
        ));
    }
    if o.max_iterations == 0 {
        return Err("Newton iteration limit = 0: must be at least 1".into());
    }
    if o.max_step.is_nan() || o.max_step <= 0.0 {
        return Err(format!(
            "Newton step cap = {}: must be positive (or inf)",
            o.max_step
        ));
    }
    if !(o.min_damping > 0.0 && o.min_damping <= 1.0) {
        return Err(format!(
            "Newton minimum damping = {}: must be in (0, 1]",
            o.min_damping
        ));
    }
    Ok(())
}

impl Mission {
    /// The mission's Newton options (declared, else defaults).
    pub fn newton_options(&self) -> Options {
        let mut o = Options::default();
        let n = &self.spec.newton;
        if let Some(t) = n.tolerance {
            o.tolerance = t;
        }
        if let Some(m) = n.max_iterations {
            o.max_iterations = m;
        }
        if let Some(s) = n.max_step {
            o.max_step = s;
        }
        o
    }

    /// Solves from the declared guesses (or `warm`, every unknown), once.
    pub(crate) fn solve_once(
        &self,
        plan: &Plan,
        warm: Option<&[f64]>,
        opts: &SolveOptions,
    ) -> (Outcome, Vec<f64>) {
        let k = plan.unknowns.len();
        let mut z = vec![0.0; k];
        match warm {
            Some(w) if w.len() == k => z.copy_from_slice(w),
            _ => {
                z[..plan.n_declared].copy_from_slice(&plan.guess);
                plan.start_multipliers(&mut z);
            }
        }
        let mut system = plan.system(opts.partials);
        let report = newton::solve(&mut system, &z, &opts.newton);
        let error = report.outcome.as_ref().err().map(|e| e.to_string());
        let names: Vec<String> = plan.unknowns.iter().map(|u| u.name.clone()).collect();
        let pairs = |r: std::ops::Range<usize>| -> Vec<(String, f64)> {
            r.map(|j| (names[j].clone(), report.x[j])).collect()
        };
        let outcome = Outcome {
            mission: self.name().to_string(),
            converged: error.is_none(),
            iterations: report.steps(),
            residual_norm: report.residual_norm,
            unknowns: pairs(0..plan.n_declared),
            multipliers: pairs(plan.n_declared..k),
            figures: Vec::new(),
            error,
            report: report.to_string(),
            continuation: None,
        };
        (outcome, report.x)
    }

    /// [`Mission::solve_once`], and when that fails with an unbounded step,
    /// once more with the scaled step capped at 1: a full Newton step from a
    /// poor guess can leave the basin (same iteration limit).
    pub(crate) fn solve_globalized(
        &self,
        plan: &Plan,
        warm: Option<&[f64]>,
        opts: &SolveOptions,
    ) -> (Outcome, Vec<f64>) {
        let (o, z) = self.solve_once(plan, warm, opts);
        if o.converged || !opts.newton.max_step.is_infinite() {
            return (o, z);
        }
        let mut bounded = opts.clone();
        bounded.newton.max_step = 1.0;
        let (o2, z2) = self.solve_once(plan, warm, &bounded);
        if o2.converged {
            (o2, z2)
        } else {
            (o, z)
        }
    }

    /// Solves: directly, then (when that fails and the mission declares where
    /// to start) by continuation; or along the explicit continuation of
    /// `opts`. Figures and the table are those of the last point reached.
    pub fn solve(&self, opts: &SolveOptions) -> Result<Solution, Errors> {
        // The plan of a direct solve is reused for the figures (building it
        // compiles every expression: a fifth of a TN D-5117 solve).
        let mut direct_plan = None;
        let (mut outcome, z, mission) = match &opts.continuation {
            Some((name, from, to)) => self.continue_along(name, *from, *to, opts)?,
            None => {
                let plan = self.plan()?;
                let (o, z) = self.solve_globalized(&plan, None, opts);
                match (&self.spec.continuation, o.converged, opts.auto_continue) {
                    (Some(c), false, true)
                        if self.settings.get(c.setting.get_ref()) != Some(c.from) =>
                    {
                        let to = self.settings.get(c.setting.get_ref()).unwrap_or(c.from);
                        let (mut o2, z2, m2) =
                            self.continue_along(c.setting.get_ref(), c.from, to, opts)?;
                        if !o2.converged {
                            o2.error = Some(format!(
                                "{} (the direct solve failed too: {})",
                                o2.error.unwrap_or_default(),
                                o.error.unwrap_or_default()
                            ));
                        }
                        (o2, z2, m2)
                    }
                    _ => {
                        direct_plan = Some(plan);
                        (o, z, self.clone())
                    }
                }
            }
        };
        let plan = match direct_plan {
            Some(p) => p,
            None => mission.plan()?,
        };
        let table = mission.figures(&plan, &z, &mut outcome, opts.table);
        Ok(Solution { outcome, table, z })
    }

    /// Solves at `name = from` from the declared guesses, then steps to `to`,
    /// warm-starting each step from the last solution; a failed step is
    /// retried at half the length, a success doubles it.
    fn continue_along(
        &self,
        name: &str,
        from: f64,
        to: f64,
        opts: &SolveOptions,
    ) -> Result<(Outcome, Vec<f64>, Mission), Errors> {
        let setting = self
            .settings
            .find(name)
            .ok_or_else(|| {
                crate::MissionError::at(
                    &self.source.file,
                    0,
                    "continuation",
                    format!("no setting `{}`", crate::scope::short(name)),
                )
            })?
            .clone();
        for v in [from, to] {
            setting
                .admits(v)
                .map_err(|e| crate::MissionError::at(&self.source.file, 0, "continuation", e))?;
        }
        let say = |s: String| {
            if let Some(p) = opts.progress {
                p(&s)
            }
        };
        let mut m = self.clone();
        m.settings.set_unchecked(name, from);
        let plan = m.plan()?;
        let (mut o, z) = m.solve_once(&plan, None, opts);
        let mut path = vec![PathStep {
            value: from,
            converged: o.converged,
            iterations: o.iterations,
            residual_norm: o.residual_norm,
        }];
        say(format!("continuation {name} = {from}: {}", status(&o)));
        if !o.converged {
            o.continuation = Some((name.to_string(), path));
            o.error = Some(format!(
                "the continuation could not start at {name} = {from}: {}",
                o.error.unwrap_or_default()
            ));
            return Ok((o, z, m));
        }
        let mut at = from;
        let mut step = to - from;
        let min_step = 1e-6 * (to - from).abs();
        let mut last_good = (o.clone(), z.clone(), m.clone());
        let mut attempts = 0;
        while at != to && attempts < 200 {
            attempts += 1;
            let next = if (to - at).abs() <= step.abs() {
                to
            } else {
                at + step
            };
            let mut trial = last_good.2.clone();
            trial.settings.set_unchecked(name, next);
            let plan = trial.plan()?;
            let (ot, zt) = trial.solve_once(&plan, Some(&last_good.1), opts);
            path.push(PathStep {
                value: next,
                converged: ot.converged,
                iterations: ot.iterations,
                residual_norm: ot.residual_norm,
            });
            say(format!("continuation {name} = {next}: {}", status(&ot)));
            if ot.converged {
                at = next;
                step *= 2.0;
                last_good = (ot, zt, trial);
            } else {
                step /= 2.0;
                if step.abs() < min_step {
                    break;
                }
            }
        }
        let (mut o, z, m) = if at == to {
            last_good
        } else {
            let (mut o, z, m) = last_good;
            o.converged = false;
            o.error = Some(format!(
                "the continuation stalled at {name} = {at} (target {to})"
            ));
            (o, z, m)
        };
        o.continuation = Some((name.to_string(), path));
        Ok((o, z, m))
    }

    /// Fills the figures (and the drift of H) from a shot at `z`; returns the table.
    pub(crate) fn figures(
        &self,
        plan: &Plan,
        z: &[f64],
        outcome: &mut Outcome,
        want_table: bool,
    ) -> Option<Table> {
        let system = plan.system(PartialsMode::Integrated);
        let per_step = plan.table.as_ref().map_or(4, |t| t.per_step);
        let mut rec = Recorder::new(per_step);
        let traj = match system.problem.shoot_observed(z, false, &mut rec) {
            Ok(t) => t,
            Err(e) => {
                if outcome.error.is_none() {
                    outcome.error = Some(format!("the solution cannot be integrated again: {e}"));
                    outcome.converged = false;
                }
                return None;
            }
        };
        let h_at = |i: usize, t: f64, y: &[f64]| {
            let a = &plan.arcs[i];
            a.model.hamiltonian(t, y, &a.params.at_time(z, t))
        };
        // `[H, controls...]` at a point, for figures and table columns.
        let extra_at = |i: usize, t: f64, y: &[f64]| {
            let a = &plan.arcs[i];
            let p = a.params.at_time(z, t);
            let mut e = vec![a.model.hamiltonian(t, y, &p); 1 + a.model.n_controls()];
            a.model.control_values(t, y, &p, &mut e[1..]);
            e
        };
        for f in &plan.figures {
            let (i, b) = match f.at {
                Point::Start(i) => (i, &traj.arcs[i].start),
                Point::End(i) => (i, &traj.arcs[i].end),
            };
            let v = f.f.value(b.t, &b.y, z, &extra_at(i, b.t, &b.y));
            outcome.figures.push((f.name.clone(), v));
            if let Some(message) = &f.require {
                if outcome.converged && (v.is_nan() || v <= 0.0) {
                    outcome.converged = false;
                    outcome.error = Some(format!(
                        "{message} (figure {} = {v}, must be positive)",
                        f.name
                    ));
                }
            }
        }
        let first = &traj.arcs[0].start;
        outcome
            .figures
            .push(("hamiltonian".into(), h_at(0, first.t, &first.y)));
        let mut drift = 0.0f64;
        let mut h0: Option<(usize, f64)> = None;
        for s in &rec.samples {
            let h = h_at(s.arc, s.t, &s.y);
            match h0 {
                Some((arc, v)) if arc == s.arc => drift = drift.max((h - v).abs()),
                _ => h0 = Some((s.arc, h)),
            }
        }
        outcome.figures.push(("hamiltonian_drift".into(), drift));
        let t = plan.table.as_ref().filter(|_| want_table)?;
        let mut rows = Vec::with_capacity(rec.samples.len());
        let mut previous: Vec<Option<f64>> = vec![None; t.columns.len()];
        for s in &rec.samples {
            let mut row = vec![0.0; t.columns.len()];
            t.per_arc[s.arc].values(s.t, &s.y, z, &extra_at(s.arc, s.t, &s.y), &mut row);
            for (c, v) in row.iter_mut().enumerate() {
                if t.unwrap[c] {
                    if let Some(p) = previous[c] {
                        *v += 360.0 * ((p - *v) / 360.0).round();
                    }
                    previous[c] = Some(*v);
                }
            }
            rows.push(row);
        }
        Some(Table {
            columns: t.columns.clone(),
            rows,
        })
    }
}

impl Mission {
    /// The objective `Phi` at the end of the trajectory of `z` (NaN when the
    /// mission has none or the trajectory cannot be integrated).
    pub(crate) fn objective_value(&self, plan: &Plan, z: &[f64]) -> f64 {
        let Some(obj) = &plan.objective else {
            return f64::NAN;
        };
        let system = plan.system(PartialsMode::Integrated);
        let Ok(traj) = system.problem.shoot(z, false) else {
            return f64::NAN;
        };
        let i = plan.arcs.len() - 1;
        let end = &traj.arcs[i].end;
        let a = &plan.arcs[i];
        let p = a.params.at_time(z, end.t);
        let mut extra = vec![a.model.hamiltonian(end.t, &end.y, &p); 1 + a.model.n_controls()];
        a.model.control_values(end.t, &end.y, &p, &mut extra[1..]);
        obj.f.value(end.t, &end.y, z, &extra)
    }
}

fn status(o: &Outcome) -> String {
    if o.converged {
        format!(
            "converged in {} iterations, residual {:.2e}",
            o.iterations, o.residual_norm
        )
    } else {
        format!(
            "failed after {} iterations ({})",
            o.iterations,
            o.error.as_deref().unwrap_or("")
        )
    }
}
