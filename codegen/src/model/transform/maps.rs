//! The generated maps of a transformation: `<Type>Map`, implementing
//! `costate_runtime::Transformation` (points both ways, their Jacobians, the
//! parameter maps and the declared requirements) and `DualTransformation`,
//! with a `#[cfg(test)]` module checking the Jacobians against dual numbers
//! and the round trip source -> target -> source.

use std::collections::HashMap;

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::super::spec::ModelSpec;
use super::super::validate::Checked;
use super::{Derivation, Required};
use crate::{ExprId, Program, Sym};

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Straight-line code computing `outs` into `out[i]`, reading symbols through `reads`.
fn code(
    der: &Derivation,
    reads: &HashMap<Sym, TokenStream>,
    outs: &[ExprId],
    dual: bool,
) -> TokenStream {
    let prog = Program::new(&der.g, outs);
    let read = |s: Sym| reads.get(&s).cloned().unwrap_or_else(|| quote!(f64::NAN));
    let write = |i: usize| {
        let i = lit(i);
        quote!(out[#i])
    };
    if dual {
        prog.emit_dual(&read, &write, &quote!(D))
    } else {
        prog.emit_f64(&read, &write)
    }
}

/// Reads of one side's variables: `z = [independent, states, costates]`, `p` the side's parameters.
fn reads(t: Sym, x: &[Sym], lam: &[Sym], params: &[(Sym, usize)]) -> HashMap<Sym, TokenStream> {
    let mut m = HashMap::new();
    m.insert(t, quote!(z[0]));
    for (i, s) in x.iter().chain(lam).enumerate() {
        let k = lit(i + 1);
        m.insert(*s, quote!(z[#k]));
    }
    for (s, k) in params {
        let k = lit(*k);
        m.insert(*s, quote!(p[#k]));
    }
    m
}

pub(super) fn emit(
    mut der: Derivation,
    source: &ModelSpec,
    checked: &Checked,
    target: &ModelSpec,
) -> TokenStream {
    let dim = 1 + der.old_x.len() * 2;
    let n_src = der.params.len();
    let kept: Vec<usize> = (0..n_src)
        .filter(|i| !der.fixed.iter().any(|f| f.0 == *i))
        .collect();
    let src_params: Vec<(Sym, usize)> = der.params.iter().copied().zip(0..).collect();
    let tgt_params: Vec<(Sym, usize)> = kept
        .iter()
        .enumerate()
        .map(|(k, &i)| (der.params[i], k))
        .collect();
    let fwd_reads = reads(der.old_t, &der.old_x, &der.old_lam, &src_params);
    let bwd_reads = reads(der.new_s, &der.new_x, &der.new_lam, &tgt_params);
    let mut x_fwd = vec![der.old_t];
    x_fwd.extend(&der.old_x);
    x_fwd.extend(&der.old_lam);
    let mut x_bwd = vec![der.new_s];
    x_bwd.extend(&der.new_x);
    x_bwd.extend(&der.new_lam);
    let jf: Vec<ExprId> = der
        .g
        .jacobian(&der.forward, &x_fwd)
        .into_iter()
        .flatten()
        .collect();
    let jb: Vec<ExprId> = der
        .g
        .jacobian(&der.backward, &x_bwd)
        .into_iter()
        .flatten()
        .collect();
    let der = &der;

    let fwd = code(der, &fwd_reads, &der.forward, false);
    let bwd = code(der, &bwd_reads, &der.backward, false);
    let fwd_jac = code(der, &fwd_reads, &jf, false);
    let bwd_jac = code(der, &bwd_reads, &jb, false);
    let fwd_dual = code(der, &fwd_reads, &der.forward, true);
    let bwd_dual = code(der, &bwd_reads, &der.backward, true);
    let requirement_checks =
        |reqs: &[Required], reads: &HashMap<Sym, TokenStream>| -> Vec<TokenStream> {
            reqs.iter()
                .map(|r| {
                    let body = code(der, reads, &[r.lhs, r.rhs], false);
                    let holds = if r.greater {
                        quote!(out[0] > out[1])
                    } else {
                        quote!(out[0] < out[1])
                    };
                    let constant_rhs = der.g.as_const(r.rhs).is_some();
                    let msg = if constant_rhs {
                        format!(
                            "the transformation requires {}, but here {} = {{}}",
                            r.text, r.lhs_text
                        )
                    } else {
                        format!(
                            "the transformation requires {}, but here {} = {{}} and {} = {{}}",
                            r.text, r.lhs_text, r.rhs_text
                        )
                    };
                    let args = if constant_rhs {
                        quote!(out[0])
                    } else {
                        quote!(out[0], out[1])
                    };
                    quote! {{
                        let mut out = [0.0_f64; 2];
                        #body
                        if !(#holds) {
                            return Some(format!(#msg, #args));
                        }
                    }}
                })
                .collect()
        };
    let fixed_checks = der.fixed.iter().map(|(slot, v, name)| {
        let k = lit(*slot);
        quote! {
            if p[#k] != #v {
                return Some(format!("the transformation fixes {} = {}, but the point has {} = {}", #name, #v, #name, p[#k]));
            }
        }
    });
    let fwd_req = requirement_checks(&der.forward_requires, &fwd_reads);
    let bwd_req = requirement_checks(&der.backward_requires, &bwd_reads);
    let fwd_params = kept.iter().enumerate().map(|(k, &i)| {
        let (k, i) = (lit(k), lit(i));
        quote!(q[#k] = p[#i];)
    });
    let mut bwd_params: Vec<TokenStream> = kept
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let (k, i) = (lit(k), lit(i));
            quote!(p[#i] = q[#k];)
        })
        .collect();
    for (slot, v, _) in &der.fixed {
        let s = lit(*slot);
        bwd_params.push(quote!(p[#s] = #v;));
    }

    let ty = format_ident!("{}Map", target.type_name);
    let target_ty = &target.type_name;
    let (src_name, tgt_name) = (&source.name, &target.name);
    let doc = format!(
        " The declared transformation of `{src_name}` into `{tgt_name}` (see [`{target_ty}`]): points both ways, with their Jacobians, generated by `hamiltonian!`."
    );
    let (dim_l, nq) = (lit(dim), lit(kept.len()));
    let np = lit(n_src);
    let dim2 = lit(dim * dim);

    // Sample ranges of the source for the generated checks; fixed
    // parameters at their value.
    let range_of = |name: &str| checked.samples.get(name).copied();
    let mut y_ranges = Vec::new();
    for s in &checked.states {
        y_ranges.push(range_of(&s.name.text));
    }
    for s in &checked.states {
        y_ranges.push(range_of(&s.costate.text));
    }
    let tuple = |r: Option<(f64, f64)>| {
        let (lo, hi) = r.unwrap_or((0.5, 1.5));
        quote!((#lo, #hi))
    };
    let ys = y_ranges.into_iter().map(tuple);
    let ps = checked.params.iter().enumerate().map(|(i, (name, _))| {
        match der.fixed.iter().find(|f| f.0 == i) {
            Some((_, v, _)) => quote!((#v, #v)),
            None => tuple(range_of(&name.text)),
        }
    });
    let (t_lo, t_hi) = range_of(&checked.independent.text).unwrap_or((0.0, 1.0));
    let module = format_ident!("{}_map_checks", target.name);
    let check_doc = format!(" Dual-number and round-trip checks of the transformation `{src_name}` -> `{tgt_name}`, generated by `hamiltonian!`.");

    quote! {
        #[doc = #doc]
        #[derive(Debug, Clone, Copy, Default)]
        pub struct #ty;

        #[allow(clippy::all, unused_variables, unused_mut)]
        impl ::costate_runtime::Transformation for #ty {
            fn source(&self) -> &'static str { #src_name }
            fn target(&self) -> &'static str { #tgt_name }
            fn dim(&self) -> usize { #dim_l }
            fn source_params(&self) -> usize { #np }
            fn target_params(&self) -> usize { #nq }
            fn forward(&self, z: &[f64], p: &[f64], out: &mut [f64]) { #fwd }
            fn backward(&self, z: &[f64], p: &[f64], out: &mut [f64]) { #bwd }
            fn forward_jacobian(&self, z: &[f64], p: &[f64], out: &mut [f64]) {
                let out = &mut out[..#dim2];
                #fwd_jac
            }
            fn backward_jacobian(&self, z: &[f64], p: &[f64], out: &mut [f64]) {
                let out = &mut out[..#dim2];
                #bwd_jac
            }
            fn forward_params(&self, p: &[f64], q: &mut [f64]) { #(#fwd_params)* }
            fn backward_params(&self, q: &[f64], p: &mut [f64]) { #(#bwd_params)* }
            fn forward_refusal(&self, z: &[f64], p: &[f64]) -> Option<String> {
                #(#fixed_checks)*
                #(#fwd_req)*
                None
            }
            fn backward_refusal(&self, z: &[f64], p: &[f64]) -> Option<String> {
                #(#bwd_req)*
                None
            }
        }

        #[allow(clippy::all, unused_variables, unused_mut)]
        impl ::costate_runtime::DualTransformation for #ty {
            fn forward_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(&self, z: &[D], p: &[D], out: &mut [D]) { #fwd_dual }
            fn backward_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(&self, z: &[D], p: &[D], out: &mut [D]) { #bwd_dual }
        }

        #[cfg(test)]
        #[doc = #check_doc]
        mod #module {
            const RANGES: ::costate_runtime::dual_check::Ranges<'static> = ::costate_runtime::dual_check::Ranges {
                independent: (#t_lo, #t_hi),
                y: &[#(#ys),*],
                p: &[#(#ps),*],
            };
            #[test]
            fn jacobians() {
                if let Err(e) = ::costate_runtime::dual_check::transformation_jacobians(&super::#ty, &RANGES) {
                    panic!("{e}");
                }
            }
            #[test]
            fn round_trip() {
                if let Err(e) = ::costate_runtime::dual_check::transformation_round_trip(&super::#ty, &RANGES) {
                    panic!("{e}");
                }
            }
        }
    }
}
