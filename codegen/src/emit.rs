//! Emission of a [`Program`] as Rust statements (`proc_macro2::TokenStream`).
//!
//! * [`Program::emit_f64`]: `let` bindings of `f64` temporaries, then one
//!   assignment per output; nothing allocates.
//! * [`Program::emit_dual`]: the same schedule for a generic scalar `D:
//!   num_dual::DualNum<Primitive = f64> + Copy`. Constants become `D::from(c)`,
//!   except as an operand of `+ - * /` with a `D` on the left, where the `f64`
//!   itself is used (`x * 2.0f64`: cheaper, and exact since `+` and `*` commute
//!   in IEEE arithmetic). `powf` with a non-constant exponent is `powd`,
//!   `min`/`max` compare real parts, `sign(x)` is `D::from(x.re().signum())`,
//!   and `atan2` is regular at `x = 0` (num-dual's own is not, see below).
//!
//! The temporaries are named `t0, t1, ...` with [`Span::mixed_site`] hygiene,
//! so inside a macro expansion they cannot capture or shadow the caller's names.
//! Evaluation order is the interpreter's: operands of non-associative floating
//! point operations are parenthesized exactly as the tree nests.

use proc_macro2::{Delimiter, Ident, Literal, Span, TokenStream, TokenTree};
use quote::quote;

use crate::cse::Program;
use crate::ir::{Func, Op2, Sym};
use crate::render::{Piece, Prec, Style};

struct Rust<'a> {
    read: &'a dyn Fn(Sym) -> TokenStream,
    /// The dual scalar type as a path prefix (`D` or `<a::B<C>>`), or `None` for `f64`.
    dual: Option<TokenStream>,
}

