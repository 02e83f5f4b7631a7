//! A point of a model in the `costate eval` format (docs/cli.md contract), built
//! once and read two ways: as the JSON the command line takes, and as the flat
//! vector a hand-written reference implementation takes. Also the comparison
//! used by the paper tests.

use costate_models::cli::eval::{evaluate, Evaluation};
use serde_json::{Map, Value};

/// Named values; a value of length 1 is a scalar, of length 3 a 3-vector.
pub type Named = Vec<(&'static str, Vec<f64>)>;

#[derive(Debug, Clone)]
pub struct Point {
    pub t: f64,
    pub states: Named,
    pub costates: Named,
    pub params: Named,
}

fn object(named: &Named) -> Value {
    let mut m = Map::new();
    for (name, value) in named {
        let v = if value.len() == 1 {
            Value::from(value[0])
        } else {
            Value::from(value.clone())
        };
        m.insert(name.to_string(), v);
    }
    Value::Object(m)
}

fn slot_names(named: &Named) -> Vec<String> {
    named
        .iter()
        .flat_map(|(name, value)| {
            if value.len() == 1 {
                vec![name.to_string()]
            } else {
                (0..value.len()).map(|k| format!("{name}[{k}]")).collect()
            }
        })
        .collect()
}

impl Point {
    /// The input of `costate eval`.
    pub fn json(&self) -> Value {
        serde_json::json!({
            "t": self.t,
            "state": object(&self.states),
            "costate": object(&self.costates),
            "params": object(&self.params),
        })
    }

    /// States then costates, flattened in the listed order.
    pub fn y(&self) -> Vec<f64> {
        self.states
            .iter()
            .chain(&self.costates)
            .flat_map(|(_, v)| v.iter().copied())
            .collect()
    }

    /// The `order` that `costate eval` must print for this layout.
    pub fn order(&self) -> Vec<String> {
        let mut names = slot_names(&self.states);
        names.extend(slot_names(&self.costates));
        names
    }

    /// A copy with `y` replaced (same layout).
    pub fn with_y(&self, y: &[f64]) -> Point {
        let mut out = self.clone();
        let mut k = 0;
        for (_, v) in out.states.iter_mut().chain(out.costates.iter_mut()) {
            for x in v.iter_mut() {
                *x = y[k];
                k += 1;
            }
        }
        out
    }
}

/// Evaluate registered model `name` at `point` through the code path of
/// `costate eval` (JSON in, [`Evaluation`] out).
pub fn eval(name: &str, point: &Point) -> Evaluation {
    let model = costate_models::registry::find(name)
        .unwrap_or_else(|| panic!("model {name} is not registered"));
    evaluate(model, &point.json()).unwrap_or_else(|e| panic!("costate eval {name}: {e}"))
}

/// Assert `got` equals `want` entry by entry to relative tolerance `rel`. An
/// entry whose exact value is zero (or nearly, by cancellation) is compared
/// against `rel * 1e-3` times the largest entry instead, so that rounding in a
/// vanishing entry is not mistaken for a disagreement.
pub fn assert_close(label: &str, got: &[f64], want: &[f64], rel: f64) {
    assert_eq!(got.len(), want.len(), "{label}: lengths differ");
    let scale = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let tol = rel * w.abs().max(g.abs()).max(1e-3 * scale);
        assert!(
            (g - w).abs() <= tol,
            "{label}[{i}]: got {g:e}, reference {w:e} (difference {:e}, tolerance {tol:e})",
            (g - w).abs()
        );
    }
}

/// Central finite-difference Jacobian of `f` at `y` (for checks at ~1e-6, never
/// for the 1e-10 comparisons).
pub fn fd_jacobian(f: &dyn Fn(&[f64]) -> Vec<f64>, y: &[f64]) -> Vec<Vec<f64>> {
    let n = y.len();
    let m = f(y).len();
    let mut jac = vec![vec![0.0; n]; m];
    for j in 0..n {
        let h = 1e-6 * y[j].abs().max(1e-3);
        let mut yp = y.to_vec();
        let mut ym = y.to_vec();
        yp[j] += h;
        ym[j] -= h;
        let (fp, fm) = (f(&yp), f(&ym));
        for i in 0..m {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

/// Central finite-difference gradient of a scalar function.
pub fn fd_gradient(f: &dyn Fn(&[f64]) -> f64, y: &[f64]) -> Vec<f64> {
    fd_jacobian(&|x: &[f64]| vec![f(x)], y).remove(0)
}

/// Assert `got` equals `want` to `rel` times the largest entry of `want`: the
/// comparison for finite-difference estimates, whose error scales with the
/// size of the whole row rather than of each entry.
pub fn assert_close_to_scale(label: &str, got: &[f64], want: &[f64], rel: f64) {
    assert_eq!(got.len(), want.len(), "{label}: lengths differ");
    let scale = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let tol = rel * scale;
        assert!(
            (g - w).abs() <= tol,
            "{label}[{i}]: got {g:e}, finite differences {w:e} (difference {:e}, tolerance {tol:e})",
            (g - w).abs()
        );
    }
}
