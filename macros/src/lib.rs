//! `costate-macros`: the `hamiltonian!` proc-macro.
//!
//! The macro hands its tokens to `costate_codegen::model::parse` (the one DSL
//! parser, shared with mission files and transcribed equations), then to
//! `costate_codegen::model`, which
//! checks names and shapes, derives the canonical equations and emits the code.
//! Every mistake in the model text is a compile error at the offending token.
//! See [`hamiltonian!`] for the language and `docs/tutorial.md` for a walk-through.

use proc_macro::TokenStream;
use proc_macro2::TokenTree;

mod transformation;

/// Declare a model by its Hamiltonian; derive and emit everything else.
///
/// # Example
///
/// ```
/// use costate_macros::hamiltonian;
/// use costate_runtime::Model;
///
/// hamiltonian! {
///     /// Bryson-Ho maximum-radius transfer (Bryson & Ho, Applied Optimal Control, 2.5).
///     model PolarMass = "polar_mass";
///     independent t;
///     param gm, thrust, mdot;
///     state r -> lam_r, theta -> lam_theta, u -> lam_u, v -> lam_v, m -> lam_m;
///     let p = sqrt(lam_u^2 + lam_v^2);
///     control sin_phi = lam_u / p;
///     control cos_phi = lam_v / p;
///     hamiltonian = lam_r*u + lam_theta*v/r
///         + lam_u*(v^2/r - gm/r^2 + thrust/m*sin_phi)
///         + lam_v*(-u*v/r + thrust/m*cos_phi)
///         - lam_m*mdot;
///     boundary circular = v - sqrt(gm/r);
///     switching throttle = p/m - lam_m;
///     sample r in 0.8..1.6, m in 0.5..1.0;
/// }
///
/// assert_eq!(PolarMass.order()[7], "lam_u");
/// assert_eq!(PolarMass.function_index("throttle"), Some(1));
/// ```
///
/// This defines `pub struct PolarMass;` implementing `costate_runtime::Model`
/// and `costate_runtime::DualModel`, plus generated checks under `#[cfg(test)]`.
/// The crate using the macro must depend on `costate-runtime` (generated code
/// refers to `::costate_runtime::...` by path).
///
/// # Grammar
///
/// ```text
/// model       := doc* "model" TypeName "=" "registered_name" ";" decl*
/// decl        := "independent" name ";"
///              | "param" item ("," item)* ";"          constants along an arc
///              | "input" item ("," item)* ";"          time-dependent inputs a(t), written by the runtime
///              | "state" state ("," state)* ";"
///              | "let" name "=" expr ";"               local definition, inlined
///              | "control" name (":" shape)? "=" expr ";"   control law
///              | "control" name "in" expr ".." expr ";"   bounded control entering H linearly (no law)
///              | "constraint" name "=" expr ";"        state constraint expr <= 0 (order one)
///              | "hamiltonian" "=" expr ";"
///              | "boundary" name "=" expr ";"          boundary function (value + gradient generated)
///              | "switching" name "=" expr ";"         switching function (value + gradient generated)
///              | "sample" name "in" const ".." const ("," ...)* ";"   ranges for the generated checks
///              | "export" "source" ";"                 emit `<name>_source!` (see "Transformations")
///              | "transformation" "of" name ("in" path)? "{" tdecl* "}"
/// tdecl       := "independent" name "=" expr ";"       the new independent variable, in the old variables
///              | "param" name "=" const ("," ...)* ";" source parameters fixed to a value
///              | "state" name "->" costate_name ("," ...)* ";"   the new states
///              | name "=" expr ";"                     a new state in the old variables
///              | "let" name "=" expr ";"
///              | "require" expr (">" | "<") expr ("," ...)* ";"  the domain of the forward map
///              | "inverse" "{" idecl* "}"
/// idecl       := name "=" expr ";"                     an old state or the old independent variable, in the new variables
///              | "let" name "=" expr ";"
///              | "require" expr (">" | "<") expr ("," ...)* ";"  the domain of the backward map
/// item        := name (":" shape)?
/// state       := name (":" shape)? "->" costate_name
/// shape       := "vec3" | "scalar"                     (scalar when omitted)
/// expr        := term (("+" | "-") term)*
/// term        := unary (("*" | "/") unary)*
/// unary       := "-" unary | power
/// power       := postfix ("^" unary)?                  right-associative; -x^2 = -(x^2)
/// postfix     := primary ("[" 0|1|2 "]")*              component of a 3-vector
/// primary     := number | name | name "(" args ")" | "(" expr ")" | "[" expr "," expr "," expr "]"
/// ```
///
/// Declarations may come in any order after the `model` line, and `let`s and
/// controls may refer to ones declared later; only cycles are errors. Every name
/// (independent, parameters, inputs, states, costates, lets, controls, functions)
/// must be unique.
///
/// # Expressions
///
/// Numbers are `f64` (`2`, `0.5`, `1e-3`). Operators: `+ - * /`, unary `-`, and
/// `^` for powers (an integer literal exponent such as `r^2` or `r^-3` becomes
/// `powi`; any other exponent `powf`). Shapes are checked: `+`/`-` need equal
/// shapes; `*` takes scalar*scalar, scalar*vector or vector*scalar; `/` divides by
/// a scalar; `^` takes scalars. Functions:
///
/// | function | arguments | result |
/// |---|---|---|
/// | `sqrt exp ln sin cos tan asin acos atan sinh cosh tanh abs sign` | scalar | scalar |
/// | `atan2(y, x)`, `min(a, b)`, `max(a, b)` | scalars | scalar |
/// | `dot(u, v)` | 3-vectors | scalar |
/// | `cross(u, v)` | 3-vectors | 3-vector |
/// | `norm(v)` | 3-vector | scalar |
/// | `unit(v)` (= `v / norm(v)`) | 3-vector | 3-vector |
///
/// `v[0]` is a component; `[a, b, c]` builds a vector from scalars.
/// `sign`, `abs`, `min` and `max` have derivative zero (or the one-sided value)
/// away from their kinks; the runtime puts events at the kinks.
///
/// # Semantics
///
/// - **Canonical equations with controls held fixed.** The macro forms
///   `x' = dH/dlambda` and `lambda' = -dH/dx` treating every control as an
///   independent symbol, then substitutes the control laws (and inlines the
///   lets), then differentiates the closed-loop right-hand side with respect to
///   `y = (states, costates)` for the Jacobian. This is right whether or not the
///   declared law maximizes H (TN D-5117 (2)-(3) with omega from (8)/(9)).
///   A control law may use other controls (not cyclically) and lets; a let may use
///   controls (it is then part of H's dependence on them).
/// - **Layout.** `y` is every state scalar in declaration order, then every
///   costate scalar in the same order (`r[0], r[1], r[2], v[0], ..., mu[0], ...`).
///   `p` is every `param` scalar in declaration order, then every `input` scalar.
/// - **Inputs** are read from `p` like parameters: the runtime writes `a(t)` into
///   its slot before each evaluation, so `function_gradient`'s partial derivative
///   with respect to the independent variable does not include `da/dt`.
/// - **Functions.** `boundary` and `switching` functions are scalar functions of
///   (independent, y, p); their gradient with respect to `y` and their partial
///   derivative with respect to the independent variable are generated. They may
///   use controls and lets (substituted).
/// - **Sample ranges** (`sample r in 0.8..1.6`) set where the generated checks
///   evaluate the model; a vector's range applies to each component. The defaults
///   are `0.5..1.5` for every scalar and `0..1` for the independent variable. The
///   ends must be constant numbers.
///
/// # Transformations
///
/// A model may be declared as a canonical transformation of another model
/// (de Veubeke's section 4 is `orbital_veubeke`, a transformation of
/// `polar_veubeke`):
///
/// ```text
/// model OrbitalVeubeke = "orbital_veubeke";
/// transformation of polar_veubeke in crate::polar::polar_veubeke {
///     param xi = 1;
///     independent phi = c*ln(mu);
///     state t -> lam_t, theta -> cap_lam_theta, z -> lam_z, a_orb -> lam_a, b_orb -> lam_b;
///     t = t;
///     theta = theta;
///     z = 1/(r*u_theta);
///     ...
///     require r > 0, u_theta > 0;
///     inverse {
///         mu = exp(phi/c);
///         u_theta = z + a_orb*cos(theta) + b_orb*sin(theta);
///         r = 1/(z*u_theta);
///         ...
///         require z > 0;
///     }
/// }
/// switching s = -(h0 + lam_t)/(a*mu);
/// ```
///
/// - The source declares `export source;`; `in PATH` names the module that
///   declares it (without it, `<name>_source!` must be in scope).
/// - One new state per old state: the old independent variable usually
///   becomes a state (`t = t;`), one old state the new independent variable.
///   Each new state and the new independent variable are given in the old
///   variables (old states, old costates, parameters; a definition may use
///   the other definitions and lets, in any order); the inverse gives each old
///   state and the old independent variable in the new variables. A name of
///   the side's own variables always means that variable.
/// - A new variable may keep an old variable's name only when the map leaves
///   it unchanged both ways (`theta = theta;`); a new costate may not reuse an
///   old costate's name.
/// - The generated model has the new independent variable and states, the
///   source's parameters except the fixed ones, and, as lets, the fixed
///   parameters, the old coordinates (the inverse), the old costates from the
///   costate map, and the source's lets and control laws; so its own
///   functions (`boundary`, `switching`) and `sample` ranges may use all of
///   them. The Hamiltonian is `(H + lam_t) / (ds/dt)`, derived as explained in
///   `costate_codegen::model::transform`; a source whose extended Hamiltonian
///   is not affine in the new independent variable's momentum is a compile
///   error. The source must have scalar states and parameters, no inputs and
///   no bounded control.
/// - The model may declare `hamiltonian = ...;` itself: the paper's simplified
///   form of the derived Hamiltonian (`orbital_veubeke` declares (4.4), where
///   the Kepler part of `H0` vanishes, which the simplifier cannot see). The
///   generator derives the model both ways and uses the declared form only
///   when the Hamiltonian and every canonical equation agree to 1e-9 relative
///   at 24 sample points; otherwise it is a compile error at its `hamiltonian`
///   keyword naming the equation and the point. The audit shows both.
/// - Besides the model, `pub struct TypeNameMap;` implements
///   `costate_runtime::Transformation` and `DualTransformation` (points both
///   ways with their Jacobians, the parameter maps, the requirements and fixed
///   parameters as refusals), with generated checks `<name>_map_checks`:
///   both Jacobians against dual numbers and the round trip, at sample points
///   of the source's ranges (fixed parameters at their value).
///
/// # Bounded controls, singular and boundary arcs
///
/// `control u in 0..1;` declares a scalar control with bounds and no law, in a
/// Hamiltonian affine in it (`H = H0 + u H1`; anything else is a compile error
/// at the control). The macro then generates, besides the declared model with
/// `u` as a parameter (a bang arc sets it to a bound) and the switching
/// function `h1` = H1 and the Poisson brackets `h10` = {H1, H0}, `h100` =
/// {{H1, H0}, H0}, `h101` = {{H1, H0}, H1} as declared functions:
///
/// - when `h101` is not identically zero (order one), `glc` = `h101` (the
///   generalized Legendre-Clebsch condition for a maximized H is `glc >= 0`) and
///   the model `TypeNameSingular` (`"name_singular"`) whose control law is the
///   singular control `u = -h100/h101`;
/// - for each `constraint c = ...;` (meaning `c <= 0`, of order one: `u`
///   appears in `dc/dt`), the model `TypeNameBoundaryC` (`"name_boundary_c"`)
///   with `u` the control that keeps `dc/dt = 0` and the multiplier
///   `eta_c = h10/{c, H1}` adjoined as `eta_c c` (costates continuous at entry
///   and exit), plus the functions `constraint_c` and `multiplier_c`.
///
/// All of them get the generated checks below. Derivation and conventions:
/// `costate_codegen::model::affine`.
///
/// # What is generated
///
/// - `pub struct TypeName;` (unit struct, `Debug, Clone, Copy, Default`), with the
///   doc comment; the first paragraph is also `Model::description`.
/// - `impl costate_runtime::Model`: names and order, `rhs` (f64, straight-line
///   code, no allocation), `jacobian`, `rhs_and_jacobian` (shared temporaries),
///   `param_jacobian`, `hamiltonian` (law substituted), `control_values`,
///   `function`, `function_gradient`, `audit_text`, `audit_latex`.
/// - `impl costate_runtime::DualModel`: `rhs_dual`, `hamiltonian_open_loop_dual`
///   (controls given), `hamiltonian_dual`, `function_dual`.
/// - Inherent constants `TypeName::AUDIT` and `AUDIT_LATEX` (the audit),
///   `RHS_OPS` and `JACOBIAN_OPS` (operation counts as text), `RHS_OP_TOTAL` and
///   `JACOBIAN_OP_TOTAL`, and `EXPANSION_MICROS` (how long this macro invocation
///   took, measured by the macro itself).
/// - `#[cfg(test)] mod <registered_name>_checks` with the tests `jacobian`,
///   `rhs_is_symplectic_gradient` and `hamiltonian`, plus `param_jacobian` when
///   the model has parameters or inputs and `function_gradients` when it declares
///   functions; each calls `costate_runtime::dual_check` at five sample points and
///   panics with the model, the entry and both values on a mismatch. (They are
///   compiled only in the crate's own `cargo test`, not in doc tests.)
///
/// # Errors
///
/// Undeclared names (with "did you mean"), a state without a costate, duplicate
/// names, a name both state and costate, shape mismatches (`cross` of scalars,
/// vector used where a scalar is needed and the reverse), unknown functions,
/// wrong argument counts, a missing or repeated Hamiltonian or independent
/// variable, control laws or lets that depend on themselves, non-constant sample
/// ranges: each is a compile error at the offending token saying how to fix it.
#[proc_macro]
pub fn hamiltonian(input: TokenStream) -> TokenStream {
    // Parsing, every pass and dropping the parsed model recurse on the depth of
    // the model's expressions: all of it runs on the deep stack.
    costate_codegen::model::deep::with_deep_stack(|| expand(input))
}

