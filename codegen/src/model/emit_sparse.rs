//! `Model::jacobian_pattern` and `Model::rhs_and_jacobian_sparse` for a
//! derived model: the right-hand side fused with the structurally nonzero
//! Jacobian entries, written as a compressed list of values.
//!
//! The structure is known at macro-expansion time: the entries that are not
//! the literal `0` after simplification, row by row (the order of
//! `jacobian_pattern`). Rhs and entries are one straight-line program, so
//! they share every temporary, and nothing is zero-filled: the dense
//! `rhs_and_jacobian` has to clear `dim * dim` slots first.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::{ExprId, Func, Node, Op2, Program, Sym};

use super::derive::Derived;

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// The two items of `impl Model`: the pattern and the fused evaluation.
pub fn emit(d: &Derived) -> TokenStream {
    let l = &d.lowered;
    let g = &l.g;
    let dim = l.y.len();
    let np = l.p.len();
    let mut pattern: Vec<(u32, u32)> = Vec::new();
    let mut entries: Vec<ExprId> = Vec::new();
    for (i, row) in d.jacobian.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            if g.as_const(e) != Some(0.0) {
                pattern.push((i as u32, j as u32));
                entries.push(e);
            }
        }
    }
    let nnz = entries.len();
    let outputs: Vec<ExprId> = d.rhs.iter().chain(&entries).copied().collect();
    let prog = Program::new(g, &outputs).with_fewer_divisions();
    let used = prog.symbols();
    let read = |s: Sym| -> TokenStream {
        if let Some(i) = l.y.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(y[#i])
        } else if let Some(i) = l.p.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(p[#i])
        } else if s == l.t {
            quote!(t)
        } else {
            // The closed-loop system reads only (independent, y, p).
            quote!(f64::NAN)
        }
    };
    let write = |i: usize| {
        if i < dim {
            let i = lit(i);
            quote!(dy[#i])
        } else {
            let k = lit(i - dim);
            quote!(values[#k])
        }
    };
    let statements = prog.emit_f64(&read, &write);
    let mut reslice = TokenStream::new();
    for (slice, syms) in [(quote!(y), &l.y), (quote!(p), &l.p)] {
        if used.iter().any(|s| syms.contains(s)) {
            let n = lit(syms.len());
            reslice.extend(quote!(let #slice = &#slice[..#n];));
        }
    }
    let t_arg = if used.contains(&l.t) {
        quote!(t: f64)
    } else {
        quote!(_t: f64)
    };
    let x4 = emit_x4(d, &outputs, &used, dim, np, nnz);
    let rhs_x4 = emit_rhs_x4(d, dim, np);
    let rows = pattern.iter().map(|&(i, _)| Literal::u32_unsuffixed(i));
    let cols = pattern.iter().map(|&(_, j)| Literal::u32_unsuffixed(j));
    let (dim_l, np_l, nnz_l) = (lit(dim), lit(np), lit(nnz));
    quote! {
        #[inline]
        fn jacobian_pattern(&self) -> Option<&'static [(u32, u32)]> {
            const PATTERN: &[(u32, u32)] = &[#((#rows, #cols)),*];
            Some(PATTERN)
        }
        #[inline]
        fn rhs_and_jacobian_sparse(&self, #t_arg, y: &[f64], p: &[f64], dy: &mut [f64], values: &mut [f64]) {
            debug_assert_eq!(y.len(), #dim_l);
            debug_assert_eq!(p.len(), #np_l);
            debug_assert_eq!(dy.len(), #dim_l);
            debug_assert_eq!(values.len(), #nnz_l);
            #reslice
            let dy = &mut dy[..#dim_l];
            let values = &mut values[..#nnz_l];
            #statements
        }
        #x4
        #rhs_x4
    }
}

/// Whether every operation of the program acts lane by lane on
/// `costate_runtime::lanes::F64x4` (the dual-number emission of `min`,
/// `max`, `sign`, `atan2` and variable powers compares or branches on one
/// value, which four lanes do not have).
fn lane_wise(g: &crate::Graph, outputs: &[ExprId]) -> bool {
    g.reachable(outputs).into_iter().all(|e| match g.node(e) {
        Node::Call(Func::Sign, _) => false,
        Node::Bin(Op2::Min | Op2::Max | Op2::Atan2, _, _) => false,
        Node::Bin(Op2::Powf, _, b) => g.as_const(b).is_some(),
        _ => true,
    })
}

/// `fn rhs_and_jacobian_sparse_x4`: the same program over four lanes, or
/// four scalar calls through stack buffers when an operation is not lane-wise.
fn emit_x4(
    d: &Derived,
    outputs: &[ExprId],
    used: &[Sym],
    dim: usize,
    np: usize,
    nnz: usize,
) -> TokenStream {
    let l = &d.lowered;
    let g = &l.g;
    let lanes = quote!(::costate_runtime::lanes::F64x4);
    let (dim_l, np_l, nnz_l) = (lit(dim), lit(np), lit(nnz));
    if !lane_wise(g, outputs) {
        // Four scalar calls through stack buffers of the known sizes (the
        // trait's default would allocate them).
        return quote! {
            #[inline]
            fn rhs_and_jacobian_sparse_x4(&self, t: f64, y: &[#lanes], p: &[f64], dy: &mut [#lanes], values: &mut [#lanes]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(dy.len(), #dim_l);
                debug_assert_eq!(values.len(), #nnz_l);
                let (mut yl, mut dyl, mut vl) = ([0.0_f64; #dim_l], [0.0_f64; #dim_l], [0.0_f64; #nnz_l]);
                for lane in 0..4 {
                    for (a, b) in yl.iter_mut().zip(y) {
                        *a = b.0[lane];
                    }
                    ::costate_runtime::Model::rhs_and_jacobian_sparse(self, t, &yl, p, &mut dyl, &mut vl);
                    for (a, b) in dy.iter_mut().zip(&dyl) {
                        a.0[lane] = *b;
                    }
                    for (a, b) in values.iter_mut().zip(&vl) {
                        a.0[lane] = *b;
                    }
                }
            }
        };
    }
    let prog = Program::new(g, outputs).with_fewer_divisions();
    let read = |s: Sym| -> TokenStream {
        if let Some(i) = l.y.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(y[#i])
        } else if let Some(i) = l.p.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(#lanes::splat(p[#i]))
        } else if s == l.t {
            quote!(#lanes::splat(t))
        } else {
            quote!(#lanes::splat(f64::NAN))
        }
    };
    let write = |i: usize| {
        if i < dim {
            let i = lit(i);
            quote!(dy[#i])
        } else {
            let k = lit(i - dim);
            quote!(values[#k])
        }
    };
    let statements = prog.emit_dual(&read, &write, &lanes);
    let mut reslice = TokenStream::new();
    for (slice, syms) in [(quote!(y), &l.y), (quote!(p), &l.p)] {
        if used.iter().any(|s| syms.contains(s)) {
            let n = lit(syms.len());
            reslice.extend(quote!(let #slice = &#slice[..#n];));
        }
    }
    let t_arg = if used.contains(&l.t) {
        quote!(t: f64)
    } else {
        quote!(_t: f64)
    };
    quote! {
        #[inline]
        fn rhs_and_jacobian_sparse_x4(&self, #t_arg, y: &[#lanes], p: &[f64], dy: &mut [#lanes], values: &mut [#lanes]) {
            debug_assert_eq!(y.len(), #dim_l);
            debug_assert_eq!(p.len(), #np_l);
            debug_assert_eq!(dy.len(), #dim_l);
            debug_assert_eq!(values.len(), #nnz_l);
            #reslice
            let dy = &mut dy[..#dim_l];
            let values = &mut values[..#nnz_l];
            #statements
        }
    }
}

/// `fn rhs_x4`: the right-hand side alone over four lanes, each lane at its
/// own time (four trajectories of a lane-parallel integrator), or four
/// scalar calls through stack buffers when an operation is not lane-wise.
fn emit_rhs_x4(d: &Derived, dim: usize, np: usize) -> TokenStream {
    let l = &d.lowered;
    let g = &l.g;
    let lanes = quote!(::costate_runtime::lanes::F64x4);
    let (dim_l, np_l) = (lit(dim), lit(np));
    if !lane_wise(g, &d.rhs) {
        return quote! {
            #[inline]
            fn rhs_x4(&self, t: #lanes, y: &[#lanes], p: &[f64], dy: &mut [#lanes]) {
                debug_assert_eq!(y.len(), #dim_l);
                debug_assert_eq!(dy.len(), #dim_l);
                let (mut yl, mut dyl) = ([0.0_f64; #dim_l], [0.0_f64; #dim_l]);
                for lane in 0..4 {
                    for (a, b) in yl.iter_mut().zip(y) {
                        *a = b.0[lane];
                    }
                    ::costate_runtime::Model::rhs(self, t.0[lane], &yl, p, &mut dyl);
                    for (a, b) in dy.iter_mut().zip(&dyl) {
                        a.0[lane] = *b;
                    }
                }
            }
        };
    }
    let prog = Program::new(g, &d.rhs).with_fewer_divisions();
    let used = prog.symbols();
    let read = |s: Sym| -> TokenStream {
        if let Some(i) = l.y.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(y[#i])
        } else if let Some(i) = l.p.iter().position(|&x| x == s) {
            let i = lit(i);
            quote!(#lanes::splat(p[#i]))
        } else if s == l.t {
            quote!(t)
        } else {
            quote!(#lanes::splat(f64::NAN))
        }
    };
    let write = |i: usize| {
        let i = lit(i);
        quote!(dy[#i])
    };
    let statements = prog.emit_dual(&read, &write, &lanes);
    let mut reslice = TokenStream::new();
    for (slice, syms) in [(quote!(y), &l.y), (quote!(p), &l.p)] {
        if used.iter().any(|s| syms.contains(s)) {
            let n = lit(syms.len());
            reslice.extend(quote!(let #slice = &#slice[..#n];));
        }
    }
    let t_arg = if used.contains(&l.t) {
        quote!(t: #lanes)
    } else {
        quote!(_t: #lanes)
    };
    // Inlined into the integrator's step, which may be compiled for wider
    // vectors than the baseline target (see `costate_runtime::integrate`).
    quote! {
        #[inline(always)]
        fn rhs_x4(&self, #t_arg, y: &[#lanes], p: &[f64], dy: &mut [#lanes]) {
            debug_assert_eq!(y.len(), #dim_l);
            debug_assert_eq!(p.len(), #np_l);
            debug_assert_eq!(dy.len(), #dim_l);
            #reslice
            let dy = &mut dy[..#dim_l];
            #statements
        }
    }
}
