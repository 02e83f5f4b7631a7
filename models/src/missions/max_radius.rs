//! # `max-radius`: the Bryson-Ho maximum-radius orbit transfer
//!
//! Bryson & Ho, *Applied Optimal Control* (1975), section 2.5: a low-thrust
//! spacecraft leaves a circular orbit and, in a fixed time, reaches the largest
//! circular orbit it can. Model `polar_mass` (DESIGN.md): states
//! `(r, theta, u, v, m)` (radius, polar angle, radial and tangential velocity,
//! mass), costates `(lam_r, lam_theta, lam_u, lam_v, lam_m)`, parameters
//! `(gm, thrust, mdot)`;
//!
//! `H = lam_r u + lam_theta v/r + lam_u (v^2/r - gm/r^2 + T sin(phi)/m)
//!      + lam_v (-u v/r + T cos(phi)/m) - lam_m mdot`,
//!
//! maximized by the thrust angle `sin(phi) = lam_u/p`, `cos(phi) = lam_v/p`,
//! `p = sqrt(lam_u^2 + lam_v^2)` (`phi` measured from the local horizontal).
//!
//! ## Data (normalized units, Bryson and Ho's)
//!
//! `gm = 1`; `r0 = 1`, `theta0 = 0`, `u0 = 0`, `v0 = 1`, `m0 = 1`;
//! `thrust = 0.1405`, `mdot = 0.0749`, `tf = 3.32` (193 days for an Earth-Mars
//! transfer in their units). Every one of these can be changed with `--set`.
//!
//! ## Terminal and transversality conditions (derived here)
//!
//! Maximize `Phi = r(tf)` subject to `psi_1 = u(tf) = 0` and
//! `psi_2 = v(tf) - sqrt(gm/r(tf)) = 0`; `theta(tf)` and `m(tf)` are free and
//! `tf` is fixed. With `H` maximized, the costates at `tf` are
//! `lam(tf) = dPhi/dx + nu_1 dpsi_1/dx + nu_2 dpsi_2/dx`:
//!
//! * `lam_r(tf) = 1 + nu_2 sqrt(gm) / (2 r^{3/2})` (from `d psi_2 / d r = +sqrt(gm)/(2 r^{3/2})`),
//! * `lam_theta(tf) = 0` (`theta` appears in neither `Phi` nor `psi`),
//! * `lam_u(tf) = nu_1`,
//! * `lam_v(tf) = nu_2`,
//! * `lam_m(tf) = 0` (`m` appears in neither).
//!
//! Eliminating the multipliers: `lam_u(tf)` is free and
//! `lam_r(tf) - 1 - lam_v(tf) sqrt(gm) / (2 r(tf)^{3/2}) = 0`.
//! `H` does not depend on `theta`, so `lam_theta' = 0` and with
//! `lam_theta(tf) = 0`, `lam_theta = 0` throughout: it is set to zero, not
//! solved for. `lam_m` enters no other equation (`lam_m' = T p / m^2`); its
//! terminal condition fixes `lam_m(0)`, kept as an unknown so that the
//! converged costates are complete (the Jacobian is block-triangular in it).
//! No condition on `H(tf)`: `tf` is fixed.
//!
//! ## The shooting problem
//!
//! Unknowns `lam_r0, lam_u0, lam_v0, lam_m0` (the initial costates); residuals
//! `u(tf)`, `circular(tf) = v - sqrt(gm/r)` (the model's declared boundary
//! function and its generated gradient), the `lam_r` transversality condition
//! and `lam_m(tf)`. Newton-Raphson with integrated partials (one arc, 10 x 4
//! sensitivities), DOP853 at `rtol = atol = 1e-12`.
//!
//! **Initial guess** (generic, not the answer): every unknown costate `= 1`.
//! Change it with `--set lam_r0=...` (and `lam_u0`, `lam_v0`, `lam_m0`).
//!
//! Bryson and Ho report `r(tf) = 1.525` (section 2.5); the tests compare
//! with that value, with the tolerance of its printed digits.

use std::path::{Path, PathBuf};

use costate_runtime::integrate::Options;
use costate_runtime::newton::{self, Unknown};
use costate_runtime::shooting::{
    Arc, Condition, End, PartialsMode, Point, Problem, Recorder, ShootingSystem,
};
use costate_runtime::Model;

use super::plot::{self, Panel};
use super::{Mission, Outcome, Parameter, Table};

/// Name of the model the mission integrates.
pub const MODEL: &str = "polar_mass";

