//! `costate-codegen`: symbolic IR, exact derivatives, simplification, CSE,
//! Rust emission and audit printers.
//!
//! ```
//! use costate_codegen::{Graph, Program, SymKind};
//! use quote::quote;
//!
//! let mut g = Graph::new();
//! let r = g.vector_symbol("r", SymKind::State);
//! let n = g.norm(r);                       // sqrt(r . r)
//! let s = g.sym("r[0]").unwrap();
//! let d = g.derivative(n, s);              // r[0] / sqrt(r . r)
//! let val = g.eval(d, &|sym| [3.0, 4.0, 0.0][sym.index()]);
//! assert!((val - 0.6).abs() < 1e-15);
//!
//! let prog = Program::new(&g, &[n, d]);
//! let body = prog.emit_f64(&|s| { let i = s.index(); quote!(y[#i]) }, &|i| quote!(out[#i]));
//! assert!(body.to_string().contains("sqrt"));
//! assert_eq!(prog.to_text(&[]).lines().count(), 3); // t0 = sqrt(...), out[0], out[1]
//! ```
//!
//! Modules, one idea each: [`ir`] (the hash-consed arena, hashed by
//! [`fast_hash`]), [`ops`] and
//! [`vector`] (constructors), [`simplify`] (the rewrite rules and their domain
//! argument), [`diff`], [`subst`], [`eval`], [`cse`] ([`Program`]), [`emit`],
//! [`pretty`] (source layout of emitted tokens), [`recip`] (fewer divisions in a program), [`print`](mod@print),
//! [`listing`] (the audit's listing over one set of named temporaries), [`count`].
//!
//! # Notes for users of the phase-1 contract (`notes/codegen_api.md`)
//!
//! Every name of the contract exists with the contract's signature. Additions:
//! [`OpCount`] also has a `neg` field and `total()`; `Graph::{bin, call, sum,
//! raw, node, as_const, simplify, substitute_all, eval_all, reachable,
//! dag_size, tree_size, symbols}`; `Program::{len_outputs, len_ops, len_nodes,
//! symbols, eval}`; [`Node`], [`Func`] and [`Op2`] are public so that a graph
//! can be inspected. Declaring a symbol name twice returns the first symbol.
//! [`Program::emit_dual`] does not call num-dual's `atan2` (whose derivative
//! goes through `atan(y/x)`, NaN at `x = 0`) but an equivalent that is regular
//! wherever `atan2` is differentiable.
//!
//! # How emitted code is tested
//!
//! A crate cannot be its own build-dependency, so the emitted functions that
//! the tests and the benchmark compile are checked-in generated files
//! (`benches/generated/`, `tests/generated/`); `tests/generate.rs` fails when
//! they differ from what the current emitter writes, and
//! `COSTATE_BLESS=1 cargo test -p costate-codegen --test generate` rewrites
//! them. `tests/emitted.rs` compares them, compiled, with the interpreter (bit
//! for bit) and with num-dual.

pub mod count;
pub mod cse;
pub mod diff;
pub mod emit;
pub mod eval;
pub mod fast_hash;
pub mod ir;
pub mod latex_listing;
pub mod listing;
pub mod model;
pub mod ops;
pub mod pretty;
pub mod print;
pub mod recip;
mod render;
pub mod simplify;
pub mod subst;
pub mod vector;

pub use count::OpCount;
pub use cse::Program;
pub use fast_hash::{FastMap, FastSet};
pub use ir::{ExprId, Func, Graph, Node, Op2, Sym, SymKind};
pub use vector::Vec3;
