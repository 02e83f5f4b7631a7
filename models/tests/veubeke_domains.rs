//! Figures 2 and 3 of de Veubeke (1966): where the initial gradient of the
//! switching function is positive over `(f(a), psi(a))`, computed from the
//! generated `orbital_veubeke` (gradient of its switching function `s` along
//! its right-hand side at the initial point of section 5), against the
//! analytic condition (6.2) and its boundaries (6.3), for the initial
//! eccentricities of the figures, e = 0.64 and e = 0.
//!
//! 1. On a 1-degree grid the sign of the generated `ds/dPhi` equals the sign of
//!    (6.2) everywhere (the reduction of the paper multiplies by positive
//!    factors only).
//! 2. Along every `f` column the numerical boundaries (sign changes between
//!    neighbouring `psi` grid points) are the roots (6.3), each within one grid
//!    step, and no root is missed.
//! 3. The initial switching function is zero there, as (4.16)/(5.9) require.

use costate_models::domains;
use costate_models::registry::find;
use std::f64::consts::PI;

const STEP_DEG: f64 = 1.0;

fn orbital() -> (&'static dyn costate_runtime::Model, Vec<f64>) {
    let m = find("orbital_veubeke").unwrap();
    let mut p = vec![0.0; m.n_params()];
    p[m.param_slot("a").unwrap()] = 0.1;
    p[m.param_slot("c").unwrap()] = 0.5;
    (m, p)
}

/// psi grid strictly inside (-90, 90) degrees, half-step offset so that no
/// point is on a root of (6.3) at the grid's f values.
fn psi_grid() -> Vec<f64> {
    let n = (180.0 / STEP_DEG) as usize;
    (0..n)
        .map(|j| (-90.0 + STEP_DEG * (j as f64 + 0.5)).to_radians())
        .collect()
}

/// f grid over (-180, 180) degrees, avoiding 0 and +-180 (5.10) and +-90 (tan f).
fn f_grid() -> Vec<f64> {
    (0..72)
        .map(|i| (-177.5 + 5.0 * i as f64).to_radians())
        .collect()
}

#[test]
fn generated_gradient_has_the_sign_of_6_2() {
    let (m, p) = orbital();
    let s = m.function_index("s").unwrap();
    for e in [0.64, 0.0] {
        let (mut positive, mut total) = (0, 0);
        for &f in &f_grid() {
            for &psi in &psi_grid() {
                let y = domains::initial_point(1.0, e, f, psi).unwrap();
                assert!(m.function(s, 0.0, &y, &p).abs() < 1e-12);
                let g = domains::initial_gradient(m, 0.0, &y, &p);
                let an = domains::analytic(e, f, psi);
                assert_eq!(
                    g > 0.0,
                    an > 0.0,
                    "e {e}, f {f}, psi {psi}: {g} vs (6.2) {an}"
                );
                positive += (g > 0.0) as usize;
                total += 1;
            }
        }
        // both kinds of region exist (the figures' hatching is not trivial)
        assert!(
            positive > total / 5 && positive < 4 * total / 5,
            "{positive}/{total}"
        );
    }
}

#[test]
fn numerical_boundaries_are_6_3_to_the_grid_resolution() {
    let (m, p) = orbital();
    let step = STEP_DEG.to_radians();
    for e in [0.64, 0.0] {
        let mut checked = 0;
        for &f in &f_grid() {
            let psis = psi_grid();
            let signs: Vec<bool> = psis
                .iter()
                .map(|&psi| {
                    let y = domains::initial_point(1.0, e, f, psi).unwrap();
                    domains::initial_gradient(m, 0.0, &y, &p) > 0.0
                })
                .collect();
            let crossings: Vec<f64> = (1..psis.len())
                .filter(|&j| signs[j] != signs[j - 1])
                .map(|j| 0.5 * (psis[j] + psis[j - 1]))
                .collect();
            let lo = psis[0];
            let hi = psis[psis.len() - 1];
            let roots: Vec<f64> = domains::boundaries(e, f)
                .into_iter()
                .filter(|r| *r > lo && *r < hi)
                .collect();
            // every numerical boundary is a root of (6.3) within a grid step
            for c in &crossings {
                assert!(
                    roots.iter().any(|r| (r - c).abs() <= step),
                    "e {e}, f {:.1} deg: boundary at {:.2} deg is no root of (6.3) {:?}",
                    f.to_degrees(),
                    c.to_degrees(),
                    roots.iter().map(|r| r.to_degrees()).collect::<Vec<_>>()
                );
            }
            // every root of (6.3) is a numerical boundary (two roots in one cell cancel)
            for r in &roots {
                let paired = roots.iter().filter(|q| (*q - r).abs() < step).count() > 1;
                assert!(
                    paired || crossings.iter().any(|c| (r - c).abs() <= step),
                    "e {e}, f {:.1} deg: root {:.2} deg of (6.3) not found",
                    f.to_degrees(),
                    r.to_degrees()
                );
                checked += 1;
            }
        }
        assert!(checked > 50, "{checked}");
    }
}

#[test]
fn limit_of_the_lower_boundary_at_f_pi_2_is_e_over_2() {
    // the paper's remark under (6.3): tan f (1 - 1/sqrt(1 + e cos f)) -> e/2 as f -> pi/2
    let e = 0.64;
    let f = PI / 2.0 - 1e-6;
    let b = domains::boundaries(e, f)[1].tan();
    assert!((b - e / 2.0).abs() < 1e-5, "{b}");
}

#[test]
fn the_figures_are_drawn() {
    let (m, p) = orbital();
    let dir = std::env::temp_dir().join(format!("costate-veubeke-domains-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (e, name) in [(0.64, "figure2.svg"), (0.0, "figure3.svg")] {
        let path = dir.join(name);
        domains::write_svg(m, &p, e, &path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains(&format!("e = {e}")) && svg.contains("<circle"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
