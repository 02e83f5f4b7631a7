//! The declaration: what a mission file says, field by field, before any name
//! is resolved. A mission file is this structure in TOML
//! ([`MissionSpec::from_toml`]); a Rust program may build the same structure
//! field by field. Every expression is DSL text (`v - sqrt(gm/r)`), kept with
//! its place in the file so that errors can name the line.

use serde::Deserialize;

use crate::ordered::OrderedMap;

/// A string with the byte range it came from (empty for Rust-built specs).
pub type Text = toml::Spanned<String>;

/// A whole mission.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// The name on the command line (`max-radius`).
    pub name: Text,
    /// One line for `costate missions`.
    pub title: String,
    /// Where the problem comes from (book, paper, section).
    #[serde(default)]
    pub source: String,
    /// Longer description, shown by `costate audit --mission`.
    #[serde(default)]
    pub doc: String,
    /// Named numbers `--set` may change.
    #[serde(default)]
    pub settings: OrderedMap<SettingSpec>,
    /// Conditions on the settings together, checked once after every `--set`.
    #[serde(default)]
    pub require: Vec<RequireSpec>,
    /// The Newton unknowns; each one's guess is also a setting of its name.
    #[serde(default)]
    pub unknown: Vec<UnknownSpec>,
    pub start: StartSpec,
    /// Named expressions (`ra = "a*(1 + e)"`): a name defined here stands for
    /// its expression, in parentheses, wherever an expression uses it, and is
    /// read in that expression's scope (so a definition may use the variables
    /// of the arc where it is used). A definition may use earlier ones, and
    /// hides a model variable of the same name; a mistake inside it is reported
    /// at the expression that uses it.
    #[serde(default)]
    pub define: OrderedMap<Text>,
    /// The arcs, in order.
    pub arc: Vec<ArcSpec>,
    pub objective: ObjectiveSpec,
    /// Equality conditions, `expr = 0` (or `lhs = rhs`).
    #[serde(default)]
    pub target: Vec<TargetSpec>,
    /// Figures reported by `costate solve`.
    #[serde(default)]
    pub figure: Vec<FigureSpec>,
    /// Columns of the trajectory table (CSV).
    #[serde(default)]
    pub table: Option<TableSpec>,
    /// Panels of the trajectory plot.
    #[serde(default)]
    pub plot: Vec<PanelSpec>,
    #[serde(default)]
    pub integrator: IntegratorSpec,
    #[serde(default)]
    pub newton: NewtonSpec,
    /// Where a failed direct solve continues from.
    #[serde(default)]
    pub continuation: Option<ContinuationSpec>,
    /// The name of another mission that is solved first, with this one's settings
    /// (those it has), to start this one: every unknown of this mission still at
    /// its declared guess takes the value of the other mission's unknown or figure
    /// of the same name. Read by the application that knows the other missions
    /// (`costate-models`); this crate only carries it.
    #[serde(default)]
    pub warm_start: Option<Text>,
}

/// A named number with its documentation and valid range.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettingSpec {
    pub default: f64,
    #[serde(default)]
    pub unit: String,
    #[serde(default)]
    pub doc: String,
    /// Smallest allowed value (inclusive).
    #[serde(default)]
    pub min: Option<f64>,
    /// Largest allowed value (inclusive).
    #[serde(default)]
    pub max: Option<f64>,
    /// The value must be strictly positive.
    #[serde(default)]
    pub positive: bool,
}

/// `positive = "m0 - mdot*tf"`: an expression of the settings that must be > 0.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequireSpec {
    pub positive: Text,
    pub message: String,
}

/// A Newton unknown: a named scalar that start values, junction values, arc
/// ends and arc parameters may use.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnknownSpec {
    pub name: Text,
    /// The guess (the default of the setting of the same name).
    pub guess: f64,
    /// Typical magnitude (Newton works in `z / scale`).
    #[serde(default = "one")]
    pub scale: f64,
    #[serde(default)]
    pub doc: String,
    /// Bounds on the guess setting.
    #[serde(default)]
    pub min: Option<f64>,
    #[serde(default)]
    pub max: Option<f64>,
}

fn one() -> f64 {
    1.0
}

/// The start of the first arc.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// The independent variable's initial value (settings only).
    #[serde(default = "zero_text")]
    pub t: Text,
    /// Every state and costate of the first arc's model: an expression of the
    /// settings and unknowns.
    pub values: OrderedMap<Text>,
}

fn zero_text() -> Text {
    toml::Spanned::new(0..0, "0".to_string())
}

/// One arc.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArcSpec {
    /// Name used by `at = "..."` of targets and figures.
    pub name: Text,
    pub model: Text,
    /// Every constant parameter of the model: an expression of the settings,
    /// or exactly the name of an unknown.
    #[serde(default)]
    pub params: OrderedMap<Text>,
    /// A closed-form flow of the model that replaces the integration (a
    /// registered name, e.g. `kepler_polar`); the arc then ends at a time.
    #[serde(default)]
    pub flow: Option<Text>,
    pub end: EndSpec,
    /// How this arc starts from the previous one's end: variables not listed
    /// are carried over by name.
    #[serde(default)]
    pub junction: OrderedMap<Text>,
    /// Table columns computed differently on this arc (a column of `[table]`
    /// by name, with an expression in this arc's variables), e.g. a control
    /// that is a state on some arcs and a function of the costates on others.
    #[serde(default)]
    pub table: OrderedMap<Text>,
}

