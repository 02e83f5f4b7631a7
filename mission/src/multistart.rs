//! Multi-start: one mission solved by Newton from many perturbed guesses, in
//! parallel, with the distinct solutions it finds.
//!
//! Newton's basin around a solution is finite (max-radius: every costate
//! guess within +-20 % of the solution converges, 61 % within +-100 %), and an
//! indirect problem can have several extremals (a local maximum beside the
//! global one, a transfer with one more revolution). A multi-start answers
//! both questions at once: how often the declared guess's neighbourhood
//! converges, and to what.
//!
//! Start 0 is the declared guess itself; start `i > 0` multiplies each declared
//! unknown's guess by `1 + spread * U(-1, 1)` (an unknown whose guess is 0 gets
//! `spread * scale * U(-1, 1)`, `scale` its declared magnitude), clamped to the
//! unknown's `min`/`max`, from a splitmix64 stream seeded by `seed`, so a run
//! is reproducible and independent of the number of threads. The multipliers
//! `nu` start by least squares from each start's first shot, as in a single
//! solve. Every start gets the single solve's globalization (a retry with the
//! scaled step capped at 1) but no continuation: a multi-start explores
//! guesses, a continuation follows settings.
//!
//! Threads take starts from a shared counter; each builds its own plan once
//! (the plan's tapes keep scratch space), so the starts share nothing mutable.
//! Two converged starts are the same solution when their declared unknowns
//! agree to `1e-6 (1 + |z|)` each; the distinct solutions are ranked by the
//! objective (`maximize` larger first, `minimize` smaller first).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::solve::{Solution, SolveOptions};
use crate::{Errors, Mission, Outcome};

/// How many starts, how far from the declared guess, and on how many threads.
#[derive(Debug, Clone, Copy)]
pub struct StartsOptions {
    pub starts: usize,
    /// Relative half-width of the perturbation.
    pub spread: f64,
    pub seed: u64,
    /// Threads (at least 1).
    pub jobs: usize,
}

/// One start: its guess (declared unknowns) and where Newton went from it.
#[derive(Debug, Clone)]
pub struct Start {
    pub guess: Vec<f64>,
    pub converged: bool,
    pub iterations: usize,
    pub residual_norm: f64,
    /// Index into [`MultiStart::solutions`] when converged.
    pub solution: Option<usize>,
    z: Vec<f64>,
    report: String,
}

/// A solution found by at least one start, with its figures.
#[derive(Debug, Clone)]
pub struct Distinct {
    /// Starts that converged to it.
    pub count: usize,
    /// The first start that found it.
    pub first: usize,
    /// The objective's value `Phi` (NaN when the mission declares none that
    /// can be evaluated).
    pub objective: f64,
    pub solution: Solution,
}

/// Every start and the distinct solutions, best first.
#[derive(Debug, Clone)]
pub struct MultiStart {
    pub starts: Vec<Start>,
    pub solutions: Vec<Distinct>,
}

impl MultiStart {
    pub fn converged(&self) -> usize {
        self.starts.iter().filter(|s| s.converged).count()
    }

    /// `{"starts", "converged", "spread", "seed", "solutions": [{"count",
    /// "first_start", "objective", "unknowns", "figures"}...], "per_start":
    /// [{"converged", "iterations", "residual_norm", "solution"}...]}`
    /// (`solution` the index into `solutions`, or null).
    pub fn to_json(&self, o: &StartsOptions) -> serde_json::Value {
        let num = |x: f64| {
            serde_json::Number::from_f64(x)
                .map(serde_json::Value::Number)
                .unwrap_or(serde_json::Value::Null)
        };
        let named = |v: &[(String, f64)]| {
            serde_json::Value::Object(v.iter().map(|(k, x)| (k.clone(), num(*x))).collect())
        };
        serde_json::json!({
            "starts": self.starts.len(),
            "converged": self.converged(),
            "spread": num(o.spread),
            "seed": o.seed,
            "solutions": self.solutions.iter().map(|d| serde_json::json!({
                "count": d.count,
                "first_start": d.first,
                "objective": num(d.objective),
                "unknowns": named(&d.solution.outcome.unknowns),
                "figures": named(&d.solution.outcome.figures),
            })).collect::<Vec<_>>(),
            "per_start": self.starts.iter().map(|s| serde_json::json!({
                "converged": s.converged,
                "iterations": s.iterations,
                "residual_norm": num(s.residual_norm),
                "solution": s.solution,
            })).collect::<Vec<_>>(),
        })
    }
}

/// The splitmix64 generator: tiny, seedable, and the same stream on every
/// platform (the reproducibility of a multi-start depends on it).
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Uniform on [0, 1).
    pub fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Checks the options a user gives.
pub fn validate(o: &StartsOptions) -> Result<(), String> {
    if o.starts == 0 || o.starts > 1_000_000 {
        return Err(format!(
            "--starts {}: must be between 1 and 1000000",
            o.starts
        ));
    }
    if !(o.spread.is_finite() && o.spread >= 0.0) {
        return Err(format!(
            "--spread {}: must be a finite number >= 0",
            o.spread
        ));
    }
    if o.jobs == 0 {
        return Err("--jobs 0: at least one thread".into());
    }
    Ok(())
}

impl Mission {
    /// The guesses of the declared unknowns for `o.starts` starts (start 0 is
    /// the declared guess).
    pub fn start_guesses(&self, o: &StartsOptions) -> Result<Vec<Vec<f64>>, Errors> {
        let plan = self.plan()?;
        let mut rng = SplitMix(o.seed);
        let spec = &self.spec.unknown;
        Ok((0..o.starts)
            .map(|i| {
                plan.guess
                    .iter()
                    .zip(spec)
                    .map(|(&g, u)| {
                        // Draw for every unknown of every start, so that start
                        // i's guess does not depend on the others' clamping.
                        let w = o.spread * (2.0 * rng.next_unit() - 1.0);
                        if i == 0 {
                            return g;
                        }
                        let v = if g == 0.0 { w * u.scale } else { g * (1.0 + w) };
                        v.clamp(
                            u.min.unwrap_or(f64::NEG_INFINITY),
                            u.max.unwrap_or(f64::INFINITY),
                        )
                    })
                    .collect()
            })
            .collect())
    }

