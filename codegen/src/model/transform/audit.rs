//! The audit's section on a transformed model: the maps as declared, then
//! the old momenta and the Hamiltonian as derived, so that a reader can put
//! them beside the paper's.

use super::super::spec::{Decl, Expr, ModelSpec, Transformation};
use super::source::Source;

/// The audit's account of the derivation: the maps as declared, the old
/// momenta and the Hamiltonian as derived.
pub(super) fn section(src: &Source, t: &Transformation, spec: &ModelSpec, h_new: &Expr) -> String {
    let (source, old_t, old_costates) = (src.spec, &src.independent, &src.costates);
    let mut s = String::new();
    s.push_str(&format!(
        "\nTransformation of {} (declared)\n\n",
        source.name
    ));
    if let Some((n, e)) = &t.independent {
        s.push_str(&format!("  independent {} = {e}\n", n.text));
    }
    for (n, e) in t.forward.lets.iter().chain(&t.forward.definitions) {
        s.push_str(&format!("  {} = {e}\n", n.text));
    }
    for (k, v) in &t.fixed {
        s.push_str(&format!("  fixed {} = {v}\n", k.text));
    }
    if let Some((_, inv)) = &t.inverse {
        s.push_str("  inverse:\n");
        for (n, e) in inv.lets.iter().chain(&inv.definitions) {
            s.push_str(&format!("    {} = {e}\n", n.text));
        }
    }
    s.push_str(&format!(
        "\nDerived: old momenta in the new variables ((lam, lam_{old_t}) = J^T (lam', p_s), at p_s = 0)\n\n"
    ));
    for d in &spec.decls {
        if let Decl::Let { name, value } = d {
            if name.text.starts_with("tr") && name.text[2..].chars().all(|c| c.is_ascii_digit()) {
                s.push_str(&format!("  {} = {value}\n", name.text));
            }
        }
    }
    for d in &spec.decls {
        if let Decl::Let { name, value } = d {
            if old_costates.contains(&name.text) {
                s.push_str(&format!("  {} = {value}\n", name.text));
            }
        }
    }
    s.push_str(&format!(
        "\nDerived Hamiltonian ((H + lam_{old_t}) / (ds/d{old_t}))\n\n  H' = {h_new}\n"
    ));
    s
}
