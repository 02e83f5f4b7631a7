//! Models declared as a canonical transformation of another model
//! (`transformation of SOURCE { ... }`).
//!
//! # The mechanism
//!
//! The source has coordinates `x` with momenta `lam` and independent variable
//! `t`; in the extended phase space `(x, t)` has momenta `(lam, lam_t)` and the
//! extended Hamiltonian `K = H + lam_t` vanishes along the flow (de Veubeke
//! (1.8), `lam_t = -H`). The declaration gives a point transformation of the
//! extended coordinates, `(x', s) = F(x, t)` (the new states and the new
//! independent variable, in the old variables), and its inverse
//! `(x, t) = G(x', s)` (the generator does not invert symbolically). Momenta
//! map by the transpose of the Jacobian `J = dF/d(x, t)`:
//!
//! ```text
//! (lam, lam_t) = J^T (lam', p_s)            (lam', p_s) = (dG/d(x', s))^T (lam, lam_t)
//! ```
//!
//! With `s` as the independent variable the new Hamiltonian is `-p_s` solved
//! from `K = 0`. `K` is affine in `p_s` whenever `H` is affine in the momenta
//! that `p_s` enters (as in de Veubeke, where `H = H0 + a xi mu (mu lam_mu / c
//! + ...)` and `s = Phi = c ln mu`): `K = A + B p_s` with `B = dK/dp_s = ds/dt`,
//! so `H' = A / B`. The generator forms `B` with the controls held fixed and
//! checks symbolically that it does not depend on `p_s`, and that no control
//! law does; otherwise the case is not supported (a compile error at the
//! `transformation` keyword).
//!
//! # What it generates
//!
//! An ordinary model ([`expand`] writes it as declarations, so the whole
//! pipeline applies): the new independent variable and states; the source's
//! parameters except the fixed ones (`param xi = 1;`), which become lets; the
//! old coordinates as lets (the inverse definitions, except those that are
//! the new variable of the same name); the old momenta at `p_s = 0` as lets
//! (`lam_ur = ...` from `J^T lam'`); the source's lets and control laws as
//! written; `hamiltonian = (H + lam_t) / B` with `H` the source's Hamiltonian
//! as written. Then the maps of points both ways with their Jacobians
//! (module `maps`), and the audit section showing the derivation.

pub mod parse;

pub use declared::{compare, declared_form, DeclaredForm};

mod audit;
mod declarations;
mod declared;
mod maps;
mod momenta;
mod points;
mod scope;
mod sides;
mod source;

#[cfg(test)]
mod tests;

use proc_macro2::{Span, TokenStream};

use super::error::ModelError;
use super::spec::{BinOp, Decl, Expr, Loc, ModelSpec, Transformation};
use crate::{ExprId, Graph, Sym};

/// The model a transformation expands to, its maps and its audit section.
pub struct Expanded {
    /// The model with the derived Hamiltonian `(H + lam_t) / B`.
    pub spec: ModelSpec,
    /// The model with the target's own `hamiltonian = ...` instead, when it
    /// declares one (the paper's simplified form, see [`declared_form`]).
    pub declared: Option<DeclaredForm>,
    /// The map type, its `impl`s and its generated checks.
    pub maps: TokenStream,
    /// Appended to the model's audit text.
    pub audit: String,
}

/// Whether the spec is a transformation of another model.
pub fn transformation(spec: &ModelSpec) -> Option<&Transformation> {
    spec.decls.iter().find_map(|d| match d {
        Decl::Transformation(t) => Some(&**t),
        _ => None,
    })
}

/// Prefix of the new variables' symbols in the working graph, where the old
/// and the new variables live side by side (`theta` and `new:theta`).
const NEW: &str = "new:";

fn err(loc: Loc, m: impl Into<String>) -> Vec<ModelError> {
    vec![ModelError::new(loc, m)]
}

