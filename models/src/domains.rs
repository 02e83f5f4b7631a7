//! Figures 2 and 3 of de Veubeke (1966): the departure conditions
//! `(f(a), psi(a))` for which the switching function starts to grow.
//!
//! [`initial_point`] is the initial point of section 5 in the layout of
//! `orbital_veubeke`; [`initial_gradient`] is `ds/dPhi` there, computed from the
//! generated model: the gradient of its declared switching function `s` (4.14)
//! dotted with its generated right-hand side, plus the explicit `Phi`
//! derivative. [`analytic`] is the left-hand side of (6.2), whose roots in
//! `tan psi` are the boundaries (6.3).

use costate_runtime::Model;

/// The initial point (5.1)-(5.12) for open time and angle, departure from the
/// true anomaly `f` of an orbit with `z` and eccentricity `e` (pericenter
/// direction `theta_0 = 0`, (5.3)) with steering angle `psi`:
/// `[t, theta, z, A, B, lam_t, Lambda_theta, lam_z, lam_A, lam_B]` at `Phi = 0`.
///
/// `theta = f` (5.7), `A = z e`, `B = 0` (5.4), `t = 0` (5.6), `lam_t = 0`
/// (open time), `lam_B = 0` (5.8), `lambda = M = 1` (5.9), `lam_A = sin psi / sin f`
/// (5.10), `Lambda_z = (1 + e cos f)(lam_A cos f - cos psi)` (5.11),
/// `lam_z = Lambda_z + lam_A cos f` (5.12), and `Lambda_theta = 0`, which is what
/// (4.12) gives for `M = lambda` with `lam_t = 0`. For `e = 0` the same formulas
/// hold with `f` read as `theta(a)` (section 5). `f = 0` or `pi` (where (5.10)
/// leaves `lam_A` undetermined) is refused.
pub fn initial_point(z: f64, e: f64, f: f64, psi: f64) -> Result<Vec<f64>, String> {
    let (sf, cf) = f.sin_cos();
    if sf.abs() < 1e-12 {
        return Err(format!(
            "f = {f}: (5.10) leaves lam_A undetermined at f = 0 or pi"
        ));
    }
    let (sp, cp) = psi.sin_cos();
    let la = sp / sf; // (5.10)
    let cap_lz = (1.0 + e * cf) * (la * cf - cp); // (5.11)
    let lz = cap_lz + la * cf; // (5.12)
    Ok(vec![0.0, f, z, z * e, 0.0, 0.0, 0.0, lz, la, 0.0])
}

/// `ds/dPhi` at `(phi, y)` of the generated `orbital_veubeke` (`p`: its
/// parameters), from the generated gradient of its switching function `s`.
pub fn initial_gradient(model: &dyn Model, phi: f64, y: &[f64], p: &[f64]) -> f64 {
    let k = model
        .function_index("s")
        .expect("orbital_veubeke declares the switching function s");
    let mut grad = vec![0.0; model.dim()];
    let partial_phi = model.function_gradient(k, phi, y, p, &mut grad);
    let mut dy = vec![0.0; model.dim()];
    model.rhs(phi, y, p, &mut dy);
    grad.iter().zip(&dy).map(|(g, d)| g * d).sum::<f64>() + partial_phi
}

/// The left-hand side of (6.2): `cot f tan^2 psi - 2 tan psi + e sin f/(1 + e cos f)`.
pub fn analytic(e: f64, f: f64, psi: f64) -> f64 {
    let t = psi.tan();
    t * t / f.tan() - 2.0 * t + e * f.sin() / (1.0 + e * f.cos())
}

/// The boundaries (6.3): `tan psi = tan f (1 +- 1/sqrt(1 + e cos f))`, as angles
/// in `(-pi/2, pi/2)`.
pub fn boundaries(e: f64, f: f64) -> [f64; 2] {
    let q = 1.0 / (1.0 + e * f.cos()).sqrt();
    [(f.tan() * (1.0 + q)).atan(), (f.tan() * (1.0 - q)).atan()]
}

/// Draws the figure (2 for `e = 0.64`, 3 for `e = 0`): grid points of positive
/// generated `ds/dPhi` as dots (the paper's hatching) over `f` and `psi` in
/// degrees, with the analytic boundaries (6.3) as curves. Written atomically
/// by the caller's path handling (`costate veubeke-domains`).
pub fn write_svg(
    model: &dyn Model,
    p: &[f64],
    e: f64,
    path: &std::path::Path,
) -> Result<(), String> {
    use plotters::prelude::*;
    let err = |x: &dyn std::fmt::Display| format!("cannot draw {}: {x}", path.display());
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| err(&x))?;
    let title = format!("positive initial switching-function gradient, e = {e}");
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(-180.0..180.0, -90.0..90.0)
        .map_err(|x| err(&x))?;
    chart
        .configure_mesh()
        .x_desc("f(a) (deg)")
        .y_desc("psi(a) (deg)")
        .draw()
        .map_err(|x| err(&x))?;
    let mut dots = Vec::new();
    for i in 0..120 {
        let f = (-178.5 + 3.0 * i as f64).to_radians();
        for j in 0..60 {
            let psi = (-88.5 + 3.0 * j as f64).to_radians();
            let y = initial_point(1.0, e, f, psi)?;
            if initial_gradient(model, 0.0, &y, p) > 0.0 {
                dots.push((f.to_degrees(), psi.to_degrees()));
            }
        }
    }
    chart
        .draw_series(
            dots.iter()
                .map(|&c| Circle::new(c, 1, RGBColor(120, 120, 120).filled())),
        )
        .map_err(|x| err(&x))?;
    for (k, color) in [(0usize, RGBColor(214, 39, 40)), (1, RGBColor(31, 119, 180))] {
        // each branch of (6.3), split where tan f is singular
        for (lo, hi) in [(-179.9, -90.1), (-89.9, 89.9), (90.1, 179.9)] {
            let pts: Vec<(f64, f64)> = (0..=400)
                .map(|i| lo + (hi - lo) * i as f64 / 400.0)
                .map(|fd: f64| (fd, boundaries(e, fd.to_radians())[k].to_degrees()))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(|x| err(&x))?;
        }
    }
    root.present().map_err(|x| err(&x))?;
    Ok(())
}
