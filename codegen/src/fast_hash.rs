//! A fast, non-cryptographic hasher for the arena's own maps.
//!
//! Hash-consing looks up every node a constructor makes, the derivative memo
//! every `(node, symbol)` pair, and a mission's plan build makes hundreds of
//! thousands of such lookups: with the standard library's SipHash they were
//! a third of a plan build. The keys are the arena's own indices and node
//! payloads, never adversarial input, so the protection SipHash buys against
//! chosen collisions is not needed here. The mixing step is the one of the
//! Rust compiler's `FxHasher` (a rotate, an xor and a multiply per word).

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;
/// `HashSet` with [`FastHasher`].
pub type FastSet<K> = HashSet<K, BuildHasherDefault<FastHasher>>;

/// Word-at-a-time multiplicative hasher (see the module comment).
#[derive(Debug, Default, Clone, Copy)]
pub struct FastHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u16(&mut self, i: u16) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_keep_every_key_apart() {
        // Near-identical keys (the arena's consecutive indices and node
        // tuples) must all stay distinct entries with their own values.
        let mut m: FastMap<(u32, u64), usize> = FastMap::default();
        for i in 0..10_000u32 {
            m.insert((i, u64::from(i) * 3), i as usize);
            m.insert((i + 1, u64::from(i) * 3), i as usize + 1);
        }
        assert_eq!(m.len(), 10_001 + 9_999);
        assert_eq!(m[&(500, 1500)], 500);
        assert_eq!(m[&(501, 1500)], 501);
        let s: FastSet<String> = ["a", "b", "ab"].iter().map(|s| s.to_string()).collect();
        assert!(s.contains("ab") && !s.contains("ba"));
    }

    #[test]
    fn the_hash_depends_on_every_byte() {
        let h = |b: &[u8]| {
            let mut x = FastHasher::default();
            x.write(b);
            x.finish()
        };
        assert_ne!(h(b"abcdefghi"), h(b"abcdefghj"));
        assert_ne!(h(b"abcdefgh"), h(b"abcdefgi"));
    }
}
