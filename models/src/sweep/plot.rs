//! `costate plot`: one figure (or unknown) of a results file against one
//! setting, one curve per value of another setting. This is the generic tool
//! from which figures such as the space tug's payload loss against alpha, one
//! curve per C3, are drawn.

use std::collections::BTreeMap;

use plotters::prelude::*;
use serde_json::Value;

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// Setting on the horizontal axis.
    pub x: String,
    /// Figure (or unknown) on the vertical axis.
    pub y: String,
    /// Setting with one curve per value.
    pub group: Option<String>,
    /// Only points with these settings.
    pub filters: Vec<(String, f64)>,
}

/// One curve, sorted by x.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The group's value (`None` without `--group`).
    pub group: Option<f64>,
    pub points: Vec<(f64, f64)>,
}

/// A curve's points keyed by the order-preserving bits of x.
type PointsByX = BTreeMap<u64, (f64, f64)>;

/// The curves of `text` (results lines), and how many unconverged points
/// were left out. A point must not be ambiguous: two points with the same x
/// and group (another setting varies) are an error naming the settings to fix.
pub fn curves(text: &str, spec: &Spec) -> Result<(Vec<Curve>, usize), String> {
    let mut groups: BTreeMap<u64, (f64, PointsByX)> = BTreeMap::new();
    let mut unconverged = 0;
    let mut names: Option<Vec<String>> = None;
    let mut seen = 0;
    // Order-preserving keys for f64 (all finite here): the IEEE bits with the
    // sign handled, so curves come out sorted by value.
    let key = |v: f64| {
        let b = v.to_bits();
        if b >> 63 == 1 {
            !b
        } else {
            b | (1 << 63)
        }
    };
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let at = || format!("line {}", n + 1);
        let v: Value =
            serde_json::from_str(line).map_err(|e| format!("{}: not valid JSON ({e})", at()))?;
        let settings = v["settings"]
            .as_object()
            .ok_or_else(|| format!("{}: no \"settings\" (not a sweep's results)", at()))?;
        if names.is_none() {
            names = Some(settings.keys().cloned().collect());
        }
        let setting = |name: &str| -> Result<f64, String> {
            settings.get(name).and_then(Value::as_f64).ok_or_else(|| {
                format!(
                    "no setting `{name}` (settings: {})",
                    names.as_deref().unwrap_or_default().join(", ")
                )
            })
        };
        if spec
            .filters
            .iter()
            .map(|(f, want)| setting(f).map(|v| v == *want))
            .collect::<Result<Vec<bool>, _>>()?
            .contains(&false)
        {
            continue;
        }
        seen += 1;
        let x = setting(&spec.x)?;
        let g = spec.group.as_deref().map(setting).transpose()?;
        if v["converged"] != true {
            unconverged += 1;
            continue;
        }
        let y = v["figures"]
            .get(&spec.y)
            .or_else(|| v["unknowns"].get(&spec.y))
            .ok_or_else(|| {
                let mut known: Vec<String> = Vec::new();
                for k in ["figures", "unknowns"] {
                    if let Some(o) = v[k].as_object() {
                        known.extend(o.keys().cloned());
                    }
                }
                format!(
                    "no figure or unknown `{}` (known: {})",
                    spec.y,
                    known.join(", ")
                )
            })?
            .as_f64();
        let Some(y) = y else {
            unconverged += 1;
            continue;
        };
        let gv = g.unwrap_or(0.0);
        let curve = &mut groups.entry(key(gv)).or_insert((gv, BTreeMap::new())).1;
        if curve.insert(key(x), (x, y)).is_some() {
            let others: Vec<&String> = settings
                .keys()
                .filter(|k| **k != spec.x && Some(k.as_str()) != spec.group.as_deref())
                .filter(|k| !spec.filters.iter().any(|(f, _)| f == *k))
                .collect();
            return Err(format!(
                "several points have {} = {x}{}: other settings vary too; choose one value of each with --where NAME=VALUE (settings: {})",
                spec.x,
                g.map_or(String::new(), |g| format!(" and {} = {g}", spec.group.as_deref().unwrap_or(""))),
                others.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
            ));
        }
    }
    if seen == 0 {
        return Err("no points to plot (empty results, or --where matches none)".into());
    }
    let curves = groups
        .into_values()
        .map(|(g, pts)| Curve {
            group: spec.group.as_ref().map(|_| g),
            points: pts.into_values().collect(),
        })
        .collect();
    Ok((curves, unconverged))
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The SVG document of the curves.
pub fn svg(curves: &[Curve], spec: &Spec, title: &str) -> Result<String, String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot draw the plot: {e}");
    let all: Vec<(f64, f64)> = curves
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .collect();
    if all.is_empty() {
        return Err("no converged points to plot".into());
    }
    let (x0, x1) = range(all.iter().map(|p| p.0));
    let (y0, y1) = range(all.iter().map(|p| p.1));
    let (px, py) = (0.03 * (x1 - x0), 0.05 * (y1 - y0));
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(72)
            .build_cartesian_2d((x0 - px)..(x1 + px), (y0 - py)..(y1 + py))
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(spec.x.as_str())
            .y_desc(spec.y.as_str())
            .draw()
            .map_err(|e| err(&e))?;
        for (i, c) in curves.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let label = match (c.group, &spec.group) {
                (Some(g), Some(name)) => format!("{name} = {g}"),
                _ => spec.y.clone(),
            };
            chart
                .draw_series(LineSeries::new(
                    c.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|e| err(&e))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(out)
}

/// Range of finite values, widened when flat so that the axis is not empty.
fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: f64, b: f64, c: f64, y: f64, converged: bool) -> String {
        format!(
            r#"{{"converged":{converged},"figures":{{"r_tf":{y}}},"unknowns":{{}},"settings":{{"a":{a},"b":{b},"c":{c}}}}}"#
        )
    }

    #[test]
    fn groups_sorts_filters_and_refuses_ambiguity() {
        let text = [
            line(2.0, 1.0, 0.0, 20.0, true),
            line(1.0, 1.0, 0.0, 10.0, true),
            line(1.0, -1.0, 0.0, 5.0, true),
            line(3.0, -1.0, 0.0, 7.0, false),
            line(1.0, 1.0, 9.0, 99.0, true),
        ]
        .join("\n");
        let mut spec = Spec {
            x: "a".into(),
            y: "r_tf".into(),
            group: Some("b".into()),
            filters: vec![],
        };
        let e = curves(&text, &spec).unwrap_err();
        assert!(e.contains("--where") && e.contains('c'), "{e}");
        spec.filters = vec![("c".into(), 0.0)];
        let (cs, skipped) = curves(&text, &spec).unwrap();
        assert_eq!(skipped, 1);
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].group, Some(-1.0));
        assert_eq!(cs[0].points, vec![(1.0, 5.0)]);
        assert_eq!(cs[1].points, vec![(1.0, 10.0), (2.0, 20.0)]);
        let svg = svg(&cs, &spec, "t").unwrap();
        assert!(svg.contains("<svg") && svg.contains("b = -1"));
        spec.y = "nope".into();
        assert!(curves(&text, &spec).unwrap_err().contains("r_tf"));
        spec.y = "r_tf".into();
        spec.x = "zz".into();
        assert!(curves(&text, &spec)
            .unwrap_err()
            .contains("no setting `zz`"));
    }
}
