//! `costate eval MODEL --point FILE`: a model's closed-loop right-hand side,
//! Jacobian and Hamiltonian at one point, as JSON (the format of DESIGN.md, a
//! **contract** read by checks outside this crate).
//!
//! Input (`FILE`, or `-` for standard input):
//!
//! ```json
//! {"t": 0.0, "state": {"r": [7000, 0, 0], "v": [0, 7.5, 0]},
//!  "costate": {"mu": [0.1, 0, 0], "lambda": [0, 1, 0]},
//!  "params": {"gm": 398600.4418, "a": 0.01}}
//! ```
//!
//! `t` is the independent variable whatever the model calls it (`phi` for
//! `orbital_veubeke`; the model's own name is accepted as an alias). `params`
//! holds the constant parameters and the time-dependent inputs by name. Every
//! declared name must appear exactly once and nothing else may: a point that
//! silently ignored a misspelt key would evaluate something other than what the
//! user meant. Vector variables are 3-element arrays.
//!
//! Output: `{"model", "order", "rhs", "jacobian", "hamiltonian"}` with
//! `jacobian[i][j] = d rhs[i] / d order[j]`. Numbers are printed with the
//! shortest representation that reads back to the same `f64`.
//!
//! [`evaluate`] is the whole computation without the file handling, so tests
//! call exactly the code path of the command.

use costate_runtime::{Model, Shape};
use serde::Serialize;
use serde_json::{Map, Value};

use super::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Registered model name (see `costate list`).
    pub model: String,
    /// JSON file with the point: keys `t`, `state`, `costate`, `params`; `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    pub point: String,
}

/// The printed result of `costate eval` (field order is the printed key order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    pub model: String,
    /// Names of the scalar slots: states, then costates (`r[0]`, `m`, `mu[2]`, ...).
    pub order: Vec<String>,
    /// `rhs[i]` is the derivative of `order[i]` with respect to the independent variable.
    pub rhs: Vec<f64>,
    /// `jacobian[i][j] = d rhs[i] / d order[j]` of the closed-loop system.
    pub jacobian: Vec<Vec<f64>>,
    /// Hamiltonian with the control law substituted.
    pub hamiltonian: f64,
}

impl Evaluation {
    /// The JSON object `costate eval` prints.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("an Evaluation of finite numbers is always JSON")
    }
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = super::list::find(&args.model)?;
    let text = read_point(&args.point)?;
    let point = parse_point(&text).map_err(|e| {
        CliError::new(format!(
            "malformed JSON in {}: {e}",
            source_name(&args.point)
        ))
    })?;
    let evaluation = evaluate(model, &point)?;
    let out = serde_json::to_string(&evaluation)
        .map_err(|e| CliError::new(format!("cannot print the result: {e}")))?;
    println!("{out}");
    Ok(())
}

fn source_name(path: &str) -> String {
    if path == "-" {
        "standard input".to_string()
    } else {
        quoted(path)
    }
}

pub fn read_point(path: &str) -> Result<String, CliError> {
    read_input(path, MAX_POINT_BYTES)
}

/// Largest point file `costate eval` reads: a point of the largest model is a
/// few kilobytes (4 MiB leaves room for any formatting), and an unbounded read of `/dev/zero` would never end.
pub const MAX_POINT_BYTES: u64 = 1 << 22;

/// Reads the file `path` (`-`: standard input) as UTF-8, stopping with an
/// error past `limit` bytes instead of reading an endless or huge input.
pub fn read_input(path: &str, limit: u64) -> Result<String, CliError> {
    super::read_bounded(std::path::Path::new(path), limit, &source_name(path))
        .map_err(CliError::new)
}

/// `text` for an error message, quoted, shortened past 60 characters so that
/// a megabyte-long key gives a one-line message.
pub fn quoted(text: &str) -> String {
    const SHOWN: usize = 60;
    match text.char_indices().nth(SHOWN) {
        None => format!("'{text}'"),
        Some((end, _)) => format!("'{}...' ({} bytes)", &text[..end], text.len()),
    }
}

/// Parse the text of a point. Unlike `serde_json::from_str::<Value>`, a key
/// given twice in one object is an error: keeping the last silently would
/// evaluate a point the user did not write.
pub fn parse_point(text: &str) -> Result<Value, serde_json::Error> {
    serde_json::from_str::<strict::Strict>(text).map(|s| s.0)
}

mod strict {
    //! A JSON value deserializer that rejects duplicate object keys.
    use serde::de::{Deserialize, Deserializer, Error, MapAccess, SeqAccess, Visitor};
    use serde_json::{Map, Number, Value};