/// The mission's data; `--set` names are the field names.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub gm: f64,
    pub thrust: f64,
    pub mdot: f64,
    pub tf: f64,
    pub r0: f64,
    pub theta0: f64,
    pub u0: f64,
    pub v0: f64,
    pub m0: f64,
    /// Initial guess of `(lam_r0, lam_u0, lam_v0, lam_m0)`.
    pub guess: [f64; 4],
    /// Relative (and absolute) integration tolerance.
    pub rtol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            gm: 1.0,
            thrust: 0.1405,
            mdot: 0.0749,
            tf: 3.32,
            r0: 1.0,
            theta0: 0.0,
            u0: 0.0,
            v0: 1.0,
            m0: 1.0,
            guess: [1.0; 4],
            rtol: 1e-12,
        }
    }
}

/// Names of the unknowns, in order.
pub const UNKNOWNS: [&str; 4] = ["lam_r0", "lam_u0", "lam_v0", "lam_m0"];

const DOCS: &[(&str, &str)] = &[
    ("gm", "gravitational parameter (normalized: 1)"),
    ("thrust", "thrust T"),
    ("mdot", "mass flow rate"),
    ("tf", "final time"),
    ("r0", "initial radius"),
    ("theta0", "initial polar angle"),
    ("u0", "initial radial velocity"),
    ("v0", "initial tangential velocity"),
    ("m0", "initial mass"),
    ("lam_r0", "initial guess of lam_r(0)"),
    ("lam_u0", "initial guess of lam_u(0)"),
    ("lam_v0", "initial guess of lam_v(0)"),
    ("lam_m0", "initial guess of lam_m(0)"),
    ("rtol", "integration tolerance (relative and absolute)"),
];

impl Settings {
    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "gm" => &mut self.gm,
            "thrust" => &mut self.thrust,
            "mdot" => &mut self.mdot,
            "tf" => &mut self.tf,
            "r0" => &mut self.r0,
            "theta0" => &mut self.theta0,
            "u0" => &mut self.u0,
            "v0" => &mut self.v0,
            "m0" => &mut self.m0,
            "lam_r0" => &mut self.guess[0],
            "lam_u0" => &mut self.guess[1],
            "lam_v0" => &mut self.guess[2],
            "lam_m0" => &mut self.guess[3],
            "rtol" => &mut self.rtol,
            _ => return None,
        })
    }

    /// Sets `name` to `value`, then checks the whole setting (a value that makes
    /// the problem meaningless is refused and the old value kept).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{name} = {value}: not a finite number"));
        }
        let mut next = self.clone();
        match next.slot(name) {
            Some(v) => *v = value,
            None => {
                let names: Vec<&str> = DOCS.iter().map(|(n, _)| *n).collect();
                return Err(format!(
                    "max-radius has no parameter `{name}` (known: {})",
                    names.join(", ")
                ));
            }
        }
        next.validate()?;
        *self = next;
        Ok(())
    }

    /// The physical constraints of the data.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("gm", self.gm),
            ("tf", self.tf),
            ("r0", self.r0),
            ("m0", self.m0),
        ];
        for (n, v) in positive {
            if v.is_nan() || v <= 0.0 {
                return Err(format!("{n} must be positive, got {v}"));
            }
        }
        if self.thrust < 0.0 || self.mdot < 0.0 {
            return Err("thrust and mdot must not be negative".into());
        }
        if self.m0 - self.mdot * self.tf <= 0.0 {
            return Err(format!(
                "the mass runs out before tf: m0 - mdot tf = {}",
                self.m0 - self.mdot * self.tf
            ));
        }
        if !(1e-14..=1e-3).contains(&self.rtol) {
            return Err(format!("rtol must be in [1e-14, 1e-3], got {}", self.rtol));
        }
        Ok(())
    }
}

/// Slots of the model's variables, looked up by their DESIGN.md names so that
/// any model with those names (generated or hand-written) can be used.
#[derive(Debug, Clone, Copy)]
struct Slots {
    y: [usize; 10],
    p: [usize; 3],
}

