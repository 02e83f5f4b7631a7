//! SVG line plots of trajectory tables (plotters' SVG backend: no fonts or
//! system libraries needed, the text is left to the SVG viewer).

use std::path::Path;

use plotters::prelude::*;

use super::Table;

/// One panel: several columns against its own x column or the shared one.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    pub title: &'a str,
    pub y_label: &'a str,
    /// This panel's x column (`None`: the shared one).
    pub x: Option<&'a str>,
    /// `(column, legend)` pairs.
    pub series: Vec<(&'a str, &'a str)>,
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Stacks `panels` vertically, each plotting its columns against its own x
/// column or, without one, column `x`.
pub fn write_svg(table: &Table, x: &str, panels: &[Panel<'_>], path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", path.display());
    let shared = x;
    let root = SVGBackend::new(path, (900, 300 * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (panel, area) in panels.iter().zip(&areas) {
        let x = panel.x.unwrap_or(shared);
        let xs = table.column(x).ok_or_else(|| format!("no column `{x}`"))?;
        let (x0, x1) = range(&xs);
        let mut cols = Vec::new();
        for (c, legend) in &panel.series {
            cols.push((
                table.column(c).ok_or_else(|| format!("no column `{c}`"))?,
                *legend,
            ));
        }
        let all: Vec<f64> = cols.iter().flat_map(|(v, _)| v.iter().copied()).collect();
        let (y0, y1) = range(&all);
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(x)
            .y_desc(panel.y_label)
            .draw()
            .map_err(|e| err(&e))?;
        for (i, (ys, legend)) in cols.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    // Points where a column is undefined (NaN) are left out.
                    xs.iter()
                        .copied()
                        .zip(ys.iter().copied())
                        .filter(|(x, y)| x.is_finite() && y.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(*legend)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Finite range of `v`, widened when flat so that plotters gets a non-empty axis.
fn range(v: &[f64]) -> (f64, f64) {
    let (lo, hi) = v
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}
