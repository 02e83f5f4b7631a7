//! The few 3-vector operations the papers' equations are written with, on plain
//! arrays, so that the reference implementations read like the printed equations
//! and share no code with the generated models.

pub type V3 = [f64; 3];

pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

pub fn unit(a: V3) -> V3 {
    scale(1.0 / norm(a), a)
}

/// The `k`-th unit vector (a basis direction for a linearized variable `delta x`).
pub fn basis(k: usize) -> V3 {
    let mut e = [0.0; 3];
    e[k] = 1.0;
    e
}

/// Components `3k..3k+3` of a flat vector.
pub fn part(y: &[f64], k: usize) -> V3 {
    [y[3 * k], y[3 * k + 1], y[3 * k + 2]]
}

/// Concatenate 3-vectors into one flat vector.
pub fn flat(parts: &[V3]) -> Vec<f64> {
    parts.iter().flat_map(|p| p.iter().copied()).collect()
}
