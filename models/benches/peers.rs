//! The peers' work, done by costate: every row of the peer study (heyoka.py,
//! CasADi; see BENCHMARKS.md, "Side by side with the peers") that the project
//! can do, on the same problem, from the same reference costates, with the
//! same error measure.
//!
//! `cargo bench -p costate-models --bench peers`
//!
//! Problem: the Bryson-Ho maximum-radius transfer (model `polar_mass`, all 10
//! equations), 0 -> tf = 3.3155, x(0) = (1, 0, 0, 1, 1), gm = 1, thrust
//! 0.1405, mdot 0.0749. err = max over the 10 components of
//! |y(tf) - reference| (the peers' reference: heyoka at tol 2.2e-16, checked in
//! long double). The STM error is the largest entry of |Phi - Phi_ref| with
//! Phi_ref propagated here at the tightest setting (stated in the output).
//!
//! Times: median and minimum of single calls for calls of 20 us or more (as
//! the peer scripts time theirs), otherwise over batches of repeated calls
//! (each batch about 10 ms); ratios are against baselines measured in this
//! same process. The machine is shared, so absolute times are noisy;
//! `uptime` is printed.
//!
//! Environment: `COSTATE_PEERS_QUICK=1` runs the short configuration (fewer
//! batches); `COSTATE_PEERS_ONLY=1a,1b,1c,2,4` runs only those sections;
//! `COSTATE_STM_REF=FILE` reads an external reference STM (100 numbers,
//! row-major d y_i(tf)/d y_j(0), e.g. from the peers' integrator at its
//! tightest tolerance) and measures the STM errors against it; `COSTATE_ENSEMBLE_COSTATES=FILE` reads the ensemble's initial
//! costates (one trajectory a line, five numbers lam_r lam_theta lam_u lam_v
//! lam_m) so that they are exactly the peers' (the heyoka ensemble script
//! draws them with numpy's generator); without it the same distribution is
//! drawn with splitmix64.

use std::hint::black_box;
use std::time::{Duration, Instant};

use costate_runtime::ensemble::Ensemble;
use costate_runtime::integrate::{IntegrationError, Method, Options, Outcome};
use costate_runtime::variational::{Propagator, SensitivityControl};
use costate_runtime::Model;

const TF: f64 = 3.3155;
const PARAMS: [f64; 3] = [1.0, 0.1405, 0.0749];
const X0: [f64; 5] = [1.0, 0.0, 0.0, 1.0, 1.0];
const LAM0_REF: [f64; 5] = [
    1.8757529359274994,
    0.0,
    0.929320479582078,
    2.0213543240908867,
    -0.5744810583727087,
];
const XF_REF: [f64; 10] = [
    1.5236761255327032,
    2.4875293126969362,
    1.8123766289603076e-15,
    0.8101280484426998,
    0.7516690500000001,
    1.3357637452161173,
    0.0,
    -1.4227622413831793,
    1.2629983701679757,
    -2.241790951133373e-16,
];
const GUESS: [f64; 5] = [1.0, 0.0, 1.0, 1.0, 0.0];

/// (median, minimum) per-call wall time of `f` over batches of ~10 ms.
/// Seconds, unrounded (a `Duration` keeps whole nanoseconds).
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
struct Secs(f64);

impl Secs {
    fn as_secs_f64(self) -> f64 {
        self.0
    }
}

fn time<T>(budget: Duration, mut f: impl FnMut() -> T) -> (Secs, Secs) {
    let start = Instant::now();
    black_box(f());
    let once = start.elapsed().max(Duration::from_nanos(20));
    // Calls of 20 us or more are timed one by one, as the peer scripts time
    // theirs (a single short call is rarely preempted on a loaded machine,
    // a 10 ms batch nearly always is); shorter ones in batches of ~10 ms.
    let single = once >= Duration::from_micros(20);
    let reps = if single {
        1
    } else {
        (Duration::from_millis(10).as_nanos() / once.as_nanos()).max(1) as u32
    };
    let cap = if single { 2001 } else { 101 };
    let mut samples = Vec::new();
    let begin = Instant::now();
    while samples.len() < 7 || (begin.elapsed() < budget && samples.len() < cap) {
        let t = Instant::now();
        for _ in 0..reps {
            black_box(f());
        }
        samples.push(t.elapsed().as_secs_f64() / f64::from(reps));
    }
    samples.sort_by(f64::total_cmp);
    (Secs(samples[samples.len() / 2]), Secs(samples[0]))
}

