//! Parameter sweeps: `costate sweep` solves every point of a grid of mission
//! settings, continuing solutions along lines, in parallel, resumably, and in
//! shards; `costate merge` joins the shards. The design is in `docs/sweeps.md`.
//!
//! Files by concern: [`grid`] (axes, points, lines), [`shard`] (which lines a
//! process solves), [`descriptor`] (`DIR/sweep.json`, the sweep's identity),
//! [`results`] (`DIR/results.jsonl`: append, validate, resume, sorted
//! rewrite), [`solver`] (the one place that talks to the mission layer),
//! [`progress`] (the bar), [`merge`], [`plot`] (figures against settings).

pub mod descriptor;
pub mod grid;
pub mod merge;
pub mod plot;
pub mod progress;
pub mod results;
pub mod shard;
pub mod solver;

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use descriptor::{Descriptor, LOCK_FILE, RESULTS_FILE};
use grid::{Axis, Grid};
use progress::Progress;
use results::{Appender, Record};
use shard::Shard;

/// Most worker threads a sweep starts.
pub const MAX_JOBS: usize = 1024;

/// Why a sweep stopped: bad input (nothing was solved; exit 2) or a failure
/// while running (exit 1; rerunning the command resumes).
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    Input(String),
    Run(String),
}

/// What `costate sweep` was asked to do.
#[derive(Debug, Clone)]
pub struct Options {
    pub mission: String,
    pub axes: Vec<Axis>,
    pub out: PathBuf,
    pub jobs: usize,
    pub shard: Option<Shard>,
    /// Draw the progress bar.
    pub progress: bool,
}

/// What a finished sweep did.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Points of this shard (all points without `--shard`).
    pub points: usize,
    /// Of which already done when the run started.
    pub resumed: usize,
    /// Unconverged points in the results.
    pub failed: usize,
    /// Bytes of a partial last line that were cut off.
    pub cut: usize,
    pub results: PathBuf,
}

/// Takes the directory's lock, so that two processes never append to one
/// results file. The kernel drops it when the process dies, even by `kill -9`,
/// so it never goes stale.
pub fn lock(dir: &Path) -> Result<File, String> {
    let path = dir.join(LOCK_FILE);
    let f = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(std::fs::TryLockError::WouldBlock) => Err(format!(
            "{} is in use by another costate sweep or merge",
            dir.display()
        )),
        Err(std::fs::TryLockError::Error(e)) => Err(format!("cannot lock {}: {e}", path.display())),
    }
}

/// Creates `dir` if needed and checks that it can hold this sweep: a
/// directory with no descriptor and no results, or one with the same
/// descriptor (a resume).
fn prepare(dir: &Path, wanted: &Descriptor) -> Result<File, String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create --out {}: {e}", dir.display()))?;
    let lock = lock(dir)?;
    remove_stale_temporaries(dir);
    match Descriptor::read(dir)? {
        Some(d) if d == *wanted => {}
        Some(d) => {
            return Err(format!(
                "{} holds a different sweep ({}); use another --out, or the same command as before to resume",
                dir.display(),
                wanted.difference(&d)
            ))
        }
        None => {
            if dir.join(RESULTS_FILE).exists() {
                return Err(format!(
                    "{} has a {RESULTS_FILE} but no {}: not a directory made by costate sweep",
                    dir.display(),
                    descriptor::DESCRIPTOR_FILE
                ));
            }
            wanted.write(dir)?;
        }
    }
    Ok(lock)
}

