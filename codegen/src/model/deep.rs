//! Room for deep expressions.
//!
//! Every pass over an expression (the parser, the validator, the shape
//! checker, lowering, derivation, simplification, CSE, the printers) recurses
//! on the expression's depth, and a sum of 20,000 terms is a left-leaning tree
//! 20,000 deep. Rather than rewrite each pass with an explicit stack, the entry
//! points ([`super::expand`], [`super::derive_audit`], [`super::parse::parse_expr_str`],
//! the `hamiltonian!` macro, the command line's readers) run on a stack of
//! [`STACK_BYTES`] of address space, switched to on the same thread (so the
//! compiler's `proc_macro` handles stay valid), of which only the pages used
//! are committed. What still bounds the recursion is the parser's nesting limit
//! [`MAX_NESTING`] and the size limit [`MAX_EXPRESSION_NODES`], both reported
//! as located errors.

/// Stack the deep passes run on: 1 GiB of address space. At a few hundred
/// bytes per frame and a handful of frames per level, this holds the
/// recursion of [`MAX_EXPRESSION_NODES`] levels with a wide margin.
pub const STACK_BYTES: usize = 1 << 30;

/// Deepest nesting of parentheses, brackets, calls, unary minus and powers the
/// parser accepts in one expression.
pub const MAX_NESTING: usize = 20_000;

/// Most operators, names and numbers in one parsed expression (a 200,000-term
/// sum is a tree 200,000 deep once parsed).
pub const MAX_EXPRESSION_NODES: usize = 200_000;

/// Runs `f` on a stack of [`STACK_BYTES`] unless half of that is left
/// on the current one.
pub fn with_deep_stack<R>(f: impl FnOnce() -> R) -> R {
    stacker::maybe_grow(STACK_BYTES / 2, STACK_BYTES, f)
}
