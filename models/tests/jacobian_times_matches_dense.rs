//! The generated `jacobian_times` (right-hand side and `J S` from the
//! structurally nonzero Jacobian entries only) agrees with the dense
//! `jacobian` times `S`, for every registered model, at several points and
//! random directions.

/// splitmix64 mapped to [-1, 1): reproducible directions without a dependency.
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
fn jacobian_times_equals_dense_product_for_every_model() {
    let models = costate_models::registry::models();
    assert!(models.len() >= 2);
    let mut rng = Rng(20261213);
    for m in models {
        let (n, np) = (m.dim(), m.n_params());
        let mut checked = 0;
        for point in 0..200 {
            if checked == 5 {
                break;
            }
            // Positive values of at most unit size; points where a model is
            // not defined (its sample ranges are narrower) are skipped.
            let y: Vec<f64> = (0..n).map(|_| 0.8 + 0.7 * rng.next()).collect();
            let p: Vec<f64> = (0..np).map(|_| 0.8 + 0.7 * rng.next()).collect();
            let t = 0.3 + 0.001 * point as f64;
            let mut dy_ref = vec![0.0; n];
            let mut jac = vec![0.0; n * n];
            m.rhs(t, &y, &p, &mut dy_ref);
            m.jacobian(t, &y, &p, &mut jac);
            if jac.iter().chain(&dy_ref).any(|v| !v.is_finite()) {
                continue;
            }
            for cols in [1, 4, n] {
                let s: Vec<f64> = (0..n * cols).map(|_| rng.next()).collect();
                // NaN where nothing must be read: the product must write every slot.
                let mut dy = vec![f64::NAN; n];
                let mut ds = vec![f64::NAN; n * cols];
                let mut scratch = vec![f64::NAN; n * n];
                m.jacobian_times(t, &y, &p, &s, cols, &mut dy, &mut ds, &mut scratch);
                for i in 0..n {
                    let scale = dy_ref[i].abs().max(f64::MIN_POSITIVE);
                    assert!(
                        (dy[i] - dy_ref[i]).abs() <= 1e-13 * scale,
                        "model `{}`: dy[{i}] = {} vs rhs {}",
                        m.name(),
                        dy[i],
                        dy_ref[i]
                    );
                }
                for c in 0..cols {
                    for i in 0..n {
                        let terms = (0..n).map(|j| jac[i * n + j] * s[c * n + j]);
                        let exact: f64 = terms.clone().sum();
                        // Relative to the size of the terms: the sums may add
                        // in a different order, and cancellation is not an error.
                        let scale: f64 = terms.map(f64::abs).sum::<f64>().max(f64::MIN_POSITIVE);
                        let got = ds[c * n + i];
                        assert!(
                            (got - exact).abs() <= 1e-13 * scale,
                            "model `{}`, column {c} of {cols}, row {i}: {got} vs dense {exact}",
                            m.name()
                        );
                    }
                }
            }
            checked += 1;
        }
        assert_eq!(checked, 5, "model `{}`: too few finite points", m.name());
    }
}

/// The trait's dense default (seen through `DenseJacobianTimes`) must agree too.
#[test]
fn default_jacobian_times_is_the_dense_product() {
    use costate_runtime::Model;
    let mut rng = Rng(7);
    for generated in costate_models::registry::models() {
        let m = costate_runtime::baseline::DenseJacobianTimes(generated);
        let (n, np) = (m.dim(), m.n_params());
        let (mut y, mut p) = (vec![0.0; n], vec![0.0; np]);
        let mut jac = vec![0.0; n * n];
        let finite = (0..200).any(|_| {
            y.iter_mut().for_each(|v| *v = 0.8 + 0.7 * rng.next());
            p.iter_mut().for_each(|v| *v = 0.8 + 0.7 * rng.next());
            m.jacobian(0.4, &y, &p, &mut jac);
            jac.iter().all(|v| v.is_finite())
        });
        assert!(finite, "model `{}`: no finite point", m.name());
        let cols = 3;
        let s: Vec<f64> = (0..n * cols).map(|_| rng.next()).collect();
        let (mut dy, mut ds) = (vec![0.0; n], vec![0.0; n * cols]);
        m.jacobian_times(0.4, &y, &p, &s, cols, &mut dy, &mut ds, &mut jac);
        let (mut dy_g, mut ds_g, mut jac_g) = (vec![0.0; n], vec![0.0; n * cols], vec![0.0; n * n]);
        generated.jacobian_times(0.4, &y, &p, &s, cols, &mut dy_g, &mut ds_g, &mut jac_g);
        for (a, b) in dy.iter().zip(&dy_g).chain(ds.iter().zip(&ds_g)) {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "model `{}`: default {a} vs generated {b}",
                m.name()
            );
        }
    }
}