const Y_NAMES: [&str; 10] = [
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

impl Slots {
    fn of(model: &dyn Model) -> Result<Slots, String> {
        let mut y = [0; 10];
        for (s, n) in y.iter_mut().zip(Y_NAMES) {
            *s = model
                .slot(n)
                .ok_or_else(|| format!("model {} has no variable `{n}`", model.name()))?;
        }
        let mut p = [0; 3];
        for (s, n) in p.iter_mut().zip(["gm", "thrust", "mdot"]) {
            *s = model
                .param_slot(n)
                .ok_or_else(|| format!("model {} has no parameter `{n}`", model.name()))?;
        }
        if model.dim() != 10 {
            return Err(format!(
                "model {} has dimension {}, expected 10",
                model.name(),
                model.dim()
            ));
        }
        Ok(Slots { y, p })
    }
}

/// The mission bound to a model.
pub struct MaxRadius {
    pub model: Option<&'static dyn Model>,
    pub settings: Settings,
    /// How the Newton Jacobian is obtained (integrated partials by default).
    pub partials: PartialsMode,
    pub newton: newton::Options,
}

impl MaxRadius {
    pub fn new(model: &'static dyn Model) -> Self {
        MaxRadius {
            model: Some(model),
            settings: Settings::default(),
            partials: PartialsMode::Integrated,
            newton: newton::Options::default(),
        }
    }

    /// With the registered `polar_mass` model (an error at solve time if absent).
    pub fn from_registry() -> Self {
        MaxRadius {
            model: crate::registry::find(MODEL),
            ..MaxRadius::new_unbound()
        }
    }

    fn new_unbound() -> Self {
        MaxRadius {
            model: None,
            settings: Settings::default(),
            partials: PartialsMode::Integrated,
            newton: newton::Options::default(),
        }
    }

    fn model(&self) -> Result<&'static dyn Model, String> {
        self.model
            .ok_or_else(|| format!("model `{MODEL}` is not registered"))
    }

    /// The shooting system: one arc from the initial state to `tf`.
    pub fn system(&self) -> Result<ShootingSystem<'static>, String> {
        let model = self.model()?;
        let s = &self.settings;
        s.validate()?;
        let slots = Slots::of(model)?;
        let mut params = vec![0.0; model.n_params()];
        params[slots.p[0]] = s.gm;
        params[slots.p[1]] = s.thrust;
        params[slots.p[2]] = s.mdot;

        let mut y0 = vec![0.0; 10];
        for (i, v) in [s.r0, s.theta0, s.u0, s.v0, s.m0].into_iter().enumerate() {
            y0[slots.y[i]] = v;
        }
        // lam_theta = 0 throughout (see the module docs); the four unknowns
        // are lam_r, lam_u, lam_v, lam_m at t = 0.
        let unknown_slots = [slots.y[5], slots.y[7], slots.y[8], slots.y[9]];
        let initial = Box::new(move |z: &[f64], y: &mut [f64], d: Option<&mut [f64]>| {
            y.copy_from_slice(&y0);
            for (c, &slot) in unknown_slots.iter().enumerate() {
                y[slot] = z[c];
            }
            if let Some(d) = d {
                for (c, &slot) in unknown_slots.iter().enumerate() {
                    d[slot * 4 + c] = 1.0;
                }
            }
        });
        let options = Options::new(s.rtol, s.rtol);
        let arc = Arc::new(model, params.clone(), End::At(s.tf));
        let problem = Problem::single(0.0, initial, arc, 4, options);

        let at = Point::End(0);
        let circular = model.function_index("circular").ok_or_else(|| {
            format!(
                "model {} declares no boundary function `circular`",
                model.name()
            )
        })?;
        let (r, lam_r, lam_v) = (slots.y[0], slots.y[5], slots.y[8]);
        let sqrt_gm = s.gm.sqrt();
        let conditions = vec![
            Condition::slot_equals("u(tf)", at, slots.y[2], 0.0),
            Condition::function("circular(tf)", 1.0, at, model, circular, params, 0.0),
            Condition::new(
                "lam_r(tf) - 1 - lam_v sqrt(gm)/(2 r^1.5)",
                1.0,
                at,
                move |_t, y, _z, d| {
                    let k = 0.5 * sqrt_gm * y[r].powf(-1.5);
                    if let Some(d) = d {
                        d.y[lam_r] = 1.0;
                        d.y[lam_v] = -k;
                        d.y[r] = 1.5 * k * y[lam_v] / y[r];
                    }
                    y[lam_r] - 1.0 - k * y[lam_v]
                },
            ),
            Condition::slot_equals("lam_m(tf)", at, slots.y[9], 0.0),
        ];
        let unknowns = UNKNOWNS.iter().map(|n| Unknown::new(*n, 1.0)).collect();
        Ok(ShootingSystem::new(problem, unknowns, conditions).with_mode(self.partials))
    }

    /// Solves and returns the outcome together with the system (for further shots).
    pub fn run(&self) -> Result<(Outcome, ShootingSystem<'static>, Vec<f64>), String> {
        let mut system = self.system()?;
        let report = newton::solve(&mut system, &self.settings.guess, &self.newton);
        let mut figures = Vec::new();
        let mut error = report.outcome.as_ref().err().map(|e| e.to_string());
        if let Ok(traj) = system.problem.shoot(&report.x, false) {
            let slots = Slots::of(self.model()?)?;
            let yf = &traj.last().y;
            for (name, i) in [
                ("r_tf", 0),
                ("theta_tf", 1),
                ("u_tf", 2),
                ("v_tf", 3),
                ("m_tf", 4),
            ] {
                figures.push((name.to_string(), yf[slots.y[i]]));
            }
        } else if error.is_none() {
            error = Some("the converged point cannot be integrated again".into());
        }
        let outcome = Outcome {
            mission: "max-radius",
            converged: error.is_none(),
            iterations: report.steps(),
            residual_norm: report.residual_norm,
            unknowns: UNKNOWNS
                .iter()
                .map(|n| n.to_string())
                .zip(report.x.iter().copied())
                .collect(),
            figures,
            error,
            report: report.to_string(),
        };
        Ok((outcome, system, report.x))
    }

    /// The trajectory at `z`: time, states, costates, thrust angle (degrees from
    /// the local horizontal, positive outward, unwrapped) and `H`, `per_step`
    /// points per integration step.
    pub fn table(
        &self,
        system: &ShootingSystem<'_>,
        z: &[f64],
        per_step: usize,
    ) -> Result<Table, String> {
        let model = self.model()?;
        let slots = Slots::of(model)?;
        let mut rec = Recorder::new(per_step);
        system
            .problem
            .shoot_observed(z, false, &mut rec)
            .map_err(|e| e.to_string())?;
        let params = &system.problem.arcs[0].params;
        let mut columns = vec!["t".to_string()];
        columns.extend(Y_NAMES.iter().map(|s| s.to_string()));
        columns.push("thrust_angle_deg".into());
        columns.push("hamiltonian".into());
        // The angle is unwrapped (kept continuous): the optimal thrust turns
        // through more than 180 degrees, from outward through backward to
        // inward, as in Bryson and Ho's plot.
        let mut previous: Option<f64> = None;
        let rows = rec
            .samples
            .iter()
            .map(|s| {
                let mut row = vec![s.t];
                row.extend(slots.y.iter().map(|&i| s.y[i]));
                let (lu, lv) = (s.y[slots.y[7]], s.y[slots.y[8]]);
                let mut phi = lu.atan2(lv).to_degrees();
                if let Some(prev) = previous {
                    phi += 360.0 * ((prev - phi) / 360.0).round();
                }
                previous = Some(phi);
                row.push(phi);
                row.push(model.hamiltonian(s.t, &s.y, params));
                row
            })
            .collect();
        Ok(Table { columns, rows })
    }
}

