//! The result of solving a mission, and its `--json` form.

use serde_json::{json, Map, Value};

/// What `costate solve` reports. Field names are the JSON contract of DESIGN.md.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub mission: &'static str,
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
}

impl Outcome {
    /// `{"mission", "converged", "iterations", "residual_norm", "unknowns",
    /// "figures"}`, plus `"error"` when not converged. Non-finite numbers
    /// (a residual norm that could not be evaluated) are `null`.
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
