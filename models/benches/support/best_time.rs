//! The timing rule the benchmarks share: the best (smallest) per-call wall
//! time over batches of repeated calls. The minimum rather than the median:
//! the machine is shared, and interference only ever adds time.

use std::hint::black_box;
use std::time::{Duration, Instant};

/// Batches of about `batch` each, at least `min_samples` and, within
/// `budget`, at most `max_samples` of them.
pub fn best_time<T>(
    budget: Duration,
    batch: Duration,
    (min_samples, max_samples): (usize, usize),
    mut f: impl FnMut() -> T,
) -> Duration {
    let start = Instant::now();
    black_box(f());
    let once = start.elapsed().max(Duration::from_nanos(50));
    let reps = (batch.as_nanos() / once.as_nanos()).max(1) as u32;
    let mut samples = Vec::new();
    let begin = Instant::now();
    while samples.len() < min_samples || (begin.elapsed() < budget && samples.len() < max_samples) {
        let t = Instant::now();
        for _ in 0..reps {
            black_box(f());
        }
        samples.push(t.elapsed() / reps);
    }
    samples.sort();
    samples[0]
}
