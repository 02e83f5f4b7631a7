//! `costate-mission`: missions as declarations.
//!
//! A mission is data a reader checks against the paper: the start, the arcs
//! (model, parameters, how each ends), the junctions between them, the
//! objective, the targets, the unknowns, the settings, the figures, the table
//! and the plot. It is written as a mission file (TOML, expressions in the
//! DSL's syntax; `docs/missions.md`), read into a [`MissionSpec`], resolved
//! against the registered models once ([`Mission::load`]: every mistake is
//! reported with the file, the line and the item), and, with its settings
//! applied, compiled into a [`Plan`] whose [`Plan::system`] is the runtime's
//! shooting system.
//!
//! The necessary conditions are **derived**, not written: from the objective
//! and the targets the builder forms the transversality conditions, the
//! condition on `H` at a free final time and the matching conditions of free
//! initial values (see [`build`] for the equations), each with its exact
//! gradient from the codegen graph. `costate audit --mission NAME` prints them.
//!
//! An arc is integrated, or mapped by a closed-form flow that the model side
//! registers ([`Mission::from_toml_with_flows`], `flow = "NAME"` on the arc;
//! `docs/missions.md`, arc kinds).
//!
//! Modules, in the order data flows through them: [`spec`] (the declaration)
//! and [`ordered`], [`settings`], [`scope`] (names to graph symbols),
//! [`tape`] (compiled expressions), [`point`] (conditions, events and
//! junctions over a point of the trajectory), [`build`] (resolution and the
//! derived conditions) into [`plan`], then [`solve`] (Newton, continuation,
//! figures, table) producing an [`Outcome`] and a [`Table`], and
//! [`multistart`] (the same Newton from many guesses, in parallel).
//!
//! Why a file and not a Rust builder or macro: a mission file is loaded by
//! `costate solve --mission FILE` for any registered model without
//! recompiling, the shipped missions are the same files (embedded), so there
//! is one format to learn, one parser, and one audit; a Rust program that
//! needs a mission builds the same [`MissionSpec`] value. The conditions are
//! evaluated once per shot, so interpreting their compiled tapes costs nothing
//! measurable next to the integration.

pub mod build;
pub mod error;
pub mod multistart;
pub mod ordered;
pub mod outcome;
pub mod plan;
pub mod point;
pub mod scope;
pub mod settings;
pub mod solve;
pub mod spec;
pub mod table;
pub mod tape;

pub use build::{FlowRegistry, Registry};
pub use error::{Errors, MissionError};
pub use outcome::{Outcome, PathStep};
pub use plan::Plan;
pub use settings::{Setting, Settings};
pub use solve::SolveOptions;
pub use spec::MissionSpec;
pub use table::Table;

use costate_runtime::shooting::Flow;
use costate_runtime::Model;

use build::Builder;
use scope::{Scope, Source};

/// A mission resolved against the registered models, with its current settings.
#[derive(Clone)]
pub struct Mission {
    pub spec: MissionSpec,
    pub source: Source,
    /// The model of each arc.
    pub models: Vec<&'static dyn Model>,
    /// The closed-form flow of each arc that names one.
    pub flows: Vec<Option<&'static dyn Flow>>,
    pub settings: Settings,
}

impl std::fmt::Debug for Mission {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mission")
            .field("name", self.spec.name.get_ref())
            .field("file", &self.source.file)
            .finish()
    }
}

impl Mission {
    /// Reads a mission file's text (`file` names it in messages) and resolves it.
    pub fn from_toml(file: &str, text: &str, registry: Registry<'_>) -> Result<Mission, Errors> {
        Mission::from_toml_with_flows(file, text, registry, &|_| None)
    }

    /// [`Mission::from_toml`] with the closed-form arc flows arcs may name.
    pub fn from_toml_with_flows(
        file: &str,
        text: &str,
        registry: Registry<'_>,
        flows: FlowRegistry<'_>,
    ) -> Result<Mission, Errors> {
        let spec = MissionSpec::from_toml(file, text)?;
        Mission::load_with_flows(spec, Source::new(file, text), registry, flows)
    }

    /// Resolves a declaration: models, settings, and a trial build with the
    /// default settings so that every mistake is reported now, together.
    pub fn load(
        spec: MissionSpec,
        source: Source,
        registry: Registry<'_>,
    ) -> Result<Mission, Errors> {
        Mission::load_with_flows(spec, source, registry, &|_| None)
    }

