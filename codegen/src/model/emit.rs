//! The generated Rust: the model type, `impl Model`, `impl DualModel`, the
//! audit constants and the `#[cfg(test)]` checks. Generated code refers to the
//! runtime by path (`::costate_runtime::...`), so codegen does not depend on it.

use std::collections::HashMap;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::recip::Goal;
use crate::{ExprId, Program, Sym};

use super::audit::Audit;
use super::derive::Derived;
use super::spec::{Decl, FunctionKind, Shape};
use super::validate::Checked;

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
/// Largest right-hand side (operations of the emitted program) that
/// is always inlined into its callers.
const INLINE_ALWAYS_OPS: usize = 400;

#[derive(Clone, Copy)]
enum Num {
    F64,
    /// `f64` for the right-hand side, whose evaluations follow one another
    /// through the integrator's stages ([`crate::recip::Goal::Latency`]).
    F64Chained,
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
///
/// Returns the statements, whether they read the independent variable, and
/// the emitted program's operation count.
fn body(
    d: &Derived,
    reads: &Reads,
    outputs: &[ExprId],
    num: Num,
    skip_zeros: bool,
    write: &dyn Fn(usize) -> TokenStream,
    sinks: &[Sink],
) -> (TokenStream, bool, usize) {
    let l = &d.lowered;
    let g = &l.g;
    let kept: Vec<usize> = (0..outputs.len())
        .filter(|&i| !(skip_zeros && g.as_const(outputs[i]) == Some(0.0)))
        .collect();
    let outs: Vec<ExprId> = kept.iter().map(|&i| outputs[i]).collect();
    let prog = Program::new(g, &outs);
    // The f64 code is what the integrators run; the dual bodies serve the
    // checks and keep the plain quotients.
    let prog = match num {
        Num::F64 => prog.with_fewer_divisions(),
        Num::F64Chained => prog.with_fewer_divisions_for(Goal::Latency),
        Num::Dual => prog,
    };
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
        Num::F64 | Num::F64Chained => prog.emit_f64(&read, &write_kept),
        Num::Dual => prog.emit_dual(&read, &write_kept, &quote!(D)),
    });
    (tokens, uses_t, prog.op_count().total())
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

/// What every generated item needs: the model, its derivation, how symbols
/// are read, and the dimensions as literals.
struct Emitter<'c, 'a> {
    m: &'c Checked<'a>,
    d: &'c Derived,
    reads: Reads,
    dim: usize,
    np: usize,
    nu: usize,
}