/// `c` as an `f64` expression.
fn f64_lit(c: f64) -> Piece<TokenStream> {
    if c.is_nan() {
        Piece::new(quote!(f64::NAN), Prec::Atom)
    } else if c.is_infinite() {
        let t = if c > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
        Piece::new(t, Prec::Atom)
    } else if c < 0.0 {
        let l = Literal::f64_suffixed(-c);
        Piece::new(quote!(-#l), Prec::Unary)
    } else {
        Piece::new(TokenTree::from(Literal::f64_suffixed(c)).into(), Prec::Atom)
    }
}

/// `p` parenthesized unless it binds at least as tightly as `min`.
fn at_least(p: Piece<TokenStream>, min: Prec) -> TokenStream {
    let out = p.out;
    if p.prec >= min {
        out
    } else {
        quote!((#out))
    }
}

/// Whether `ts` is a path, field, index or call chain (`y[3]`, `self.p.gm`, `f(x)`),
/// which can be an operand or a method receiver without parentheses.
fn is_postfix_chain(ts: &TokenStream) -> bool {
    let mut any = false;
    for tt in ts.clone() {
        any = true;
        let ok = match &tt {
            TokenTree::Ident(_) | TokenTree::Literal(_) => true,
            TokenTree::Punct(p) => matches!(p.as_char(), '.' | ':'),
            TokenTree::Group(g) => g.delimiter() != Delimiter::Brace,
        };
        if !ok {
            return false;
        }
    }
    any
}

fn temp_ident(k: usize) -> Ident {
    Ident::new(&format!("t{k}"), Span::mixed_site())
}

impl Rust<'_> {
    fn binop(&self, op: Op2) -> TokenStream {
        match op {
            Op2::Add => quote!(+),
            Op2::Sub => quote!(-),
            Op2::Mul => quote!(*),
            _ => quote!(/),
        }
    }
}

impl Style for Rust<'_> {
    type Out = TokenStream;

    fn constant(&self, c: f64) -> Piece<TokenStream> {
        match &self.dual {
            None => f64_lit(c),
            Some(d) => {
                let l = f64_lit(c).out;
                Piece::new(quote!(#d::from(#l)), Prec::Atom)
            }
        }
    }

    fn sym(&self, s: Sym) -> Piece<TokenStream> {
        let ts = (self.read)(s);
        if is_postfix_chain(&ts) {
            Piece::new(ts, Prec::Atom)
        } else {
            Piece::new(quote!((#ts)), Prec::Atom)
        }
    }

    fn temp(&self, k: usize) -> Piece<TokenStream> {
        let t = temp_ident(k);
        Piece::new(quote!(#t), Prec::Atom)
    }

    fn neg(&self, a: Piece<TokenStream>) -> Piece<TokenStream> {
        let a = at_least(a, Prec::Atom);
        Piece::new(quote!(-#a), Prec::Unary)
    }

    fn powi(&self, a: Piece<TokenStream>, n: i32) -> Piece<TokenStream> {
        let a = at_least(a, Prec::Atom);
        let n = Literal::i32_unsuffixed(n);
        Piece::new(quote!(#a.powi(#n)), Prec::Atom)
    }

    fn call(&self, f: Func, a: Piece<TokenStream>) -> Piece<TokenStream> {
        let a = at_least(a, Prec::Atom);
        let out = match (f, &self.dual) {
            (Func::Sign, Some(d)) => quote!(#d::from(#a.re().signum())),
            _ => {
                let m = Ident::new(f.name(), Span::call_site());
                quote!(#a.#m())
            }
        };
        Piece::new(out, Prec::Atom)
    }

    fn bin(&self, op: Op2, a: Piece<TokenStream>, b: Piece<TokenStream>) -> Piece<TokenStream> {
        let dual = self.dual.is_some();
        let (a, b) = match op {
            // D op f64 is available; f64 op D is not.
            Op2::Add | Op2::Mul if dual && a.konst.is_some() && b.konst.is_none() => (b, a),
            _ => (a, b),
        };
        let lit_if_dual = |p: Piece<TokenStream>| match p.konst {
            Some(c) if dual => f64_lit(c),
            _ => p,
        };
        match op {
            Op2::Add | Op2::Sub | Op2::Mul | Op2::Div => {
                let (left, right) = if matches!(op, Op2::Add | Op2::Sub) {
                    (Prec::Sum, Prec::Product)
                } else {
                    (Prec::Product, Prec::Unary)
                };
                let b = lit_if_dual(b);
                let (a, b) = (at_least(a, left), at_least(b, right));
                let o = self.binop(op);
                Piece::new(quote!(#a #o #b), left)
            }
            Op2::Powf => {
                let a = at_least(a, Prec::Atom);
                let out = match (b.konst, dual) {
                    (None, true) => {
                        let b = b.out;
                        quote!(#a.powd(#b))
                    }
                    _ => {
                        let b = lit_if_dual(b).out;
                        quote!(#a.powf(#b))
                    }
                };
                Piece::new(out, Prec::Atom)
            }
            Op2::Atan2 if dual => {
                // num-dual's atan2 differentiates atan(y/x), NaN at x = 0; this
                // uses whichever of atan(y/x), -atan(x/y) is regular and adds the
                // constant that makes the real part atan2's (derivatives of every
                // order are those of atan2, since the two differ by a constant).
                let (y, x, base) = (
                    Ident::new("num", Span::mixed_site()),
                    Ident::new("den", Span::mixed_site()),
                    Ident::new("base", Span::mixed_site()),
                );
                let (a, b) = (a.out, b.out);
                let out = quote!({
                    let (#y, #x) = (#a, #b);
                    let #base = if #x.re().abs() >= #y.re().abs() {
                        (#y / #x).atan()
                    } else {
                        -(#x / #y).atan()
                    };
                    #base + (#y.re().atan2(#x.re()) - #base.re())
                });
                Piece::new(out, Prec::Atom)
            }
            Op2::Atan2 => {
                let (a, b) = (at_least(a, Prec::Atom), b.out);
                Piece::new(quote!(#a.atan2(#b)), Prec::Atom)
            }
            Op2::Min | Op2::Max if dual => {
                // f64::min/max semantics on the real parts; each operand evaluated once.
                let (x, y) = (
                    Ident::new("first", Span::mixed_site()),
                    Ident::new("second", Span::mixed_site()),
                );
                let cmp = if op == Op2::Min { quote!(<) } else { quote!(>) };
                let (a, b) = (a.out, b.out);
                let out = quote!({
                    let (#x, #y) = (#a, #b);
                    if #y.re() #cmp #x.re() { #y } else { #x }
                });
                Piece::new(out, Prec::Atom)
            }
            Op2::Min | Op2::Max => {
                let a = at_least(a, Prec::Atom);
                let b = b.out;
                let m = if op == Op2::Min {
                    quote!(min)
                } else {
                    quote!(max)
                };
                Piece::new(quote!(#a.#m(#b)), Prec::Atom)
            }
        }
    }
}

impl Program {
    fn emit(&self, style: &Rust<'_>, write: &dyn Fn(usize) -> TokenStream) -> TokenStream {
        let st = self.statements(style);
        let temps = st.temps.into_iter().map(|(k, e)| {
            let t = temp_ident(k);
            quote!(let #t = #e;)
        });
        let outs = st.outputs.into_iter().enumerate().map(|(i, e)| {
            let lv = write(i);
            quote!(#lv = #e;)
        });
        quote!(#(#temps)* #(#outs)*)
    }

    /// Statements computing the outputs in `f64`: `read(s)` is the expression
    /// of symbol `s` (e.g. `quote!(y[3])`), `write(i)` the place of output `i`
    /// (e.g. `quote!(out[#i])`).
    pub fn emit_f64(
        &self,
        read: &dyn Fn(Sym) -> TokenStream,
        write: &dyn Fn(usize) -> TokenStream,
    ) -> TokenStream {
        self.emit(&Rust { read, dual: None }, write)
    }

    /// Statements computing the outputs in the generic dual scalar `scalar`
    /// (e.g. `quote!(D)` with `D: DualNum<Primitive = f64> + Copy`); `read(s)`
    /// must be an expression of that type.
    pub fn emit_dual(
        &self,
        read: &dyn Fn(Sym) -> TokenStream,
        write: &dyn Fn(usize) -> TokenStream,
        scalar: &TokenStream,
    ) -> TokenStream {
        // `D::from` for a plain identifier, `<path<..>>::from` otherwise.
        let single_ident = {
            let mut it = scalar.clone().into_iter();
            matches!((it.next(), it.next()), (Some(TokenTree::Ident(_)), None))
        };
        let prefix = if single_ident {
            scalar.clone()
        } else {
            quote!(<#scalar>)
        };
        self.emit(
            &Rust {
                read,
                dual: Some(prefix),
            },
            write,
        )
    }
}
