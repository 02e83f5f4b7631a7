//! `costate merge DIR... --out DIR`: joins the results of shards (or of any
//! directories of one sweep) into one sorted results file.
//!
//! Every input must have a descriptor of the same sweep (mission and grid;
//! the shard may differ) and only valid lines of its own shard; anything else
//! is refused before `--out` is touched. A point found in several inputs must
//! have the same line in each. A partial last line (a shard killed while
//! writing) is not a result and is left out. The output directory gets an
//! unsharded descriptor, so it is itself a sweep directory: if shards were
//! missing, running the unsharded `costate sweep` command into it solves just
//! the missing points.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::descriptor::{Descriptor, RESULTS_FILE};
use super::results::{self, Record};

/// What a merge did.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub points: usize,
    pub total: usize,
    pub inputs: usize,
    /// Partial last lines left out, by input directory.
    pub partial: Vec<PathBuf>,
    pub results: PathBuf,
}

fn read_input(dir: &Path) -> Result<(Descriptor, results::Loaded), String> {
    if !dir.is_dir() {
        return Err(format!("{} is not a directory", dir.display()));
    }
    let d = Descriptor::read(dir)?.ok_or_else(|| {
        format!(
            "{} has no {}: not a directory made by costate sweep",
            dir.display(),
            super::descriptor::DESCRIPTOR_FILE
        )
    })?;
    let grid = d.grid()?;
    let loaded = results::load(&dir.join(RESULTS_FILE), &d.mission, &grid, d.shard)?;
    Ok((d, loaded))
}

/// Merges `inputs` into `out` (which may already hold results of the same
/// sweep; they are kept).
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<Summary, String> {
    if inputs.is_empty() {
        return Err("merge needs at least one input directory".into());
    }
    let mut first: Option<(PathBuf, Descriptor)> = None;
    let mut records: BTreeMap<usize, (Record, PathBuf)> = BTreeMap::new();
    let mut partial = Vec::new();
    let mut add = |dir: &Path, d: Descriptor, loaded: results::Loaded| -> Result<(), String> {
        match &first {
            None => first = Some((dir.to_path_buf(), d)),
            Some((fdir, fd)) if !fd.same_sweep(&d) => {
                return Err(format!(
                    "{} and {} are shards of different sweeps ({}); refusing to merge",
                    fdir.display(),
                    dir.display(),
                    fd.difference(&d)
                ))
            }
            Some(_) => {}
        }
        if loaded.partial_tail > 0 {
            partial.push(dir.to_path_buf());
        }
        for (p, r) in loaded.records {
            match records.get(&p) {
                Some((old, odir)) if old.text != r.text => {
                    return Err(format!(
                        "point {p} differs between {} and {}; refusing to merge",
                        odir.display(),
                        dir.display()
                    ))
                }
                Some(_) => {}
                None => {
                    records.insert(p, (r, dir.to_path_buf()));
                }
            }
        }
        Ok(())
    };
    for dir in inputs {
        let (d, loaded) = read_input(dir)?;
        add(dir, d, loaded)?;
    }
    let (_, d) = first.expect("at least one input");
    let grid = d.grid()?;
    let merged = Descriptor { shard: None, ..d };

    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create --out {}: {e}", out.display()))?;
    let _lock = super::lock(out)?;
    // Results already in --out (of the same sweep) are kept, not overwritten.
    if let Some(od) = Descriptor::read(out)? {
        if !od.same_sweep(&merged) {
            return Err(format!(
                "--out {} holds a different sweep ({})",
                out.display(),
                merged.difference(&od)
            ));
        }
        let existing = results::load(&out.join(RESULTS_FILE), &od.mission, &grid, od.shard)?;
        for (p, r) in existing.records {
            match records.get(&p) {
                Some((old, _)) if old.text != r.text => {
                    return Err(format!(
                        "point {p} differs between {} and the inputs; refusing to merge",
                        out.display()
                    ))
                }
                Some(_) => {}
                None => {
                    records.insert(p, (r, out.to_path_buf()));
                }
            }
        }
    } else if out.join(RESULTS_FILE).exists() {
        return Err(format!(
            "--out {} has a {RESULTS_FILE} but no descriptor",
            out.display()
        ));
    }
    let sorted: BTreeMap<usize, Record> = records.into_iter().map(|(p, (r, _))| (p, r)).collect();
    let path = out.join(RESULTS_FILE);
    // The descriptor first: every line of the inputs is valid under the
    // unsharded descriptor, so a crash between the two writes leaves a
    // consistent directory that a rerun of the merge completes.
    merged.write(out)?;
    results::atomic_write(&path, results::sorted_text(&sorted).as_bytes())?;
    Ok(Summary {
        points: sorted.len(),
        total: grid.len(),
        inputs: inputs.len(),
        partial,
        results: path,
    })
}
