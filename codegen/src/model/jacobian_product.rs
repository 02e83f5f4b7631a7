//! `Model::jacobian_times` for a derived model: the right-hand side and the
//! closed-loop Jacobian applied to a block of directions, `ds_c = J s_c`,
//! without forming the dense `dim x dim` matrix.
//!
//! The sparsity of `J` is known here, at macro-expansion time: each
//! structurally nonzero entry is computed once (together with the right-hand
//! side, so they share temporaries), entries equal to the same expression are
//! computed once between them, and each row of the product is a straight-line
//! sum over that row's nonzero entries only. Entries that are the literals
//! `1` and `-1` (the `x' = v` rows of every model) become an addition or a
//! subtraction of the direction's component, with no multiplication.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::{ExprId, Program, Sym};

use super::derive::Derived;

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// How one nonzero entry `J[i][j]` enters row `i` of the product.
#[derive(Clone, Copy)]
enum Coef {
    One,
    MinusOne,
    /// The entry is the value computed into local `k`.
    Local(usize),
}

fn local_ident(k: usize) -> Ident {
    Ident::new(&format!("jac_nz{k}"), Span::mixed_site())
}

/// Row `i` of the product as an expression in the direction `sc`.
fn row_sum(terms: &[(Coef, usize)], sc: &Ident) -> TokenStream {
    let mut out = TokenStream::new();
    for (n, &(coef, j)) in terms.iter().enumerate() {
        let j = lit(j);
        let (minus, term) = match coef {
            Coef::One => (false, quote!(#sc[#j])),
            Coef::MinusOne => (true, quote!(#sc[#j])),
            Coef::Local(k) => {
                let v = local_ident(k);
                (false, quote!(#v * #sc[#j]))
            }
        };
        out.extend(match (n == 0, minus) {
            (true, false) => term,
            (true, true) => quote!(-#term),
            (false, false) => quote!(+ #term),
            (false, true) => quote!(- #term),
        });
    }
    if terms.is_empty() {
        quote!(0.0)
    } else {
        out
    }
}

/// The `fn jacobian_times` item of `impl Model` for a derived model.
pub fn emit(d: &Derived) -> TokenStream {
    let l = &d.lowered;
    let g = &l.g;
    let dim = l.y.len();
    let np = l.p.len();

    // The entries to compute (deduplicated by expression) and each row's terms.
    let mut locals: Vec<ExprId> = Vec::new();
    let mut local_of: HashMap<ExprId, usize> = HashMap::new();
    let rows: Vec<Vec<(Coef, usize)>> = d
        .jacobian
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .filter_map(|(j, &e)| {
                    let coef = match g.as_const(e) {
                        Some(0.0) => return None,
                        Some(1.0) => Coef::One,
                        Some(-1.0) => Coef::MinusOne,
                        _ => Coef::Local(*local_of.entry(e).or_insert_with(|| {
                            locals.push(e);
                            locals.len() - 1
                        })),
                    };
                    Some((coef, j))
                })
                .collect()
        })
        .collect();

    // Right-hand side and the nonzero entries, as one program (shared CSE).
    let outputs: Vec<ExprId> = d.rhs.iter().chain(&locals).copied().collect();
    let prog = Program::new(g, &outputs).with_fewer_divisions();
    let used = prog.symbols();
    let mut reads: HashMap<Sym, TokenStream> = HashMap::new();
    for (i, s) in l.y.iter().enumerate() {
        let i = lit(i);
        reads.insert(*s, quote!(y[#i]));
    }
    for (i, s) in l.p.iter().enumerate() {
        let i = lit(i);
        reads.insert(*s, quote!(p[#i]));
    }
    reads.insert(l.t, quote!(t));
    // The closed-loop system reads only (independent, y, p); anything else
    // would be a derivation bug, and NaN makes it visible in the checks.
    let read = |s: Sym| reads.get(&s).cloned().unwrap_or_else(|| quote!(f64::NAN));
    let write = |i: usize| {
        if i < dim {
            let i = lit(i);
            quote!(dy[#i])
        } else {
            let v = local_ident(i - dim);
            quote!(#v)
        }
    };
    let statements = prog.emit_f64(&read, &write);
    let declare = (0..locals.len()).map(|k| {
        let v = local_ident(k);
        quote!(let #v: f64;)
    });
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

    let sc = Ident::new("sc", Span::mixed_site());
    let dsc = Ident::new("dsc", Span::mixed_site());
    let row_stmts = rows.iter().enumerate().map(|(i, terms)| {
        let i = lit(i);
        let sum = row_sum(terms, &sc);
        quote!(#dsc[#i] = #sum;)
    });
    let (dim_l, np_l, jac_len) = (lit(dim), lit(np), lit(dim * dim));
    quote! {
        #[inline]
        #[allow(clippy::too_many_arguments)]
        fn jacobian_times(
            &self,
            #t_arg,
            y: &[f64],
            p: &[f64],
            s: &[f64],
            cols: usize,
            dy: &mut [f64],
            ds: &mut [f64],
            _jac: &mut [f64],
        ) {
            debug_assert_eq!(y.len(), #dim_l);
            debug_assert_eq!(p.len(), #np_l);
            debug_assert_eq!(dy.len(), #dim_l);
            debug_assert!(s.len() >= #dim_l * cols && ds.len() >= #dim_l * cols);
            debug_assert_eq!(_jac.len(), #jac_len);
            #reslice
            let dy = &mut dy[..#dim_l];
            #(#declare)*
            #statements
            let (s, ds) = (&s[..#dim_l * cols], &mut ds[..#dim_l * cols]);
            for (#sc, #dsc) in s.chunks_exact(#dim_l).zip(ds.chunks_exact_mut(#dim_l)) {
                let (#sc, #dsc) = (&#sc[..#dim_l], &mut #dsc[..#dim_l]);
                #(#row_stmts)*
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use proc_macro2::{Ident, Span};

    use super::super::spec::*;
    use super::super::{derive, validate};

    fn loc() -> Loc {
        Loc::at(Span::call_site())
    }
    fn var(s: &str) -> Expr {
        Expr::Name(Name::new(s, Span::call_site()))
    }
    fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
        Expr::Binary {
            op,
            lhs: Box::new(a),
            rhs: Box::new(b),
            op_loc: loc(),
        }
    }
    fn state(x: &str, lam: &str) -> Decl {
        Decl::State {
            name: Name::new(x, Span::call_site()),
            costate: Some(Name::new(lam, Span::call_site())),
            shape: Shape::Scalar,
        }
    }

    /// The oscillator `H = lam_x v - k x lam_v`: `J` has the literal entries
    /// `dx'/dv = 1` and `dlam_v'/dlam_x = -1`, and `-k`, `k` elsewhere.
    #[test]
    fn unit_entries_are_additions_and_only_nonzero_entries_are_computed() {
        use BinOp::*;
        let spec = ModelSpec {
            doc: vec![" Oscillator.".into()],
            type_name: Ident::new("Osc", Span::call_site()),
            name: "osc".into(),
            name_loc: loc(),
            decls: vec![
                Decl::Independent {
                    name: Name::new("t", Span::call_site()),
                    keyword: loc(),
                },
                Decl::Param {
                    name: Name::new("k", Span::call_site()),
                    shape: Shape::Scalar,
                },
                state("x", "lam_x"),
                state("v", "lam_v"),
                Decl::Hamiltonian {
                    keyword: loc(),
                    value: bin(
                        Sub,
                        bin(Mul, var("lam_x"), var("v")),
                        bin(Mul, bin(Mul, var("k"), var("x")), var("lam_v")),
                    ),
                },
            ],
            header_loc: loc(),
        };
        let d = derive::derive(&validate::validate(&spec).unwrap());
        let code = super::emit(&d).to_string().replace(' ', "");
        // y = (x, v, lam_x, lam_v): x' = v, v' = -k x, lam_x' = k lam_v, lam_v' = -lam_x.
        assert!(code.contains("dsc[0]=sc[1];"), "{code}");
        assert!(code.contains("dsc[3]=-sc[2];"), "{code}");
        assert!(code.contains("dsc[1]=jac_nz0*sc[0];"), "{code}");
        assert!(code.contains("dsc[2]=jac_nz1*sc[3];"), "{code}");
        // Two computed entries (-k and k), nothing for the zeros or the units.
        assert!(
            code.contains("letjac_nz1:f64;") && !code.contains("jac_nz2"),
            "{code}"
        );
    }
}