fn here() -> Loc {
    Loc::at(Span::call_site())
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    Expr::Binary {
        op,
        lhs: Box::new(lhs),
        rhs: Box::new(rhs),
        op_loc: here(),
    }
}

/// A requirement lowered: `lhs > rhs` (or `<`), with its text.
pub(super) struct Required {
    pub lhs: ExprId,
    pub rhs: ExprId,
    pub greater: bool,
    pub text: String,
    pub lhs_text: String,
    pub rhs_text: String,
}

/// The old and the new variables as graph symbols, and the derived maps.
pub(super) struct Derivation {
    pub g: Graph,
    /// Old: independent, states, costates, parameters (source layout).
    pub old_t: Sym,
    pub old_x: Vec<Sym>,
    pub old_lam: Vec<Sym>,
    pub params: Vec<Sym>,
    /// New: independent, states, costates, and `p_s`.
    pub new_s: Sym,
    pub new_x: Vec<Sym>,
    pub new_lam: Vec<Sym>,
    /// Fixed parameters: slot in the source's `p`, value, name.
    pub fixed: Vec<(usize, f64, String)>,
    /// `[s, x', lam']` in the old variables.
    pub forward: Vec<ExprId>,
    /// `[t, x, lam]` in the new variables.
    pub backward: Vec<ExprId>,
    /// Requirements of each side.
    pub forward_requires: Vec<Required>,
    pub backward_requires: Vec<Required>,
}

/// Expands a transformation whose source has been handed over.
pub fn expand(target: &ModelSpec) -> Result<Expanded, Vec<ModelError>> {
    let t = transformation(target).expect("called on a transformation");
    let Some(source) = t.source.as_deref() else {
        return Err(err(
            t.keyword,
            "the source model was not handed over (its `_source!` macro expands this declaration); this is a bug of the generator",
        ));
    };
    check_target(target, t)?;
    let mut src = source::open(source, t)?;
    let sd = sides::lower(&mut src, t)?;
    let m = momenta::derive(&mut src, &sd, t)?;
    let (spec, h_new) = declarations::write(&src, &sd, &m, t, target);
    let pts = points::derive(&mut src, &sd, &m, t)?;
    let audit = audit::section(&src, t, &spec, &h_new);
    let source::Source {
        g,
        t: old_t,
        x: old_x,
        lam: old_lam,
        p: params,
        fixed,
        checked,
        ..
    } = src;
    let der = Derivation {
        g,
        old_t,
        old_x,
        old_lam,
        params,
        new_s: sd.s,
        new_x: sd.x,
        new_lam: sd.lam,
        fixed,
        forward: pts.forward,
        backward: pts.backward,
        forward_requires: pts.forward_requires,
        backward_requires: pts.backward_requires,
    };
    let maps = maps::emit(der, source, &checked, &spec);
    let declared = declared_form(target, &spec);
    Ok(Expanded {
        spec,
        declared,
        maps,
        audit,
    })
}

/// What the transformation declares for the new model; the target may not
/// declare it again.
fn check_target(target: &ModelSpec, t: &Transformation) -> Result<(), Vec<ModelError>> {
    let mut errors = Vec::new();
    let mut count = 0;
    for d in &target.decls {
        let (loc, what) = match d {
            Decl::Transformation(x) => {
                count += 1;
                if count > 1 {
                    errors.push(ModelError::new(
                        x.keyword,
                        "a second `transformation`: a model is a transformation of one model",
                    ));
                }
                continue;
            }
            Decl::Independent { keyword, .. } => (*keyword, "the independent variable"),
            Decl::State { name, .. } => (name.loc, "the states"),
            Decl::Param { name, .. } | Decl::Input { name, .. } => (name.loc, "the parameters"),
            Decl::AffineControl { name, .. } | Decl::Constraint { name, .. } => {
                (name.loc, "the controls")
            }
            _ => continue,
        };
        errors.push(ModelError::new(loc, format!("{what} of a transformed model come from the `transformation of {}` declaration; remove this line", t.source_name.text)));
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}
