//! The transformed model written as ordinary declarations: the new
//! independent variable and states, the kept parameters, the fixed ones and
//! the old coordinates and momenta as lets, the source's lets and control
//! laws as written, `hamiltonian = (H + lam_t) / B`, then the target's own
//! declarations (functions, samples).

use proc_macro2::Span;

use super::super::affine::Writer;
use super::super::spec::{BinOp, Decl, Expr, ModelSpec, Name, Shape, Transformation};
use super::momenta::Momenta;
use super::scope::rename;
use super::sides::Sides;
use super::source::Source;
use super::{binary, NEW};
use crate::ExprId;

/// The model's spec and its derived Hamiltonian.
pub(super) fn write(
    src: &Source,
    sd: &Sides,
    m: &Momenta,
    t: &Transformation,
    target: &ModelSpec,
) -> (ModelSpec, Expr) {
    let n = src.names.len();
    let rename_new = |s: &str| s.strip_prefix(NEW).map(str::to_owned);
    let mut w = Writer::with_prefix(&src.g, "tr");
    let written = |w: &mut Writer, e: ExprId| {
        let mut x = w.expr(e);
        rename(&mut x, &rename_new);
        x
    };
    let lam_exprs: Vec<Expr> = m.lam0[..n].iter().map(|&e| written(&mut w, e)).collect();
    let lam_t_expr = written(&mut w, m.lam0[n]);
    let b_expr = written(&mut w, m.b);
    let mut shared = w.lets();
    for d in &mut shared {
        if let Decl::Let { value, .. } = d {
            rename(value, &rename_new);
        }
    }

    let mut decls = vec![Decl::Independent {
        name: sd.s_name.clone(),
        keyword: t.keyword,
    }];
    for (i, (name, shape)) in src.checked.params.iter().enumerate() {
        if !src.fixed.iter().any(|f| f.0 == i) {
            decls.push(Decl::Param {
                name: name.clone(),
                shape: *shape,
            });
        }
    }
    for (st, co) in &sd.states {
        decls.push(Decl::State {
            name: st.clone(),
            costate: Some(co.clone()),
            shape: Shape::Scalar,
        });
    }
    decls.extend(src.fixed_decls.iter().cloned());
    for (name, e) in sd.inverse.lets.iter().chain(
        sd.inverse
            .definitions
            .iter()
            .filter(|(name, _)| !sd.identities.contains(&name.text)),
    ) {
        decls.push(Decl::Let {
            name: name.clone(),
            value: e.clone(),
        });
    }
    decls.extend(shared);
    for (i, name) in src.costates.iter().enumerate() {
        // Kept names are the new costate itself (checked in `momenta`).
        if sd.states.iter().any(|(_, co)| co.text == *name) {
            continue;
        }
        decls.push(Decl::Let {
            name: Name::new(name.clone(), Span::call_site()),
            value: lam_exprs[i].clone(),
        });
    }
    let mut h_src = None;
    for d in &src.spec.decls {
        match d {
            Decl::Let { .. } | Decl::Control { .. } => decls.push(d.clone()),
            Decl::Hamiltonian { value, .. } => h_src = Some(value.clone()),
            _ => {}
        }
    }
    let h_src = h_src.expect("a checked source has a Hamiltonian");
    let h_new = binary(BinOp::Div, binary(BinOp::Add, h_src, lam_t_expr), b_expr);
    decls.push(Decl::Hamiltonian {
        keyword: t.keyword,
        value: h_new.clone(),
    });
    // The target's own Hamiltonian is a declared form of the derived one
    // (see `DeclaredForm`); it replaces the derived one only after the two
    // are compared.
    decls.extend(
        target
            .decls
            .iter()
            .filter(|d| !matches!(d, Decl::Transformation(_) | Decl::Hamiltonian { .. }))
            .cloned(),
    );
    let mut doc = target.doc.clone();
    doc.push(String::new());
    doc.push(format!(
        " Generated from `{0}` by the declared transformation (`transformation of {0}`): the Hamiltonian is `(H + lam_{1}) / (d{2}/d{1})` with the old variables written in the new ones.",
        src.spec.name, src.independent, sd.s_name.text
    ));
    let spec = ModelSpec {
        doc,
        decls,
        ..target.clone()
    };
    (spec, h_new)
}
