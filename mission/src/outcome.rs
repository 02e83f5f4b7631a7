//! The result of solving a mission, and its `--json` form.

use serde_json::{json, Map, Value};

/// One step of a continuation path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathStep {
    /// Value of the continued setting.
    pub value: f64,
    pub converged: bool,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// What `costate solve` reports. Field names are the JSON contract of
/// `docs/cli.md`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    pub mission: String,
    pub converged: bool,
    /// Newton steps taken.
    pub iterations: usize,
    /// Scaled residual norm at the last accepted point.
    pub residual_norm: f64,
    /// The unknowns by name, at the last accepted point.
    pub unknowns: Vec<(String, f64)>,
    /// The mission's figures (`r_tf`, ...), at the last accepted point.
    pub figures: Vec<(String, f64)>,
    /// Why it did not converge.
    pub error: Option<String>,
    /// The printable iteration report.
    pub report: String,
    /// The derived multipliers `nu` (extra unknowns), by name.
    pub multipliers: Vec<(String, f64)>,
    /// The continued setting and the path taken, when the solve continued.
    pub continuation: Option<(String, Vec<PathStep>)>,
}

impl Outcome {
    /// `{"mission", "converged", "iterations", "residual_norm", "unknowns",
    /// "figures"}`, plus `"error"` when not converged, `"multipliers"` when the
    /// mission has any, and `"continuation"` (`{"setting", "path": [{"value",
    /// "converged", "iterations", "residual_norm"}...]}`) when it continued.
    /// Non-finite numbers (a residual norm that could not be evaluated) are
    /// `null`.
    pub fn to_json(&self) -> Value {
        let named = |v: &[(String, f64)]| {
            Value::Object(
                v.iter()
                    .map(|(k, x)| (k.clone(), num(*x)))
                    .collect::<Map<_, _>>(),
            )
        };
        let mut o = json!({
            "mission": self.mission,
            "converged": self.converged,
            "iterations": self.iterations,
            "residual_norm": num(self.residual_norm),
            "unknowns": named(&self.unknowns),
            "figures": named(&self.figures),
        });
        if let Some(e) = &self.error {
            o["error"] = Value::String(e.clone());
        }
        if !self.multipliers.is_empty() {
            o["multipliers"] = named(&self.multipliers);
        }
        if let Some((setting, path)) = &self.continuation {
            let steps: Vec<Value> = path
                .iter()
                .map(|s| {
                    json!({"value": num(s.value), "converged": s.converged,
                           "iterations": s.iterations, "residual_norm": num(s.residual_norm)})
                })
                .collect();
            o["continuation"] = json!({"setting": setting, "path": steps});
        }
        o
    }

    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }

    pub fn unknown(&self, name: &str) -> Option<f64> {
        self.unknowns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}