fn expand(input: TokenStream) -> TokenStream {
    let started = std::time::Instant::now();
    let input = proc_macro2::TokenStream::from(input);
    let parsed = match syn::parse2::<transformation::Invocation>(input.clone()) {
        Ok(p) => p,
        Err(e) => return e.to_compile_error().into(),
    };
    let (parsed, handed_over) = match parsed {
        transformation::Invocation::Model(m) => (m, false),
        transformation::Invocation::WithSource(m) => (m, true),
    };
    if !handed_over {
        // A transformation needs its source's declaration: ask the source's
        // macro to hand it over (it calls this macro again with both).
        if let Some(t) = costate_codegen::model::transform::transformation(&parsed) {
            return transformation::ask_source(t, input).into();
        }
    }
    let export = transformation::export(&parsed, &input);
    match costate_codegen::model::expand(&parsed) {
        Ok(mut tokens) => {
            let micros = u64::try_from(started.elapsed().as_micros()).unwrap_or(u64::MAX);
            let ty = &parsed.type_name;
            tokens.extend(export);
            tokens.extend(quote::quote! {
                impl #ty {
                    /// Wall-clock time this model's `hamiltonian!` expansion took
                    /// (parse, check, derive, emit), in microseconds, measured by the macro.
                    pub const EXPANSION_MICROS: u64 = #micros;
                }
            });
            tokens.into()
        }
        Err(errors) => {
            let mut all: Option<syn::Error> = None;
            for e in errors {
                let mut err = spanned(e.loc, &e.message);
                for (loc, note) in &e.notes {
                    err.combine(spanned(*loc, note));
                }
                match &mut all {
                    Some(a) => a.combine(err),
                    None => all = Some(err),
                }
            }
            all.map(|e| e.to_compile_error()).unwrap_or_default().into()
        }
    }
}

/// A `syn::Error` underlining the range `loc` (first to last token).
fn spanned(loc: costate_codegen::model::spec::Loc, message: &str) -> syn::Error {
    let range: proc_macro2::TokenStream = [
        TokenTree::Punct(proc_macro2::Punct::new('<', proc_macro2::Spacing::Alone)),
        TokenTree::Punct(proc_macro2::Punct::new('>', proc_macro2::Spacing::Alone)),
    ]
    .into_iter()
    .zip([loc.start, loc.end])
    .map(|(mut t, s)| {
        t.set_span(s);
        t
    })
    .collect();
    syn::Error::new_spanned(range, message)
}
