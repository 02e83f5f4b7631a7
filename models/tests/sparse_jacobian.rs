//! The generated `rhs_and_jacobian_sparse` writes the right-hand side and the
//! entries listed by `jacobian_pattern`, equal to the dense Jacobian's, and
//! the dense Jacobian is zero everywhere else; the ensemble propagator gives
//! the sequential propagations' results bit for bit.

use costate_runtime::ensemble::Ensemble;
use costate_runtime::integrate::{IntegrationError, Options, Outcome};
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
fn sparse_entries_are_the_dense_nonzeros_for_every_model() {
    let mut rng = Rng(20261215);
    for m in costate_models::registry::models() {
        let (n, np) = (m.dim(), m.n_params());
        let pattern = m
            .jacobian_pattern()
            .unwrap_or_else(|| panic!("{}: generated models have a pattern", m.name()));
        assert_eq!(m.jacobian_nnz(), pattern.len());
        assert!(
            pattern.len() < n * n,
            "{}: the Jacobian is sparse",
            m.name()
        );
        let mut checked = 0;
        for _ in 0..200 {
            if checked == 5 {
                break;
            }
            let y: Vec<f64> = (0..n).map(|_| 0.8 + 0.7 * rng.next()).collect();
            let p: Vec<f64> = (0..np).map(|_| 0.8 + 0.7 * rng.next()).collect();
            let (mut dy_ref, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
            m.rhs_and_jacobian(0.4, &y, &p, &mut dy_ref, &mut jac);
            if jac.iter().chain(&dy_ref).any(|v| !v.is_finite()) {
                continue;
            }
            let mut dy = vec![f64::NAN; n];
            let mut values = vec![f64::NAN; pattern.len()];
            m.rhs_and_jacobian_sparse(0.4, &y, &p, &mut dy, &mut values);
            assert_eq!(dy, dy_ref, "{}: rhs", m.name());
            // Four lanes: point `l` is `y` scaled by `1 + l/100`; each lane
            // equals the scalar evaluation at its point.
            use costate_runtime::lanes::F64x4;
            let y4: Vec<F64x4> = y
                .iter()
                .map(|&v| F64x4(std::array::from_fn(|l| v * (1.0 + l as f64 / 100.0))))
                .collect();
            let mut dy4 = vec![F64x4::splat(f64::NAN); n];
            let mut v4 = vec![F64x4::splat(f64::NAN); pattern.len()];
            m.rhs_and_jacobian_sparse_x4(0.4, &y4, &p, &mut dy4, &mut v4);
            for l in 0..4 {
                let yl: Vec<f64> = y4.iter().map(|v| v.0[l]).collect();
                let (mut dyl, mut vl) = (vec![0.0; n], vec![0.0; pattern.len()]);
                m.rhs_and_jacobian_sparse(0.4, &yl, &p, &mut dyl, &mut vl);
                for (a, b) in dy4.iter().zip(&dyl).chain(v4.iter().zip(&vl)) {
                    let scale = b.abs().max(1.0);
                    assert!(
                        (a.0[l] - b).abs() <= 1e-13 * scale || !b.is_finite(),
                        "{}: lane {l}: {} vs scalar {b}",
                        m.name(),
                        a.0[l]
                    );
                }
            }
            let mut dense = vec![0.0; n * n];
            for (&(i, j), v) in pattern.iter().zip(&values) {
                dense[i as usize * n + j as usize] = *v;
            }
            for k in 0..n * n {
                let scale = jac[k].abs().max(1.0);
                assert!(
                    (dense[k] - jac[k]).abs() <= 1e-14 * scale,
                    "{}: J[{}][{}] = {} (sparse) vs {} (dense)",
                    m.name(),
                    k / n,
                    k % n,
                    dense[k],
                    jac[k]
                );
            }
            checked += 1;
        }
        assert_eq!(checked, 5, "{}: too few finite sample points", m.name());
    }
}

#[test]
fn ensemble_propagation_equals_sequential_propagations() {
    let m = costate_models::registry::find("polar_mass").unwrap();
    let params = [1.0, 0.1405, 0.0749];
    let options = Options::new(1e-10, 1e-10);
    let n = 37;
    let mut rng = Rng(7);
    let mut states = Vec::new();
    for _ in 0..n {
        let lam = [1.88, 0.0, 0.93, 2.02, -0.57].map(|v| v * (1.0 + 0.05 * rng.next()));
        states.extend_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0]);
        states.extend_from_slice(&lam);
    }
    let mut expected = states.clone();
    let mut prop = Propagator::new(m, &params, options.clone()).unwrap();
    for y in expected.chunks_exact_mut(10) {
        prop.propagate(0.0, 3.3155, y, &mut [], &mut ()).unwrap();
    }
    let mut outs: Vec<Result<Outcome, IntegrationError>> = (0..n)
        .map(|_| Err(IntegrationError::InvalidOption))
        .collect();
    Ensemble::new(3)
        .with_chunk(4)
        .propagate(m, &params, &options, 0.0, 3.3155, &mut states, &mut outs)
        .unwrap();
    assert!(outs.iter().all(|o| o.is_ok()));
    assert_eq!(states, expected);
    // A length that is not n * dim is refused.
    let err = Ensemble::new(2).propagate(
        m,
        &params,
        &options,
        0.0,
        1.0,
        &mut states[..15],
        &mut outs[..2],
    );
    assert!(err.is_err());
}