    /// [`Mission::load`] with the closed-form arc flows arcs may name.
    pub fn load_with_flows(
        spec: MissionSpec,
        source: Source,
        registry: Registry<'_>,
        flow_registry: FlowRegistry<'_>,
    ) -> Result<Mission, Errors> {
        let mut errors = Errors::default();
        let mut source = source;
        for (name, t) in spec.define.iter() {
            if !valid_name(name) {
                errors.push(source.error(
                    t,
                    &format!("define {}", scope::short(name)),
                    "a definition's name is a letter followed by letters, digits and `_`",
                ));
                continue;
            }
            if spec.settings.get(name).is_some()
                || spec.unknown.iter().any(|u| u.name.get_ref() == name)
            {
                errors.push(source.error(
                    t,
                    &format!("define {name}"),
                    "also a setting or an unknown; a definition needs a name of its own",
                ));
                continue;
            }
            if let Err(e) = source.define(name, t) {
                errors.push(e);
            }
        }
        let name = spec.name.get_ref();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_')
        {
            errors.push(source.error(
                &spec.name,
                "name",
                "a mission name is lowercase letters, digits, `-` and `_` (e.g. `max-radius`)",
            ));
        }
        let mut models = Vec::new();
        for a in &spec.arc {
            match registry(a.model.get_ref()) {
                Some(m) => models.push(m),
                None => errors.push(source.error(
                    &a.model,
                    &format!("arc {}", a.name.get_ref()),
                    format!(
                        "no registered model `{}` (`costate list` shows them)",
                        scope::short(a.model.get_ref())
                    ),
                )),
            }
        }
        let mut flows = Vec::new();
        for a in &spec.arc {
            let Some(f) = &a.flow else {
                flows.push(None);
                continue;
            };
            match flow_registry(f.get_ref()) {
                Some(flow) => flows.push(Some(flow)),
                None => {
                    flows.push(None);
                    errors.push(source.error(
                        f,
                        &format!("arc {}", a.name.get_ref()),
                        format!("no registered flow `{}`", scope::short(f.get_ref())),
                    ))
                }
            }
        }
        let mut settings = Settings::default();
        for (name, s) in spec.settings.iter() {
            let key = &spec
                .settings
                .0
                .iter()
                .find(|(k, _)| k.get_ref() == name)
                .expect("present")
                .0;
            if !valid_name(name) {
                errors.push(source.error(
                    key,
                    &format!("setting {}", scope::short(name)),
                    "a setting name is a letter followed by letters, digits and `_`",
                ));
            }
            if settings.find(name).is_some() {
                errors.push(source.error(key, &format!("setting {name}"), "declared twice"));
            }
            let st = Setting::from_spec(name, s);
            if let Err(e) = st.admits(st.default) {
                errors.push(source.error(
                    key,
                    &format!("setting {name}"),
                    format!("the default is invalid: {e}"),
                ));
            }
            settings.0.push(st);
        }
        for u in &spec.unknown {
            let name = u.name.get_ref();
            let item = format!("unknown {}", scope::short(name));
            if !valid_name(name) {
                errors.push(source.error(
                    &u.name,
                    &item,
                    "an unknown's name is a letter followed by letters, digits and `_`",
                ));
            }
            if settings.find(name).is_some() {
                errors.push(source.error(&u.name, &item, format!("`{name}` is also a setting; the guess of an unknown is already a setting of its name")));
                continue;
            }
            if !(u.scale.is_finite() && u.scale > 0.0) {
                errors.push(source.error(
                    &u.name,
                    &item,
                    format!("scale = {} must be positive", u.scale),
                ));
            }
            let st = Setting {
                name: name.clone(),
                value: u.guess,
                default: u.guess,
                unit: String::new(),
                doc: if u.doc.is_empty() {
                    format!("initial guess of the unknown {name}")
                } else {
                    format!("initial guess: {}", u.doc)
                },
                // Unbounded guesses are still kept finite and below the size
                // where a first shot can only overflow.
                min: Some(u.min.unwrap_or(-1e9)),
                max: Some(u.max.unwrap_or(1e9)),
                positive: false,
            };
            if let Err(e) = st.admits(st.default) {
                errors.push(source.error(&u.name, &item, format!("the guess is invalid: {e}")));
            }
            settings.0.push(st);
        }
        if let Some(c) = &spec.continuation {
            if settings.find(c.setting.get_ref()).is_none() {
                errors.push(source.error(
                    &c.setting,
                    "continuation",
                    format!("no setting `{}`", scope::short(c.setting.get_ref())),
                ));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let mission = Mission {
            spec,
            source,
            models,
            flows,
            settings,
        };
        mission
            .check_requirements()
            .map_err(|e| MissionError::at(&mission.source.file, 0, "settings", e))?;
        mission.plan()?;
        Ok(mission)
    }

    pub fn name(&self) -> &str {
        self.spec.name.get_ref()
    }

    /// Applies `--set` values together, then checks the whole setting once.
    pub fn set(&mut self, sets: &[(String, f64)]) -> Result<(), String> {
        let before = self.settings.clone();
        self.settings.apply(sets)?;
        if let Err(e) = self.check_requirements() {
            self.settings = before;
            return Err(e);
        }
        Ok(())
    }

    /// The `require` conditions on the settings together.
    pub fn check_requirements(&self) -> Result<(), String> {
        let mut s = Scope::new("the settings");
        for name in self.settings.names() {
            s.scalar(name, costate_codegen::SymKind::Param);
        }
        for r in &self.spec.require {
            let e = s
                .scalar_expr(&self.source, &r.positive, "require")
                .map_err(|e| e.to_string())?;
            let v = s.tape(&[e]).eval1(&self.settings.values());
            if v.is_nan() || v <= 0.0 {
                return Err(format!(
                    "{} ({} = {v}, must be positive)",
                    r.message,
                    r.positive.get_ref()
                ));
            }
        }
        Ok(())
    }

    /// Compiles the mission with the current settings.
    pub fn plan(&self) -> Result<Plan, Errors> {
        // One deep stack for the whole build: the parser and the checks it
        // calls grow the stack only when less than half of it is left, so
        // inside this call none of them maps a new one.
        costate_codegen::model::deep::with_deep_stack(|| {
            let active = self.active_targets()?;
            let spec = active.as_ref().unwrap_or(&self.spec);
            let mut b = Builder::new(
                spec,
                &self.source,
                &self.models,
                &self.flows,
                &self.settings,
            );
            let plan = build::build(&mut b);
            match plan {
                Some(p) if b.errors.is_empty() => Ok(p),
                _ => Err(b.errors),
            }
        })
    }

    /// The declaration without the targets whose `when` is not positive with
    /// the current settings (`None`: every target applies).
    fn active_targets(&self) -> Result<Option<MissionSpec>, Errors> {
        if self.spec.target.iter().all(|t| t.when.is_none()) {
            return Ok(None);
        }
        let mut s = Scope::new("the settings");
        for name in self.settings.names() {
            s.scalar(name, costate_codegen::SymKind::Param);
        }
        let values = self.settings.values();
        let mut spec = self.spec.clone();
        let mut keep = Vec::new();
        for (i, t) in self.spec.target.iter().enumerate() {
            let Some(w) = &t.when else {
                keep.push(true);
                continue;
            };
            let item = format!("target {}", build::target_name(&self.spec, i));
            let e = s.scalar_expr(&self.source, w, &item)?;
            let v = s.tape(&[e]).eval1(&values);
            if v.is_nan() {
                return Err(self
                    .source
                    .error(w, &item, format!("`when` is NaN ({})", w.get_ref()))
                    .into());
            }
            keep.push(v > 0.0);
        }
        let mut it = keep.into_iter();
        spec.target.retain(|_| it.next().unwrap_or(true));
        Ok(Some(spec))
    }

    /// The derived conditions and the declaration, as text for an audit.
    pub fn audit(&self) -> Result<String, Errors> {
        let plan = self.plan()?;
        let mut s = String::new();
        let spec = &self.spec;
        s += &format!("mission {}: {}\n", self.name(), spec.title);
        if !spec.source.is_empty() {
            s += &format!("source: {}\n", spec.source);
        }
        if !spec.doc.is_empty() {
            s += &format!("\n{}\n", spec.doc.trim_end());
        }
        s += "\narcs:\n";
        for (i, a) in spec.arc.iter().enumerate() {
            let end = match (&a.end.at, &a.end.event) {
                (Some(t), _) => format!("ends at {}", t.get_ref()),
                (_, Some(e)) => format!(
                    "ends when {} crosses zero ({})",
                    e.get_ref(),
                    a.end
                        .direction
                        .as_ref()
                        .map_or("either", |d| d.get_ref().as_str())
                ),
                _ => String::new(),
            };
            let flow = self.flows[i].map_or(String::new(), |f| {
                format!(", closed-form flow {}", f.name())
            });
            s += &format!(
                "  {}. {} (model {}{flow}), {end}\n",
                i + 1,
                a.name.get_ref(),
                self.models[i].name()
            );
        }
        let obj = match (&spec.objective.maximize, &spec.objective.minimize) {
            (Some(m), _) => format!("maximize {}", m.get_ref()),
            (_, Some(m)) => format!("minimize {}", m.get_ref()),
            _ => String::new(),
        };
        s += &format!("\nobjective: {obj} at the end of the last arc\n");
        s += "\nunknowns:\n";
        for (j, u) in plan.unknowns.iter().enumerate() {
            let kind = if j < plan.n_declared {
                format!("guess {}", plan.guess[j])
            } else {
                "multiplier, started by least squares".to_string()
            };
            s += &format!("  {} (scale {}, {kind})\n", u.name, u.scale);
        }
        s += &format!(
            "\nconditions ({} for {} unknowns):\n",
            plan.conditions.len(),
            plan.unknowns.len()
        );
        for c in &plan.conditions {
            s += &format!("  {}\n", c.text);
        }
        Ok(s)
    }
}

fn valid_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}
