//! Named numbers with defaults, units, docs and valid ranges.
//!
//! `--set` values are collected first and the whole setting is validated once
//! (each value in its range, then the mission's `require` conditions), so the
//! order in which values are given does not matter, and a name given twice is
//! an error rather than a silent override.

use crate::spec::SettingSpec;

/// One setting's declaration and current value.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub name: String,
    pub value: f64,
    pub default: f64,
    pub unit: String,
    pub doc: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub positive: bool,
}

impl Setting {
    pub fn from_spec(name: &str, s: &SettingSpec) -> Setting {
        Setting {
            name: name.to_string(),
            value: s.default,
            default: s.default,
            unit: s.unit.clone(),
            doc: s.doc.clone(),
            min: s.min,
            max: s.max,
            positive: s.positive,
        }
    }

    /// The range as text (`> 0`, `[1e-14, 1e-3]`, ...), for listings and messages.
    pub fn range_text(&self) -> String {
        let lo = match (self.positive, self.min) {
            (true, Some(m)) if m > 0.0 => format!("[{m}"),
            (true, _) => "(0".to_string(),
            (false, Some(m)) => format!("[{m}"),
            (false, None) => "(-inf".to_string(),
        };
        let hi = match self.max {
            Some(m) => format!("{m}]"),
            None => "inf)".to_string(),
        };
        format!("{lo}, {hi}")
    }

    /// Whether `v` is an allowed value, with the reason when it is not.
    pub fn admits(&self, v: f64) -> Result<(), String> {
        let out = !v.is_finite()
            || (self.positive && v <= 0.0)
            || self.min.is_some_and(|m| v < m)
            || self.max.is_some_and(|m| v > m);
        if out {
            let unit = if self.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", self.unit)
            };
            return Err(format!(
                "setting `{}` = {v}{unit} is outside its range {} ({})",
                self.name,
                self.range_text(),
                self.doc
            ));
        }
        Ok(())
    }
}

/// All settings of a mission, in declaration order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Settings(pub Vec<Setting>);

impl Settings {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.iter().find(|s| s.name == name).map(|s| s.value)
    }

    pub fn find(&self, name: &str) -> Option<&Setting> {
        self.0.iter().find(|s| s.name == name)
    }

    pub fn names(&self) -> Vec<&str> {
        self.0.iter().map(|s| s.name.as_str()).collect()
    }

    pub fn values(&self) -> Vec<f64> {
        self.0.iter().map(|s| s.value).collect()
    }

    /// Sets every `(name, value)`; a name given twice, an unknown name or a
    /// value outside its range is an error and nothing changes. The mission's
    /// joint conditions are checked by the caller afterwards.
    pub fn apply(&mut self, sets: &[(String, f64)]) -> Result<(), String> {
        let mut next = self.clone();
        for (i, (name, value)) in sets.iter().enumerate() {
            if sets[..i].iter().any(|(n, _)| n == name) {
                return Err(format!("setting `{name}` is given twice"));
            }
            let Some(s) = next.0.iter_mut().find(|s| &s.name == name) else {
                return Err(format!(
                    "no setting `{}` (known: {})",
                    crate::scope::short(name),
                    self.names().join(", ")
                ));
            };
            s.value = *value;
        }
        for s in &next.0 {
            s.admits(s.value)?;
        }
        *self = next;
        Ok(())
    }

    /// Sets one value without the range check (a continuation step's
    /// intermediate values lie between two checked ends).
    pub(crate) fn set_unchecked(&mut self, name: &str, value: f64) {
        if let Some(s) = self.0.iter_mut().find(|s| s.name == name) {
            s.value = value;
        }
    }
}
