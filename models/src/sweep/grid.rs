//! The grid of a sweep: named axes, their Cartesian product, and the lines
//! along which solutions are continued.
//!
//! Points are numbered row-major in the order the axes were given (the last
//! axis varies fastest). The continuation axis is the **last** axis with more
//! than one value; a *line* is the set of points that differ only in that
//! coordinate, ordered as its values were listed. Lines are numbered row-major
//! over the other axes, so line numbers and point numbers depend only on the
//! command line, never on threads or timing.

/// Largest grid accepted: beyond this a typo (an extra list) is more likely
/// than a real sweep, and the bookkeeping would need gigabytes.
pub const MAX_POINTS: usize = 10_000_000;

/// One `--set NAME=V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<f64>,
}

/// The axes of a sweep, in command-line order.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub axes: Vec<Axis>,
    /// Index into `axes` of the continuation axis (the last with several values;
    /// the last axis when every list has one value).
    pub continuation: usize,
    points: usize,
}

/// Parses one value list: `V1,V2,...`, or `START:STOP:COUNT` for `COUNT`
/// evenly spaced values from `START` to `STOP` inclusive.
pub fn parse_values(text: &str) -> Result<Vec<f64>, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err("empty value list".into());
    }
    let number = |s: &str| -> Result<f64, String> {
        let s = s.trim();
        if s.is_empty() {
            return Err("empty value in the list".into());
        }
        let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("`{s}` is not a finite number"));
        }
        Ok(v)
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(format!("`{text}`: a range is START:STOP:COUNT"));
        }
        let (a, b) = (number(parts[0])?, number(parts[1])?);
        let n: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| format!("`{}`: COUNT must be a positive integer", parts[2].trim()))?;
        if n == 0 || n > MAX_POINTS {
            return Err(format!("`{text}`: COUNT must be in 1..={MAX_POINTS}"));
        }
        if n == 1 {
            if a != b {
                return Err(format!("`{text}`: one value cannot span {a} to {b}"));
            }
            return Ok(vec![a]);
        }
        // a + (b - a) i / (n - 1), with the end points exact.
        let values = (0..n)
            .map(|i| {
                if i == n - 1 {
                    b
                } else {
                    a + (b - a) * (i as f64) / ((n - 1) as f64)
                }
            })
            .collect();
        return Ok(values);
    }
    text.split(',').map(number).collect()
}

/// Splits `NAME=LIST` into an axis.
pub fn parse_axis(text: &str) -> Result<Axis, String> {
    let (name, list) = text
        .split_once('=')
        .ok_or_else(|| format!("--set {text}: expected NAME=V1,V2,..."))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("--set {text}: empty parameter name"));
    }
    let values = parse_values(list).map_err(|e| format!("--set {text}: {e}"))?;
    Ok(Axis {
        name: name.to_string(),
        values,
    })
}