/// Deletes temporary files of atomic writes that a killed process left
/// behind (they are never read: the rename had not happened). Only called
/// with the directory's lock held, so no live writer owns them.
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        let ours = [RESULTS_FILE, descriptor::DESCRIPTOR_FILE]
            .iter()
            .any(|f| name.starts_with(&format!(".{f}.tmp")));
        if ours {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Runs (or resumes) a sweep.
pub fn run(opts: &Options) -> Result<Summary, Error> {
    if opts.jobs == 0 {
        return Err(Error::Input("--jobs must be at least 1".into()));
    }
    let grid = Grid::new(opts.axes.clone()).map_err(Error::Input)?;
    solver::check(&opts.mission, &grid).map_err(Error::Input)?;
    let wanted = Descriptor::new(&opts.mission, &grid, opts.shard);
    let _lock = prepare(&opts.out, &wanted).map_err(Error::Input)?;
    let path = opts.out.join(RESULTS_FILE);

    let loaded = results::load(&path, &opts.mission, &grid, opts.shard).map_err(Error::Input)?;
    if loaded.partial_tail > 0 {
        results::truncate(&path, loaded.complete_len).map_err(Error::Run)?;
        // Said even with --quiet: the file was changed.
        eprintln!(
            "costate: cut a partial last line ({} bytes) from {}; its point is solved again",
            loaded.partial_tail,
            path.display()
        );
    }
    let done = loaded.records;
    let lines: Vec<usize> = (0..grid.lines())
        .filter(|l| opts.shard.is_none_or(|s| s.owns(*l)))
        .collect();
    let points = lines.len() * grid.line_len();
    let resumed = done.len();
    let failed_before = done.values().filter(|r| !r.converged).count();

    if resumed < points {
        let appender = Appender::open(&path).map_err(Error::Run)?;
        let todo: Vec<usize> = lines
            .iter()
            .copied()
            .filter(|&l| grid.line(l).iter().any(|p| !done.contains_key(p)))
            .collect();
        // More threads than lines would idle; the cap keeps a typo such as
        // `--jobs 100000` from exhausting the process's threads.
        let jobs = opts.jobs.min(todo.len()).clamp(1, MAX_JOBS);
        if opts.progress {
            eprintln!(
                "costate sweep {}: {points} points in {} lines{}, {resumed} already done, {jobs} jobs; results in {}",
                opts.mission,
                lines.len(),
                opts.shard.map_or(String::new(), |s| format!(" (shard {s})")),
                path.display()
            );
        }
        let progress = Mutex::new(Progress::new(points, resumed, failed_before));
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let first_error: Mutex<Option<String>> = Mutex::new(None);
        let running = AtomicUsize::new(jobs);
        std::thread::scope(|scope| {
            for _ in 0..jobs {
                scope.spawn(|| {
                    // Counts this worker out however it ends (a panic
                    // included), so that the progress ticker below stops.
                    struct Out<'a>(&'a AtomicUsize);
                    impl Drop for Out<'_> {
                        fn drop(&mut self) {
                            self.0.fetch_sub(1, Ordering::Relaxed);
                        }
                    }
                    let _out = Out(&running);
                    while !stop.load(Ordering::Relaxed) {
                        let Some(&l) = todo.get(next.fetch_add(1, Ordering::Relaxed)) else {
                            break;
                        };
                        let r = solve_line(&opts.mission, &grid, l, &done, &appender, &stop, |c| {
                            if opts.progress {
                                progress.lock().unwrap_or_else(|p| p.into_inner()).tick(c);
                            }
                        });
                        if let Err(e) = r {
                            stop.store(true, Ordering::Relaxed);
                            first_error
                                .lock()
                                .unwrap_or_else(|p| p.into_inner())
                                .get_or_insert(e);
                        }
                    }
                });
            }
            if opts.progress {
                scope.spawn(|| {
                    while running.load(Ordering::Relaxed) > 0 {
                        std::thread::sleep(std::time::Duration::from_millis(50));
                        progress.lock().unwrap_or_else(|p| p.into_inner()).refresh();
                    }
                });
            }
        });
        if opts.progress {
            progress.lock().unwrap_or_else(|p| p.into_inner()).finish();
        }
        if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(Error::Run(e));
        }
    }

    // Every point of the shard is on disk: rewrite the file sorted by point
    // (atomically), so the bytes do not depend on thread timing or restarts.
    let all = results::load(&path, &opts.mission, &grid, opts.shard).map_err(Error::Run)?;
    if all.records.len() != points {
        return Err(Error::Run(format!(
            "{} has {} of {points} points after the sweep",
            path.display(),
            all.records.len()
        )));
    }
    results::atomic_write(&path, results::sorted_text(&all.records).as_bytes())
        .map_err(Error::Run)?;
    Ok(Summary {
        points,
        resumed,
        failed: all.records.values().filter(|r| !r.converged).count(),
        cut: loaded.partial_tail,
        results: path,
    })
}

/// Solves the points of line `l` not yet in `done`, in continuation order,
/// each warm-started from the last converged point before it on the line
/// (solved now or read from the results file: the same unknowns either way,
/// since both come from parsing the written line).
fn solve_line(
    mission: &str,
    grid: &Grid,
    l: usize,
    done: &BTreeMap<usize, Record>,
    appender: &Appender,
    stop: &AtomicBool,
    mut tick: impl FnMut(bool),
) -> Result<(), String> {
    let mut warm: Option<Vec<(String, f64)>> = None;
    for p in grid.line(l) {
        if let Some(r) = done.get(&p) {
            if r.warm.is_some() {
                warm.clone_from(&r.warm);
            }
            continue;
        }
        if stop.load(Ordering::Relaxed) {
            return Ok(());
        }
        let settings = grid.settings(p);
        let solve = solver::solve(mission, &settings, warm.as_deref());
        let text = results::line(solve, &settings);
        let r = results::parse(&text, mission, grid)
            .map_err(|e| format!("internal: a result line does not read back: {e}"))?;
        appender.append(&text)?;
        tick(r.converged);
        if r.warm.is_some() {
            warm = r.warm;
        }
    }
    Ok(())
}
