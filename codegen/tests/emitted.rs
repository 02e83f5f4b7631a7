//! Emitted code really compiles, runs, and agrees with the interpreter and
//! with num-dual. The functions are the checked-in generated files (see
//! `tests/generate.rs` for why and how they are kept current).

#[path = "support/sources.rs"]
mod sources;

mod launch {
    include!("../benches/generated/launch_singular_free.rs");
}
mod all_ops {
    include!("generated/all_ops.rs");
}
// Half of these expressions are deliberately unsimplified (`x / x`), and
// folded constants may happen to be near `ln 2` or `pi`.
#[allow(clippy::eq_op, clippy::approx_constant, clippy::identity_op)]
mod random {
    include!("generated/random.rs");
}

use costate_codegen::Sym;
use num_dual::Dual64;
use proptest::prelude::*;
use sources::{all_ops_graph, launch_model, random_graph};

/// `|a - b| <= tol * max(|a|, |b|, 1)`, NaN equal to NaN.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn launch_emitted_rhs_and_jacobian_equal_the_interpreter_bit_for_bit() {
    let m = launch_model::launch_singular_free();
    let points = [launch_model::Y0, {
        let mut y = launch_model::Y0;
        y.iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = *v * 0.7 - 0.01 * i as f64);
        y
    }];
    for y in points {
        let env = |s: Sym| {
            let i = s.index();
            if i < 12 {
                y[i]
            } else if i < 14 {
                launch_model::P0[i - 12]
            } else {
                f64::NAN
            }
        };
        let mut rhs = [0.0; 12];
        launch::rhs(&y, &launch_model::P0, &mut rhs);
        let mut jac = [0.0; 144];
        launch::jacobian(&y, &launch_model::P0, &mut jac);
        for (i, &e) in m.rhs.iter().enumerate() {
            let want = m.g.eval(e, &env);
            assert_eq!(
                rhs[i].to_bits(),
                want.to_bits(),
                "rhs[{i}]: {} vs {want}",
                rhs[i]
            );
        }
        for (k, &e) in m.jac.concat().iter().enumerate() {
            let want = m.g.eval(e, &env);
            assert_eq!(
                jac[k].to_bits(),
                want.to_bits(),
                "jac[{k}]: {} vs {want}",
                jac[k]
            );
        }
    }
}

#[test]
fn launch_emitted_jacobian_equals_num_dual_jacobian_of_emitted_dual_rhs() {
    let y0 = launch_model::Y0;
    let mut jac = [0.0; 144];
    launch::jacobian(&y0, &launch_model::P0, &mut jac);
    let p = launch_model::P0.map(Dual64::from);
    for j in 0..12 {
        let y = std::array::from_fn(|i| {
            let d = Dual64::from(y0[i]);
            if i == j {
                d.derivative()
            } else {
                d
            }
        });
        let mut out = [Dual64::from(0.0); 12];
        launch::rhs_dual(&y, &p, &mut out);
        for i in 0..12 {
            let (sym, dual) = (jac[12 * i + j], out[i].eps);
            assert!(
                close(sym, dual, 1e-12),
                "d rhs[{i}] / d y[{j}]: {sym} vs {dual}"
            );
        }
    }
    // The a delta-f term of (B2): d v'/d lambda is nonzero.
    assert!(jac[12 * 3 + 9].abs() > 1e-6);
}

#[test]
fn all_ops_emitted_f64_and_dual_equal_the_interpreter_and_its_derivatives() {
    let a = all_ops_graph();
    let mut g = a.g;
    for y in [
        [0.7, -1.3, 0.4],
        [1.9, 0.25, -2.2],
        [0.05, 3.0, 1.0],
        [0.5, -0.8, 1.5],
    ] {
        let env = |s: Sym| y[s.index()];
        let mut out = [0.0; all_ops::N];
        all_ops::eval(&y, &mut out);
        for (i, &e) in a.outputs.iter().enumerate() {
            // bit for bit: the emitted code performs the interpreter's operations in its order
            let want = g.eval(e, &env);
            assert!(
                out[i].to_bits() == want.to_bits() || (out[i].is_nan() && want.is_nan()),
                "output {i}: {} vs {want}",
                out[i]
            );
        }
        for (j, &s) in a.y.iter().enumerate() {
            let yd = std::array::from_fn(|i| {
                let d = Dual64::from(y[i]);
                if i == j {
                    d.derivative()
                } else {
                    d
                }
            });
            let mut dout = [Dual64::from(0.0); all_ops::N];
            all_ops::eval_dual(&yd, &mut dout);
            for (i, &e) in a.outputs.iter().enumerate() {
                assert!(close(dout[i].re, out[i], 1e-14), "dual value {i}");
                if out[i].is_nan() {
                    continue; // outside the domain (a negative base to a real power)
                }
                let de = g.derivative(e, s);
                let want = g.eval(de, &env);
                let got = dout[i].eps;
                // kinks of abs/sign/min/max are not at these points
                assert!(
                    close(got, want, 1e-12),
                    "d output {i} / d y[{j}]: {got} vs {want}"
                );
            }
        }
    }
}

/// The random expressions' compiled code agrees bit for bit with the interpreter
/// at 1,000 random points (NaN where the interpreter gives NaN).
#[test]
fn random_expressions_compiled_equal_the_interpreter_at_random_points() {
    let a = random_graph();
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 1000,
        ..ProptestConfig::default()
    });
    runner
        .run(&prop::array::uniform3(-3.0..3.0f64), |y| {
            let mut out = [0.0; random::N];
            random::eval(&y, &mut out);
            let want = a.g.eval_all(&a.outputs, &|s: Sym| y[s.index()]);
            for (i, (&got, &w)) in out.iter().zip(&want).enumerate() {
                prop_assert!(
                    got.to_bits() == w.to_bits() || (got.is_nan() && w.is_nan()),
                    "output {i} at {y:?}: {got} vs {w}"
                );
            }
            Ok(())
        })
        .unwrap();
}