impl Grid {
    /// Checks the axes: at least one, distinct names, distinct values within a
    /// list (two equal values would be one point solved twice), a bounded size.
    pub fn new(axes: Vec<Axis>) -> Result<Grid, String> {
        if axes.is_empty() {
            return Err("a sweep needs at least one --set NAME=V1,V2,...".into());
        }
        let mut points: usize = 1;
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.name == a.name) {
                return Err(format!("--set {}: given twice", a.name));
            }
            if a.values.is_empty() {
                return Err(format!("--set {}: empty value list", a.name));
            }
            for (j, v) in a.values.iter().enumerate() {
                if !v.is_finite() {
                    return Err(format!("--set {}: {v} is not a finite number", a.name));
                }
                if a.values[..j].contains(v) {
                    return Err(format!("--set {}: the value {v} is listed twice", a.name));
                }
            }
            points = points
                .checked_mul(a.values.len())
                .filter(|&p| p <= MAX_POINTS)
                .ok_or_else(|| format!("the grid has more than {MAX_POINTS} points"))?;
        }
        let continuation = axes
            .iter()
            .rposition(|a| a.values.len() > 1)
            .unwrap_or(axes.len() - 1);
        Ok(Grid {
            axes,
            continuation,
            points,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points
    }

    pub fn is_empty(&self) -> bool {
        self.points == 0
    }

    /// Points per line (the length of the continuation axis).
    pub fn line_len(&self) -> usize {
        self.axes[self.continuation].values.len()
    }

    /// Number of lines.
    pub fn lines(&self) -> usize {
        self.points / self.line_len()
    }

    /// Coordinates (value index per axis) of point `p`.
    pub fn coords(&self, mut p: usize) -> Vec<usize> {
        let mut c = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            c[k] = p % a.values.len();
            p /= a.values.len();
        }
        c
    }

    /// Point number of the coordinates.
    pub fn index(&self, coords: &[usize]) -> usize {
        self.axes
            .iter()
            .zip(coords)
            .fold(0, |p, (a, &c)| p * a.values.len() + c)
    }

    /// `(name, value)` of every axis at point `p`, in axis order.
    pub fn settings(&self, p: usize) -> Vec<(&str, f64)> {
        self.axes
            .iter()
            .zip(self.coords(p))
            .map(|(a, c)| (a.name.as_str(), a.values[c]))
            .collect()
    }

    /// The points of line `l`, in continuation order.
    pub fn line(&self, l: usize) -> Vec<usize> {
        let n = self.line_len();
        // Line numbers are row-major over the other axes: expand `l` into
        // their coordinates with the continuation coordinate left at 0.
        let mut coords = vec![0; self.axes.len()];
        let mut rest = l;
        for (k, a) in self.axes.iter().enumerate().rev() {
            if k == self.continuation {
                continue;
            }
            coords[k] = rest % a.values.len();
            rest /= a.values.len();
        }
        (0..n)
            .map(|c| {
                coords[self.continuation] = c;
                self.index(&coords)
            })
            .collect()
    }

    /// Line number of point `p`.
    pub fn line_of(&self, p: usize) -> usize {
        let coords = self.coords(p);
        self.axes
            .iter()
            .zip(&coords)
            .enumerate()
            .filter(|(k, _)| *k != self.continuation)
            .fold(0, |l, (_, (a, &c))| l * a.values.len() + c)
    }

    /// The point whose settings are exactly `named` (every axis once, values
    /// equal bit for bit to listed ones), if any.
    pub fn find(&self, named: &[(String, f64)]) -> Option<usize> {
        if named.len() != self.axes.len() {
            return None;
        }
        let mut coords = Vec::with_capacity(self.axes.len());
        for a in &self.axes {
            let (_, v) = named.iter().find(|(n, _)| *n == a.name)?;
            coords.push(a.values.iter().position(|x| x == v)?);
        }
        Some(self.index(&coords))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(spec: &[&str]) -> Grid {
        Grid::new(spec.iter().map(|s| parse_axis(s).unwrap()).collect()).unwrap()
    }

    #[test]
    fn lines_partition_the_grid_along_the_last_multi_valued_axis() {
        let g = grid(&["a=1,2,3", "b=10,20", "c=5"]);
        assert_eq!(g.len(), 6);
        assert_eq!(g.continuation, 1);
        assert_eq!(g.lines(), 3);
        let mut seen = vec![false; g.len()];
        for l in 0..g.lines() {
            let pts = g.line(l);
            assert_eq!(pts.len(), 2);
            for (k, &p) in pts.iter().enumerate() {
                assert!(!seen[p]);
                seen[p] = true;
                assert_eq!(g.line_of(p), l);
                assert_eq!(g.coords(p)[1], k);
                assert_eq!(g.coords(p)[0], l);
            }
        }
        assert!(seen.iter().all(|s| *s));
        assert_eq!(g.settings(3), vec![("a", 2.0), ("b", 20.0), ("c", 5.0)]);
        let named: Vec<(String, f64)> =
            vec![("c".into(), 5.0), ("a".into(), 2.0), ("b".into(), 20.0)];
        assert_eq!(g.find(&named), Some(3));
    }

    #[test]
    fn ranges_and_bad_lists() {
        assert_eq!(
            parse_values("0:1:5").unwrap(),
            vec![0.0, 0.25, 0.5, 0.75, 1.0]
        );
        assert_eq!(parse_values(" 1, 2.5 ").unwrap(), vec![1.0, 2.5]);
        for bad in [
            "", "1,,2", "1,x", "inf", "1,NaN", "0:1", "0:1:0", "0:1:1", "0:1:z",
        ] {
            assert!(parse_values(bad).is_err(), "{bad}");
        }
        assert!(parse_axis("tf").is_err());
        assert!(parse_axis("=1").is_err());
        assert!(Grid::new(vec![parse_axis("a=1,1").unwrap()]).is_err());
        assert!(Grid::new(vec![parse_axis("a=1").unwrap(), parse_axis("a=2").unwrap()]).is_err());
        assert!(Grid::new(vec![]).is_err());
        let huge = vec![
            parse_axis("a=0:1:10000").unwrap(),
            parse_axis("b=0:1:10000").unwrap(),
        ];
        assert!(Grid::new(huge).is_err());
    }
}