impl Mission for MaxRadius {
    fn name(&self) -> &'static str {
        "max-radius"
    }

    fn parameters(&self) -> Vec<Parameter> {
        let mut s = self.settings.clone();
        DOCS.iter()
            .filter_map(|(name, doc)| {
                let value = *s.slot(name)?;
                Some(Parameter { name, value, doc })
            })
            .collect()
    }

    fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        self.settings.set(name, value)
    }

    fn set_partials(&mut self, mode: PartialsMode) {
        self.partials = mode;
    }

    fn solve(&self) -> Result<(Outcome, Option<Table>), String> {
        let (mut outcome, system, z) = self.run()?;
        let table = self.table(&system, &z, 8).ok();
        if let Some(t) = &table {
            if let Some(h) = t.column("hamiltonian") {
                let h0 = h[0];
                let drift = h.iter().fold(0.0f64, |m, v| m.max((v - h0).abs()));
                outcome.figures.push(("hamiltonian".into(), h0));
                outcome.figures.push(("hamiltonian_drift".into(), drift));
            }
        }
        Ok((outcome, table))
    }

    fn write_outputs(&self, table: &Table, dir: &Path) -> Result<Vec<PathBuf>, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let csv = dir.join("trajectory.csv");
        std::fs::write(&csv, table.to_csv())
            .map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
        let svg = dir.join("trajectory.svg");
        let panels = [
            Panel {
                title: "thrust angle from the local horizontal",
                y_label: "phi (deg)",
                series: vec![("thrust_angle_deg", "phi")],
            },
            Panel {
                title: "radius",
                y_label: "r",
                series: vec![("r", "r")],
            },
            Panel {
                title: "velocities",
                y_label: "velocity",
                series: vec![("u", "u (radial)"), ("v", "v (tangential)")],
            },
        ];
        plot::write_svg(table, "t", &panels, &svg)?;
        Ok(vec![csv, svg])
    }
}
