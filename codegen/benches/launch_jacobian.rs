//! `cargo bench -p costate-codegen`: the closed-loop Jacobian of
//! `launch_singular_free` three ways, in one process:
//!
//! 1. the emitted `f64` Jacobian (`benches/generated/launch_singular_free.rs`);
//! 2. num-dual forward mode on the emitted dual right-hand side of the same
//!    expressions: one pass with `DualSVec64<12>` (`num_dual::jacobian`), and
//!    twelve passes with `Dual64` (one column each);
//! 3. central finite differences of the emitted `f64` right-hand side.
//!
//! Criterion reports each; a final same-process timing prints the ratios, the
//! node and operation counts, and whether the acceptance (emitted >= 3x num-dual,
//! >= 5x finite differences) holds.

#[path = "support/launch_model.rs"]
mod launch_model;

mod launch {
    include!("generated/launch_singular_free.rs");
}

use std::hint::black_box;
use std::time::{Duration, Instant};

use costate_codegen::Program;
use criterion::{criterion_group, Criterion};
use launch_model::{P0, Y0};
use nalgebra::SVector;
use num_dual::{Dual64, DualSVec64};

fn emitted(y: &[f64; 12], p: &[f64; 2], jac: &mut [f64; 144]) {
    launch::jacobian(y, p, jac);
}

fn dual_vec(y: &[f64; 12], p: &[f64; 2], jac: &mut [f64; 144]) {
    let (_, j) = num_dual::jacobian(
        |x: SVector<DualSVec64<12>, 12>| {
            let y: [DualSVec64<12>; 12] = std::array::from_fn(|i| x[i]);
            let p = p.map(DualSVec64::from);
            let mut out = [DualSVec64::from(0.0); 12];
            launch::rhs_dual(&y, &p, &mut out);
            SVector::from(out)
        },
        &SVector::from(*y),
    );
    for i in 0..12 {
        for k in 0..12 {
            jac[12 * i + k] = j[(i, k)];
        }
    }
}

fn dual_columns(y: &[f64; 12], p: &[f64; 2], jac: &mut [f64; 144]) {
    let p = p.map(Dual64::from);
    for k in 0..12 {
        let yd: [Dual64; 12] = std::array::from_fn(|i| {
            let d = Dual64::from(y[i]);
            if i == k {
                d.derivative()
            } else {
                d
            }
        });
        let mut out = [Dual64::from(0.0); 12];
        launch::rhs_dual(&yd, &p, &mut out);
        for i in 0..12 {
            jac[12 * i + k] = out[i].eps;
        }
    }
}

fn finite_differences(y: &[f64; 12], p: &[f64; 2], jac: &mut [f64; 144]) {
    let (mut fp, mut fm) = ([0.0; 12], [0.0; 12]);
    for k in 0..12 {
        let h = f64::EPSILON.cbrt() * y[k].abs().max(1.0);
        let mut yk = *y;
        yk[k] = y[k] + h;
        launch::rhs(&yk, p, &mut fp);
        yk[k] = y[k] - h;
        launch::rhs(&yk, p, &mut fm);
        for i in 0..12 {
            jac[12 * i + k] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
}

type JacFn = fn(&[f64; 12], &[f64; 2], &mut [f64; 144]);
const METHODS: [(&str, JacFn); 4] = [
    ("emitted f64 jacobian", emitted),
    ("num-dual DualSVec64<12>, 1 pass", dual_vec),
    ("num-dual Dual64, 12 passes", dual_columns),
    ("central differences, 24 rhs", finite_differences),
];

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("launch_singular_free jacobian");
    for (name, f) in METHODS {
        let mut jac = [0.0; 144];
        group.bench_function(name, |b| {
            b.iter(|| f(black_box(&Y0), black_box(&P0), black_box(&mut jac)))
        });
    }
    group.finish();
}

/// Median over batches of the time per call, each batch ~5 ms.
fn time_per_call(f: JacFn) -> f64 {
    let mut jac = [0.0; 144];
    let mut n = 1u32;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f(black_box(&Y0), black_box(&P0), black_box(&mut jac));
        }
        if t.elapsed() > Duration::from_millis(5) {
            break;
        }
        n *= 2;
    }
    let mut per: Vec<f64> = (0..41)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f(black_box(&Y0), black_box(&P0), black_box(&mut jac));
            }
            t.elapsed().as_secs_f64() / f64::from(n)
        })
        .collect();
    per.sort_by(f64::total_cmp);
    per[per.len() / 2]
}

fn summary() {
    let m = launch_model::launch_singular_free();
    let flat = m.jac.concat();
    let (rhs, jac) = (Program::new(&m.g, &m.rhs), Program::new(&m.g, &flat));
    println!("\nlaunch_singular_free (12 variables, f = lambda/|lambda|)");
    println!(
        "  rhs:      {:>4} DAG nodes ({} as a tree), {} temporaries, ops: {}",
        m.g.dag_size(&m.rhs),
        m.g.tree_size(&m.rhs),
        rhs.len_temps(),
        rhs.op_count()
    );
    println!(
        "  jacobian: {:>4} DAG nodes ({} as a tree), {} temporaries, ops: {}",
        m.g.dag_size(&flat),
        m.g.tree_size(&flat),
        jac.len_temps(),
        jac.op_count()
    );
    // All methods agree before they are timed.
    let mut want = [0.0; 144];
    emitted(&Y0, &P0, &mut want);
    for (name, f) in METHODS {
        let mut got = [0.0; 144];
        f(&Y0, &P0, &mut got);
        let err = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-3))
            .fold(0.0, f64::max);
        println!("  max relative difference from emitted, {name}: {err:.1e}");
    }
    let times: Vec<f64> = METHODS.iter().map(|(_, f)| time_per_call(*f)).collect();
    println!("  same-process timing (median of 41 batches):");
    for ((name, _), t) in METHODS.iter().zip(&times) {
        println!(
            "    {name:<34} {:>9.1} ns   {:>5.1}x emitted",
            t * 1e9,
            t / times[0]
        );
    }
    let dual_best = times[1].min(times[2]);
    let (r_dual, r_fd) = (dual_best / times[0], times[3] / times[0]);
    println!(
        "  acceptance: num-dual (faster variant) / emitted = {r_dual:.1} (>= 3: {}), finite differences / emitted = {r_fd:.1} (>= 5: {})",
        if r_dual >= 3.0 { "yes" } else { "NO" },
        if r_fd >= 5.0 { "yes" } else { "NO" }
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(20);
    targets = bench
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    summary();
}
