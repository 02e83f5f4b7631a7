//! Declared canonical transformations between models: what `hamiltonian!`
//! generates for a model declared as `transformation of SOURCE { ... }`.
//!
//! A point of a model is `z = [independent, y...]` (the `y` layout of
//! [`crate::Model`]) with its parameter vector. `forward` carries a point of
//! the source to the target, `backward` the reverse; both are exact
//! expressions of the declaration (the new coordinates, the inverse, and the
//! momenta through the transpose of the Jacobian, with the old independent
//! variable's momentum `-H` and the new one's `-H'`). [`map_forward`] and
//! [`map_backward`] add the refusals: the declared requirements, the fixed
//! parameters, non-finite images, and images the other direction does not
//! bring back (a singular map).

use num_dual::DualNum;

/// A generated transformation (the `<Type>Map` of a transformed model).
pub trait Transformation: Send + Sync {
    /// The source model's registered name.
    fn source(&self) -> &'static str;
    /// The target model's registered name.
    fn target(&self) -> &'static str;
    /// Length of a point `z`: 1 + the models' `dim`.
    fn dim(&self) -> usize;
    fn source_params(&self) -> usize;
    fn target_params(&self) -> usize;
    /// Source point to target point (unchecked: see [`map_forward`]).
    fn forward(&self, z: &[f64], p: &[f64], out: &mut [f64]);
    /// Target point to source point (unchecked: see [`map_backward`]).
    fn backward(&self, z: &[f64], q: &[f64], out: &mut [f64]);
    /// `d forward / d z`, row-major `dim x dim`.
    fn forward_jacobian(&self, z: &[f64], p: &[f64], out: &mut [f64]);
    /// `d backward / d z`, row-major `dim x dim`.
    fn backward_jacobian(&self, z: &[f64], q: &[f64], out: &mut [f64]);
    /// The target's parameters from the source's.
    fn forward_params(&self, p: &[f64], q: &mut [f64]);
    /// The source's parameters from the target's (fixed ones at their value).
    fn backward_params(&self, q: &[f64], p: &mut [f64]);
    /// Why a source point is outside the declared domain, if it is.
    fn forward_refusal(&self, z: &[f64], p: &[f64]) -> Option<String>;
    /// Why a target point is outside the declared domain, if it is.
    fn backward_refusal(&self, z: &[f64], q: &[f64]) -> Option<String>;
}

/// The maps in any dual-number type, for the generated checks.
pub trait DualTransformation: Transformation {
    fn forward_dual<D: DualNum<Primitive = f64> + Copy>(&self, z: &[D], p: &[D], out: &mut [D]);
    fn backward_dual<D: DualNum<Primitive = f64> + Copy>(&self, z: &[D], q: &[D], out: &mut [D]);
}

/// A mapped point: `z = [independent, y...]` and the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedPoint {
    pub z: Vec<f64>,
    pub p: Vec<f64>,
}

/// Relative agreement the round trip must reach for a point to be accepted
/// (far above roundoff, far below any genuine failure of invertibility).
pub const ROUND_TRIP_TOL: f64 = 1e-8;

fn agree(a: &[f64], b: &[f64]) -> bool {
    let scale = a.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= ROUND_TRIP_TOL * scale)
}

fn check_sizes(tr: &dyn Transformation, z: &[f64], p: &[f64], np: usize) -> Result<(), String> {
    if z.len() != tr.dim() || p.len() != np {
        return Err(format!(
            "a point has {} values and {np} parameters here, got {} and {}",
            tr.dim(),
            z.len(),
            p.len()
        ));
    }
    Ok(())
}

/// The names of a point's values, for messages (`order` of the model, after the independent variable).
fn first_bad(out: &[f64], names: &[&str]) -> Option<String> {
    out.iter().position(|v| !v.is_finite()).map(|i| {
        format!(
            "the image's {} is not finite ({})",
            names.get(i).copied().unwrap_or("value"),
            out[i]
        )
    })
}

/// Source point to target point, refused outside the declared domain, when
/// the image is not finite, or when the backward map does not return the
/// point (the map is singular there). `names` names the target's values
/// (independent variable first) for messages.
pub fn map_forward(
    tr: &dyn Transformation,
    z: &[f64],
    p: &[f64],
    names: &[&str],
) -> Result<MappedPoint, String> {
    check_sizes(tr, z, p, tr.source_params())?;
    if let Some(why) = tr.forward_refusal(z, p) {
        return Err(why);
    }
    let mut out = vec![0.0; tr.dim()];
    tr.forward(z, p, &mut out);
    let mut q = vec![0.0; tr.target_params()];
    tr.forward_params(p, &mut q);
    if let Some(why) = first_bad(&out, names) {
        return Err(why);
    }
    let mut back = vec![0.0; tr.dim()];
    tr.backward(&out, &q, &mut back);
    if !agree(&back, z) {
        return Err(
            "the transformation is singular here: mapping the image back does not return the point"
                .into(),
        );
    }
    Ok(MappedPoint { z: out, p: q })
}

/// Target point to source point, with the refusals of [`map_forward`].
pub fn map_backward(
    tr: &dyn Transformation,
    z: &[f64],
    q: &[f64],
    names: &[&str],
) -> Result<MappedPoint, String> {
    check_sizes(tr, z, q, tr.target_params())?;
    if let Some(why) = tr.backward_refusal(z, q) {
        return Err(why);
    }
    let mut out = vec![0.0; tr.dim()];
    tr.backward(z, q, &mut out);
    let mut p = vec![0.0; tr.source_params()];
    tr.backward_params(q, &mut p);
    if let Some(why) = first_bad(&out, names) {
        return Err(why);
    }
    if let Some(why) = tr.forward_refusal(&out, &p) {
        return Err(format!(
            "the image is outside the transformation's domain: {why}"
        ));
    }
    let mut again = vec![0.0; tr.dim()];
    tr.forward(&out, &p, &mut again);
    if !agree(&again, z) {
        return Err(
            "the transformation is singular here: mapping the image back does not return the point"
                .into(),
        );
    }
    Ok(MappedPoint { z: out, p })
}