    pub struct Strict(pub Value);

    impl<'de> Deserialize<'de> for Strict {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(StrictVisitor).map(Strict)
        }
    }

    struct StrictVisitor;

    impl<'de> Visitor<'de> for StrictVisitor {
        type Value = Value;

        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a JSON value")
        }
        fn visit_bool<E: Error>(self, b: bool) -> Result<Value, E> {
            Ok(Value::Bool(b))
        }
        fn visit_i64<E: Error>(self, x: i64) -> Result<Value, E> {
            Ok(Value::from(x))
        }
        fn visit_u64<E: Error>(self, x: u64) -> Result<Value, E> {
            Ok(Value::from(x))
        }
        fn visit_f64<E: Error>(self, x: f64) -> Result<Value, E> {
            Ok(Number::from_f64(x).map_or(Value::Null, Value::Number))
        }
        fn visit_str<E: Error>(self, s: &str) -> Result<Value, E> {
            Ok(Value::String(s.to_string()))
        }
        fn visit_unit<E: Error>(self) -> Result<Value, E> {
            Ok(Value::Null)
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
            let mut items = Vec::new();
            while let Some(Strict(v)) = seq.next_element()? {
                items.push(v);
            }
            Ok(Value::Array(items))
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
            let mut out = Map::new();
            while let Some(key) = map.next_key::<String>()? {
                let Strict(value) = map.next_value()?;
                if out.insert(key.clone(), value).is_some() {
                    return Err(A::Error::custom(format!(
                        "key {} appears twice",
                        super::quoted(&key)
                    )));
                }
            }
            Ok(Value::Object(out))
        }
    }
}

/// Evaluate `model` at the point described by `point` (the parsed input JSON).
///
/// Every user mistake is an `Err` naming the offending key; a point at which
/// the model itself is not finite (for example `r = 0`) is an error too, since
/// JSON has no representation for it.
pub fn evaluate(model: &dyn Model, point: &Value) -> Result<Evaluation, CliError> {
    let (t, y, p) = point_values(model, point)?;
    let independent = model.independent();
    let dim = model.dim();
    let mut rhs = vec![0.0; dim];
    let mut jac = vec![0.0; dim * dim];
    model.rhs_and_jacobian(t, &y, &p, &mut rhs, &mut jac);
    let hamiltonian = model.hamiltonian(t, &y, &p);

    let order = model.order();
    if let Some(i) = rhs.iter().position(|v| !v.is_finite()) {
        return Err(not_finite(
            model,
            format!("rhs[{i}] (d {}/d {independent})", order[i]),
        ));
    }
    if let Some(k) = jac.iter().position(|v| !v.is_finite()) {
        let (i, j) = (k / dim, k % dim);
        return Err(not_finite(
            model,
            format!("jacobian[{i}][{j}] (d rhs[{i}] / d {})", order[j]),
        ));
    }
    if !hamiltonian.is_finite() {
        return Err(not_finite(model, "the Hamiltonian".to_string()));
    }
    Ok(Evaluation {
        model: model.name().to_string(),
        order: order.iter().map(|s| s.to_string()).collect(),
        rhs,
        jacobian: jac.chunks(dim).map(<[f64]>::to_vec).collect(),
        hamiltonian,
    })
}