    /// Solves from every start on `o.jobs` threads (see the module doc).
    ///
    /// A resolved mission keeps the parser's spans, which may not cross
    /// threads, so each thread loads its own copy with `load` (the same
    /// declaration: the shipped mission by name, or the file's text) and
    /// applies this mission's settings to it. `Err` for a mission that cannot
    /// be built with these settings.
    pub fn solve_starts<F>(
        &self,
        load: F,
        o: &StartsOptions,
        opts: &SolveOptions,
    ) -> Result<MultiStart, String>
    where
        F: Fn() -> Result<Mission, String> + Sync,
    {
        let guesses = self.start_guesses(o).map_err(|e| e.to_string())?;
        let settings: Vec<(String, f64)> = self
            .settings
            .0
            .iter()
            .map(|s| (s.name.clone(), s.value))
            .collect();
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<Start>>> = Mutex::new(vec![None; guesses.len()]);
        let failed: Mutex<Option<String>> = Mutex::new(None);
        let jobs = o.jobs.min(guesses.len()).max(1);
        std::thread::scope(|scope| {
            for _ in 0..jobs {
                scope.spawn(|| {
                    let built = load().and_then(|mut m| {
                        m.set(&settings)?;
                        let plan = m.plan().map_err(|e| e.to_string())?;
                        Ok((m, plan))
                    });
                    let (mission, plan) = match built {
                        Ok(p) => p,
                        Err(e) => {
                            *failed.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                            return;
                        }
                    };
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(g) = guesses.get(i) else { break };
                        let mut z = vec![0.0; plan.unknowns.len()];
                        z[..plan.n_declared].copy_from_slice(g);
                        plan.start_multipliers(&mut z);
                        let (out, zf) = mission.solve_globalized(&plan, Some(&z), opts);
                        let start = Start {
                            guess: g.clone(),
                            converged: out.converged,
                            iterations: out.iterations,
                            residual_norm: out.residual_norm,
                            solution: None,
                            z: zf,
                            report: out.report,
                        };
                        results.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(start);
                    }
                });
            }
        });
        if let Some(e) = failed.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(e);
        }
        let mut starts: Vec<Start> = results
            .into_inner()
            .unwrap_or_else(|p| p.into_inner())
            .into_iter()
            .flatten()
            .collect();
        let plan = self.plan().map_err(|e| e.to_string())?;
        let n = plan.n_declared;
        let same = |a: &[f64], b: &[f64]| {
            a[..n]
                .iter()
                .zip(&b[..n])
                .all(|(x, y)| (x - y).abs() <= 1e-6 * (1.0 + x.abs().max(y.abs())))
        };
        let mut reps: Vec<(usize, usize)> = Vec::new(); // (first start, count)
        for i in 0..starts.len() {
            if !starts[i].converged {
                continue;
            }
            let found = reps
                .iter()
                .position(|&(f, _)| same(&starts[f].z, &starts[i].z));
            let k = match found {
                Some(k) => {
                    reps[k].1 += 1;
                    k
                }
                None => {
                    reps.push((i, 1));
                    reps.len() - 1
                }
            };
            starts[i].solution = Some(k);
        }
        let mut solutions: Vec<Distinct> = reps
            .iter()
            .map(|&(first, count)| {
                let z = starts[first].z.clone();
                let mut outcome = Outcome {
                    mission: self.name().to_string(),
                    converged: true,
                    iterations: starts[first].iterations,
                    residual_norm: starts[first].residual_norm,
                    unknowns: pairs(&plan, &z, 0..n),
                    multipliers: pairs(&plan, &z, n..z.len()),
                    figures: Vec::new(),
                    error: None,
                    report: starts[first].report.clone(),
                    continuation: None,
                };
                let objective = self.objective_value(&plan, &z);
                let table = self.figures(&plan, &z, &mut outcome, opts.table);
                Distinct {
                    count,
                    first,
                    objective,
                    solution: Solution { outcome, table, z },
                }
            })
            .collect();
        // Best first; NaN objectives last, ties by how often they were found.
        let sign = plan.objective.as_ref().map_or(1.0, |p| p.sign);
        let mut order: Vec<usize> = (0..solutions.len()).collect();
        order.sort_by(|&a, &b| {
            let (x, y) = (sign * solutions[a].objective, sign * solutions[b].objective);
            match (x.is_nan(), y.is_nan()) {
                (false, false) => y.total_cmp(&x),
                (a_nan, b_nan) => a_nan.cmp(&b_nan),
            }
            .then(solutions[b].count.cmp(&solutions[a].count))
        });
        let mut rank = vec![0; order.len()];
        for (r, &k) in order.iter().enumerate() {
            rank[k] = r;
        }
        for s in &mut starts {
            s.solution = s.solution.map(|k| rank[k]);
        }
        let mut sorted: Vec<Option<Distinct>> = solutions.drain(..).map(Some).collect();
        let solutions = order.iter().filter_map(|&k| sorted[k].take()).collect();
        Ok(MultiStart { starts, solutions })
    }
}

fn pairs(plan: &crate::Plan, z: &[f64], r: std::ops::Range<usize>) -> Vec<(String, f64)> {
    r.map(|j| (plan.unknowns[j].name.clone(), z[j])).collect()
}
