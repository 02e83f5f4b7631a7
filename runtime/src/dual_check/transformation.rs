//! Checks of a generated [`Transformation`]: both Jacobians against dual
//! numbers, and the round trip source -> target -> source.

use num_dual::Dual64;

use super::compare::{close, Mismatch};
use super::points::{sample_values, Ranges};
use super::{POINTS, SEED};
use crate::transformation::{DualTransformation, Transformation};

/// A point `z` of a model and its parameters.
type MapPoint = (Vec<f64>, Vec<f64>);

/// One direction of a map in dual numbers: `(z, p, out)`.
type DualMap<'a> = &'a dyn Fn(&[Dual64], &[Dual64], &mut [Dual64]);

fn label(z: &[f64], p: &[f64]) -> String {
    format!("z = {z:?}, p = {p:?}")
}

/// Source points drawn from `ranges` (those of the source model), with the
/// refused ones left out; an error when every one is refused (the check
/// would check nothing).
fn points<T: Transformation>(
    tr: &T,
    ranges: &Ranges,
    check: &'static str,
) -> Result<Vec<MapPoint>, Mismatch> {
    let pts: Vec<_> = sample_values(ranges, tr.dim() - 1, tr.source_params(), POINTS, SEED)
        .into_iter()
        .map(|(t, y, p)| {
            let mut z = vec![t];
            z.extend(y);
            (z, p)
        })
        .filter(|(z, p)| tr.forward_refusal(z, p).is_none())
        .collect();
    if pts.is_empty() {
        return Err(Mismatch {
            model: tr.target(),
            check,
            entry: "sample points".into(),
            value: 0.0,
            expected: POINTS as f64,
            point: "every sample point was refused by the transformation's requirements: give the source sample ranges inside them".into(),
        });
    }
    Ok(pts)
}

fn jacobian_against_duals(
    name: &'static str,
    check: &'static str,
    z: &[f64],
    p: &[f64],
    jac: &[f64],
    f: DualMap,
) -> Result<(), Mismatch> {
    let n = z.len();
    let pd: Vec<Dual64> = p.iter().map(|&v| Dual64::from_re(v)).collect();
    let scale = jac.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for col in 0..n {
        let zd: Vec<Dual64> = z
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                if i == col {
                    Dual64::new(v, 1.0)
                } else {
                    Dual64::from_re(v)
                }
            })
            .collect();
        let mut out = vec![Dual64::from_re(0.0); n];
        f(&zd, &pd, &mut out);
        for row in 0..n {
            let (a, b) = (jac[row * n + col], out[row].eps);
            if !close(a, b, scale) {
                return Err(Mismatch {
                    model: name,
                    check,
                    entry: format!("d out[{row}] / d z[{col}]"),
                    value: a,
                    expected: b,
                    point: label(z, p),
                });
            }
        }
    }
    Ok(())
}

/// Both Jacobians against dual numbers: at source sample points and at their images.
pub fn transformation_jacobians<T: DualTransformation>(
    tr: &T,
    ranges: &Ranges,
) -> Result<(), Mismatch> {
    let n = tr.dim();
    for (z, p) in points(tr, ranges, "transformation_jacobians")? {
        let mut jac = vec![0.0; n * n];
        tr.forward_jacobian(&z, &p, &mut jac);
        jacobian_against_duals(tr.target(), "forward_jacobian", &z, &p, &jac, &|a, b, c| {
            tr.forward_dual(a, b, c)
        })?;
        let mut w = vec![0.0; n];
        tr.forward(&z, &p, &mut w);
        let mut q = vec![0.0; tr.target_params()];
        tr.forward_params(&p, &mut q);
        tr.backward_jacobian(&w, &q, &mut jac);
        jacobian_against_duals(
            tr.target(),
            "backward_jacobian",
            &w,
            &q,
            &jac,
            &|a, b, c| tr.backward_dual(a, b, c),
        )?;
    }
    Ok(())
}

/// `backward(forward(z)) = z` at source sample points, and the two Jacobians
/// inverse to each other there.
pub fn transformation_round_trip<T: Transformation>(
    tr: &T,
    ranges: &Ranges,
) -> Result<(), Mismatch> {
    let n = tr.dim();
    for (z, p) in points(tr, ranges, "transformation_round_trip")? {
        let mut w = vec![0.0; n];
        tr.forward(&z, &p, &mut w);
        let mut q = vec![0.0; tr.target_params()];
        tr.forward_params(&p, &mut q);
        let mut back = vec![0.0; n];
        tr.backward(&w, &q, &mut back);
        let scale = z.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            if !close(back[i], z[i], scale) {
                return Err(Mismatch {
                    model: tr.target(),
                    check: "transformation_round_trip",
                    entry: format!("z[{i}] after forward and backward"),
                    value: back[i],
                    expected: z[i],
                    point: label(&z, &p),
                });
            }
        }
        let mut p_back = vec![0.0; tr.source_params()];
        tr.backward_params(&q, &mut p_back);
        for i in 0..p.len() {
            if p_back[i] != p[i] {
                return Err(Mismatch {
                    model: tr.target(),
                    check: "transformation_round_trip",
                    entry: format!("p[{i}] after forward and backward"),
                    value: p_back[i],
                    expected: p[i],
                    point: label(&z, &p),
                });
            }
        }
        let (mut jf, mut jb) = (vec![0.0; n * n], vec![0.0; n * n]);
        tr.forward_jacobian(&z, &p, &mut jf);
        tr.backward_jacobian(&w, &q, &mut jb);
        for r in 0..n {
            for c in 0..n {
                let prod: f64 = (0..n).map(|k| jb[r * n + k] * jf[k * n + c]).sum();
                let expected = if r == c { 1.0 } else { 0.0 };
                let scale = (0..n)
                    .map(|k| (jb[r * n + k] * jf[k * n + c]).abs())
                    .fold(1.0, f64::max);
                if !close(prod, expected, scale) {
                    return Err(Mismatch {
                        model: tr.target(),
                        check: "transformation_round_trip",
                        entry: format!("(d backward/dz d forward/dz)[{r}][{c}]"),
                        value: prod,
                        expected,
                        point: label(&z, &p),
                    });
                }
            }
        }
    }
    Ok(())
}
