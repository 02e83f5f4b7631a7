//! Integration benchmarks, printed as ratios against baselines run in the same
//! process (see BENCHMARKS.md, section "Integration"):
//!
//! `cargo run --release -p costate-runtime --example integrate_bench`
//!
//! 1. One Kepler period (e = 0.5) by DOP853 at rtol 1e-8 and 1e-12: steps,
//!    evaluations, time; baseline RK4 with enough steps to match the error.
//! 2. The Bryson-Ho polar state transition matrix over tf = 3.32 by the
//!    variational equations vs by central differences of 20 whole
//!    trajectories: time ratio and largest relative difference.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

use common::checks::{relative_max_diff, significant_digits};
use common::kepler::{periapsis_state, period, Kepler};
use common::polar::{initial_state, Polar, PARAMS_BRYSON_HO};
use costate_runtime::integrate::{Dop853, Options, Rk4};
use costate_runtime::variational::{Differences, Propagator};

fn two_body(_t: f64, y: &[f64], dy: &mut [f64]) {
    let r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    let r3 = r2 * r2.sqrt();
    for i in 0..3 {
        dy[i] = y[3 + i];
        dy[3 + i] = -y[i] / r3;
    }
}

/// Median wall time of `f` in microseconds over `reps` runs (after one warm-up).
fn time_us(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut samples: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[reps / 2]
}

fn kepler_start() -> [f64; 6] {
    let e: f64 = 0.5;
    let rp = 1.0 - e;
    [rp, 0.0, 0.0, 0.0, ((1.0 + e) / rp).sqrt(), 0.0]
}

