//! The progress bar on standard error: points done of the total, failures,
//! points per second and the time left.
//!
//! On a terminal the bar is redrawn in place (`\r`) at most ten times a
//! second; otherwise (a log file, a Slurm job) a plain line is printed every
//! few seconds, so that logs stay readable and small.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Progress {
    total: usize,
    /// Points found done in the results file when the run started.
    resumed: usize,
    done: usize,
    failed: usize,
    start: Instant,
    last: Option<Instant>,
    tty: bool,
    every: Duration,
}

impl Progress {
    /// `total` points of which `resumed` are already done, `failed_before` of
    /// those unconverged.
    pub fn new(total: usize, resumed: usize, failed_before: usize) -> Progress {
        let tty = std::io::stderr().is_terminal();
        Progress {
            total,
            resumed,
            done: resumed,
            failed: failed_before,
            start: Instant::now(),
            last: None,
            tty,
            every: if tty {
                Duration::from_millis(100)
            } else {
                Duration::from_secs(5)
            },
        }
    }

    /// One more point finished.
    pub fn tick(&mut self, converged: bool) {
        self.done += 1;
        if !converged {
            self.failed += 1;
        }
        self.refresh();
    }

    /// Redraws if the last drawing is old enough; called between points too,
    /// so that elapsed time and the estimate keep moving while slow points
    /// are being solved.
    pub fn refresh(&mut self) {
        let now = Instant::now();
        if self.last.is_none_or(|t| now - t >= self.every) {
            self.last = Some(now);
            self.draw(false);
        }
    }

    /// The final state, always printed.
    pub fn finish(&mut self) {
        self.draw(true);
    }

    fn line(&self) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let solved = self.done - self.resumed;
        let rate = if elapsed > 0.0 {
            solved as f64 / elapsed
        } else {
            0.0
        };
        let left = self.total - self.done;
        let eta = if left == 0 {
            "done".to_string()
        } else if rate > 0.0 {
            format!("{} left", clock(left as f64 / rate))
        } else {
            "? left".to_string()
        };
        let width = 30;
        let filled = (width * self.done).checked_div(self.total).unwrap_or(width);
        format!(
            "[{}{}] {}/{} points, {} failed, {:.1} points/s, {}, {} elapsed",
            "#".repeat(filled),
            ".".repeat(width - filled),
            self.done,
            self.total,
            self.failed,
            rate,
            eta,
            clock(elapsed)
        )
    }

    fn draw(&self, last: bool) {
        let mut e = std::io::stderr().lock();
        // Progress is advisory: a closed stderr must not stop the sweep.
        let _ = if self.tty {
            write!(e, "\r{}\x1b[K{}", self.line(), if last { "\n" } else { "" })
        } else {
            writeln!(e, "{}", self.line())
        };
        let _ = e.flush();
    }
}

/// `1h02m03s`, `2m05s`, `4.2s`.
fn clock(s: f64) -> String {
    if s < 60.0 {
        return format!("{s:.1}s");
    }
    let t = s.round() as u64;
    let (h, m, sec) = (t / 3600, t / 60 % 60, t % 60);
    if h > 0 {
        format!("{h}h{m:02}m{sec:02}s")
    } else {
        format!("{m}m{sec:02}s")
    }
}
