//! `--shard I/N`: which lines of a sweep one process solves.
//!
//! Line `l` belongs to shard `I/N` when `l % N == I % N`. `I` may be anything
//! from `0` to `N`, so that both Slurm conventions work unchanged:
//! `--array=0-3` gives shards `0/4 .. 3/4` and `--array=1-4` gives
//! `1/4 .. 4/4`, where `4/4` is the same shard as `0/4`. Either way the `N`
//! jobs cover every line exactly once. The assignment is round-robin over line
//! numbers (not contiguous blocks) so that each shard gets a similar mix of
//! easy and hard regions of the grid.

use std::fmt;

/// A normalized shard: `index` in `0..count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` with `N >= 1` and `0 <= I <= N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = |why: &str| format!("--shard {text}: {why} (expected I/N, 0 <= I <= N, N >= 1)");
        let (i, n) = text.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if i > n {
            return Err(bad("I is larger than N"));
        }
        Ok(Shard {
            index: i % n,
            count: n,
        })
    }

    /// Whether line `line` is this shard's.
    pub fn owns(&self, line: usize) -> bool {
        line % self.count == self.index
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_slurm_conventions_cover_every_line_once() {
        for first in [0, 1] {
            let shards: Vec<Shard> = (first..first + 4)
                .map(|i| Shard::parse(&format!("{i}/4")).unwrap())
                .collect();
            for line in 0..20 {
                assert_eq!(shards.iter().filter(|s| s.owns(line)).count(), 1);
            }
        }
        assert_eq!(Shard::parse("4/4").unwrap(), Shard::parse("0/4").unwrap());
    }

    #[test]
    fn bad_specs_are_refused() {
        for bad in [
            "", "1", "1/0", "5/4", "-1/4", "a/4", "1/b", "1/4/2", "1.5/4",
        ] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
