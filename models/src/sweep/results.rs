//! `DIR/results.jsonl`: one line per finished point, the solve object of
//! `costate solve --json` plus `"settings"` (the point's values by name).
//!
//! Crash safety rests on three rules. Each line is written with one
//! `write_all` of the whole line and its `\n` to a file opened in append mode,
//! then `sync_data`, so a line on disk is either complete or the last thing in
//! the file. On resume a last line without its `\n` (the process died while
//! writing it) is cut off and its point solved again; every complete line must
//! parse and name a point of this sweep, or the resume is refused (a
//! malformed file is never silently rewritten). When every point is done the
//! file is rewritten, sorted by point number, through a temporary file and a
//! rename, so a finished sweep has the same bytes however it was interrupted
//! or parallelized.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde_json::{Map, Value};

use super::grid::Grid;
use super::shard::Shard;

/// One validated line of a results file.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Point number in the grid.
    pub point: usize,
    /// The line as written, without its `\n`.
    pub text: String,
    pub converged: bool,
    /// The converged unknowns, the warm start of the next point on the line;
    /// `None` for an unconverged point (the next one starts from the last
    /// converged point before it).
    pub warm: Option<Vec<(String, f64)>>,
}

/// The line for a solved point: the solve object with `"settings"` added.
pub fn line(mut solve: Value, settings: &[(&str, f64)]) -> String {
    let named: Map<String, Value> = settings
        .iter()
        .map(|(n, v)| ((*n).to_string(), Value::from(*v)))
        .collect();
    if let Value::Object(o) = &mut solve {
        o.insert("settings".into(), Value::Object(named));
    }
    serde_json::to_string(&solve).expect("JSON of plain data")
}

/// Parses and checks one line against the sweep's mission and grid.
pub fn parse(text: &str, mission: &str, grid: &Grid) -> Result<Record, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not valid JSON ({e})"))?;
    let o = v.as_object().ok_or("not a JSON object")?;
    match o.get("mission").and_then(Value::as_str) {
        Some(m) if m == mission => {}
        Some(m) => return Err(format!("a result of mission `{m}`, not `{mission}`")),
        None => return Err("no \"mission\"".into()),
    }
    let converged = o
        .get("converged")
        .and_then(Value::as_bool)
        .ok_or("no \"converged\" true/false")?;
    let unknowns = o
        .get("unknowns")
        .and_then(Value::as_object)
        .ok_or("no \"unknowns\" object")?;
    if !o.get("figures").is_some_and(Value::is_object) {
        return Err("no \"figures\" object".into());
    }
    let settings = o
        .get("settings")
        .and_then(Value::as_object)
        .ok_or("no \"settings\" object")?;
    let named = settings
        .iter()
        .map(|(n, v)| {
            v.as_f64()
                .map(|x| (n.clone(), x))
                .ok_or_else(|| format!("setting `{n}` is not a number"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let point = grid.find(&named).ok_or_else(|| {
        format!(
            "settings {} are not a point of this sweep's grid",
            Value::Object(settings.clone())
        )
    })?;
    let warm = if converged {
        unknowns
            .iter()
            .map(|(n, v)| v.as_f64().map(|x| (n.clone(), x)))
            .collect::<Option<Vec<_>>>()
    } else {
        None
    };
    Ok(Record {
        point,
        text: text.to_string(),
        converged,
        warm,
    })
}

/// The valid lines of a results file, by point.
#[derive(Debug, Default)]
pub struct Loaded {
    pub records: BTreeMap<usize, Record>,
    /// Bytes of a last line without its `\n`, if any (a write cut short).
    pub partial_tail: usize,
    /// Length of the file up to the end of its last complete line.
    pub complete_len: u64,
}

/// Reads `path` (missing is empty). Every complete line must be a point of
/// `grid` for `mission`, belonging to `shard` when given; a point twice must
/// be the same line twice.
pub fn load(
    path: &Path,
    mission: &str,
    grid: &Grid,
    shard: Option<Shard>,
) -> Result<Loaded, String> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Loaded::default()),
        Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
    };
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut loaded = Loaded {
        partial_tail: bytes.len() - complete,
        complete_len: complete as u64,
        ..Loaded::default()
    };
    let text = std::str::from_utf8(&bytes[..complete])
        .map_err(|_| format!("{} is not UTF-8 text", path.display()))?;
    for (n, l) in text.lines().enumerate() {
        let at = || format!("{} line {}", path.display(), n + 1);
        if l.trim().is_empty() {
            return Err(format!("{}: empty line", at()));
        }
        let r = parse(l, mission, grid).map_err(|e| format!("{}: {e}", at()))?;
        if let Some(s) = shard {
            if !s.owns(grid.line_of(r.point)) {
                return Err(format!(
                    "{}: point {} is not in shard {s} (a line from another shard?)",
                    at(),
                    r.point
                ));
            }
        }
        if let Some(old) = loaded.records.get(&r.point) {
            if old.text != r.text {
                return Err(format!(
                    "{}: point {} is recorded twice with different results",
                    at(),
                    r.point
                ));
            }
            continue;
        }
        loaded.records.insert(r.point, r);
    }
    Ok(loaded)
}

