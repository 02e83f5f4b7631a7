//! TN D-5117's sample missions: one Newton solve with integrated partials
//! (TN D-5117 appendix B, the variational equations carried through every
//! junction) against the same Newton iteration with central finite-difference
//! partials of whole trajectories, from the same appendix-C guesses (the
//! mission files' declared guesses). TN D-5117 reports that finite-difference
//! partials made its 8x8 iteration "very difficult" to converge.
//!
//! `cargo bench -p costate-models --bench launch`

use std::time::Duration;

use costate_models::missions;
use costate_runtime::shooting::PartialsMode;

#[path = "support/best_time.rs"]
mod best_time;

/// Best per-call time of `f` (batches of 50 ms, 3 to 50 of them).
fn time<T>(budget: Duration, f: impl FnMut() -> T) -> Duration {
    best_time::best_time(budget, Duration::from_millis(50), (3, 50), f)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    println!("TN D-5117 missions: Newton with integrated partials vs central differences, same guesses\n");
    println!("| mission | partials | converged | iterations | residual norm | time (ms) | time / integrated |");
    println!("|---|---|---|---|---|---|---|");
    for name in ["sun-synchronous", "interplanetary"] {
        let base = missions::load(name).expect("shipped mission");
        let mut rows = Vec::new();
        let modes: [(&str, PartialsMode); 4] = [
            ("integrated", PartialsMode::Integrated),
            (
                "differences 1e-4",
                PartialsMode::CentralDifference {
                    relative_step: 1e-4,
                },
            ),
            (
                "differences 1e-6",
                PartialsMode::CentralDifference {
                    relative_step: 1e-6,
                },
            ),
            (
                "differences 1e-8",
                PartialsMode::CentralDifference {
                    relative_step: 1e-8,
                },
            ),
        ];
        let mut t_int = f64::NAN;
        for (label, mode) in modes {
            let mut m = base.clone();
            m.set_partials(mode);
            // One solve of the layer (no payload_unlimited twin calibration).
            let solve = || m.mission.solve(&m.options).expect("builds");
            let s = solve();
            let o = &s.outcome;
            let t = ms(time(Duration::from_secs(2), solve));
            if label == "integrated" {
                t_int = t;
            }
            rows.push(format!(
                "| {name} | {label} | {} | {} | {:.1e} | {t:.1} | {:.2} |",
                o.converged,
                o.iterations,
                o.residual_norm,
                t / t_int
            ));
        }
        for r in rows {
            println!("{r}");
        }
        // Where the time of one solve goes: building the plan (parse, derive the
        // conditions, compile the tapes; `Mission::solve` builds it twice, for the
        // iteration and for the figures), and the solve without the trajectory table.
        let t_plan = ms(time(Duration::from_secs(1), || {
            base.mission.plan().expect("builds")
        }));
        let mut no_table = base.clone();
        no_table.options.table = false;
        let t_nt = ms(time(Duration::from_secs(2), || {
            no_table.mission.solve(&no_table.options).expect("builds")
        }));
        println!(
            "| {name} | of which: one plan build | | | | {t_plan:.1} | {:.2} |",
            t_plan / t_int
        );
        println!(
            "| {name} | integrated, without the table | | | | {t_nt:.1} | {:.2} |",
            t_nt / t_int
        );
        // The whole `costate solve NAME` (adds the twin's payload_unlimited secant).
        let m = base.clone();
        let t = ms(time(Duration::from_secs(2), || {
            m.solve_full().expect("builds")
        }));
        println!(
            "| {name} | integrated, with the unlimited twin | | | | {t:.1} | {:.2} |",
            t / t_int
        );
    }
}
