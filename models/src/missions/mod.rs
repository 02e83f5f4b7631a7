//! The shipped missions and the one [`Mission`] implementation every mission
//! uses: a declaration (`models/missions/*.toml`, embedded here, or any file
//! given to `costate solve --mission`) resolved against the registered models
//! by `costate-mission`.
//!
//! Every mission has named settings (changed with `--set NAME=VALUE`), solves
//! to an [`Outcome`] whose JSON form is the `costate solve --json` **contract**
//! of `docs/cli.md`, and writes its trajectory as CSV plus an SVG plot.

pub mod output;
pub mod plot;
pub mod space_tug;

use std::path::{Path, PathBuf};

use costate_mission::solve::{Solution, SolveOptions};
use costate_mission::Errors;
pub use costate_mission::{Outcome, Table};
use costate_runtime::shooting::PartialsMode;

/// A mission setting that `--set` may change.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: f64,
    pub unit: String,
    /// The valid range, as text.
    pub range: String,
    pub doc: String,
}

/// The shipped missions: name and declaration.
pub const SHIPPED: &[(&str, &str)] = &[
    ("max-radius", include_str!("../../missions/max-radius.toml")),
    (
        "geo-min-time",
        include_str!("../../missions/geo-min-time.toml"),
    ),
    (
        "double-integrator",
        include_str!("../../missions/double-integrator.toml"),
    ),
    ("goddard", include_str!("../../missions/goddard.toml")),
    ("turnpike", include_str!("../../missions/turnpike.toml")),
    ("dubins", include_str!("../../missions/dubins.toml")),
    ("space-tug", include_str!("../../missions/space-tug.toml")),
    (
        "space-tug-exact",
        include_str!("../../missions/space-tug-exact.toml"),
    ),
    (
        "veubeke-transfer",
        include_str!("../../missions/veubeke-transfer.toml"),
    ),
    (
        "sun-synchronous",
        include_str!("../../missions/sun-synchronous.toml"),
    ),
    (
        "sun-synchronous-unlimited",
        include_str!("../../missions/sun-synchronous-unlimited.toml"),
    ),
    (
        "interplanetary",
        include_str!("../../missions/interplanetary.toml"),
    ),
    (
        "interplanetary-unlimited",
        include_str!("../../missions/interplanetary-unlimited.toml"),
    ),
];

/// Names of the missions `costate solve` knows.
pub const MISSIONS: &[&str] = &[
    "max-radius",
    "geo-min-time",
    "double-integrator",
    "goddard",
    "turnpike",
    "dubins",
    "space-tug",
    "space-tug-exact",
    "veubeke-transfer",
    "sun-synchronous",
    "sun-synchronous-unlimited",
    "interplanetary",
    "interplanetary-unlimited",
];

/// TN D-5117's rate-limited missions and their twins without the rate limit.
///
/// The figure `payload_unlimited` of the first is the payload that the second,
/// with the same settings (the same vehicle and mission), injects at Centaur
/// propellant depletion: the twin's `payload` setting is varied by a secant
/// until its minimum time `tf` equals the setting `t_dep`. This is the same
/// formulation as the calibration of the rate-limited mission (whose
/// `centaur_burnout_mass` is set so that it injects its `payload` at `t_dep`);
/// the mass history depends on `centaur_burnout_mass + payload` only, so the
/// difference of the two payloads is the payload the rate limit costs.
pub const TWINS: &[(&str, &str)] = &[
    ("sun-synchronous", "sun-synchronous-unlimited"),
    ("interplanetary", "interplanetary-unlimited"),
];

/// A declared mission bound to the registry, with its settings and solve options.
#[derive(Clone)]
pub struct Mission {
    pub mission: costate_mission::Mission,
    pub options: SolveOptions,
}

fn registry(name: &str) -> Option<&'static dyn costate_runtime::Model> {
    crate::registry::find(name)
}

impl Mission {
    /// A mission file's text (`file` names it in messages).
    pub fn from_toml(file: &str, text: &str) -> Result<Mission, Errors> {
        Ok(Mission {
            mission: costate_mission::Mission::from_toml_with_flows(
                file,
                text,
                &registry,
                &crate::registry::find_flow,
            )?,
            options: SolveOptions::default(),
        })
    }

    /// A mission file on disk (at most 1 MB).
    pub fn from_file(path: &Path) -> Result<Mission, String> {
        let shown = path.display().to_string();
        let text = crate::cli::read_bounded(path, 1 << 20, &shown)?;
        Mission::from_toml(&shown, &text).map_err(|e| e.to_string())
    }

    pub fn name(&self) -> &str {
        self.mission.name()
    }

