//! `DIR/sweep.json`: what a sweep directory holds, so that a rerun with a
//! different grid, or a merge of shards of different sweeps, is refused
//! instead of silently mixing results.

use std::path::Path;

use serde_json::{json, Value};

use super::grid::{Axis, Grid};
use super::shard::Shard;

/// Identifies the format of `sweep.json` and `results.jsonl`.
pub const FORMAT: &str = "costate-sweep/1";

/// File names inside a sweep directory.
pub const DESCRIPTOR_FILE: &str = "sweep.json";
pub const RESULTS_FILE: &str = "results.jsonl";
/// Held locked (advisory, released by the kernel when the process dies, even
/// by `kill -9`) while a sweep or merge writes into the directory.
pub const LOCK_FILE: &str = "lock";

/// The mission, the grid and the shard of a sweep directory.
#[derive(Debug, Clone, PartialEq)]
pub struct Descriptor {
    pub mission: String,
    pub axes: Vec<Axis>,
    pub shard: Option<Shard>,
}

impl Descriptor {
    pub fn new(mission: &str, grid: &Grid, shard: Option<Shard>) -> Descriptor {
        Descriptor {
            mission: mission.to_string(),
            axes: grid.axes.clone(),
            shard,
        }
    }

    /// Same mission and grid, whatever the shard.
    pub fn same_sweep(&self, other: &Descriptor) -> bool {
        self.mission == other.mission && self.axes == other.axes
    }

    pub fn grid(&self) -> Result<Grid, String> {
        Grid::new(self.axes.clone())
    }

    pub fn to_json(&self) -> Value {
        let axes: Vec<Value> = self
            .axes
            .iter()
            .map(|a| json!({"name": a.name, "values": a.values}))
            .collect();
        json!({
            "format": FORMAT,
            "mission": self.mission,
            "axes": axes,
            "shard": self.shard.map(|s| json!({"index": s.index, "count": s.count})),
        })
    }

    pub fn from_json(v: &Value) -> Result<Descriptor, String> {
        if v["format"] != FORMAT {
            return Err(format!("not a `{FORMAT}` descriptor"));
        }
        let mission = v["mission"]
            .as_str()
            .ok_or("no \"mission\" name")?
            .to_string();
        let mut axes = Vec::new();
        for a in v["axes"].as_array().ok_or("no \"axes\" list")? {
            let name = a["name"].as_str().ok_or("an axis without a name")?;
            let values = a["values"]
                .as_array()
                .ok_or("an axis without values")?
                .iter()
                .map(|x| x.as_f64().ok_or("a value that is not a number"))
                .collect::<Result<Vec<f64>, _>>()?;
            axes.push(Axis {
                name: name.to_string(),
                values,
            });
        }
        let shard = match &v["shard"] {
            Value::Null => None,
            s => {
                let get = |k: &str| {
                    s[k].as_u64()
                        .map(|x| x as usize)
                        .ok_or(format!("shard without \"{k}\""))
                };
                let (index, count) = (get("index")?, get("count")?);
                if count == 0 || index >= count {
                    return Err(format!("impossible shard {index}/{count}"));
                }
                Some(Shard { index, count })
            }
        };
        let d = Descriptor {
            mission,
            axes,
            shard,
        };
        d.grid()?;
        Ok(d)
    }

    /// Reads `DIR/sweep.json`; `Ok(None)` when there is none.
    pub fn read(dir: &Path) -> Result<Option<Descriptor>, String> {
        let path = dir.join(DESCRIPTOR_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
        };
        let v: Value = serde_json::from_str(&text)
            .map_err(|e| format!("{} is not valid JSON: {e}", path.display()))?;
        Descriptor::from_json(&v)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Writes `DIR/sweep.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let mut text = serde_json::to_string_pretty(&self.to_json()).expect("JSON of plain data");
        text.push('\n');
        super::results::atomic_write(&dir.join(DESCRIPTOR_FILE), text.as_bytes())
    }

    /// A short human description of how `self` differs from `other`.
    pub fn difference(&self, other: &Descriptor) -> String {
        if self.mission != other.mission {
            return format!("mission {} vs {}", self.mission, other.mission);
        }
        let names = |d: &Descriptor| {
            d.axes
                .iter()
                .map(|a| a.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        if names(self) != names(other) {
            return format!("settings [{}] vs [{}]", names(self), names(other));
        }
        for (a, b) in self.axes.iter().zip(&other.axes) {
            if a.values != b.values {
                return format!("{} values {:?} vs {:?}", a.name, a.values, b.values);
            }
        }
        let shard = |d: &Descriptor| d.shard.map_or("none".to_string(), |s| s.to_string());
        format!("shard {} vs {}", shard(self), shard(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::grid::parse_axis;

    #[test]
    fn round_trips_and_compares_without_the_shard() {
        let g = Grid::new(vec![
            parse_axis("a=0.1,0.7").unwrap(),
            parse_axis("b=3.0:3.6:7").unwrap(),
        ])
        .unwrap();
        let d = Descriptor::new("m", &g, Some(Shard::parse("2/3").unwrap()));
        let back = Descriptor::from_json(&serde_json::from_str(&d.to_json().to_string()).unwrap())
            .unwrap();
        assert_eq!(back, d);
        let unsharded = Descriptor {
            shard: None,
            ..d.clone()
        };
        assert!(d.same_sweep(&unsharded) && d != unsharded);
        assert!(d.difference(&unsharded).contains("shard"));
        let g2 = Grid::new(vec![
            parse_axis("a=0.1,0.8").unwrap(),
            parse_axis("b=3.0:3.6:7").unwrap(),
        ])
        .unwrap();
        let other = Descriptor::new("m", &g2, None);
        assert!(!d.same_sweep(&other));
        assert!(d.difference(&other).starts_with("a values"));
        let mut bad = d.to_json();
        bad["format"] = "something-else".into();
        assert!(Descriptor::from_json(&bad).is_err());
        bad = d.to_json();
        bad["shard"]["index"] = 5.into();
        assert!(Descriptor::from_json(&bad).is_err());
    }
}
