//! The generated Rust: the model type, `impl Model`, `impl DualModel`, the
//! audit constants and the `#[cfg(test)]` checks. Generated code refers to the
//! runtime by path (`::costate_runtime::...`), so codegen does not depend on it.

use std::collections::HashMap;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::{ExprId, Program, Sym};

use super::audit::Audit;
use super::check::Checked;
use super::derive::Derived;
use super::spec::{Decl, FunctionKind, Shape};

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

fn shape_tokens(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!(::costate_runtime::Shape::Scalar),
        Shape::Vector3 => quote!(::costate_runtime::Shape::Vector3),
    }
}

/// How each symbol is read in a generated function body.
struct Reads {
    map: HashMap<Sym, TokenStream>,
    t: Sym,
}

impl Reads {
    fn new(d: &Derived) -> Self {
        let l = &d.lowered;
        let mut map = HashMap::new();
        for (i, s) in l.y.iter().enumerate() {
            let i = lit(i);
            map.insert(*s, quote!(y[#i]));
        }
        for (i, s) in l.p.iter().enumerate() {
            let i = lit(i);
            map.insert(*s, quote!(p[#i]));
        }
        for (i, s) in l.u.iter().enumerate() {
            let i = lit(i);
            map.insert(*s, quote!(u[#i]));
        }
        map.insert(l.t, quote!(t));
        Reads { map, t: l.t }
    }

    fn read(&self, s: Sym) -> TokenStream {
        // Every symbol of a derived program is one of the above.
        self.map
            .get(&s)
            .cloned()
            .unwrap_or_else(|| quote!(f64::NAN))
    }
}

/// Scalar type of a generated body.
#[derive(Clone, Copy)]
enum Num {
    F64,
    Dual,
}

/// An output slice of a generated method: its name, length, and which outputs
/// of the program are written into it.
type Sink = (TokenStream, usize, std::ops::Range<usize>);

/// The statements computing `outputs`, writing output `i` to `write(i)`.
/// Constant-zero outputs are skipped when `skip_zeros` (the caller zero-fills).
///
/// The statements start by re-slicing every input and output slice they use to
/// its exact length (`let y = &y[..10];`): one bounds check up front, after
/// which the compiler can prove every constant index in range and drop the
/// per-access checks of the straight-line code.
fn body(
    d: &Derived,
    reads: &Reads,
    outputs: &[ExprId],
    num: Num,
    skip_zeros: bool,
    write: &dyn Fn(usize) -> TokenStream,
    sinks: &[Sink],
) -> (TokenStream, bool) {
    let l = &d.lowered;
    let g = &l.g;
    let kept: Vec<usize> = (0..outputs.len())
        .filter(|&i| !(skip_zeros && g.as_const(outputs[i]) == Some(0.0)))
        .collect();
    let outs: Vec<ExprId> = kept.iter().map(|&i| outputs[i]).collect();
    let prog = Program::new(g, &outs);
    let used = prog.symbols();
    let uses_t = used.contains(&reads.t);
    let mut tokens = TokenStream::new();
    for (slice, syms) in [(quote!(y), &l.y), (quote!(p), &l.p), (quote!(u), &l.u)] {
        if used.iter().any(|s| syms.contains(s)) {
            let n = lit(syms.len());
            tokens.extend(quote!(let #slice = &#slice[..#n];));
        }
    }
    for (slice, len, range) in sinks {
        if kept.iter().any(|i| range.contains(i)) {
            let n = lit(*len);
            tokens.extend(quote!(let #slice = &mut #slice[..#n];));
        }
    }
    let read = |s: Sym| reads.read(s);
    let write_kept = |k: usize| write(kept[k]);
    tokens.extend(match num {
        Num::F64 => prog.emit_f64(&read, &write_kept),
        Num::Dual => prog.emit_dual(&read, &write_kept, &quote!(D)),
    });
    (tokens, uses_t)
}

fn t_param(used: bool, ty: TokenStream) -> TokenStream {
    if used {
        quote!(t: #ty)
    } else {
        quote!(_t: #ty)
    }
}

/// The first paragraph of the doc comment, on one line.
fn description(doc: &[String]) -> String {
    doc.iter()
        .map(|l| l.trim())
        .skip_while(|l| l.is_empty())
        .take_while(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Emits everything for a derived model.
pub fn emit(m: &Checked, d: &Derived, audit: &Audit) -> TokenStream {
    let spec = m.spec;
    let ty = &spec.type_name;
    let l = &d.lowered;
    let g = &l.g;
    let reads = Reads::new(d);
    let dim = l.y.len();
    let np = l.p.len();
    let nu = l.u.len();
    let (dim_l, np_l, nu_l, nx_l) = (lit(dim), lit(np), lit(nu), lit(dim / 2));
    let jac_len = lit(dim * dim);
    let pjac_len = lit(dim * np);

    // Static descriptions.
    let name = &spec.name;
    let desc = description(&spec.doc);
    let doc_attrs = spec.doc.iter().map(|line| quote!(#[doc = #line]));
    let indep = &m.independent.text;
    let states = m.states.iter().map(|s| {
        let (n, c, sh) = (&s.name.text, &s.costate.text, shape_tokens(s.shape));
        quote!(::costate_runtime::StateInfo { name: #n, costate: #c, shape: #sh })
    });
    let params = spec.decls.iter().filter_map(|decl| {
        let (name, shape, kind) = match decl {
            Decl::Param { name, shape } => {
                (name, shape, quote!(::costate_runtime::ParamKind::Constant))
            }
            Decl::Input { name, shape } => {
                (name, shape, quote!(::costate_runtime::ParamKind::Input))
            }
            _ => return None,
        };
        let (n, sh) = (&name.text, shape_tokens(*shape));
        Some(quote!(::costate_runtime::ParamInfo { name: #n, shape: #sh, kind: #kind }))
    });
    let controls = m.controls.iter().map(|c| {
        let (n, sh) = (&c.name.text, shape_tokens(c.shape));
        quote!(::costate_runtime::ControlInfo { name: #n, shape: #sh })
    });
    let functions = m.functions.iter().map(|f| {
        let n = &f.name.text;
        let kind = match f.kind {
            FunctionKind::Boundary => quote!(::costate_runtime::FunctionKind::Boundary),
            FunctionKind::Switching => quote!(::costate_runtime::FunctionKind::Switching),
        };
        quote!(::costate_runtime::FunctionInfo { name: #n, kind: #kind })
    });
    let order: Vec<String> = l.y.iter().map(|&s| g.sym_name(s).to_string()).collect();
    let param_order: Vec<String> = l.p.iter().map(|&s| g.sym_name(s).to_string()).collect();

    // rhs, jacobian, rhs + jacobian.
    let jac_flat: Vec<ExprId> = d.jacobian.iter().flatten().copied().collect();
    let pjac_flat: Vec<ExprId> = d.param_jacobian.iter().flatten().copied().collect();
    let write_dy = |i: usize| {
        let i = lit(i);
        quote!(dy[#i])
    };
    let write_jac = |i: usize| {
        let i = lit(i);
        quote!(jac[#i])
    };
    let dy_sink: Sink = (quote!(dy), dim, 0..dim);
    let jac_sink: Sink = (quote!(jac), dim * dim, 0..dim * dim);
    let (rhs_body, rhs_t) = body(
        d,
        &reads,
        &d.rhs,
        Num::F64,
        false,
        &write_dy,
        std::slice::from_ref(&dy_sink),
    );
    let (jac_body, jac_t) = body(
        d,
        &reads,
        &jac_flat,
        Num::F64,
        true,
        &write_jac,
        std::slice::from_ref(&jac_sink),
    );
    let both: Vec<ExprId> = d.rhs.iter().chain(&jac_flat).copied().collect();
    let write_both = |i: usize| {
        if i < dim {
            write_dy(i)
        } else {
            write_jac(i - dim)
        }
    };
    let (both_body, both_t) = body(
        d,
        &reads,
        &both,
        Num::F64,
        true,
        &write_both,
        &[
            dy_sink.clone(),
            (quote!(jac), dim * dim, dim..dim + dim * dim),
        ],
    );
    let (pjac_body, pjac_t) = body(
        d,
        &reads,
        &pjac_flat,
        Num::F64,
        true,
        &write_jac,
        &[(quote!(jac), dim * np, 0..dim * np)],
    );
    let out0 = |_: usize| quote!(out[0]);
    let (h_body, h_t) = body(d, &reads, &[d.hamiltonian], Num::F64, false, &out0, &[]);
    let laws: Vec<ExprId> = d.control_map.iter().map(|(_, e)| *e).collect();
    let write_u = |i: usize| {
        let i = lit(i);
        quote!(u[#i])
    };
    let (u_body, u_t) = body(
        d,
        &reads,
        &laws,
        Num::F64,
        false,
        &write_u,
        &[(quote!(u), nu, 0..nu)],
    );

    let (rhs_dual_body, rhs_dual_t) = body(
        d,
        &reads,
        &d.rhs,
        Num::Dual,
        false,
        &write_dy,
        std::slice::from_ref(&dy_sink),
    );
    let (hopen_body, hopen_t) = body(d, &reads, &[l.h], Num::Dual, false, &out0, &[]);
    let (hdual_body, hdual_t) = body(d, &reads, &[d.hamiltonian], Num::Dual, false, &out0, &[]);

    // Functions: one match arm each.
    let mut f_arms = Vec::new();
    let mut fd_arms = Vec::new();
    let mut fg_arms = Vec::new();
    let (mut f_t, mut fd_t, mut fg_t) = (false, false, false);
    let write_grad = |i: usize| {
        if i < dim {
            let i = lit(i);
            quote!(grad[#i])
        } else {
            quote!(dt[0])
        }
    };
    let mut fp_arms = Vec::new();
    let mut fp_t = false;
    let write_pgrad = |i: usize| {
        let i = lit(i);
        quote!(grad[#i])
    };
    for (k, (&f, grad)) in d.functions.iter().zip(&d.function_gradients).enumerate() {
        let (b, ut) = body(
            d,
            &reads,
            &d.function_param_gradients[k],
            Num::F64,
            true,
            &write_pgrad,
            &[(quote!(grad), np, 0..np)],
        );
        fp_t |= ut;
        let k = lit(k);
        fp_arms.push(quote!(#k => { grad.fill(0.0); #b true }));
        let (b, ut) = body(d, &reads, &[f], Num::F64, false, &out0, &[]);
        f_t |= ut;
        f_arms.push(quote!(#k => { let mut out = [0.0_f64; 1]; #b out[0] }));
        let (b, ut) = body(d, &reads, &[f], Num::Dual, false, &out0, &[]);
        fd_t |= ut;
        fd_arms.push(quote!(#k => { let mut out = [D::from(0.0); 1]; #b out[0] }));
        let (b, ut) = body(
            d,
            &reads,
            grad,
            Num::F64,
            true,
            &write_grad,
            &[(quote!(grad), dim, 0..dim)],
        );
        fg_t |= ut;
        fg_arms.push(quote!(#k => { let mut dt = [0.0_f64; 1]; grad.fill(0.0); #b dt[0] }));
    }
    // Exact for every declared function, so `true` except for an index out of
    // range (where `function` gives NaN). A model without declared functions
    // keeps the trait's default.
    let fpt = t_param(fp_t, quote!(f64));
    let function_param_gradient_fn = if fp_arms.is_empty() {
        TokenStream::new()
    } else {
        quote! {
            fn function_param_gradient(&self, k: usize, #fpt, y: &[f64], p: &[f64], grad: &mut [f64]) -> bool {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(grad.len(), #np_l);
                match k {
                    #(#fp_arms)*
                    _ => false,
                }
            }
        }
    };
    let (function_fn, function_gradient_fn, function_dual_fn) = if f_arms.is_empty() {
        (
            quote! {
                fn function(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64]) -> f64 {
                    f64::NAN
                }
            },
            quote! {
                fn function_gradient(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64], grad: &mut [f64]) -> f64 {
                    grad.fill(f64::NAN);
                    f64::NAN
                }
            },
            quote! {
                fn function_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                    &self, _k: usize, _t: D, _y: &[D], _p: &[D],
                ) -> D {
                    D::from(f64::NAN)
                }
            },
        )
    } else {
        let (ft, fdt, fgt) = (
            t_param(f_t, quote!(f64)),
            t_param(fd_t, quote!(D)),
            t_param(fg_t, quote!(f64)),
        );
        (
            quote! {
                fn function(&self, k: usize, #ft, y: &[f64], p: &[f64]) -> f64 {
                    debug_assert_eq!(y.len(), #dim_l);
                    debug_assert_eq!(p.len(), #np_l);
                    match k {
                        #(#f_arms)*
                        _ => f64::NAN,
                    }
                }
            },
            quote! {
                fn function_gradient(&self, k: usize, #fgt, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
                    debug_assert_eq!(y.len(), #dim_l);
                    debug_assert_eq!(p.len(), #np_l);
                    debug_assert_eq!(grad.len(), #dim_l);
                    match k {
                        #(#fg_arms)*
                        _ => {
                            grad.fill(f64::NAN);
                            f64::NAN
                        }
                    }
                }
            },
            quote! {
                fn function_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                    &self, k: usize, #fdt, y: &[D], p: &[D],
                ) -> D {
                    debug_assert_eq!(y.len(), #dim_l);
                    debug_assert_eq!(p.len(), #np_l);
                    match k {
                        #(#fd_arms)*
                        _ => D::from(f64::NAN),
                    }
                }
            },
        )
    };

    let (rt, jt, bt, pt, ht, ut) = (
        t_param(rhs_t, quote!(f64)),
        t_param(jac_t, quote!(f64)),
        t_param(both_t, quote!(f64)),
        t_param(pjac_t, quote!(f64)),
        t_param(h_t, quote!(f64)),
        t_param(u_t, quote!(f64)),
    );
    let (rdt, hot, hdt) = (
        t_param(rhs_dual_t, quote!(D)),
        t_param(hopen_t, quote!(D)),
        t_param(hdual_t, quote!(D)),
    );
    let audit_text = &audit.text;
    let audit_latex = &audit.latex;
    let rhs_ops = audit.rhs_ops.to_string();
    let jac_ops = audit.jacobian_ops.to_string();
    let (rhs_total, jac_total) = (audit.rhs_ops.total(), audit.jacobian_ops.total());
    let type_doc = format!(" Generated by `hamiltonian!`: implements `Model` and `DualModel` for the registered model `{name}`.");
    let checks = super::checks::emit_checks(m, d);
    let jacobian_times_fn = super::jacobian_product::emit(d);
    let sparse_fns = super::emit_sparse::emit(d);

    quote! {
        #(#doc_attrs)*
        #[doc = ""]
        #[doc = #type_doc]
        #[derive(Debug, Clone, Copy, Default)]
        pub struct #ty;

        impl #ty {
            /// The derived equations (see `Model::audit_text`).
            pub const AUDIT: &'static str = #audit_text;
            /// The derived equations as LaTeX.
            pub const AUDIT_LATEX: &'static str = #audit_latex;
            /// Operation counts of the closed-loop right-hand side.
            pub const RHS_OPS: &'static str = #rhs_ops;
            /// Operation counts of the closed-loop Jacobian.
            pub const JACOBIAN_OPS: &'static str = #jac_ops;
            /// Total operations of the right-hand side.
            pub const RHS_OP_TOTAL: usize = #rhs_total;
            /// Total operations of the Jacobian.
            pub const JACOBIAN_OP_TOTAL: usize = #jac_total;
        }

        impl ::costate_runtime::Model for #ty {
            fn name(&self) -> &'static str { #name }
            fn description(&self) -> &'static str { #desc }
            fn independent(&self) -> &'static str { #indep }
            fn states(&self) -> &'static [::costate_runtime::StateInfo] {
                const S: &[::costate_runtime::StateInfo] = &[#(#states),*];
                S
            }
            fn parameters(&self) -> &'static [::costate_runtime::ParamInfo] {
                const P: &[::costate_runtime::ParamInfo] = &[#(#params),*];
                P
            }
            fn controls(&self) -> &'static [::costate_runtime::ControlInfo] {
                const C: &[::costate_runtime::ControlInfo] = &[#(#controls),*];
                C
            }
            fn functions(&self) -> &'static [::costate_runtime::FunctionInfo] {
                const F: &[::costate_runtime::FunctionInfo] = &[#(#functions),*];
                F
            }
            fn order(&self) -> &'static [&'static str] { &[#(#order),*] }
            fn param_order(&self) -> &'static [&'static str] { &[#(#param_order),*] }
            fn dim(&self) -> usize { #dim_l }
            fn n_states(&self) -> usize { #nx_l }
            fn n_params(&self) -> usize { #np_l }
            fn n_controls(&self) -> usize { #nu_l }

            #[inline]
            fn rhs(&self, #rt, y: &[f64], p: &[f64], dy: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                #rhs_body
            }
            #[inline]
            fn jacobian(&self, #jt, y: &[f64], p: &[f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(jac.len(), #jac_len);
                jac.fill(0.0);
                #jac_body
            }
            #[inline]
            fn rhs_and_jacobian(&self, #bt, y: &[f64], p: &[f64], dy: &mut [f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                debug_assert_eq!(jac.len(), #jac_len);
                dy.fill(0.0);
                jac.fill(0.0);
                #both_body
            }
            #[inline]
            fn param_jacobian(&self, #pt, y: &[f64], p: &[f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(jac.len(), #pjac_len);
                jac.fill(0.0);
                #pjac_body
            }
            fn hamiltonian(&self, #ht, y: &[f64], p: &[f64]) -> f64 {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                let mut out = [0.0_f64; 1];
                #h_body
                out[0]
            }
            fn control_values(&self, #ut, y: &[f64], p: &[f64], u: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(u.len(), #nu_l);
                #u_body
            }
            #function_fn
            #function_gradient_fn
            #function_param_gradient_fn
            #jacobian_times_fn
            #sparse_fns
            fn audit_text(&self) -> Option<&'static str> { Some(Self::AUDIT) }
            fn audit_latex(&self) -> Option<&'static str> { Some(Self::AUDIT_LATEX) }
        }

        impl ::costate_runtime::DualModel for #ty {
            fn rhs_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #rdt, y: &[D], p: &[D], dy: &mut [D],
            ) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                #rhs_dual_body
            }
            fn hamiltonian_open_loop_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #hot, y: &[D], p: &[D], u: &[D],
            ) -> D {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(u.len(), #nu_l);
                let mut out = [D::from(0.0); 1];
                #hopen_body
                out[0]
            }
            fn hamiltonian_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #hdt, y: &[D], p: &[D],
            ) -> D {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                let mut out = [D::from(0.0); 1];
                #hdual_body
                out[0]
            }
            #function_dual_fn
        }

        #checks
    }
}
