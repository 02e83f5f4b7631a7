//! Model-level derivation and emission: from a model specification (built by the
//! `hamiltonian!` parser) to canonical equations, closed-loop Jacobian, function
//! gradients, generated checks and audit text.
//!
//! The pipeline, one module per step:
//!
//! 1. [`parse`]: DSL tokens (from the macro, or text read at run time) to
//!    [`spec`], the parsed model (every node keeps its source location);
//! 2. [`check`]: names, shapes, cycles, sample ranges, reported as
//!    [`ModelError`]s at the offending tokens (shapes and cycles in `shapes`);
//! 3. [`lower`]: expressions to graph nodes (lets inlined, controls as symbols);
//! 4. [`derive`](mod@derive): `x' = dH/dlambda`, `lambda' = -dH/dx` with the controls held
//!    fixed, then the control laws substituted, then the closed-loop Jacobian
//!    and parameter Jacobian, H with the law, function gradients;
//! 5. [`audit`]: the derived equations as text and LaTeX, with operation counts;
//! 6. [`emit`]: `impl Model`, `impl DualModel`, and (in `checks`) the
//!    `#[cfg(test)]` checks.

pub mod affine;
pub mod audit;
pub mod builtins;
pub mod check;
mod checks;
pub mod derive;
mod display;
pub mod emit;
mod emit_sparse;
pub mod error;
mod jacobian_product;
pub mod lower;
pub mod namespace;
pub mod parse;
mod shapes;
pub mod spec;

#[cfg(test)]
mod tests;

pub use audit::Audit;
pub use derive::Derived;
pub use error::ModelError;
pub use spec::ModelSpec;

use proc_macro2::TokenStream;

/// Checks, derives and emits a model: the whole of `hamiltonian!` after parsing.
/// A model with a bounded control expands to several models (see [`affine`]).
pub fn expand(spec: &ModelSpec) -> Result<TokenStream, Vec<ModelError>> {
    if affine::has_affine(spec) {
        let mut out = TokenStream::new();
        for s in affine::expand(spec)? {
            out.extend(expand_one(&s)?);
        }
        return Ok(out);
    }
    expand_one(spec)
}

fn expand_one(spec: &ModelSpec) -> Result<TokenStream, Vec<ModelError>> {
    let checked = check::check(spec)?;
    let derived = derive::derive(&checked);
    let audit = audit::audit(&checked, &derived);
    Ok(emit::emit(&checked, &derived, &audit))
}

/// Checks and derives a model and returns its audit (for tools and timings;
/// a model with a bounded control: its bang model).
pub fn derive_audit(spec: &ModelSpec) -> Result<(Derived, Audit), Vec<ModelError>> {
    if affine::has_affine(spec) {
        let specs = affine::expand(spec)?;
        let checked = check::check(&specs[0])?;
        let derived = derive::derive(&checked);
        let audit = audit::audit(&checked, &derived);
        return Ok((derived, audit));
    }
    let checked = check::check(spec)?;
    let derived = derive::derive(&checked);
    let audit = audit::audit(&checked, &derived);
    Ok((derived, audit))
}