/// A tolerance as written in the grids: `1e-12`, `1.26e-12`.
fn tol_str(tol: f64) -> String {
    let short = format!("{tol:.0e}");
    if short.parse::<f64>() == Ok(tol) {
        short
    } else {
        format!("{tol:.2e}")
    }
}

fn fmt(d: Secs) -> String {
    let s = d.as_secs_f64();
    if s < 1e-6 {
        format!("{:.1} ns", s * 1e9)
    } else if s < 1e-3 {
        format!("{:.1} us", s * 1e6)
    } else {
        format!("{:.2} ms", s * 1e3)
    }
}

fn y0(lam: &[f64; 5]) -> [f64; 10] {
    let mut y = [0.0; 10];
    y[..5].copy_from_slice(&X0);
    y[5..].copy_from_slice(lam);
    y
}

fn err_ref(y: &[f64]) -> f64 {
    y.iter()
        .zip(XF_REF)
        .fold(0.0, |a, (x, r)| a.max((x - r).abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

fn uptime() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// The peers' terminal residual (maximize r(tf) with u(tf) = 0,
/// v(tf) = 1/sqrt(r(tf)), free theta and mass) and its 5 x 10 Jacobian.
fn residual(x: &[f64], res: &mut [f64; 5], jac: &mut [[f64; 10]; 5]) {
    let (r, u, v) = (x[0], x[2], x[3]);
    let (lr, lth, lv, lm) = (x[5], x[6], x[8], x[9]);
    let sr = r.sqrt();
    *res = [u, v - 1.0 / sr, lr - 1.0 - lv / (2.0 * r * sr), lth, lm];
    *jac = [[0.0; 10]; 5];
    jac[0][2] = 1.0;
    jac[1][0] = 0.5 * r.powf(-1.5);
    jac[1][3] = 1.0;
    jac[2][5] = 1.0;
    jac[2][8] = -0.5 * r.powf(-1.5);
    jac[2][0] = 0.75 * lv * r.powf(-2.5);
    jac[3][6] = 1.0;
    jac[4][9] = 1.0;
}

/// Solves the 5 x 5 system `a x = b` by Gaussian elimination with partial pivoting.
#[allow(clippy::needless_range_loop)] // rows r and c of `a` share the column index
fn solve5(mut a: [[f64; 5]; 5], mut b: [f64; 5]) -> [f64; 5] {
    for c in 0..5 {
        let p = (c..5)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..5 {
            let f = a[r][c] / a[c][c];
            for k in c..5 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 5];
    for c in (0..5).rev() {
        let s: f64 = (c + 1..5).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    x
}

/// How the Newton loop gets d x(tf) / d lam(0).
#[derive(Clone, Copy)]
enum Partials {
    /// The full 10 x 10 STM (110 equations); its costate columns are used.
    FullStm,
    /// Variational equations with respect to the 5 initial costates only (60).
    Costates,
}

/// The peers' shared Newton loop (`common.newton`): full step, halved until
/// the residual max-norm decreases (accepted anyway below 1e-3), stop at
/// max |res| < 1e-10. Returns (lam, iterations, |res|, propagations).
fn newton<M: Model + ?Sized>(
    prop: &mut Propagator<'_, M>,
    partials: Partials,
    guess: [f64; 5],
) -> ([f64; 5], usize, f64, usize) {
    let mut stm = vec![0.0; 100];
    let mut cols = vec![0.0; 50];
    let mut resjac = |lam: &[f64; 5]| -> ([f64; 5], [[f64; 5]; 5]) {
        let mut y = y0(lam);
        // dx(tf)/dlam0_j as the 10-vector `column(j)`.
        let column: &[f64] = match partials {
            Partials::FullStm => {
                prop.propagate_stm(0.0, TF, &mut y, &mut stm, &mut [])
                    .expect("propagation");
                &stm[50..]
            }
            Partials::Costates => {
                cols.fill(0.0);
                for j in 0..5 {
                    cols[j * 10 + 5 + j] = 1.0;
                }
                prop.propagate_sensitivities(0.0, TF, &mut y, &mut cols, &[], &mut [], &mut ())
                    .expect("propagation");
                &cols
            }
        };
        let (mut res, mut gx) = ([0.0; 5], [[0.0; 10]; 5]);
        residual(&y, &mut res, &mut gx);
        let mut jac = [[0.0; 5]; 5];
        for i in 0..5 {
            for j in 0..5 {
                jac[i][j] = (0..10).map(|k| gx[i][k] * column[j * 10 + k]).sum();
            }
        }
        (res, jac)
    };
    let norm = |r: &[f64; 5]| r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut z = guess;
    let (mut res, mut jac) = resjac(&z);
    let mut nres = norm(&res);
    let (mut calls, mut it) = (1, 0);
    while nres >= 1e-10 && it < 50 {
        let dz = solve5(jac, res.map(|v| -v));
        let mut a = 1.0;
        let (zn, rn, jn, nn) = loop {
            let zn: [f64; 5] = std::array::from_fn(|k| z[k] + a * dz[k]);
            let (rn, jn) = resjac(&zn);
            calls += 1;
            let nn = norm(&rn);
            if nn < nres || a < 1e-3 {
                break (zn, rn, jn, nn);
            }
            a *= 0.5;
        };
        (z, res, jac, nres) = (zn, rn, jn, nn);
        it += 1;
    }
    (z, it, nres, calls)
}

fn ensemble_costates(n: usize) -> Vec<[f64; 5]> {
    if let Ok(path) = std::env::var("COSTATE_ENSEMBLE_COSTATES") {
        let text = std::fs::read_to_string(&path).expect("COSTATE_ENSEMBLE_COSTATES");
        let rows: Vec<[f64; 5]> = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                [v[0], v[1], v[2], v[3], v[4]]
            })
            .collect();
        assert!(rows.len() >= n, "{path}: {} rows, need {n}", rows.len());
        return rows[..n].to_vec();
    }
    let mut state: u64 = 20261215;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| std::array::from_fn(|k| LAM0_REF[k] * (1.0 + 0.05 * (2.0 * next() - 1.0))))
        .collect()
}

fn main() {
    let quick = std::env::var_os("COSTATE_PEERS_QUICK").is_some();
    let budget = Duration::from_millis(if quick { 150 } else { 800 });
    // The generated type itself (not `&dyn Model`), so that the integrator is
    // compiled for it as heyoka's is for its system.
    let model = &costate_models::polar::polar_mass::PolarMass;
    let only = std::env::var("COSTATE_PEERS_ONLY").unwrap_or_default();
    let run = |section: &str| only.is_empty() || only.split(',').any(|s| s == section);
    assert_eq!(
        model.order(),
        [
            "r",
            "theta",
            "u",
            "v",
            "m",
            "lam_r",
            "lam_theta",
            "lam_u",
            "lam_v",
            "lam_m"
        ]
    );
    assert_eq!(model.param_order(), ["gm", "thrust", "mdot"]);
    if let Some(calls) = std::env::var("COSTATE_PEERS_FIXED")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        // Fixed work, for CPU-time comparisons of builds (user time depends
        // less on the machine's load than wall time): `calls` propagations
        // at rtol = atol = 1e-13, or full-STM propagations at 1e-12 with
        // COSTATE_PEERS_FIXED_STM set.
        let stm = std::env::var_os("COSTATE_PEERS_FIXED_STM").is_some();
        let tol = std::env::var("COSTATE_PEERS_FIXED_TOL")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(if stm { 1e-12 } else { 1e-13 });
        let method = match std::env::var("COSTATE_PEERS_METHOD").as_deref() {
            Ok("vern9") => Method::Vern9,
            _ => Method::Dop853,
        };
        let mut options = Options::new(tol, tol).with_method(method);
        if let Some(v) = std::env::var("COSTATE_PEERS_SAFETY")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            options.safety = v;
        }
        if let Some(reps) = std::env::var("COSTATE_PEERS_FIXED_ENS")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
        {
            // Fixed ensemble work on one thread: `reps` times the 1000
            // trajectories of section 4 (CPU time by /usr/bin/time).
            let lams = ensemble_costates(1000);
            let mut states0 = Vec::with_capacity(10_000);
            for lam in &lams {
                states0.extend_from_slice(&y0(lam));
            }
            let mut outs: Vec<Result<Outcome, IntegrationError>> = (0..1000)
                .map(|_| Err(IntegrationError::InvalidOption))
                .collect();
            let mut states = states0.clone();
            let start = Instant::now();
            for _ in 0..reps {
                states.copy_from_slice(&states0);
                Ensemble::new(1)
                    .propagate(model, &PARAMS, &options, 0.0, TF, &mut states, &mut outs)
                    .unwrap();
            }
            println!(
                "{reps} x 1000 trajectories ({method:?}, {tol:.0e}, safety {}), wall {:.3} s, max err of the first {:.1e}",
                options.safety,
                start.elapsed().as_secs_f64(),
                err_ref(&states[..10]).max(0.0)
            );
            return;
        }
        let mut prop = Propagator::new(model, &PARAMS, options).unwrap();
        let mut phi = vec![0.0; 100];
        let mut acc = 0.0;
        let mut y = y0(&LAM0_REF);
        let out = prop.propagate(0.0, TF, &mut y, &mut [], &mut ()).unwrap();
        println!(
            "{method:?} at {tol:.0e}: {} steps ({} rejected), {} evaluations, err {:.1e}",
            out.stats.accepted,
            out.stats.rejected,
            out.stats.evaluations,
            err_ref(&y)
        );
        let start = Instant::now();
        for _ in 0..calls {
            let mut y = y0(&LAM0_REF);
            if stm {
                prop.propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
                    .unwrap();
            } else {
                prop.propagate(0.0, TF, &mut y, &mut [], &mut ()).unwrap();
            }
            acc += y[0];
        }
        println!(
            "{calls} propagations, mean r(tf) {}, wall {:.3} s",
            acc / calls as f64,
            start.elapsed().as_secs_f64()
        );
        return;
    }
    println!(
        "costate on the peers' work; load average at start: {}",
        uptime()
    );
    let yref = y0(&LAM0_REF);

    // ---- 1a. state + costate propagation ------------------------------------
    if run("1a") {
        println!("\n## 1a. state+costate (10), 0 -> tf, from the reference costates\n");
        println!("| method | rtol = atol | steps (rejected) | time median (min) | err x(tf) |");
        println!("|---|---|---|---|---|");
        let mut rows_1a = Vec::new();
        // Between 1e-12 and 2e-12 in steps of 10^(1/10): the error at a
        // given tolerance is not monotone step by step (1.26e-12 can end
        // closer than 1e-12), and the row compares at equal error.
        let tols = [
            1e-8, 1e-10, 1e-11, 5e-12, 2e-12, 1.58e-12, 1.26e-12, 1e-12, 5e-13, 2e-13, 1e-13,
            5e-14, 2e-14, 1e-14, 5e-15, 2e-15, 1e-15, 5e-16, 2e-16,
        ];
        let beta: f64 = std::env::var("COSTATE_PEERS_BETA")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0);
        if beta != 0.0 {
            println!("(step-size controller with beta = {beta})\n");
        }
        // (method, safety factor of the step-size controller, predictive
        // step bound): the default controller, and Hairer's alone as the
        // baseline of the same run.
        let configs = [
            (Method::Dop853, 0.9, true),
            (Method::Dop853, 0.9, false),
            (Method::Vern9, 0.9, true),
            (Method::Vern9, 0.9, false),
            (Method::Vern9, 0.8, true),
            (Method::Vern9, 0.7, true),
            (Method::Vern9, 0.7, false),
        ];
        let label = |(method, safety, predictive): (Method, f64, bool)| {
            let controller = if predictive {
                ""
            } else {
                ", Hairer's controller alone"
            };
            format!("{method:?}, safety {safety}{controller}")
        };
        for config in configs {
            let (method, safety, predictive) = config;
            let name = label(config);
            for tol in tols {
                let mut options = Options::new(tol, tol)
                    .with_beta(beta)
                    .with_method(method)
                    .with_predictive(predictive);
                options.safety = safety;
                let mut prop = Propagator::new(model, &PARAMS, options).unwrap();
                let mut y = yref;
                match prop.propagate(0.0, TF, &mut y, &mut [], &mut ()) {
                    Ok(out) => {
                        let (med, min) = time(budget, || {
                            let mut y = yref;
                            prop.propagate(0.0, TF, &mut y, &mut [], &mut ()).unwrap()
                        });
                        let err = err_ref(&y);
                        println!(
                            "| {name} | {} | {} ({}) | {} ({}) | {err:.1e} |",
                            tol_str(tol),
                            out.stats.accepted,
                            out.stats.rejected,
                            fmt(med),
                            fmt(min)
                        );
                        rows_1a.push((config, tol, med, err));
                    }
                    Err(e) => {
                        println!("| {name} | {} | fails: {e} | | |", tol_str(tol))
                    }
                }
            }
        }
        for target in [7.1e-10, 2.4e-13, 4.4e-15] {
            // The cheapest setting that reaches the error heyoka reaches at its
            // 1e-8, 1e-12 and (with the STM) tightest settings, per method.
            for config in configs {
                match rows_1a
                    .iter()
                    .filter(|r| r.0 == config && r.3 <= target)
                    .min_by(|a, b| a.2 .0.total_cmp(&b.2 .0))
                {
                    Some((_, tol, med, err)) => println!(
                        "\nat err <= {target:.1e}, {}: rtol {}, {} (err {err:.1e})",
                        label(config),
                        tol_str(*tol),
                        fmt(*med)
                    ),
                    None => println!("\nat err <= {target:.1e}, {}: not reached", label(config)),
                }
            }
        }
    }
    // ---- 1b. full STM ---------------------------------------------------------
    if run("1b") {
        println!("\n## 1b. + full 10x10 STM (110)\n");
        let tight = 1e-15;
        let mut phi_ref = vec![0.0; 100];
        {
            let mut prop = Propagator::new(model, &PARAMS, Options::new(tight, tight))
                .unwrap()
                .with_sensitivity_control(SensitivityControl::Include {
                    rtol: tight,
                    atol: tight,
                });
            let mut y = yref;
            let out = prop
                .propagate_stm(0.0, TF, &mut y, &mut phi_ref, &mut [])
                .unwrap();
            println!(
            "STM reference: sensitivities error-controlled at rtol = atol = {tight:.0e}, {} steps, err x(tf) {:.1e}, max |Phi| {:.2}",
            out.stats.accepted,
            err_ref(&y),
            phi_ref.iter().fold(0.0f64, |a, v| a.max(v.abs()))
        );
        }
        if let Ok(path) = std::env::var("COSTATE_STM_REF") {
            // An independent reference (the peers' integrator at its tightest
            // setting), row-major d y_i(tf) / d y_j(0).
            let text = std::fs::read_to_string(&path).expect("COSTATE_STM_REF");
            let rows: Vec<f64> = text
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(rows.len(), 100, "{path}: 100 numbers");
            let other: Vec<f64> = (0..100).map(|c| rows[(c % 10) * 10 + c / 10]).collect();
            println!(
                "external STM reference read: differs from the one above by {:.1e}; used below",
                max_diff(&other, &phi_ref)
            );
            phi_ref = other;
        }
        println!("\n| control | rtol = atol | steps (rejected) | time median (min) | / state-only 1e-12 | err x(tf) | err STM |");
        println!("|---|---|---|---|---|---|---|");
        let mut base_stm = None;
        let mut rows_1b = Vec::new();
        let stm_cases: Vec<(&str, f64, SensitivityControl)> = {
            let mut v = Vec::new();
            for tol in [1e-12, 1e-8, 1e-13, 1e-14] {
                v.push(("state only", tol, SensitivityControl::StateOnly));
            }
            for tol in [1e-12, 1e-8, 1e-13, 1e-14] {
                for factor in [1000.0, 100.0, 10.0] {
                    v.push((
                        if factor == 1000.0 {
                            "scaled x1000"
                        } else if factor == 100.0 {
                            "scaled x100 (default)"
                        } else {
                            "scaled x10"
                        },
                        tol,
                        SensitivityControl::Scaled { factor },
                    ));
                }
            }
            for tol in [1e-8, 1e-10, 1e-11, 1e-12, 1e-13, 5e-14, 1e-14] {
                v.push((
                    "included",
                    tol,
                    SensitivityControl::Include {
                        rtol: tol,
                        atol: tol,
                    },
                ));
            }
            v
        };
        for (label, tol, control) in stm_cases {
            let mut prop = Propagator::new(model, &PARAMS, Options::new(tol, tol))
                .unwrap()
                .with_sensitivity_control(control);
            let mut phi = vec![0.0; 100];
            let mut y = yref;
            let out = prop
                .propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
                .unwrap();
            let (med, min) = time(budget, || {
                let mut y = yref;
                prop.propagate_stm(0.0, TF, &mut y, &mut phi, &mut [])
                    .unwrap()
            });
            let b = *base_stm.get_or_insert(med);
            let e_stm = max_diff(&phi, &phi_ref);
            println!(
                "| {label} | {tol:.0e} | {} ({}) | {} ({}) | {:.2} | {:.1e} | {:.1e} |",
                out.stats.accepted,
                out.stats.rejected,
                fmt(med),
                fmt(min),
                med.as_secs_f64() / b.as_secs_f64(),
                err_ref(&y),
                e_stm
            );
            rows_1b.push((label, tol, med, e_stm));
        }
    }
    // ---- 1c. Newton ---------------------------------------------------------
    if run("1c") {
        println!("\n## 1c. the peers' Newton loop from {GUESS:?}\n");
        println!("| partials | rtol = atol | iterations | propagations | |res| | err lam0 | time median (min) |");
        println!("|---|---|---|---|---|---|---|");
        for tol in [1e-12, 1e-8] {
            for (label, partials) in [
                ("full STM (110)", Partials::FullStm),
                ("5 costate columns (60)", Partials::Costates),
            ] {
                let mut prop = Propagator::new(model, &PARAMS, Options::new(tol, tol)).unwrap();
                let (z, it, nres, calls) = newton(&mut prop, partials, GUESS);
                let (med, min) = time(budget, || newton(&mut prop, partials, GUESS));
                println!(
                    "| {label} | {tol:.0e} | {it} | {calls} | {nres:.1e} | {:.1e} | {} ({}) |",
                    max_diff(&z, &LAM0_REF),
                    fmt(med),
                    fmt(min)
                );
            }
        }
    }
    // ---- 2. evaluation cost ---------------------------------------------------
    if run("2") {
        println!("\n## 2. evaluation cost per call (input perturbed every call)\n");
        println!("| model | what | ns median (min) | / rhs |");
        println!("|---|---|---|---|");
        let mr_point = [1.2, 0.7, 0.1, 0.9, 0.85, 1.5, 0.0, -0.4, 1.8, -0.3];
        let cart_point = [
            1.0, 0.1, 0.05, -0.05, 1.0, 0.02, 1.0, 0.3, -0.2, 0.1, 0.5, 0.4, -0.1, 0.2,
        ];
        let launch_point = [
            1.0, 0.1, 0.05, -0.05, 1.0, 0.02, 0.3, -0.2, 0.1, 0.5, 0.4, -0.1,
        ];
        for (name, point, params) in [
            ("polar_mass", &mr_point[..], &PARAMS[..]),
            ("cartesian_mass", &cart_point[..], &[1.0, 0.01, 1.0][..]),
            ("launch_singular_free", &launch_point[..], &[1.0, 0.01][..]),
        ] {
            let Some(m) = costate_models::registry::find(name) else {
                println!("| {name} | not registered | | |");
                continue;
            };
            let dim = m.dim();
            let mut y = point.to_vec();
            let mut dy = vec![0.0; dim];
            let mut jac = vec![0.0; dim * dim];
            let mut flip = 1e-12;
            let (rhs_med, rhs_min) = time(budget, || {
                y[0] += flip;
                flip = -flip;
                m.rhs(0.0, black_box(&y), params, &mut dy);
                dy[dim - 1]
            });
            let (rj_med, rj_min) = time(budget, || {
                y[0] += flip;
                flip = -flip;
                m.rhs_and_jacobian(0.0, black_box(&y), params, &mut dy, &mut jac);
                jac[dim * dim - 1]
            });
            let nnz = m.jacobian_nnz();
            let mut values = vec![0.0; nnz];
            let (sp_med, sp_min) = time(budget, || {
                y[0] += flip;
                flip = -flip;
                m.rhs_and_jacobian_sparse(0.0, black_box(&y), params, &mut dy, &mut values);
                values[nnz - 1]
            });
            // Four points per call (lanes), time per point.
            use costate_runtime::lanes::F64x4;
            let mut y4: Vec<F64x4> = point
                .iter()
                .map(|&v| F64x4([v, v * (1.0 + 1e-3), v * (1.0 - 1e-3), v * (1.0 + 2e-3)]))
                .collect();
            let mut dy4 = vec![F64x4::default(); dim];
            let mut values4 = vec![F64x4::default(); nnz];
            let (x4_med, x4_min) = time(budget, || {
                y4[0].0[0] += flip;
                flip = -flip;
                m.rhs_and_jacobian_sparse_x4(0.0, black_box(&y4), params, &mut dy4, &mut values4);
                values4[nnz - 1].0[3]
            });
            let (x4_med, x4_min) = (Secs(x4_med.0 / 4.0), Secs(x4_min.0 / 4.0));
            let r = |d: Secs| d.as_secs_f64() / rhs_med.as_secs_f64();
            println!(
                "| {name} | rhs | {:.1} ({:.1}) | 1.00 |",
                rhs_med.as_secs_f64() * 1e9,
                rhs_min.as_secs_f64() * 1e9
            );
            println!(
                "| {name} | rhs + dense Jacobian | {:.1} ({:.1}) | {:.2} |",
                rj_med.as_secs_f64() * 1e9,
                rj_min.as_secs_f64() * 1e9,
                r(rj_med)
            );
            println!(
                "| {name} | rhs + sparse Jacobian ({nnz} of {} entries) | {:.1} ({:.1}) | {:.2} |",
                dim * dim,
                sp_med.as_secs_f64() * 1e9,
                sp_min.as_secs_f64() * 1e9,
                r(sp_med)
            );
            println!(
                "| {name} | rhs + sparse Jacobian, 4 points per call (lanes), per point | {:.1} ({:.1}) | {:.2} |",
                x4_med.as_secs_f64() * 1e9,
                x4_min.as_secs_f64() * 1e9,
                r(x4_med)
            );
        }
    }
    // ---- 4. ensembles ---------------------------------------------------------
    if run("4") {
        let n = 1000;
        let lams = ensemble_costates(n);
        println!(
            "\n## 4. ensemble of {n} max-radius trajectories (costates x (1 + U(-0.05, 0.05))), load {}\n",
            uptime()
        );
        println!("| what | rtol = atol | threads | trajectories/s median (min time for all) | / 1 thread | err central x(tf) | max diff vs sequential |");
        println!("|---|---|---|---|---|---|---|");
        let threads_avail = std::thread::available_parallelism().map_or(1, |n| n.get());
        let run_only_lanes = std::env::var_os("COSTATE_PEERS_LANES_ONLY").is_some();
        let mut states0 = Vec::with_capacity(n * 10);
        for lam in &lams {
            states0.extend_from_slice(&y0(lam));
        }
        let include = |tol: f64| SensitivityControl::Include {
            rtol: tol,
            atol: tol,
        };
        // (label, tolerance, STM control or None for the 10 equations
        // alone, method, controller safety factor)
        let dop = Method::Dop853;
        let cases: [(&str, f64, Option<SensitivityControl>, Method, f64); 10] = [
            ("state+costate (10)", 1e-13, None, dop, 0.9),
            ("state+costate (10)", 1e-12, None, dop, 0.9),
            ("state+costate (10)", 1e-10, None, dop, 0.9),
            (
                "state+costate (10), Vern9 x4 lanes",
                1e-12,
                None,
                Method::Vern9,
                0.7,
            ),
            (
                "state+costate (10), Vern9 x4 lanes",
                5e-13,
                None,
                Method::Vern9,
                0.9,
            ),
            (
                "state+costate (10), Vern9 x4 lanes",
                1e-10,
                None,
                Method::Vern9,
                0.7,
            ),
            (
                "+ full STM (110), default control",
                1e-12,
                Some(SensitivityControl::default()),
                dop,
                0.9,
            ),
            (
                "+ full STM (110), included",
                5e-14,
                Some(include(5e-14)),
                dop,
                0.9,
            ),
            (
                "+ full STM (110), default control",
                1e-8,
                Some(SensitivityControl::default()),
                dop,
                0.9,
            ),
            (
                "+ full STM (110), included",
                1e-10,
                Some(include(1e-10)),
                dop,
                0.9,
            ),
        ];
        for (label, tol, control, method, safety) in cases {
            let mut options = Options::new(tol, tol).with_method(method);
            options.safety = safety;
            if run_only_lanes && method != Method::Vern9 {
                continue;
            }
            let mut outs: Vec<Result<Outcome, IntegrationError>> = (0..n)
                .map(|_| Err(IntegrationError::InvalidOption))
                .collect();
            let mut stms = vec![0.0; n * 100];
            let mut go =
                |ens: Ensemble,
                 states: &mut [f64],
                 outs: &mut [Result<Outcome, IntegrationError>]| match control {
                    None => ens
                        .propagate(model, &PARAMS, &options, 0.0, TF, states, outs)
                        .unwrap(),
                    Some(c) => ens
                        .propagate_stm(
                            model,
                            &PARAMS,
                            &options,
                            c,
                            0.0,
                            TF,
                            states,
                            &mut stms[..outs.len() * 100],
                            outs,
                        )
                        .unwrap(),
                };
            // The central trajectory (same code path) and the sequential results.
            let mut central = yref;
            go(Ensemble::new(1), &mut central, &mut outs[..1]);
            let mut seq = states0.clone();
            go(Ensemble::new(1), &mut seq, &mut outs);
            assert!(outs.iter().all(|o| o.is_ok()));
            if control.is_none() {
                // Sequential here means one scalar propagator, trajectory
                // after trajectory (for Vern9, not the lanes).
                let mut prop = Propagator::new(model, &PARAMS, options.clone()).unwrap();
                seq.copy_from_slice(&states0);
                for y in seq.chunks_exact_mut(10) {
                    prop.propagate(0.0, TF, y, &mut [], &mut ()).unwrap();
                }
            }
            let mut base = None;
            for threads in [1, threads_avail] {
                let mut states = states0.clone();
                let (med, min) = time(budget.max(Duration::from_millis(300)), || {
                    states.copy_from_slice(&states0);
                    go(Ensemble::new(threads), &mut states, &mut outs);
                });
                let b = *base.get_or_insert(med);
                println!(
                    "| {label} | {tol:.0e} | {threads} | {:.0} ({}) | {:.2} | {:.1e} | {:.1e} |",
                    n as f64 / med.as_secs_f64(),
                    fmt(min),
                    b.as_secs_f64() / med.as_secs_f64(),
                    err_ref(&central),
                    max_diff(&states, &seq)
                );
            }
        }
    }
    println!("\nload average at end: {}", uptime());
}