/// The independent variable, `y` and `p` of a point in `costate eval`'s
/// format (every declared name exactly once, nothing else).
pub fn point_values(
    model: &dyn Model,
    point: &Value,
) -> Result<(f64, Vec<f64>, Vec<f64>), CliError> {
    let point = point.as_object().ok_or_else(|| {
        CliError::new("the point must be a JSON object with keys t, state, costate, params")
    })?;
    let independent = model.independent();
    let mut t_key = None;
    for key in point.keys() {
        match key.as_str() {
            "state" | "costate" | "params" => {}
            k if k == "t" || k == independent => {
                if let Some(other) = t_key.replace(k) {
                    return Err(CliError::new(format!(
                        "both '{other}' and '{k}' give the independent variable; keep one (\"t\")"
                    )));
                }
            }
            k => {
                return Err(CliError::new(format!(
                    "unknown key {} in the point (expected t, state, costate, params)",
                    quoted(k)
                )))
            }
        }
    }
    let t_key = t_key.ok_or_else(|| {
        CliError::new(format!(
            "missing key 't' (the independent variable {independent} of model {})",
            model.name()
        ))
    })?;
    let t = finite_number(&point[t_key], t_key)?;

    let n = model.n_states();
    let mut y = vec![0.0; model.dim()];
    let states = model.states();
    let state_slots: Vec<Slot> = slots(states.iter().map(|s| (s.name, s.shape)), 0);
    let costate_slots: Vec<Slot> = slots(states.iter().map(|s| (s.costate, s.shape)), n);
    let mut p = vec![0.0; model.n_params()];
    let param_slots: Vec<Slot> = model
        .parameters()
        .iter()
        .map(|q| Slot {
            name: q.name,
            shape: q.shape,
            offset: model
                .param_slot(q.name)
                .expect("a declared parameter has a slot"),
        })
        .collect();
    let sections = [
        ("state", &state_slots),
        ("costate", &costate_slots),
        ("params", &param_slots),
    ];
    fill(model, point, "state", &sections, &mut y)?;
    fill(model, point, "costate", &sections, &mut y)?;
    fill(model, point, "params", &sections, &mut p)?;
    Ok((t, y, p))
}
fn not_finite(model: &dyn Model, what: String) -> CliError {
    CliError::new(format!(
        "model {} is not finite at this point: {what} evaluates to a non-finite number \
         (a singular point such as r = 0 or a zero costate norm?)",
        model.name()
    ))
}

/// Where one declared name lives in `y` or `p`.
struct Slot {
    name: &'static str,
    shape: Shape,
    offset: usize,
}

