//! Model-level derivation and emission: from a model specification (built by the
//! `hamiltonian!` parser) to canonical equations, closed-loop Jacobian, function
//! gradients, generated tests and audit text.
//!
//! The pipeline, one module per step:
//!
//! 1. [`parse`]: DSL tokens (from the macro, or text read at run time) to
//!    [`spec`], the parsed model (every node keeps its source location);
//! 2. [`validate`]: names, shapes, cycles, sample ranges, reported as
//!    [`ModelError`]s at the offending tokens (shapes and cycles in `shapes`,
//!    the names both share in [`names`], constants that are not finite in
//!    `constants`);
//! 3. [`lower`]: expressions to graph nodes (lets inlined, controls as symbols);
//! 4. [`derive`](mod@derive): `x' = dH/dlambda`, `lambda' = -dH/dx` with the controls held
//!    fixed, then the control laws substituted, then the closed-loop Jacobian
//!    and parameter Jacobian, H with the law, function gradients;
//! 5. [`audit`]: the derived equations as text and LaTeX, with operation counts
//!    (the canonical equations and Jacobian blocks as vector equations from
//!    [`vector_form`], the scalar listing from [`crate::listing`]);
//! 6. [`emit`]: `impl Model`, `impl DualModel`, and (in `generated_tests`)
//!    the `#[cfg(test)]` module that runs the runtime's dual-number
//!    verifications on the model.
//!
//! Beside the pipeline: [`namespace`] checks and lowers expressions outside a
//! model (mission files, transcriptions), [`transcription`] reads transcribed
//! paper equations for `costate verify`, and [`deep`] gives every recursive
//! pass the stack that deep and long models need.

pub mod affine;
pub mod audit;
pub mod builtins;
mod constants;
pub mod deep;
pub mod derive;
mod display;
pub mod emit;
mod emit_sparse;
pub mod error;
mod generated_tests;
mod jacobian_product;
pub mod lower;
pub mod names;
pub mod namespace;
pub mod parse;
mod shapes;
pub mod spec;
pub mod transcription;
pub mod transform;
pub mod validate;
pub mod vector_form;

#[cfg(test)]
mod tests;

pub use audit::Audit;
pub use derive::Derived;
pub use error::ModelError;
pub use spec::ModelSpec;

use proc_macro2::TokenStream;

/// Checks, derives and emits a model: the whole of `hamiltonian!` after parsing.
/// A model with a bounded control expands to several models (see [`affine`]).
/// Runs on a deep stack ([`deep`]).
pub fn expand(spec: &ModelSpec) -> Result<TokenStream, Vec<ModelError>> {
    deep::with_deep_stack(|| {
        if transform::transformation(spec).is_some() {
            let t = transform::expand(spec)?;
            let mut out = with_transformed(&t, |checked, derived, audit| {
                emit::emit(checked, derived, audit)
            })?;
            out.extend(t.maps);
            return Ok(out);
        }
        if affine::has_affine(spec) {
            let mut out = TokenStream::new();
            for s in affine::expand(spec)? {
                out.extend(expand_here(&s)?);
            }
            return Ok(out);
        }
        expand_here(spec)
    })
}

fn expand_here(spec: &ModelSpec) -> Result<TokenStream, Vec<ModelError>> {
    let checked = validate::validate(spec)?;
    let derived = derive::derive(&checked);
    let audit = audit::audit(&checked, &derived);
    Ok(emit::emit(&checked, &derived, &audit))
}

/// Checks and derives a model and returns its audit (for tools and timings;
/// a model with a bounded control: its bang model). Runs on a deep stack
/// ([`deep`]).
pub fn derive_audit(spec: &ModelSpec) -> Result<(Derived, Audit), Vec<ModelError>> {
    deep::with_deep_stack(|| {
        if transform::transformation(spec).is_some() {
            let t = transform::expand(spec)?;
            let mut derived_out = None;
            let audit = with_transformed(&t, |checked, _derived, audit| {
                derived_out = Some(derive::derive(checked));
                audit.clone()
            })?;
            let d = derived_out.expect("set by the closure");
            return Ok((d, audit));
        }
        if affine::has_affine(spec) {
            let specs = affine::expand(spec)?;
            return derive_audit_here(&specs[0]);
        }
        derive_audit_here(spec)
    })
}

/// A transformed model checked, derived and audited: with the derived
/// Hamiltonian, or with the declared one once the two agree
/// ([`transform::compare`]); the audit ends with the transformation's section.
fn with_transformed<T>(
    t: &transform::Expanded,
    then: impl FnOnce(&validate::Checked<'_>, &Derived, &Audit) -> T,
) -> Result<T, Vec<ModelError>> {
    let checked = validate::validate(&t.spec)?;
    let derived = derive::derive(&checked);
    match &t.declared {
        None => {
            let mut audit = audit::audit(&checked, &derived);
            audit.text.push_str(&t.audit);
            Ok(then(&checked, &derived, &audit))
        }
        Some(form) => {
            let checked_form = validate::validate(&form.spec)?;
            let derived_form = derive::derive(&checked_form);
            let line = transform::compare(
                form.keyword,
                (&checked, &derived),
                (&checked_form, &derived_form),
            )?;
            let mut audit = audit::audit(&checked_form, &derived_form);
            audit.text.push_str(&t.audit);
            audit.text.push_str(&line);
            Ok(then(&checked_form, &derived_form, &audit))
        }
    }
}

fn derive_audit_here(spec: &ModelSpec) -> Result<(Derived, Audit), Vec<ModelError>> {
    let checked = validate::validate(spec)?;
    let derived = derive::derive(&checked);
    let audit = audit::audit(&checked, &derived);
    Ok((derived, audit))
}