    /// The settings `--set` accepts, with their current values.
    pub fn parameters(&self) -> Vec<Parameter> {
        self.mission
            .settings
            .0
            .iter()
            .map(|s| Parameter {
                name: s.name.clone(),
                value: s.value,
                unit: s.unit.clone(),
                range: s.range_text(),
                doc: s.doc.clone(),
            })
            .collect()
    }

    /// Applies several settings together and validates the whole once.
    pub fn set_all(&mut self, sets: &[(String, f64)]) -> Result<(), String> {
        self.mission.set(sets)
    }

    /// One setting (validated with the others at their current values).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        self.set_all(&[(name.to_string(), value)])
    }

    /// Starts the next solve from these unknowns (each unknown's guess is the
    /// setting of its name); names that are not unknowns are ignored.
    pub fn warm_start(&mut self, unknowns: &[(String, f64)]) -> Result<(), String> {
        let known: Vec<(String, f64)> = unknowns
            .iter()
            .filter(|(n, _)| {
                self.mission
                    .spec
                    .unknown
                    .iter()
                    .any(|u| u.name.get_ref() == n)
            })
            .cloned()
            .collect();
        self.set_all(&known)
    }

    pub fn set_partials(&mut self, mode: PartialsMode) {
        self.options.partials = mode;
    }

    /// Solves (a failed iteration is an unconverged outcome; `Err` only for a
    /// mission that cannot be built with these settings).
    pub fn solve(&self) -> Result<(Outcome, Option<Table>), String> {
        let Solution { outcome, table, .. } = self.solve_full()?;
        Ok((outcome, table))
    }

    /// Solves and keeps every unknown (multipliers included). A mission that
    /// names a `warm_start` mission starts from that one's solution; a mission
    /// with a twin ([`TWINS`]) also gets the figure `payload_unlimited` (NaN,
    /// with the reason in the report, when the twin does not converge).
    pub fn solve_full(&self) -> Result<Solution, String> {
        let mut sol = match self.warm_started()? {
            Some(m) => m.mission.solve(&m.options),
            None => self.mission.solve(&self.options),
        }
        .map_err(|e| e.to_string())?;
        if let Some((_, twin)) = TWINS.iter().find(|(m, _)| *m == self.name()) {
            if sol.outcome.converged {
                let p = match self.twin_payload(twin, &sol.outcome) {
                    Ok(p) => p,
                    Err(e) => {
                        sol.outcome
                            .report
                            .push_str(&format!("\npayload_unlimited: {e}\n"));
                        f64::NAN
                    }
                };
                sol.outcome.figures.push(("payload_unlimited".into(), p));
            }
        }
        Ok(sol)
    }

    /// This mission started from the solution of its `warm_start` mission (solved
    /// with the settings the two share), or `None` when it names none or that
    /// solve fails. Only unknowns still at their declared guess are replaced.
    fn warm_started(&self) -> Result<Option<Mission>, String> {
        let spec = &self.mission.spec;
        let Some(name) = spec.warm_start.as_ref() else {
            return Ok(None);
        };
        let mut first = find(name.get_ref())
            .ok_or_else(|| format!("no warm-start mission `{}`", name.get_ref()))?;
        let is_unknown = |m: &costate_mission::Mission, n: &str| {
            m.spec.unknown.iter().any(|u| u.name.get_ref() == n)
        };
        let shared: Vec<(String, f64)> = self
            .mission
            .settings
            .0
            .iter()
            .filter(|s| !is_unknown(&self.mission, &s.name) && !is_unknown(&first.mission, &s.name))
            .filter(|s| first.mission.settings.find(&s.name).is_some())
            .map(|s| (s.name.clone(), s.value))
            .collect();
        first.set_all(&shared)?;
        first.options = self.options.clone();
        let outcome = first
            .mission
            .solve(&first.options)
            .map_err(|e| e.to_string())?
            .outcome;
        if !outcome.converged {
            return Ok(None);
        }
        let values: Vec<(String, f64)> = spec
            .unknown
            .iter()
            .filter(|u| self.mission.settings.get(u.name.get_ref()) == Some(u.guess))
            .filter_map(|u| {
                let n = u.name.get_ref();
                outcome
                    .unknowns
                    .iter()
                    .chain(&outcome.figures)
                    .find(|(k, _)| k == n)
                    .map(|(k, v)| (k.clone(), *v))
            })
            .collect();
        let mut m = self.clone();
        m.warm_start(&values)?;
        Ok(Some(m))
    }

    /// This mission's value of a setting.
    fn setting(&self, name: &str) -> Result<f64, String> {
        self.parameters()
            .into_iter()
            .find(|p| p.name == name)
            .map(|p| p.value)
            .ok_or_else(|| format!("mission `{}` has no setting `{name}`", self.name()))
    }

    /// The payload the twin mission injects at `t_dep` (see [`TWINS`]).
    fn twin_payload(&self, twin: &str, main: &Outcome) -> Result<f64, String> {
        let mut t = load(twin)?;
        t.options = self.options.clone();
        let is_unknown =
            |m: &Mission, n: &str| m.mission.spec.unknown.iter().any(|u| u.name.get_ref() == n);
        let mine = self.parameters();
        let sets: Vec<(String, f64)> = t
            .parameters()
            .iter()
            .filter(|p| !is_unknown(&t, &p.name) && !is_unknown(self, &p.name))
            .filter_map(|p| {
                mine.iter()
                    .find(|q| q.name == p.name)
                    .map(|q| (q.name.clone(), q.value))
            })
            .collect();
        t.set_all(&sets)?;
        t.warm_start(&main.unknowns)?;
        let t_dep = self.setting("t_dep")?;
        let mdot = self.setting("mdot_cent")?;
        // tf - t_dep of the twin carrying payload p, warm-starting the next solve.
        let mut miss = |p: f64| -> Result<f64, String> {
            t.set("payload", p)?;
            let s = t.solve_full()?;
            if !s.outcome.converged {
                return Err(format!(
                    "the twin `{twin}` does not converge at payload {p} kg: {}",
                    s.outcome.error.unwrap_or_default()
                ));
            }
            t.warm_start(&s.outcome.unknowns)?;
            s.outcome
                .figure("tf")
                .map(|tf| tf - t_dep)
                .ok_or_else(|| format!("the twin `{twin}` has no figure `tf`"))
        };
        let mut p0 = self.setting("payload")?;
        let mut f0 = miss(p0)?;
        // First step: the leftover Centaur propellant converted one to one.
        let mut p1 = p0 - mdot * f0;
        for _ in 0..20 {
            let f1 = miss(p1)?;
            if f1.abs() < 1e-8 {
                return Ok(p1);
            }
            let p2 = p1 - f1 * (p1 - p0) / (f1 - f0);
            (p0, f0, p1) = (p1, f1, p2);
        }
        Err(format!(
            "the twin `{twin}`: no payload with tf = t_dep in 20 secant steps"
        ))
    }

    /// Writes the trajectory table as CSV and the declared plot as SVG into
    /// `dir`, each atomically; `stem` is `trajectory` for a converged solve.
    pub fn write_outputs(
        &self,
        table: &Table,
        dir: &Path,
        stem: &str,
    ) -> Result<Vec<PathBuf>, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let csv = dir.join(format!("{stem}.csv"));
        output::write_atomic(&csv, table.to_csv().as_bytes())?;
        let mut written = vec![csv];
        let spec = &self.mission.spec;
        // Panels are grouped by their x column (the first panel's, or the
        // table's first column, when a panel names none): the first group is
        // `{stem}.svg`, every other one `{stem}-{x}.svg`.
        let default_x = spec
            .plot
            .first()
            .and_then(|p| p.x.clone())
            .unwrap_or_else(|| table.columns[0].clone());
        let mut groups: Vec<(String, Vec<plot::Panel<'_>>)> = Vec::new();
        for p in &spec.plot {
            let x = p.x.clone().unwrap_or_else(|| default_x.clone());
            let panel = plot::Panel {
                title: &p.title,
                y_label: &p.y_label,
                x: None,
                series: p.series.iter().map(|(c, l)| (c, l.as_str())).collect(),
            };
            match groups.iter_mut().find(|(g, _)| *g == x) {
                Some((_, v)) => v.push(panel),
                None => groups.push((x, vec![panel])),
            }
        }
        for (i, (x, panels)) in groups.iter().enumerate() {
            let svg = if i == 0 {
                dir.join(format!("{stem}.svg"))
            } else {
                dir.join(format!("{stem}-{x}.svg"))
            };
            output::write_atomic_with(&svg, |tmp| plot::write_svg(table, x, panels, tmp))?;
            written.push(svg);
        }
        Ok(written)
    }
}

/// The shipped mission called `name`, with default settings.
pub fn find(name: &str) -> Option<Mission> {
    let (file, text) = SHIPPED.iter().find(|(n, _)| *n == name)?;
    // The shipped files are tested to load; a failure here is reported by
    // `costate solve` as an unknown mission rather than a panic.
    Mission::from_toml(&format!("models/missions/{file}.toml"), text).ok()
}

/// Loads a shipped mission, with its errors (for tests and `costate missions`).
pub fn load(name: &str) -> Result<Mission, String> {
    let (file, text) = SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| format!("unknown mission `{name}` (known: {})", MISSIONS.join(", ")))?;
    Mission::from_toml(&format!("models/missions/{file}.toml"), text).map_err(|e| e.to_string())
}