fn slots(names: impl Iterator<Item = (&'static str, Shape)>, start: usize) -> Vec<Slot> {
    let mut offset = start;
    names
        .map(|(name, shape)| {
            let slot = Slot {
                name,
                shape,
                offset,
            };
            offset += shape.len();
            slot
        })
        .collect()
}

/// Copy the values of section `section` (`state`, `costate` or `params`) into
/// `out`, requiring exactly the names that `sections` lists for it. The other
/// sections' names let the error say where a misplaced name belongs.
fn fill(
    model: &dyn Model,
    point: &Map<String, Value>,
    section: &str,
    sections: &[(&str, &Vec<Slot>)],
    out: &mut [f64],
) -> Result<(), CliError> {
    let expected: &[Slot] = sections
        .iter()
        .find(|(name, _)| *name == section)
        .map(|(_, slots)| slots.as_slice())
        .unwrap_or(&[]);
    let names = || {
        expected
            .iter()
            .map(|s| s.name)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let empty = Map::new();
    let values = match point.get(section) {
        Some(Value::Object(m)) => m,
        None if expected.is_empty() => &empty,
        None => {
            return Err(CliError::new(format!(
                "missing key '{section}' (model {} needs {})",
                model.name(),
                names()
            )))
        }
        Some(other) => {
            return Err(CliError::new(format!(
                "'{section}' must be an object of names to values, not {}",
                kind(other)
            )))
        }
    };
    for key in values.keys() {
        if !expected.iter().any(|s| s.name == key) {
            let home = sections
                .iter()
                .find(|(other, slots)| *other != section && slots.iter().any(|s| s.name == key));
            let hint = match home {
                Some((other, _)) => format!("; {} belongs under \"{other}\"", quoted(key)),
                None => String::new(),
            };
            return Err(CliError::new(format!(
                "{section}: unknown name {} for model {} (expected {}){hint}",
                quoted(key),
                model.name(),
                names()
            )));
        }
    }
    for slot in expected {
        let value = values.get(slot.name).ok_or_else(|| {
            CliError::new(format!(
                "{section}: missing '{}' (model {} needs {})",
                slot.name,
                model.name(),
                names()
            ))
        })?;
        let label = format!("{section}.{}", slot.name);
        match slot.shape {
            Shape::Scalar => {
                if value.is_array() {
                    return Err(CliError::new(format!(
                        "{label}: '{}' is a scalar, give one number, not an array",
                        slot.name
                    )));
                }
                out[slot.offset] = finite_number(value, &label)?;
            }
            Shape::Vector3 => {
                let items = value.as_array().ok_or_else(|| {
                    CliError::new(format!(
                        "{label}: '{}' is a 3-vector, give an array [x, y, z], not {}",
                        slot.name,
                        kind(value)
                    ))
                })?;
                if items.len() != 3 {
                    return Err(CliError::new(format!(
                        "{label}: '{}' is a 3-vector, the array has {} element{} instead of 3",
                        slot.name,
                        items.len(),
                        if items.len() == 1 { "" } else { "s" }
                    )));
                }
                for (k, item) in items.iter().enumerate() {
                    out[slot.offset + k] = finite_number(item, &format!("{label}[{k}]"))?;
                }
            }
        }
    }
    Ok(())
}

fn finite_number(value: &Value, label: &str) -> Result<f64, CliError> {
    let x = value
        .as_f64()
        .ok_or_else(|| CliError::new(format!("{label}: expected a number, not {}", kind(value))))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(CliError::new(format!(
            "{label}: {x} is not a finite number"
        )))
    }
}

fn kind(value: &Value) -> String {
    match value {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(x) => format!("the number {x}"),
        Value::String(s) => format!("the string {}", quoted(s)),
        Value::Array(a) => format!("an array of {} elements", a.len()),
        Value::Object(_) => "an object".to_string(),
    }
}

#[cfg(test)]
mod tests {
    //! The input rules, checked on a small hand-written model (an oscillator with a
    //! 3-vector state, a scalar state, a parameter and an input) so that they do not
    //! depend on any generated model.
    use super::*;
    use costate_runtime::{ControlInfo, FunctionInfo, ParamInfo, ParamKind, StateInfo};
    use serde_json::json;

    /// H = p.p/2 - k x.x/2 + a m lam_m: x' = p, m' = a m, p' = k x, lam_m' = -a lam_m.
    struct Oscillator;

    impl Model for Oscillator {
        fn name(&self) -> &'static str {
            "oscillator"
        }
        fn independent(&self) -> &'static str {
            "s"
        }
        fn states(&self) -> &'static [StateInfo] {
            &[
                StateInfo {
                    name: "x",
                    costate: "p",
                    shape: Shape::Vector3,
                },
                StateInfo {
                    name: "m",
                    costate: "lam_m",
                    shape: Shape::Scalar,
                },
            ]
        }
        fn parameters(&self) -> &'static [ParamInfo] {
            &[
                ParamInfo {
                    name: "a",
                    shape: Shape::Scalar,
                    kind: ParamKind::Input,
                },
                ParamInfo {
                    name: "k",
                    shape: Shape::Scalar,
                    kind: ParamKind::Constant,
                },
            ]
        }
        fn controls(&self) -> &'static [ControlInfo] {
            &[]
        }
        fn functions(&self) -> &'static [FunctionInfo] {
            &[]
        }
        fn order(&self) -> &'static [&'static str] {
            &["x[0]", "x[1]", "x[2]", "m", "p[0]", "p[1]", "p[2]", "lam_m"]
        }
        fn param_order(&self) -> &'static [&'static str] {
            &["k", "a"]
        }
        fn rhs(&self, _t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) {
            let (k, a) = (p[0], p[1]);
            for i in 0..3 {
                dy[i] = y[4 + i];
                dy[4 + i] = k * y[i];
            }
            dy[3] = a * y[3];
            dy[7] = -a * y[7] / y[3] * y[3];
        }
        fn jacobian(&self, _t: f64, _y: &[f64], p: &[f64], jac: &mut [f64]) {
            let (k, a) = (p[0], p[1]);
            jac.fill(0.0);
            for i in 0..3 {
                jac[i * 8 + 4 + i] = 1.0;
                jac[(4 + i) * 8 + i] = k;
            }
            jac[3 * 8 + 3] = a;
            jac[7 * 8 + 7] = -a;
        }
        fn param_jacobian(&self, _t: f64, _y: &[f64], _p: &[f64], jac: &mut [f64]) {
            jac.fill(0.0);
        }
        fn hamiltonian(&self, _t: f64, y: &[f64], p: &[f64]) -> f64 {
            let pp: f64 = y[4..7].iter().map(|v| v * v).sum();
            let xx: f64 = y[..3].iter().map(|v| v * v).sum();
            pp / 2.0 - p[0] * xx / 2.0 + p[1] * y[3] * y[7]
        }
        fn control_values(&self, _t: f64, _y: &[f64], _p: &[f64], _u: &mut [f64]) {}
        fn function(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64]) -> f64 {
            0.0
        }
        fn function_gradient(
            &self,
            _k: usize,
            _t: f64,
            _y: &[f64],
            _p: &[f64],
            _g: &mut [f64],
        ) -> f64 {
            0.0
        }
    }

    fn good() -> Value {
        json!({"t": 0.5,
               "state": {"x": [1.0, 2.0, 3.0], "m": 2.0},
               "costate": {"p": [0.5, -1.0, 0.25], "lam_m": -0.5},
               "params": {"k": 3.0, "a": 0.1}})
    }

    fn error(point: Value) -> String {
        evaluate(&Oscillator, &point)
            .expect_err("the point is invalid")
            .message
    }

    #[test]
    fn a_good_point_fills_slots_in_declared_order() {
        let e = evaluate(&Oscillator, &good()).unwrap();
        assert_eq!(e.order, Oscillator.order());
        // x' = p, m' = a m, p' = k x, lam_m' = -a lam_m: each value lands in its slot.
        assert_eq!(e.rhs, vec![0.5, -1.0, 0.25, 0.2, 3.0, 6.0, 9.0, 0.05]);
        assert_eq!(e.jacobian.len(), 8);
        assert_eq!(e.jacobian[4][0], 3.0);
        assert_eq!(e.jacobian[3][3], 0.1);
        let h = (0.25 + 1.0 + 0.0625) / 2.0 - 3.0 * 14.0 / 2.0 + 0.1 * 2.0 * -0.5;
        assert_eq!(e.hamiltonian, h);
        let printed = e.to_json();
        assert_eq!(printed["model"], "oscillator");
        assert_eq!(printed["order"][7], "lam_m");
        assert_eq!(printed["jacobian"][4][0], 3.0);
    }

    #[test]
    fn the_independent_variable_may_be_called_by_its_own_name() {
        let mut p = good();
        let t = p.as_object_mut().unwrap().remove("t").unwrap();
        p["s"] = t;
        assert!(evaluate(&Oscillator, &p).is_ok());
        p["t"] = json!(0.0);
        assert!(error(p).contains("both"));
    }

    #[test]
    fn missing_and_extra_names_are_errors_naming_the_key() {
        let mut p = good();
        p["state"].as_object_mut().unwrap().remove("m");
        assert!(error(p).contains("state: missing 'm'"));

        let mut p = good();
        p["params"]["gm"] = json!(1.0);
        assert!(error(p).contains("params: unknown name 'gm'"));

        let mut p = good();
        p["state"]["lam_m"] = json!(1.0);
        let e = error(p);
        assert!(
            e.contains("unknown name 'lam_m'") && e.contains("under \"costate\""),
            "{e}"
        );

        let mut p = good();
        p["state"]["k"] = json!(1.0);
        assert!(error(p).contains("'k' belongs under \"params\""));

        let mut p = good();
        p.as_object_mut().unwrap().remove("t");
        assert!(error(p).contains("missing key 't'"));

        let mut p = good();
        p.as_object_mut().unwrap().remove("costate");
        assert!(error(p).contains("missing key 'costate'"));

        let mut p = good();
        p["extra"] = json!(1);
        assert!(error(p).contains("unknown key 'extra'"));
    }

    #[test]
    fn shapes_and_non_numbers_are_errors() {
        let mut p = good();
        p["state"]["x"] = json!([1.0, 2.0]);
        assert!(error(p).contains("2 elements instead of 3"));

        let mut p = good();
        p["state"]["x"] = json!(1.0);
        assert!(error(p).contains("3-vector"));

        let mut p = good();
        p["state"]["m"] = json!([1.0, 2.0, 3.0]);
        assert!(error(p).contains("is a scalar"));

        let mut p = good();
        p["costate"]["p"][1] = json!("NaN");
        assert!(error(p).contains("costate.p[1]: expected a number"));

        let mut p = good();
        p["params"]["k"] = Value::Null;
        assert!(error(p).contains("params.k: expected a number, not null"));

        assert!(error(json!([1, 2])).contains("must be a JSON object"));
        let mut p = good();
        p["state"] = json!([1, 2]);
        assert!(error(p).contains("'state' must be an object"));
    }

    #[test]
    fn a_key_given_twice_is_a_parse_error() {
        let e = parse_point(r#"{"t": 0, "state": {"m": 1, "m": 2}}"#).unwrap_err();
        assert!(e.to_string().contains("key 'm' appears twice"), "{e}");
        let v = parse_point(r#"{"t": 0.5, "state": {"x": [1, 2.5, -3e2]}, "n": null}"#).unwrap();
        assert_eq!(v["state"]["x"][2], -300.0);
        assert_eq!(v["t"], 0.5);
        assert!(v["n"].is_null());
    }

    #[test]
    fn a_non_finite_model_value_is_an_error_not_a_null() {
        let mut p = good();
        p["state"]["m"] = json!(0.0);
        let e = error(p);
        assert!(e.contains("rhs[7]") && e.contains("d lam_m/d s"), "{e}");
    }
}