/// How an arc ends.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndSpec {
    /// At this value of the independent variable: an expression of the
    /// settings, or exactly the name of an unknown (a free end time).
    #[serde(default)]
    pub at: Option<Text>,
    /// On the first zero of this expression (of the arc's variables and the
    /// settings; a declared function of the model by its name uses its
    /// generated gradient).
    #[serde(default)]
    pub event: Option<Text>,
    /// `rising`, `falling` or `either` (default).
    #[serde(default)]
    pub direction: Option<Text>,
    /// Give up looking for the event after this value (settings only).
    #[serde(default)]
    pub max: Option<Text>,
}

/// `maximize = "r"` or `minimize = "t"`: a function of the final state and time.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSpec {
    #[serde(default)]
    pub maximize: Option<Text>,
    #[serde(default)]
    pub minimize: Option<Text>,
    /// `"derived"` (the default): the layer derives the transversality, H(tf)
    /// and matching conditions (see `build`). `"declared"`: the mission's
    /// targets are the complete set of necessary conditions, derived by hand
    /// (as papers that eliminate their multipliers analytically do); the layer
    /// adds none, and the objective (which may then use the unknowns, e.g. a
    /// payload that enters a junction) is only reported.
    #[serde(default)]
    pub conditions: Option<Text>,
}

impl ObjectiveSpec {
    /// Whether the targets are the declared, complete set of conditions.
    pub fn declared(&self) -> bool {
        self.conditions
            .as_ref()
            .is_some_and(|c| c.get_ref().trim() == "declared")
    }
}

/// `expr = 0` at the end of the last arc (or of arc `at`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Short name (residual and multiplier names); default `target<i>`.
    #[serde(default)]
    pub name: Option<Text>,
    pub expr: Text,
    /// Arc whose end the target is at (default: the last arc).
    #[serde(default)]
    pub at: Option<Text>,
    /// Size of a residual that matters (default 1).
    #[serde(default)]
    pub scale: Option<f64>,
    /// An expression of the settings: the target applies only where it is
    /// positive (a circular arrival orbit is two conditions, `A = B = 0`, an
    /// elliptic one with a free orientation is `e = e_f` and the final cutoff).
    #[serde(default)]
    pub when: Option<Text>,
}

/// A reported figure: an expression at the end of an arc.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    pub name: Text,
    pub expr: Text,
    /// Arc whose end it is evaluated at (default: the last arc);
    /// `"start"` for the initial point.
    #[serde(default)]
    pub at: Option<Text>,
    #[serde(default)]
    pub unit: String,
    #[serde(default)]
    pub doc: String,
    /// When given, the figure must be positive at the solution, and a solve
    /// where it is not reports no convergence, with this message: for a root
    /// of the conditions that is not the one wanted (the incoming asymptote
    /// of a hyperbola satisfies the same asymptote conditions as the
    /// outgoing one).
    #[serde(default)]
    pub require: Option<String>,
}

/// The trajectory table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// Column name to expression (of every arc's variables; `H` is the
    /// Hamiltonian).
    pub columns: OrderedMap<Text>,
    /// Columns that are angles in degrees, unwrapped (kept continuous).
    #[serde(default)]
    pub unwrap_degrees: Vec<String>,
    /// Samples per integration step (default 8).
    #[serde(default)]
    pub per_step: Option<usize>,
}

/// One panel of the plot: columns of the table against `x`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelSpec {
    pub title: String,
    pub y_label: String,
    /// Column names, with their legend labels.
    pub series: OrderedMap<String>,
    /// Column on the horizontal axis (default: the first column).
    #[serde(default)]
    pub x: Option<String>,
}

/// Integration tolerances: expressions of the settings.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    #[serde(default)]
    pub rtol: Option<Text>,
    #[serde(default)]
    pub atol: Option<Text>,
}

/// Newton defaults (the command line overrides them).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NewtonSpec {
    #[serde(default)]
    pub tolerance: Option<f64>,
    #[serde(default)]
    pub max_iterations: Option<usize>,
    #[serde(default)]
    pub max_step: Option<f64>,
}

/// When a direct solve fails, solve at `setting = from` (from the declared
/// guesses) and follow the path to the requested value.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuationSpec {
    pub setting: Text,
    pub from: f64,
}

impl MissionSpec {
    /// Parses a mission file's text. `file` names it in messages.
    pub fn from_toml(file: &str, text: &str) -> Result<MissionSpec, crate::MissionError> {
        toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| crate::error::line_of(text, s.start))
                .unwrap_or(0);
            crate::MissionError::at(file, line, "file", e.message().to_string())
        })
    }
}
