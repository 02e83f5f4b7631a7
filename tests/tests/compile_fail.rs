//! `hamiltonian!` mistakes are compile errors at the offending token, with a
//! message saying how to fix them. Each case in `tests/compile_fail/` has its
//! expected compiler output beside it (`.stderr`); `compile_pass/` shows the
//! macro working in a crate that depends only on `costate-runtime` (and the macro).
//!
//! `cargo test -p costate-tests --test compile_fail`; after an intended change
//! of a message, `TRYBUILD=overwrite cargo test -p costate-tests --test compile_fail`
//! and review the diff of the `.stderr` files.

#[test]
fn dsl_mistakes_are_compile_errors_at_the_offending_token() {
    let t = trybuild::TestCases::new();
    t.compile_fail("compile_fail/*.rs");
    t.pass("compile_pass/*.rs");
}
