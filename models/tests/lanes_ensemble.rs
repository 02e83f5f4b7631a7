//! The generated `rhs_x4` evaluates four points, each at its own time, as
//! the scalar `rhs` does; the Vern9 ensemble (four trajectories per
//! `Vern9x4` call) gives the sequential Vern9 propagations' results.

use costate_runtime::ensemble::Ensemble;
use costate_runtime::integrate::{IntegrationError, Method, Options, Outcome};
use costate_runtime::lanes::F64x4;
use costate_runtime::variational::Propagator;

/// splitmix64 mapped to [-1, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[test]
fn rhs_x4_is_the_scalar_rhs_lane_by_lane_for_every_model() {
    let mut rng = Rng(20261218);
    for m in costate_models::registry::models() {
        let (n, np) = (m.dim(), m.n_params());
        let mut checked = 0;
        for _ in 0..200 {
            if checked == 5 {
                break;
            }
            let p: Vec<f64> = (0..np).map(|_| 0.8 + 0.7 * rng.next()).collect();
            let t = F64x4(std::array::from_fn(|l| 0.3 + 0.25 * l as f64));
            let y4: Vec<F64x4> = (0..n)
                .map(|_| F64x4(std::array::from_fn(|_| 0.8 + 0.7 * rng.next())))
                .collect();
            let mut scalar = vec![vec![0.0; n]; 4];
            for (l, dy) in scalar.iter_mut().enumerate() {
                let y: Vec<f64> = y4.iter().map(|v| v.0[l]).collect();
                m.rhs(t.0[l], &y, &p, dy);
            }
            if scalar.iter().flatten().any(|v| !v.is_finite()) {
                continue;
            }
            let mut dy4 = vec![F64x4::splat(f64::NAN); n];
            m.rhs_x4(t, &y4, &p, &mut dy4);
            for (l, dy) in scalar.iter().enumerate() {
                for (i, (a, b)) in dy4.iter().zip(dy).enumerate() {
                    assert!(
                        (a.0[l] - b).abs() <= 1e-13 * b.abs().max(1.0),
                        "{}: lane {l}, component {i}: {} vs scalar {b}",
                        m.name(),
                        a.0[l]
                    );
                }
            }
            checked += 1;
        }
        assert_eq!(checked, 5, "{}: too few finite sample points", m.name());
    }
}

#[test]
fn vern9_ensemble_in_lanes_equals_sequential_vern9_propagations() {
    let m = costate_models::registry::find("polar_mass").unwrap();
    let params = [1.0, 0.1405, 0.0749];
    let tol = 1e-12;
    let options = Options::new(tol, tol).with_method(Method::Vern9);
    // 37 trajectories: nine groups of four and a padded group of one.
    let n = 37;
    let mut rng = Rng(7);
    let mut states = Vec::new();
    for _ in 0..n {
        let lam = [1.88, 0.0, 0.93, 2.02, -0.57].map(|v| v * (1.0 + 0.05 * rng.next()));
        states.extend_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0]);
        states.extend_from_slice(&lam);
    }
    let mut expected = states.clone();
    let mut steps = Vec::new();
    let mut prop = Propagator::new(m, &params, options.clone()).unwrap();
    for y in expected.chunks_exact_mut(10) {
        steps.push(
            prop.propagate(0.0, 3.3155, y, &mut [], &mut ())
                .unwrap()
                .stats,
        );
    }
    for threads in [1, 3] {
        let mut got = states.clone();
        let mut outs: Vec<Result<Outcome, IntegrationError>> = (0..n)
            .map(|_| Err(IntegrationError::InvalidOption))
            .collect();
        Ensemble::new(threads)
            .with_chunk(2)
            .propagate(m, &params, &options, 0.0, 3.3155, &mut got, &mut outs)
            .unwrap();
        let mut worst = 0.0f64;
        for (k, (a, b)) in got.iter().zip(&expected).enumerate() {
            let scale = b.abs().max(1.0);
            worst = worst.max((a - b).abs() / scale);
            assert!(
                (a - b).abs() <= 10.0 * tol * scale,
                "trajectory {}, component {}: {a} vs sequential {b}",
                k / 10,
                k % 10
            );
        }
        println!("{threads} threads: largest relative difference to sequential {worst:e}");
        for (o, s) in outs.iter().zip(&steps) {
            let o = o.as_ref().unwrap();
            assert_eq!(o.t, 3.3155);
            // Rounding differences between the lane-wise and the scalar
            // program may move a step, not the step count by more than one.
            assert!(o.stats.accepted.abs_diff(s.accepted) <= 1);
        }
    }
}