/// Cuts `path` back to `len` bytes (drops a partial last line).
pub fn truncate(path: &Path, len: u64) -> Result<(), String> {
    let f = OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    f.set_len(len)
        .and_then(|_| f.sync_data())
        .map_err(|e| format!("cannot truncate {}: {e}", path.display()))
}

/// Appends lines, one `write_all` and one `sync_data` per line, from any
/// thread.
pub struct Appender {
    path: PathBuf,
    file: File,
    writing: Mutex<()>,
}

impl Appender {
    pub fn open(path: &Path) -> Result<Appender, String> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| format!("cannot open {} for appending: {e}", path.display()))?;
        Ok(Appender {
            path: path.to_path_buf(),
            file,
            writing: Mutex::new(()),
        })
    }

    pub fn append(&self, line: &str) -> Result<(), String> {
        let mut buf = Vec::with_capacity(line.len() + 1);
        buf.extend_from_slice(line.as_bytes());
        buf.push(b'\n');
        let err = |e: std::io::Error| format!("cannot append to {}: {e}", self.path.display());
        // The lock keeps lines whole (`write_all` may take several writes);
        // the sync happens outside it, so that one worker's fsync does not
        // hold up another's write (concurrent syncs of one file also share
        // the disk flush). A poisoned lock means another worker panicked
        // mid-append; the file is still consistent (a resume cuts a partial
        // last line).
        {
            let _whole = self.writing.lock().unwrap_or_else(|p| p.into_inner());
            (&self.file).write_all(&buf).map_err(err)?;
        }
        self.file.sync_data().map_err(err)
    }
}

/// The records as file content, sorted by point.
pub fn sorted_text(records: &BTreeMap<usize, Record>) -> String {
    let mut s = String::new();
    for r in records.values() {
        s.push_str(&r.text);
        s.push('\n');
    }
    s
}

/// Writes `path` through a temporary file in the same directory and a
/// rename, so that readers (and a crash) see the old or the new content,
/// never a mixture.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let name = path
        .file_name()
        .ok_or_else(|| format!("{} is not a file path", path.display()))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp{}", std::process::id()));
    let tmp = match dir {
        Some(d) => d.join(&tmp_name),
        None => PathBuf::from(&tmp_name),
    };
    let write = || -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        // The rename is durable once the directory is synced (best effort:
        // not every platform can open a directory).
        if let Ok(d) = File::open(dir.unwrap_or(Path::new("."))) {
            let _ = d.sync_all();
        }
        Ok(())
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot write {}: {e}", path.display())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::grid::{parse_axis, Grid};

    fn grid() -> Grid {
        Grid::new(vec![
            parse_axis("a=1,2").unwrap(),
            parse_axis("b=0.1,0.2,0.3").unwrap(),
        ])
        .unwrap()
    }

    fn solve_object(x: f64) -> Value {
        serde_json::json!({"mission": "m", "converged": true, "iterations": 3,
            "residual_norm": 1e-14, "unknowns": {"z": x}, "figures": {"f": 2.0 * x}})
    }

    #[test]
    fn lines_read_back_bit_for_bit_and_duplicates_are_checked() {
        let g = grid();
        // A value whose shortest decimal form needs all 17 digits.
        let x = 0.1 + 0.2;
        let text = line(solve_object(x), &g.settings(4));
        let r = parse(&text, "m", &g).unwrap();
        assert_eq!(r.point, 4);
        assert_eq!(r.warm, Some(vec![("z".to_string(), x)]));
        assert!(parse(&text, "other", &g).unwrap_err().contains("mission"));

        let dir = std::env::temp_dir().join(format!("costate-results-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.jsonl");
        let other = line(solve_object(1.0), &g.settings(4));
        std::fs::write(&path, format!("{text}\n{text}\n{}", &other[..10])).unwrap();
        let l = load(&path, "m", &g, None).unwrap();
        assert_eq!(l.records.len(), 1, "an identical duplicate counts once");
        assert_eq!(l.partial_tail, 10);
        assert_eq!(l.complete_len as usize, 2 * (text.len() + 1));
        truncate(&path, l.complete_len).unwrap();
        assert_eq!(std::fs::read(&path).unwrap().len(), 2 * (text.len() + 1));

        std::fs::write(&path, format!("{text}\n{other}\n")).unwrap();
        let e = load(&path, "m", &g, None).unwrap_err();
        assert!(e.contains("line 2") && e.contains("twice"), "{e}");
        let shard = crate::sweep::shard::Shard::parse("0/2").unwrap();
        let e = load(&path, "m", &g, Some(shard)).unwrap_err();
        assert!(e.contains("not in shard"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