/// Writes output `i` of a program to `slice[i]`.
fn write_to(slice: TokenStream) -> impl Fn(usize) -> TokenStream {
    move |i| {
        let i = lit(i);
        quote!(#slice[#i])
    }
}

fn out0(_: usize) -> TokenStream {
    quote!(out[0])
}

/// The bodies of the function methods (`function`, `function_dual`,
/// `function_gradient`, `function_param_gradient`): one match arm per declared
/// function each, and whether each method reads `t`.
struct FunctionArms {
    value: Vec<TokenStream>,
    dual: Vec<TokenStream>,
    gradient: Vec<TokenStream>,
    param_gradient: Vec<TokenStream>,
    value_t: bool,
    dual_t: bool,
    gradient_t: bool,
    param_gradient_t: bool,
}

/// Emits everything for a derived model.
pub fn emit(m: &Checked, d: &Derived, audit: &Audit) -> TokenStream {
    let l = &d.lowered;
    let e = Emitter {
        m,
        d,
        reads: Reads::new(d),
        dim: l.y.len(),
        np: l.p.len(),
        nu: l.u.len(),
    };
    let type_item = e.type_item();
    let audit_consts = e.audit_consts(audit);
    // The function bodies are built once: `function_dual` shares the pass.
    let arms = e.function_arms();
    let model_impl = e.model_impl(&arms);
    let dual_model_impl = e.dual_model_impl(&arms);
    let checks = super::generated_tests::emit_generated_tests(m, d);
    quote! {
        #type_item
        #audit_consts
        #model_impl
        #dual_model_impl
        #checks
    }
}

impl Emitter<'_, '_> {
    fn body(
        &self,
        outputs: &[ExprId],
        num: Num,
        skip_zeros: bool,
        write: &dyn Fn(usize) -> TokenStream,
        sinks: &[Sink],
    ) -> (TokenStream, bool) {
        let (tokens, uses_t, _) = body(self.d, &self.reads, outputs, num, skip_zeros, write, sinks);
        (tokens, uses_t)
    }

    fn dy_sink(&self) -> Sink {
        (quote!(dy), self.dim, 0..self.dim)
    }

    fn jac_flat(&self) -> Vec<ExprId> {
        self.d.jacobian.iter().flatten().copied().collect()
    }

    /// The unit struct, with the model's doc comment.
    fn type_item(&self) -> TokenStream {
        let spec = self.m.spec;
        let ty = &spec.type_name;
        let name = &spec.name;
        let doc_attrs = spec.doc.iter().map(|line| quote!(#[doc = #line]));
        let type_doc = format!(" Generated by `hamiltonian!`: implements `Model` and `DualModel` for the registered model `{name}`.");
        quote! {
            #(#doc_attrs)*
            #[doc = ""]
            #[doc = #type_doc]
            #[derive(Debug, Clone, Copy, Default)]
            pub struct #ty;
        }
    }

    /// The audit text, LaTeX and operation counts as associated constants.
    fn audit_consts(&self, audit: &Audit) -> TokenStream {
        let ty = &self.m.spec.type_name;
        let audit_text = &audit.text;
        let audit_latex = &audit.latex;
        let rhs_ops = audit.rhs_ops.to_string();
        let jac_ops = audit.jacobian_ops.to_string();
        let (rhs_total, jac_total) = (audit.rhs_ops.total(), audit.jacobian_ops.total());
        let ranges = self.sample_ranges();
        quote! {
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
                /// Where the model is meant to be evaluated, by declared name
                /// (`name`, low, high), for tools that sample it (`costate
                /// verify`): the `sample` ranges, and the defaults of the
                /// generated tests (0.5..1.5, the independent variable 0..1)
                /// for names without one.
                pub const SAMPLE_RANGES: &'static [(&'static str, f64, f64)] = &[#(#ranges),*];
            }
        }
    }

    /// `(name, low, high)` for the independent variable, each state, costate,
    /// parameter and input.
    fn sample_ranges(&self) -> Vec<TokenStream> {
        let m = self.m;
        let range = |name: &str, default: (f64, f64)| {
            let (lo, hi) = m.samples.get(name).copied().unwrap_or(default);
            quote!((#name, #lo, #hi))
        };
        let mut out = vec![range(&m.independent.text, (0.0, 1.0))];
        for s in &m.states {
            out.push(range(&s.name.text, (0.5, 1.5)));
            out.push(range(&s.costate.text, (0.5, 1.5)));
        }
        for (name, _) in m.params.iter().chain(&m.inputs) {
            out.push(range(&name.text, (0.5, 1.5)));
        }
        out
    }

    /// `impl Model`: the static descriptions, then one method per item.
    fn model_impl(&self, arms: &FunctionArms) -> TokenStream {
        let ty = &self.m.spec.type_name;
        let descriptions = self.descriptions();
        let rhs_fn = self.rhs_fn();
        let jacobian_fn = self.jacobian_fn();
        let rhs_and_jacobian_fn = self.rhs_and_jacobian_fn();
        let param_jacobian_fn = self.param_jacobian_fn();
        let hamiltonian_fn = self.hamiltonian_fn();
        let control_values_fn = self.control_values_fn();
        let function_fn = self.function_fn(arms);
        let function_gradient_fn = self.function_gradient_fn(arms);
        let function_param_gradient_fn = self.function_param_gradient_fn(arms);
        let jacobian_times_fn = super::jacobian_product::emit(self.d);
        let sparse_fns = super::emit_sparse::emit(self.d);
        quote! {
            impl ::costate_runtime::Model for #ty {
                #descriptions
                #rhs_fn
                #jacobian_fn
                #rhs_and_jacobian_fn
                #param_jacobian_fn
                #hamiltonian_fn
                #control_values_fn
                #function_fn
                #function_gradient_fn
                #function_param_gradient_fn
                #jacobian_times_fn
                #sparse_fns
                fn sample_ranges(&self) -> &'static [(&'static str, f64, f64)] { Self::SAMPLE_RANGES }
                fn audit_text(&self) -> Option<&'static str> { Some(Self::AUDIT) }
                fn audit_latex(&self) -> Option<&'static str> { Some(Self::AUDIT_LATEX) }
            }
        }
    }

    /// Names, shapes, order and dimensions (`name` through `n_controls`).
    fn descriptions(&self) -> TokenStream {
        let (m, spec) = (self.m, self.m.spec);
        let g = &self.d.lowered.g;
        let l = &self.d.lowered;
        let name = &spec.name;
        let desc = description(&spec.doc);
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
        let (dim_l, np_l, nu_l, nx_l) =
            (lit(self.dim), lit(self.np), lit(self.nu), lit(self.dim / 2));
        quote! {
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
        }
    }

    fn rhs_fn(&self) -> TokenStream {
        let (b, t, ops) = body(
            self.d,
            &self.reads,
            &self.d.rhs,
            Num::F64Chained,
            false,
            &write_to(quote!(dy)),
            std::slice::from_ref(&self.dy_sink()),
        );
        let rt = t_param(t, quote!(f64));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        // A small right-hand side is inlined into the integrator's step, so
        // that it is compiled into the step's AVX copy and its chain of
        // latencies overlaps the stage arithmetic (Bryson-Ho with Vern9:
        // 4 % faster, BENCHMARKS.md); a large one is left to the compiler,
        // since each of the integrators' call sites would get a copy.
        let inline = if ops <= INLINE_ALWAYS_OPS {
            quote!(#[inline(always)])
        } else {
            quote!(#[inline])
        };
        quote! {
            #inline
            fn rhs(&self, #rt, y: &[f64], p: &[f64], dy: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                #b
            }
        }
    }

    fn jacobian_fn(&self) -> TokenStream {
        let dim = self.dim;
        let jac_sink: Sink = (quote!(jac), dim * dim, 0..dim * dim);
        let (b, t) = self.body(
            &self.jac_flat(),
            Num::F64,
            true,
            &write_to(quote!(jac)),
            std::slice::from_ref(&jac_sink),
        );
        let jt = t_param(t, quote!(f64));
        let (dim_l, np_l, jac_len) = (lit(dim), lit(self.np), lit(dim * dim));
        quote! {
            #[inline]
            fn jacobian(&self, #jt, y: &[f64], p: &[f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(jac.len(), #jac_len);
                jac.fill(0.0);
                #b
            }
        }
    }

    fn rhs_and_jacobian_fn(&self) -> TokenStream {
        let dim = self.dim;
        let both: Vec<ExprId> = self.d.rhs.iter().chain(&self.jac_flat()).copied().collect();
        let (write_dy, write_jac) = (write_to(quote!(dy)), write_to(quote!(jac)));
        let write_both = |i: usize| {
            if i < dim {
                write_dy(i)
            } else {
                write_jac(i - dim)
            }
        };
        let (b, t) = self.body(
            &both,
            Num::F64,
            true,
            &write_both,
            &[
                self.dy_sink(),
                (quote!(jac), dim * dim, dim..dim + dim * dim),
            ],
        );
        let bt = t_param(t, quote!(f64));
        let (dim_l, np_l, jac_len) = (lit(dim), lit(self.np), lit(dim * dim));
        quote! {
            #[inline]
            fn rhs_and_jacobian(&self, #bt, y: &[f64], p: &[f64], dy: &mut [f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                debug_assert_eq!(jac.len(), #jac_len);
                dy.fill(0.0);
                jac.fill(0.0);
                #b
            }
        }
    }

    fn param_jacobian_fn(&self) -> TokenStream {
        let (dim, np) = (self.dim, self.np);
        let pjac_flat: Vec<ExprId> = self.d.param_jacobian.iter().flatten().copied().collect();
        let (b, t) = self.body(
            &pjac_flat,
            Num::F64,
            true,
            &write_to(quote!(jac)),
            &[(quote!(jac), dim * np, 0..dim * np)],
        );
        let pt = t_param(t, quote!(f64));
        let (dim_l, np_l, pjac_len) = (lit(dim), lit(np), lit(dim * np));
        quote! {
            #[inline]
            fn param_jacobian(&self, #pt, y: &[f64], p: &[f64], jac: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(jac.len(), #pjac_len);
                jac.fill(0.0);
                #b
            }
        }
    }

    fn hamiltonian_fn(&self) -> TokenStream {
        let (b, t) = self.body(&[self.d.hamiltonian], Num::F64, false, &out0, &[]);
        let ht = t_param(t, quote!(f64));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        quote! {
            fn hamiltonian(&self, #ht, y: &[f64], p: &[f64]) -> f64 {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                let mut out = [0.0_f64; 1];
                #b
                out[0]
            }
        }
    }

    fn control_values_fn(&self) -> TokenStream {
        let nu = self.nu;
        let laws: Vec<ExprId> = self.d.control_map.iter().map(|(_, e)| *e).collect();
        let (b, t) = self.body(
            &laws,
            Num::F64,
            false,
            &write_to(quote!(u)),
            &[(quote!(u), nu, 0..nu)],
        );
        let ut = t_param(t, quote!(f64));
        let (dim_l, np_l, nu_l) = (lit(self.dim), lit(self.np), lit(nu));
        quote! {
            fn control_values(&self, #ut, y: &[f64], p: &[f64], u: &mut [f64]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(u.len(), #nu_l);
                #b
            }
        }
    }

    fn function_arms(&self) -> FunctionArms {
        let (d, dim, np) = (self.d, self.dim, self.np);
        let mut a = FunctionArms {
            value: Vec::new(),
            dual: Vec::new(),
            gradient: Vec::new(),
            param_gradient: Vec::new(),
            value_t: false,
            dual_t: false,
            gradient_t: false,
            param_gradient_t: false,
        };
        let write_grad = |i: usize| {
            if i < dim {
                let i = lit(i);
                quote!(grad[#i])
            } else {
                quote!(dt[0])
            }
        };
        let write_pgrad = write_to(quote!(grad));
        for (k, (&f, grad)) in d.functions.iter().zip(&d.function_gradients).enumerate() {
            let (b, ut) = self.body(
                &d.function_param_gradients[k],
                Num::F64,
                true,
                &write_pgrad,
                &[(quote!(grad), np, 0..np)],
            );
            a.param_gradient_t |= ut;
            let k = lit(k);
            a.param_gradient
                .push(quote!(#k => { grad.fill(0.0); #b true }));
            let (b, ut) = self.body(&[f], Num::F64, false, &out0, &[]);
            a.value_t |= ut;
            a.value
                .push(quote!(#k => { let mut out = [0.0_f64; 1]; #b out[0] }));
            let (b, ut) = self.body(&[f], Num::Dual, false, &out0, &[]);
            a.dual_t |= ut;
            a.dual
                .push(quote!(#k => { let mut out = [D::from(0.0); 1]; #b out[0] }));
            let (b, ut) = self.body(
                grad,
                Num::F64,
                true,
                &write_grad,
                &[(quote!(grad), dim, 0..dim)],
            );
            a.gradient_t |= ut;
            a.gradient
                .push(quote!(#k => { let mut dt = [0.0_f64; 1]; grad.fill(0.0); #b dt[0] }));
        }
        a
    }

    fn function_fn(&self, a: &FunctionArms) -> TokenStream {
        if a.value.is_empty() {
            return quote! {
                fn function(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64]) -> f64 {
                    f64::NAN
                }
            };
        }
        let ft = t_param(a.value_t, quote!(f64));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        let arms = &a.value;
        quote! {
            fn function(&self, k: usize, #ft, y: &[f64], p: &[f64]) -> f64 {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                match k {
                    #(#arms)*
                    _ => f64::NAN,
                }
            }
        }
    }

    fn function_gradient_fn(&self, a: &FunctionArms) -> TokenStream {
        if a.gradient.is_empty() {
            return quote! {
                fn function_gradient(&self, _k: usize, _t: f64, _y: &[f64], _p: &[f64], grad: &mut [f64]) -> f64 {
                    grad.fill(f64::NAN);
                    f64::NAN
                }
            };
        }
        let fgt = t_param(a.gradient_t, quote!(f64));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        let arms = &a.gradient;
        quote! {
            fn function_gradient(&self, k: usize, #fgt, y: &[f64], p: &[f64], grad: &mut [f64]) -> f64 {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(grad.len(), #dim_l);
                match k {
                    #(#arms)*
                    _ => {
                        grad.fill(f64::NAN);
                        f64::NAN
                    }
                }
            }
        }
    }

    /// Exact for every declared function, so `true` except for an index out of
    /// range (where `function` gives NaN). A model without declared functions
    /// keeps the trait's default.
    fn function_param_gradient_fn(&self, a: &FunctionArms) -> TokenStream {
        if a.param_gradient.is_empty() {
            return TokenStream::new();
        }
        let fpt = t_param(a.param_gradient_t, quote!(f64));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        let arms = &a.param_gradient;
        quote! {
            fn function_param_gradient(&self, k: usize, #fpt, y: &[f64], p: &[f64], grad: &mut [f64]) -> bool {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(grad.len(), #np_l);
                match k {
                    #(#arms)*
                    _ => false,
                }
            }
        }
    }

    /// `impl DualModel`: the right-hand side, the open- and closed-loop
    /// Hamiltonians and the functions over dual numbers.
    fn dual_model_impl(&self, arms: &FunctionArms) -> TokenStream {
        let ty = &self.m.spec.type_name;
        let rhs_dual_fn = self.rhs_dual_fn();
        let hamiltonian_open_loop_dual_fn = self.hamiltonian_open_loop_dual_fn();
        let hamiltonian_dual_fn = self.hamiltonian_dual_fn();
        let function_dual_fn = self.function_dual_fn(arms);
        quote! {
            impl ::costate_runtime::DualModel for #ty {
                #rhs_dual_fn
                #hamiltonian_open_loop_dual_fn
                #hamiltonian_dual_fn
                #function_dual_fn
            }
        }
    }

    fn rhs_dual_fn(&self) -> TokenStream {
        let (b, t) = self.body(
            &self.d.rhs,
            Num::Dual,
            false,
            &write_to(quote!(dy)),
            std::slice::from_ref(&self.dy_sink()),
        );
        let rdt = t_param(t, quote!(D));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        quote! {
            fn rhs_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #rdt, y: &[D], p: &[D], dy: &mut [D],
            ) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(dy.len(), #dim_l);
                #b
            }
        }
    }

    fn hamiltonian_open_loop_dual_fn(&self) -> TokenStream {
        let (b, t) = self.body(&[self.d.lowered.h], Num::Dual, false, &out0, &[]);
        let hot = t_param(t, quote!(D));
        let (dim_l, np_l, nu_l) = (lit(self.dim), lit(self.np), lit(self.nu));
        quote! {
            fn hamiltonian_open_loop_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #hot, y: &[D], p: &[D], u: &[D],
            ) -> D {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                debug_assert_eq!(u.len(), #nu_l);
                let mut out = [D::from(0.0); 1];
                #b
                out[0]
            }
        }
    }

    fn hamiltonian_dual_fn(&self) -> TokenStream {
        let (b, t) = self.body(&[self.d.hamiltonian], Num::Dual, false, &out0, &[]);
        let hdt = t_param(t, quote!(D));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        quote! {
            fn hamiltonian_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, #hdt, y: &[D], p: &[D],
            ) -> D {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                let mut out = [D::from(0.0); 1];
                #b
                out[0]
            }
        }
    }

    fn function_dual_fn(&self, a: &FunctionArms) -> TokenStream {
        if a.dual.is_empty() {
            return quote! {
                fn function_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                    &self, _k: usize, _t: D, _y: &[D], _p: &[D],
                ) -> D {
                    D::from(f64::NAN)
                }
            };
        }
        let fdt = t_param(a.dual_t, quote!(D));
        let (dim_l, np_l) = (lit(self.dim), lit(self.np));
        let arms = &a.dual;
        quote! {
            fn function_dual<D: ::costate_runtime::num_dual::DualNum<Primitive = f64> + Copy>(
                &self, k: usize, #fdt, y: &[D], p: &[D],
            ) -> D {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(p.len(), #np_l);
                match k {
                    #(#arms)*
                    _ => D::from(f64::NAN),
                }
            }
        }
    }
}
