//! Benchmarks of the max-radius transfer: propagation cost, Newton Jacobian by
//! integrated partials vs central differences, and the whole solve. Each line
//! prints its ratio against a baseline measured in the same process.
//!
//! `cargo bench -p costate-models --bench max_radius`

use std::hint::black_box;
use std::time::Duration;

use costate_models::missions;
use costate_runtime::integrate::Options;
use costate_runtime::newton::System;
use costate_runtime::shooting::PartialsMode;
use costate_runtime::variational::Propagator;
use costate_runtime::Model;

#[path = "support/best_time.rs"]
mod best_time;

/// Best per-call time of `f` (batches of 20 ms, 5 to 200 of them).
fn time<T>(budget: Duration, f: impl FnMut() -> T) -> Duration {
    best_time::best_time(budget, Duration::from_millis(20), (5, 200), f)
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn main() {
    let Some(model) = costate_models::registry::find("polar_mass") else {
        eprintln!("polar_mass is not registered");
        std::process::exit(1);
    };
    let budget = Duration::from_millis(600);
    println!("max-radius benchmarks, model: generated polar_mass\n");

    let mission = missions::load("max-radius").expect("max-radius loads");
    let solution = mission.solve_full().expect("mission set-up");
    let (outcome, z) = (solution.outcome, solution.z);
    let plan = mission.mission.plan().expect("max-radius builds");
    let n_unknowns = z.len();
    let mut guess = z.clone();
    guess[..plan.n_declared].copy_from_slice(&plan.guess);
    plan.start_multipliers(&mut guess);
    assert!(outcome.converged, "{}", outcome.report);
    let mut y0 = vec![0.0; 10];
    let slots: Vec<usize> = [
        "r",
        "theta",
        "u",
        "v",
        "m",
        "lam_r",
        "lam_theta",
        "lam_u",
        "lam_v",
        "lam_m",
    ]
    .iter()
    .map(|n| model.slot(n).unwrap())
    .collect();
    let init = [1.0, 0.0, 0.0, 1.0, 1.0, z[0], 0.0, z[1], z[2], z[3]];
    for (s, v) in slots.iter().zip(init) {
        y0[*s] = v;
    }
    let mut p = vec![0.0; model.n_params()];
    for (n, v) in [("gm", 1.0), ("thrust", 0.1405), ("mdot", 0.0749)] {
        p[model.param_slot(n).unwrap()] = v;
    }

    println!("cost of one model evaluation at the initial point (what a stage costs)");
    let mut f = vec![0.0; 10];
    let mut jac = vec![0.0; 100];
    let t_rhs = time(budget, || {
        model.rhs(0.0, black_box(&y0), &p, &mut f);
        f[0]
    });
    let t_both = time(budget, || {
        model.rhs_and_jacobian(0.0, black_box(&y0), &p, &mut f, &mut jac);
        jac[0]
    });
    let mut s = vec![0.0; 40];
    let mut ds = vec![0.0; 40];
    let t_prod = time(budget, || {
        // The variational product A S for 4 columns, dense, as a reference.
        for c in 0..4 {
            for i in 0..10 {
                ds[c * 10 + i] = (0..10).map(|j| jac[i * 10 + j] * s[c * 10 + j]).sum();
            }
        }
        s[0] += 1e-300;
        ds[0]
    });
    let t_sparse = time(budget, || {
        // The same product skipping the zero entries of A (about two thirds
        // of the polar_mass Jacobian): a baseline for the variational system.
        ds.fill(0.0);
        for i in 0..10 {
            for j in 0..10 {
                let a = jac[i * 10 + j];
                if a != 0.0 {
                    for c in 0..4 {
                        ds[c * 10 + i] += a * s[c * 10 + j];
                    }
                }
            }
        }
        s[0] += 1e-300;
        ds[0]
    });
    // What the variational system calls per stage: rhs and J S together,
    // generated (nonzero entries only) and the trait's dense default.
    let t_times = time(budget, || {
        model.jacobian_times(0.0, black_box(&y0), &p, &s, 4, &mut f, &mut ds, &mut jac);
        ds[0]
    });
    let dense_model = costate_runtime::baseline::DenseJacobianTimes(model);
    let t_times_dense = time(budget, || {
        dense_model.jacobian_times(0.0, black_box(&y0), &p, &s, 4, &mut f, &mut ds, &mut jac);
        ds[0]
    });
    model.rhs_and_jacobian(0.0, &y0, &p, &mut f, &mut jac);
    let nonzero = jac.iter().filter(|v| **v != 0.0).count();
    println!("{:<34} {:>10} {:>8}", "", "time (ns)", "ratio");
    println!(
        "{:<34} {:>10.1} {:>8.2}",
        "rhs",
        t_rhs.as_secs_f64() * 1e9,
        1.0
    );
    println!(
        "{:<34} {:>10.1} {:>8.2}",
        "rhs_and_jacobian",
        t_both.as_secs_f64() * 1e9,
        t_both.as_secs_f64() / t_rhs.as_secs_f64()
    );
    println!(
        "{:<34} {:>10.1} {:>8.2}",
        "dense A S, 10 x 10 times 10 x 4",
        t_prod.as_secs_f64() * 1e9,
        t_prod.as_secs_f64() / t_rhs.as_secs_f64()
    );
    println!(
        "{:<34} {:>10.1} {:>8.2}",
        format!("A S skipping zeros ({nonzero}/100 nonzero)"),
        t_sparse.as_secs_f64() * 1e9,
        t_sparse.as_secs_f64() / t_rhs.as_secs_f64()
    );
    println!(
        "{:<34} {:>10.1} {:>8.2}",
        "jacobian_times, trait default",
        t_times_dense.as_secs_f64() * 1e9,
        t_times_dense.as_secs_f64() / t_rhs.as_secs_f64()
    );
    println!(
        "{:<34} {:>10.1} {:>8.2}\n",
        "jacobian_times, generated",
        t_times.as_secs_f64() * 1e9,
        t_times.as_secs_f64() / t_rhs.as_secs_f64()
    );

    println!("one propagation 0 -> 3.32 of state + costate (10 variables), converged costates");
    println!(
        "{:<8} {:>28} {:>7} {:>12} {:>10}",
        "rtol", "what", "steps", "time (us)", "ratio"
    );
    for rtol in [1e-12, 1e-8] {
        let mut prop = Propagator::new(model, &p, Options::new(rtol, rtol)).unwrap();
        let mut y = y0.clone();
        let plain = prop.propagate(0.0, 3.32, &mut y, &mut [], &mut ()).unwrap();
        let t_plain = time(budget, || {
            let mut y = y0.clone();
            prop.propagate(0.0, 3.32, &mut y, &mut [], &mut ()).unwrap()
        });
        let mut phi = vec![0.0; 100];
        let mut y = y0.clone();
        let stm = prop
            .propagate_stm(0.0, 3.32, &mut y, &mut phi, &mut [])
            .unwrap();
        let t_stm = time(budget, || {
            let mut y = y0.clone();
            prop.propagate_stm(0.0, 3.32, &mut y, &mut phi, &mut [])
                .unwrap()
        });
        let mut s = vec![0.0; 40];
        let mut y = y0.clone();
        let sens = prop
            .propagate_sensitivities(0.0, 3.32, &mut y, &mut s, &[], &mut [], &mut ())
            .unwrap();
        let t_sens = time(budget, || {
            let mut y = y0.clone();
            s.fill(0.0);
            for (c, slot) in [5, 7, 8, 9].into_iter().enumerate() {
                s[c * 10 + slots[slot]] = 1.0;
            }
            prop.propagate_sensitivities(0.0, 3.32, &mut y, &mut s, &[], &mut [], &mut ())
                .unwrap()
        });
        println!(
            "{:<8.0e} {:>28} {:>7} {:>12.2} {:>10.2}",
            rtol,
            "state + costate",
            plain.stats.accepted,
            us(t_plain),
            1.0
        );
        println!(
            "{:<8.0e} {:>28} {:>7} {:>12.2} {:>10.2}",
            rtol,
            "with full STM (10 x 10)",
            stm.stats.accepted,
            us(t_stm),
            t_stm.as_secs_f64() / t_plain.as_secs_f64()
        );
        println!(
            "{:<8.0e} {:>28} {:>7} {:>12.2} {:>10.2}",
            rtol,
            "with Newton columns (10 x 4)",
            sens.stats.accepted,
            us(t_sens),
            t_sens.as_secs_f64() / t_plain.as_secs_f64()
        );
        // The same columns through the trait's dense `jacobian_times`.
        let mut prop_dense = Propagator::new(&dense_model, &p, Options::new(rtol, rtol)).unwrap();
        let t_sens_dense = time(budget, || {
            let mut y = y0.clone();
            s.fill(0.0);
            for (c, slot) in [5, 7, 8, 9].into_iter().enumerate() {
                s[c * 10 + slots[slot]] = 1.0;
            }
            prop_dense
                .propagate_sensitivities(0.0, 3.32, &mut y, &mut s, &[], &mut [], &mut ())
                .unwrap()
        });
        println!(
            "{:<8.0e} {:>28} {:>7} {:>12.2} {:>10.2}",
            rtol,
            "Newton columns, dense default",
            sens.stats.accepted,
            us(t_sens_dense),
            t_sens_dense.as_secs_f64() / t_plain.as_secs_f64()
        );
    }

    println!(
        "\nNewton Jacobian ({n} x {n}), integrated partials vs central differences (h = 1e-6 relative)",
        n = n_unknowns
    );
    println!(
        "{:<10} {:>16} {:>16} {:>8} {:>18}",
        "at", "integrated (us)", "differences (us)", "ratio", "max rel. diff."
    );
    for (label, point) in [("guess", guess.clone()), ("solution", z.clone())] {
        let mut sys = plan.system(PartialsMode::Integrated);
        let k = n_unknowns;
        let mut r = vec![0.0; k];
        let mut ji = vec![0.0; k * k];
        let t_int = time(budget, || {
            sys.evaluate(&point, &mut r, Some(&mut ji)).unwrap()
        });
        let mut jd = vec![0.0; k * k];
        let t_fd = time(budget, || {
            sys.evaluate(&point, &mut r, None).unwrap();
            sys.jacobian_by_differences(&point, 1e-6, &mut jd).unwrap()
        });
        let size = ji.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let diff = ji
            .iter()
            .zip(&jd)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / size;
        println!(
            "{:<10} {:>16.1} {:>16.1} {:>8.2} {:>18.2e}",
            label,
            us(t_int),
            us(t_fd),
            t_fd.as_secs_f64() / t_int.as_secs_f64(),
            diff
        );
    }

    println!("\nwhole solve from the generic guess (all unknown costates = 1)");
    println!(
        "{:<26} {:>6} {:>7} {:>12} {:>10} {:>14}",
        "partials", "steps", "shots", "time (ms)", "ratio", "r(tf)"
    );
    let mut base = None;
    for (label, mode) in [
        ("integrated", PartialsMode::Integrated),
        (
            "central differences 1e-6",
            PartialsMode::CentralDifference {
                relative_step: 1e-6,
            },
        ),
    ] {
        let mut m = mission.clone();
        m.set_partials(mode);
        m.options.table = false;
        let o = m.solve_full().unwrap().outcome;
        let mut sys = plan.system(mode);
        let _ = costate_runtime::newton::solve(&mut sys, &guess, &m.options.newton);
        let t = time(budget, || m.solve_full().unwrap());
        let b = *base.get_or_insert(t);
        println!(
            "{:<26} {:>6} {:>7} {:>12.3} {:>10.2} {:>14}",
            label,
            o.iterations,
            sys.shots,
            t.as_secs_f64() * 1e3,
            t.as_secs_f64() / b.as_secs_f64(),
            if o.converged {
                format!("{:.10}", o.figure("r_tf").unwrap())
            } else {
                "not converged".into()
            }
        );
    }

    println!("\nrobustness: 200 guesses of the five costates, splitmix64 seed 20261213 (direct solve, then with the scaled step capped at 1 if it fails; multipliers by least squares)");
    println!(
        "{:<34} {:>24} {:>18}",
        "guesses", "same solution (of 200)", "mean Newton steps"
    );
    let names: Vec<String> = outcome.unknowns.iter().map(|(n, _)| n.clone()).collect();
    type Draw = Box<dyn Fn(f64, f64) -> f64>;
    let cases: [(&str, Draw); 4] = [
        (
            "solution x (1 + U(-0.2, 0.2))",
            Box::new(|zi: f64, u: f64| zi * (1.0 + 0.2 * (2.0 * u - 1.0))),
        ),
        (
            "solution x (1 + U(-0.5, 0.5))",
            Box::new(|zi: f64, u: f64| zi * (1.0 + 0.5 * (2.0 * u - 1.0))),
        ),
        (
            "solution x (1 + U(-1, 1))",
            Box::new(|zi: f64, u: f64| zi * (1.0 + (2.0 * u - 1.0))),
        ),
        (
            "broad box U(-3, 3) each",
            Box::new(|_zi: f64, u: f64| 6.0 * u - 3.0),
        ),
    ];
    for (label, draw) in &cases {
        let mut rng = SplitMix(20261213);
        let (mut ok, mut steps) = (0, 0);
        for _ in 0..200 {
            let mut m = mission.clone();
            m.options.table = false;
            let sets: Vec<(String, f64)> = names
                .iter()
                .zip(&z)
                .map(|(n, zi)| {
                    (
                        n.clone(),
                        if n == "lam_theta0" {
                            0.0
                        } else {
                            draw(*zi, rng.next())
                        },
                    )
                })
                .collect();
            m.set_all(&sets).unwrap();
            let o = m.solve_full().unwrap().outcome;
            if o.converged
                && (o.figure("r_tf").unwrap() - outcome.figure("r_tf").unwrap()).abs() < 1e-9
            {
                ok += 1;
                steps += o.iterations;
            }
        }
        println!(
            "{:<34} {:>24} {:>18.1}",
            label,
            ok,
            steps as f64 / ok.max(1) as f64
        );
    }
}

/// The generator of `models/tests/max_radius.rs`, same seed, same guesses.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}