fn error(y: &[f64]) -> f64 {
    y.iter()
        .zip(kepler_start())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

fn main() {
    let tp = period(1.0, 1.0);
    println!("## Kepler orbit, e = 0.5, one period (state only, dim 6)");
    println!("| method | rtol = atol | steps (rejected) | f evals | return error | time (us) | time / DOP853 |");
    println!("|---|---|---|---|---|---|---|");
    for tol in [1e-8, 1e-12] {
        let mut integ = Dop853::new(Options::new(tol, tol));
        let mut y = kepler_start();
        let out = integ.integrate_to(&mut two_body, 0.0, tp, &mut y).unwrap();
        let err = error(&y);
        let t_dop = time_us(200, || {
            let mut y = kepler_start();
            integ
                .integrate_to(&mut two_body, 0.0, tp, black_box(&mut y))
                .unwrap();
        });
        println!(
            "| DOP853 | {tol:.0e} | {} ({}) | {} | {err:.1e} | {t_dop:.1} | 1.00 |",
            out.stats.accepted, out.stats.rejected, out.stats.evaluations
        );
        // RK4 baseline: double the steps until its error is no larger.
        let mut rk = Rk4::new();
        let mut n = 64;
        let rk_err = loop {
            let mut y = kepler_start();
            rk.integrate(&mut two_body, 0.0, tp, n, &mut y).unwrap();
            let e = error(&y);
            if e <= err || n > 1 << 22 {
                break e;
            }
            n *= 2;
        };
        let t_rk = time_us(5, || {
            let mut y = kepler_start();
            rk.integrate(&mut two_body, 0.0, tp, n, black_box(&mut y))
                .unwrap();
        });
        println!(
            "| RK4 (fixed) | - | {n} (0) | {} | {rk_err:.1e} | {t_rk:.1} | {:.1} |",
            4 * n,
            t_rk / t_dop
        );
    }

    println!();
    println!("## Kepler with costates (hand-written Jacobian), 12 x 12 STM over 0.6 period, rtol = atol = 1e-12");
    let y0 = periapsis_state(1.0, 1.0, 0.3, 0.4, [0.3, -0.2, 0.1, 0.5, 0.4, -0.6]);
    let pk = [1.0, 0.0, 0.0, 0.0];
    let t1 = 0.6 * tp;
    let mut prop = Propagator::new(&Kepler, &pk, Options::new(1e-12, 1e-12)).unwrap();
    let mut phi = vec![0.0; 144];
    let mut y = y0;
    let out = prop
        .propagate_stm(0.0, t1, &mut y, &mut phi, &mut [])
        .unwrap();
    let t_state = time_us(100, || {
        let mut y = y0;
        prop.propagate(0.0, t1, black_box(&mut y), &mut [], &mut ())
            .unwrap();
    });
    let t_stm = time_us(100, || {
        let mut y = y0;
        prop.propagate_stm(0.0, t1, black_box(&mut y), &mut phi, &mut [])
            .unwrap();
    });
    let mut y_fd = [0.0; 12];
    let mut phi_fd = vec![0.0; 144];
    let t_fd = time_us(20, || {
        prop.finite_differences(
            0.0,
            t1,
            &y0,
            None,
            &[],
            Differences::central(1e-5),
            &mut [],
            &mut y_fd,
            black_box(&mut phi_fd),
        )
        .unwrap();
    });
    println!("| computation | steps | time (us) | time / state only |");
    println!("|---|---|---|---|");
    println!(
        "| state only (dim 12) | {} | {t_state:.1} | 1.00 |",
        out.stats.accepted
    );
    println!(
        "| state + STM by variational equations (dim 156) | {} | {t_stm:.1} | {:.2} |",
        out.stats.accepted,
        t_stm / t_state
    );
    println!(
        "| STM by central differences (25 propagations) | - | {t_fd:.1} | {:.2} |",
        t_fd / t_state
    );
    println!();
    println!(
        "variational / central differences time ratio: {:.2}; largest difference relative to max |Phi|: {:.1e}; entrywise agreement {:.1} significant digits",
        t_stm / t_fd,
        relative_max_diff(&phi_fd, &phi),
        significant_digits(&phi_fd, &phi, 1e-3)
    );

    println!();
    println!("## Bryson-Ho polar model (hand-written Jacobian), 10 x 10 STM over tf = 3.32, rtol = atol = 1e-12");
    let lam = [-0.4, 0.2, 0.8, 1.1, -0.3];
    let mut prop = Propagator::new(&Polar, &PARAMS_BRYSON_HO, Options::new(1e-12, 1e-12)).unwrap();
    let mut phi = vec![0.0; 100];
    let mut y = initial_state(lam);
    let out = prop
        .propagate_stm(0.0, 3.32, &mut y, &mut phi, &mut [])
        .unwrap();
    let t_state = time_us(100, || {
        let mut y = initial_state(lam);
        prop.propagate(0.0, 3.32, black_box(&mut y), &mut [], &mut ())
            .unwrap();
    });
    let t_stm = time_us(100, || {
        let mut y = initial_state(lam);
        prop.propagate_stm(0.0, 3.32, black_box(&mut y), &mut phi, &mut [])
            .unwrap();
    });
    let mut y_fd = [0.0; 10];
    let mut phi_fd = vec![0.0; 100];
    let t_fd = time_us(20, || {
        prop.finite_differences(
            0.0,
            3.32,
            &initial_state(lam),
            None,
            &[],
            Differences::central(1e-5),
            &mut [],
            &mut y_fd,
            black_box(&mut phi_fd),
        )
        .unwrap();
    });
    println!("| computation | steps | time (us) | time / state only |");
    println!("|---|---|---|---|");
    println!(
        "| state only (dim 10) | {} | {t_state:.1} | 1.00 |",
        out.stats.accepted
    );
    println!(
        "| state + STM by variational equations (dim 110) | {} | {t_stm:.1} | {:.2} |",
        out.stats.accepted,
        t_stm / t_state
    );
    println!(
        "| STM by central differences (21 propagations) | - | {t_fd:.1} | {:.2} |",
        t_fd / t_state
    );
    println!();
    println!(
        "variational / central differences time ratio: {:.2}; largest difference relative to max |Phi|: {:.1e}; entrywise agreement {:.1} significant digits",
        t_stm / t_fd,
        relative_max_diff(&phi_fd, &phi),
        significant_digits(&phi_fd, &phi, 1e-3)
    );
}
