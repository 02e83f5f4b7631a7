//! Operation counts of a [`Program`], as the emitted code performs them.

use std::fmt;

use crate::cse::Program;
use crate::ir::{Node, Op2};

/// Arithmetic performed by one run of a program (each node once).
///
/// `x^n` (`powi`) counts as the multiplications of binary exponentiation
/// (`x^2`: 1, `x^3`: 2, `x^4`: 2, ...) plus one division when `n < 0`, which is
/// what LLVM expands a constant-exponent `powi` into. `calls` are the library
/// functions (`sqrt`, `sin`, `powf`, `atan2`, `abs`, `min`, ...); `neg` are sign flips.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    pub mul: usize,
    pub div: usize,
    pub neg: usize,
    pub calls: usize,
}

impl OpCount {
    /// All operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.calls
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} neg, {} calls ({} total)",
            self.add,
            self.mul,
            self.div,
            self.neg,
            self.calls,
            self.total()
        )
    }
}

impl Program {
    /// Operations of the emitted code.
    pub fn op_count(&self) -> OpCount {
        let mut c = OpCount::default();
        for n in &self.nodes {
            match *n {
                Node::Const(_) | Node::Sym(_) => {}
                Node::Neg(_) => c.neg += 1,
                Node::Powi(_, n) => {
                    let m = n.unsigned_abs();
                    c.mul += m.checked_ilog2().map_or(0, |l| l + m.count_ones() - 1) as usize;
                    c.div += usize::from(n < 0);
                }
                Node::Call(..) => c.calls += 1,
                Node::Bin(op, ..) => match op {
                    Op2::Add | Op2::Sub => c.add += 1,
                    Op2::Mul => c.mul += 1,
                    Op2::Div => c.div += 1,
                    Op2::Powf | Op2::Atan2 | Op2::Min | Op2::Max => c.calls += 1,
                },
            }
        }
        c
    }
}
