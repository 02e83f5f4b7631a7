//! Sample points for the checks: deterministic pseudo-random draws from ranges.

use crate::model::Model;

/// Where to sample: a range for the independent variable, one per slot of `y`
/// and one per slot of `p`. A slot without a range (a slice shorter than the
/// model's) uses [`Ranges::DEFAULT`].
#[derive(Debug, Clone, Copy)]
pub struct Ranges<'a> {
    pub independent: (f64, f64),
    pub y: &'a [(f64, f64)],
    pub p: &'a [(f64, f64)],
}

impl Ranges<'static> {
    /// The range of a slot nobody gave one for: away from zero (so that
    /// `1/r`, `ln m` and `unit(lambda)` are defined) and of unit size.
    pub const DEFAULT: (f64, f64) = (0.5, 1.5);

    /// Defaults everywhere, and `0..1` for the independent variable.
    pub const fn defaults() -> Self {
        Ranges {
            independent: (0.0, 1.0),
            y: &[],
            p: &[],
        }
    }
}

/// One sample point.
#[derive(Debug, Clone)]
pub struct Point {
    pub t: f64,
    pub y: Vec<f64>,
    pub p: Vec<f64>,
    /// The point written out with the model's names, for failure messages.
    pub label: String,
}

/// SplitMix64: a tiny, well-mixed generator, enough for reproducible points
/// without a dependency.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn draw(&mut self, (lo, hi): (f64, f64)) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// `count` points drawn uniformly from `ranges` with a fixed seed.
pub fn sample_points<M: Model + ?Sized>(
    model: &M,
    ranges: &Ranges,
    count: usize,
    seed: u64,
) -> Vec<Point> {
    let mut rng = SplitMix(seed);
    let slot = |r: &[(f64, f64)], i: usize| r.get(i).copied().unwrap_or(Ranges::DEFAULT);
    (0..count)
        .map(|_| {
            let t = rng.draw(ranges.independent);
            let y: Vec<f64> = (0..model.dim())
                .map(|i| rng.draw(slot(ranges.y, i)))
                .collect();
            let p: Vec<f64> = (0..model.n_params())
                .map(|i| rng.draw(slot(ranges.p, i)))
                .collect();
            let mut label = format!("{} = {t:?}", model.independent());
            for (name, v) in model
                .order()
                .iter()
                .zip(&y)
                .chain(model.param_order().iter().zip(&p))
            {
                label.push_str(&format!(", {name} = {v:?}"));
            }
            Point { t, y, p, label }
        })
        .collect()
}

/// `count` draws of `(independent, y, p)` with `ny` and `np` slots, for
/// checks of things that are not models (the maps of a transformation).
pub fn sample_values(
    ranges: &Ranges,
    ny: usize,
    np: usize,
    count: usize,
    seed: u64,
) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    let mut rng = SplitMix(seed);
    let slot = |r: &[(f64, f64)], i: usize| r.get(i).copied().unwrap_or(Ranges::DEFAULT);
    (0..count)
        .map(|_| {
            let t = rng.draw(ranges.independent);
            let y = (0..ny).map(|i| rng.draw(slot(ranges.y, i))).collect();
            let p = (0..np).map(|i| rng.draw(slot(ranges.p, i))).collect();
            (t, y, p)
        })
        .collect()
}
