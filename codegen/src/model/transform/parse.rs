//! The syntax of `transformation of SOURCE (in PATH)? { ... }` (grammar in the
//! rustdoc of `costate_macros::hamiltonian`).

use proc_macro2::TokenStream;
use syn::parse::ParseStream;
use syn::{braced, Ident, Token};

use super::super::parse::{comparison_operand, declared_name, equals, expr, name, semicolon};
use super::super::spec::{Loc, MapSide, Name, Requirement, Transformation};

const KEYWORDS: &str = "`independent`, `param`, `state`, `let`, `require`, `inverse` or a new coordinate (`z = 1/(r*u_theta);`)";
const INVERSE_KEYWORDS: &str = "`let`, `require` or an old coordinate (`r = 1/(z*u_theta);`)";

/// After the `transformation` keyword.
pub fn transformation(input: ParseStream, kw: &Ident) -> syn::Result<Transformation> {
    let of: Ident = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected `of` and the source model: `transformation of polar_veubeke { ... }`",
        )
    })?;
    if of != "of" {
        return Err(syn::Error::new(
            of.span(),
            format!("expected `of`, found `{of}`: `transformation of polar_veubeke {{ ... }}`"),
        ));
    }
    let source: Ident = declared_name(input, "source model (its registered name)")?;
    let path = if input.peek(Token![in]) {
        input.parse::<Token![in]>()?;
        let path: syn::Path = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the path of the module that declares the source model, e.g. `crate::polar::polar_veubeke`",
            )
        })?;
        Some(quote::quote!(#path))
    } else {
        None
    };
    let content;
    braced!(content in input);
    let mut t = Transformation {
        keyword: Loc::at(kw.span()),
        source_name: name(&source),
        path,
        source: None,
        independent: None,
        fixed: Vec::new(),
        states: Vec::new(),
        forward: MapSide::default(),
        inverse: None,
    };
    while !content.is_empty() {
        statement(&content, &mut t)?;
    }
    Ok(t)
}

fn statement(input: ParseStream, t: &mut Transformation) -> syn::Result<()> {
    if input.peek(Token![let]) {
        let (n, e) = let_line(input)?;
        t.forward.lets.push((n, e));
        return Ok(());
    }
    let kw: Ident = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected a declaration of the transformation: {KEYWORDS}"),
        )
    })?;
    match kw.to_string().as_str() {
        "independent" if !input.peek(Token![=]) => {
            let ident = declared_name(
                input,
                "new independent variable (`independent phi = c*ln(mu);`)",
            )?;
            equals(input, &ident)?;
            let value = expr(input)?;
            semicolon(input, "the `independent` line")?;
            if t.independent.is_some() {
                return Err(syn::Error::new(
                    kw.span(),
                    "the new independent variable is declared twice",
                ));
            }
            t.independent = Some((name(&ident), value));
        }
        "param" if !input.peek(Token![=]) => loop {
            let ident = declared_name(input, "source parameter to fix (`param xi = 1;`)")?;
            equals(input, &ident)?;
            t.fixed.push((name(&ident), expr(input)?));
            if input.peek(Token![,]) {
                input.parse::<Token![,]>()?;
                continue;
            }
            semicolon(input, "the `param` line")?;
            break;
        },
        "state" if !input.peek(Token![=]) => loop {
            let ident = declared_name(input, "new state (`state z -> lam_z;`)")?;
            let costate = if input.peek(Token![->]) {
                input.parse::<Token![->]>()?;
                let c: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        format!("expected the name of the costate of `{ident}` after `->`"),
                    )
                })?;
                Some(name(&c))
            } else {
                None
            };
            t.states.push((name(&ident), costate));
            if input.peek(Token![,]) {
                input.parse::<Token![,]>()?;
                continue;
            }
            semicolon(input, "the `state` line")?;
            break;
        },
        "require" if !input.peek(Token![=]) => requires(input, &mut t.forward.requires)?,
        "inverse" if !input.peek(Token![=]) => {
            let content;
            braced!(content in input);
            if t.inverse.is_some() {
                return Err(syn::Error::new(kw.span(), "a second `inverse` block"));
            }
            let mut side = MapSide::default();
            while !content.is_empty() {
                inverse_statement(&content, &mut side)?;
            }
            t.inverse = Some((Loc::at(kw.span()), side));
        }
        _ => {
            equals(input, &kw).map_err(|e| {
                syn::Error::new(
                    e.span(),
                    format!("expected `=` after `{kw}` (a new coordinate in the old variables), or a declaration: {KEYWORDS}"),
                )
            })?;
            let value = expr(input)?;
            semicolon(input, &format!("the definition of `{kw}`"))?;
            t.forward.definitions.push((name(&kw), value));
        }
    }
    Ok(())
}

fn inverse_statement(input: ParseStream, side: &mut MapSide) -> syn::Result<()> {
    if input.peek(Token![let]) {
        side.lets.push(let_line(input)?);
        return Ok(());
    }
    let kw: Ident = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected a line of the inverse: {INVERSE_KEYWORDS}"),
        )
    })?;
    if kw == "require" && !input.peek(Token![=]) {
        return requires(input, &mut side.requires);
    }
    equals(input, &kw).map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected `=` after `{kw}` (an old coordinate in the new variables), or {INVERSE_KEYWORDS}"),
        )
    })?;
    let value = expr(input)?;
    semicolon(input, &format!("the definition of `{kw}`"))?;
    side.definitions.push((name(&kw), value));
    Ok(())
}

fn let_line(input: ParseStream) -> syn::Result<(Name, super::super::spec::Expr)> {
    input.parse::<Token![let]>()?;
    let ident = declared_name(input, "definition (`let p = ...;`)")?;
    equals(input, &ident)?;
    let value = expr(input)?;
    semicolon(input, "the `let` definition")?;
    Ok((name(&ident), value))
}

/// `require lhs > rhs, lhs < rhs;`
fn requires(input: ParseStream, out: &mut Vec<Requirement>) -> syn::Result<()> {
    loop {
        let lhs = comparison_operand(input)?;
        let greater = if input.peek(Token![>]) {
            input.parse::<Token![>]>()?;
            true
        } else if input.peek(Token![<]) {
            input.parse::<Token![<]>()?;
            false
        } else {
            return Err(input.error("expected `>` or `<`: a requirement reads `require z > 0;`"));
        };
        let rhs = comparison_operand(input)?;
        out.push(Requirement { lhs, greater, rhs });
        if input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
            continue;
        }
        return semicolon(input, "the `require` line");
    }
}

/// The tokens of the macro call that hands the source over: `PATH::name_source!`.
pub fn source_macro_path(t: &Transformation) -> TokenStream {
    let mac = Ident::new(
        &format!("{}_source", t.source_name.text),
        t.source_name.loc.start,
    );
    match &t.path {
        Some(p) => quote::quote!(#p::#mac),
        None => quote::quote!(#mac),
    }
}
