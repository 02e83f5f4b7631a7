//! The hand-over between a source model and a model declared as its
//! transformation. `export source;` makes the source's invocation emit
//! `macro_rules! <name>_source`, which holds the source's tokens; a
//! `transformation of <name>` invocation expands to a call of that macro with
//! its own tokens, and the macro calls `hamiltonian!` again with
//! `@source { <source tokens> } <target tokens>`, so that the generator sees
//! both declarations.

use proc_macro2::{Ident, Punct, Spacing, TokenStream};
use quote::quote;
use syn::parse::{Parse, ParseStream};

use costate_codegen::model::parse::Parsed;
use costate_codegen::model::spec::{Decl, ModelSpec, Transformation};

/// A model, or a model handed its source by the source's macro.
pub enum Invocation {
    Model(ModelSpec),
    WithSource(ModelSpec),
}

impl Parse for Invocation {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if !input.peek(syn::Token![@]) {
            return Ok(Invocation::Model(input.parse::<Parsed>()?.0));
        }
        input.parse::<syn::Token![@]>()?;
        let kw: Ident = input.parse()?;
        if kw != "source" {
            return Err(syn::Error::new(kw.span(), "expected `@source { ... }`"));
        }
        let content;
        syn::braced!(content in input);
        let source = content.parse::<Parsed>()?.0;
        let mut target = input.parse::<Parsed>()?.0;
        let mut handed = false;
        for d in &mut target.decls {
            if let Decl::Transformation(t) = d {
                if !handed {
                    t.source = Some(Box::new(source.clone()));
                    handed = true;
                }
            }
        }
        Ok(Invocation::WithSource(target))
    }
}

/// `PATH::<name>_source! { <the target's tokens> }`.
pub fn ask_source(t: &Transformation, input: TokenStream) -> TokenStream {
    let path = costate_codegen::model::transform::parse::source_macro_path(t);
    quote!(#path! { #input })
}

/// The source macro, when the model says `export source;`.
pub fn export(spec: &ModelSpec, input: &TokenStream) -> TokenStream {
    if !spec
        .decls
        .iter()
        .any(|d| matches!(d, Decl::ExportSource { .. }))
    {
        return TokenStream::new();
    }
    let name = Ident::new(&format!("{}_source", spec.name), spec.type_name.span());
    let d = Punct::new('$', Spacing::Alone);
    let doc = format!(
        " The declaration of `{}`, handed to `hamiltonian!` for a model declared as `transformation of {}`.",
        spec.name, spec.name
    );
    quote! {
        #[doc = #doc]
        #[allow(unused_macros)]
        macro_rules! #name {
            (#d (#d target:tt)*) => {
                ::costate_macros::hamiltonian! { @source { #input } #d (#d target)* }
            };
        }
        #[allow(unused_imports)]
        pub(crate) use #name;
    }
}
