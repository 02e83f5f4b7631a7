//! Tokens to [`ModelSpec`]: syntax only. Names, shapes and dependencies are
//! checked by [`super::validate`], which knows every declaration.
//!
//! One parser serves every place the DSL's syntax is written: the
//! `hamiltonian!` macro (tokens from the compiler), and text read at run time
//! (mission files, transcribed paper equations) through [`parse_expr_str`],
//! which tokenizes with `proc_macro2`'s fallback lexer so that errors carry a
//! line and column inside the text.

use super::deep::{MAX_EXPRESSION_NODES, MAX_NESTING};
use super::spec::{BinOp, Decl, Expr, FunctionKind, Loc, ModelSpec, Name, Sample, Shape};
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::{bracketed, parenthesized, Attribute, Ident, LitFloat, LitInt, LitStr, Token};

/// The statement keywords, for "expected one of" messages.
const KEYWORDS: &str = "`independent`, `param`, `input`, `state`, `let`, `control`, `constraint`, `hamiltonian`, `boundary`, `switching`, `sample`, `export` or `transformation`";

pub struct Parsed(pub ModelSpec);

impl Parse for Parsed {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let mut doc = Vec::new();
        for attr in &attrs {
            match &attr.meta {
                syn::Meta::NameValue(nv) if attr.path().is_ident("doc") => {
                    if let syn::Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Str(s), ..
                    }) = &nv.value
                    {
                        doc.push(s.value());
                        continue;
                    }
                    return Err(syn::Error::new_spanned(attr, "only `///` doc comments may precede `model`"));
                }
                _ => {
                    return Err(syn::Error::new_spanned(
                        attr,
                        "only `///` doc comments may precede `model`; attributes are not supported here",
                    ))
                }
            }
        }
        let kw: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "a model starts with `model TypeName = \"registered_name\";`",
            )
        })?;
        if kw != "model" {
            return Err(syn::Error::new(
                kw.span(),
                format!("expected `model`, found `{kw}`: a model starts with `model TypeName = \"registered_name\";`"),
            ));
        }
        let type_name: Ident = input.parse()?;
        input.parse::<Token![=]>().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `=` and the registered name: `model TypeName = \"registered_name\";`",
            )
        })?;
        let name: LitStr = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the registered model name as a string, e.g. `\"polar_mass\"`",
            )
        })?;
        let text = name.value();
        if text.is_empty()
            || !text
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
            || text.starts_with(|c: char| c.is_ascii_digit())
        {
            return Err(syn::Error::new(
                name.span(),
                "a registered model name is lowercase letters, digits and underscores, starting with a letter (e.g. \"polar_mass\")",
            ));
        }
        semicolon(input, "the `model` line")?;
        let mut decls = Vec::new();
        while !input.is_empty() {
            statement(input, &mut decls)?;
        }
        Ok(Parsed(ModelSpec {
            doc,
            header_loc: Loc {
                start: kw.span(),
                end: type_name.span(),
            },
            type_name,
            name: text,
            name_loc: Loc::at(name.span()),
            decls,
        }))
    }
}

pub(super) fn semicolon(input: ParseStream, what: &str) -> syn::Result<()> {
    input
        .parse::<Token![;]>()
        .map(|_| ())
        .map_err(|e| syn::Error::new(e.span(), format!("expected `;` to end {what}")))
}

pub(super) fn name(ident: &Ident) -> Name {
    Name::new(ident.to_string(), ident.span())
}

fn shape(input: ParseStream) -> syn::Result<(Shape, Loc)> {
    let ident: Ident = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected a shape after `:`: `vec3` (a 3-vector) or `scalar`",
        )
    })?;
    let shape = match ident.to_string().as_str() {
        "vec3" => Shape::Vector3,
        "scalar" => Shape::Scalar,
        other => {
            return Err(syn::Error::new(
                ident.span(),
                format!("unknown shape `{other}`: write `vec3` for a 3-vector, or leave the annotation out for a scalar"),
            ))
        }
    };
    Ok((shape, Loc::at(ident.span())))
}

fn optional_shape(input: ParseStream) -> syn::Result<Option<(Shape, Loc)>> {
    if input.peek(Token![:]) {
        input.parse::<Token![:]>()?;
        Ok(Some(shape(input)?))
    } else {
        Ok(None)
    }
}

pub(super) fn declared_name(input: ParseStream, what: &str) -> syn::Result<Ident> {
    input
        .parse()
        .map_err(|e| syn::Error::new(e.span(), format!("expected the name of the {what}")))
}

fn statement(input: ParseStream, decls: &mut Vec<Decl>) -> syn::Result<()> {
    if input.peek(Token![let]) {
        input.parse::<Token![let]>()?;
        let ident = declared_name(input, "definition (`let p = ...;`)")?;
        equals(input, &ident)?;
        let value = expr(input)?;
        semicolon(input, "the `let` definition")?;
        decls.push(Decl::Let {
            name: name(&ident),
            value,
        });
        return Ok(());
    }
    let kw: Ident = input
        .parse()
        .map_err(|e| syn::Error::new(e.span(), format!("expected a declaration: {KEYWORDS}")))?;
    match kw.to_string().as_str() {
        "independent" => {
            let ident = declared_name(input, "independent variable (`independent t;`)")?;
            semicolon(input, "the `independent` line")?;
            decls.push(Decl::Independent {
                name: name(&ident),
                keyword: Loc::at(kw.span()),
            });
        }
        "param" | "input" => {
            let is_param = kw == "param";
            loop {
                let ident = declared_name(input, if is_param { "parameter" } else { "input" })?;
                let shape = optional_shape(input)?.map_or(Shape::Scalar, |(s, _)| s);
                let name = name(&ident);
                decls.push(if is_param {
                    Decl::Param { name, shape }
                } else {
                    Decl::Input { name, shape }
                });
                if !input.peek(Token![,]) {
                    break;
                }
                input.parse::<Token![,]>()?;
            }
            semicolon(input, if is_param { "the `param` line" } else { "the `input` line" })?;
        }
        "state" => {
            loop {
                let ident = declared_name(input, "state (`state r -> lam_r;`)")?;
                let shape = optional_shape(input)?.map_or(Shape::Scalar, |(s, _)| s);
                if input.peek(Token![=>]) {
                    return Err(syn::Error::new(
                        input.span(),
                        format!("`=>` is not supported in a `state` line: the costate arrow is `->`, write `state {ident} -> lam_{ident};`"),
                    ));
                }
                let costate = if input.peek(Token![->]) {
                    input.parse::<Token![->]>()?;
                    let c: Ident = input.parse().map_err(|e| {
                        syn::Error::new(e.span(), format!("expected the name of the costate of `{ident}` after `->`"))
                    })?;
                    Some(name(&c))
                } else {
                    None
                };
                decls.push(Decl::State {
                    name: name(&ident),
                    costate,
                    shape,
                });
                if !input.peek(Token![,]) {
                    break;
                }
                input.parse::<Token![,]>()?;
            }
            semicolon(input, "the `state` line")?;
        }
        "control" => {
            let ident = declared_name(input, "control (`control u = ...;`)")?;
            if input.peek(Token![in]) {
                // `control u in low..high;`: bounded, affine, no law.
                input.parse::<Token![in]>()?;
                let low = expr(input)?;
                input.parse::<Token![..]>().map_err(|e| {
                    syn::Error::new(e.span(), format!("expected `..` between the bounds: `control {ident} in 0..1;`"))
                })?;
                let high = expr(input)?;
                semicolon(input, "the bounded control")?;
                decls.push(Decl::AffineControl {
                    name: name(&ident),
                    low,
                    high,
                });
                return Ok(());
            }
            let shape = optional_shape(input)?;
            equals(input, &ident)?;
            let value = expr(input)?;
            semicolon(input, "the control law")?;
            decls.push(Decl::Control {
                name: name(&ident),
                shape,
                value,
            });
        }
        "constraint" => {
            let ident = declared_name(input, "state constraint (`constraint vmax = v - 0.1;`, meaning <= 0)")?;
            equals(input, &ident)?;
            let value = expr(input)?;
            semicolon(input, "the state constraint")?;
            decls.push(Decl::Constraint {
                name: name(&ident),
                value,
            });
        }
        "hamiltonian" => {
            equals(input, &kw)?;
            let value = expr(input)?;
            semicolon(input, "the Hamiltonian")?;
            decls.push(Decl::Hamiltonian {
                keyword: Loc::at(kw.span()),
                value,
            });
        }
        "boundary" | "switching" => {
            let kind = if kw == "boundary" {
                FunctionKind::Boundary
            } else {
                FunctionKind::Switching
            };
            let ident = declared_name(input, &format!("{kw} function (`{kw} name = ...;`)"))?;
            equals(input, &ident)?;
            let value = expr(input)?;
            semicolon(input, &format!("the {kw} function"))?;
            decls.push(Decl::Function {
                kind,
                name: name(&ident),
                value,
            });
        }
        "sample" => {
            loop {
                let ident = declared_name(input, "variable to sample (`sample r in 0.8..1.6;`)")?;
                input.parse::<Token![in]>().map_err(|e| {
                    syn::Error::new(e.span(), format!("expected `in` and a range: `sample {ident} in 0.5..1.5;`"))
                })?;
                let low = expr(input)?;
                input
                    .parse::<Token![..]>()
                    .map_err(|e| syn::Error::new(e.span(), "expected `..` between the ends of the range (`0.5..1.5`)"))?;
                let high = expr(input)?;
                decls.push(Decl::Sample(Sample {
                    name: name(&ident),
                    low,
                    high,
                }));
                if !input.peek(Token![,]) {
                    break;
                }
                input.parse::<Token![,]>()?;
            }
            semicolon(input, "the `sample` line")?;
        }
        "export" => {
            let what: Ident = input.parse().map_err(|e| {
                syn::Error::new(e.span(), "expected `export source;`")
            })?;
            if what != "source" {
                return Err(syn::Error::new(
                    what.span(),
                    format!("expected `export source;`, found `export {what}`"),
                ));
            }
            semicolon(input, "the `export source` line")?;
            decls.push(Decl::ExportSource {
                keyword: Loc::at(kw.span()),
            });
        }
        "transformation" => {
            decls.push(Decl::Transformation(Box::new(super::transform::parse::transformation(
                input, &kw,
            )?)));
        }
        "model" => {
            return Err(syn::Error::new(
                kw.span(),
                "a second `model` line: one `hamiltonian!` invocation declares one model; start another invocation for another model",
            ))
        }
        other => {
            return Err(syn::Error::new(
                kw.span(),
                format!("unknown declaration `{other}`: expected {KEYWORDS}"),
            ))
        }
    }
    Ok(())
}

pub(super) fn equals(input: ParseStream, after: &Ident) -> syn::Result<()> {
    input
        .parse::<Token![=]>()
        .map(|_| ())
        .map_err(|e| syn::Error::new(e.span(), format!("expected `=` after `{after}`")))
}

thread_local! {
    /// Nesting depth of the expression being parsed, and how many nodes it has
    /// so far (see [`super::deep`]).
    static NESTING: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    static NODES: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// One more level of nesting, released on drop; an error past [`MAX_NESTING`].
struct Nested;

impl Nested {
    fn enter(input: ParseStream) -> syn::Result<Nested> {
        let depth = NESTING.with(|n| {
            n.set(n.get() + 1);
            n.get()
        });
        // Constructed before the check so that drop undoes the increment.
        let guard = Nested;
        if depth > MAX_NESTING {
            return Err(syn::Error::new(
                input.span(),
                format!("this expression nests deeper than {MAX_NESTING} levels (parentheses, calls, unary minus, powers): name inner parts with `let`"),
            ));
        }
        Ok(guard)
    }
}

impl Drop for Nested {
    fn drop(&mut self) {
        NESTING.with(|n| n.set(n.get().saturating_sub(1)));
    }
}

/// Counts one node of the expression being parsed; an error past
/// [`MAX_EXPRESSION_NODES`].
fn count_node(span: Span) -> syn::Result<()> {
    let nodes = NODES.with(|n| {
        n.set(n.get() + 1);
        n.get()
    });
    if nodes > MAX_EXPRESSION_NODES {
        return Err(syn::Error::new(
            span,
            format!("this expression has more than {MAX_EXPRESSION_NODES} terms, names and numbers: split it into `let` definitions"),
        ));
    }
    Ok(())
}

/// A whole expression (the value of a declaration, an end of a sample range):
/// the node count starts again from zero.
pub(super) fn expr(input: ParseStream) -> syn::Result<Expr> {
    NODES.with(|n| n.set(0));
    let e = super::deep::with_deep_stack(|| sub_expr(input));
    NODES.with(|n| n.set(0));
    e
}

/// `expr := term (("+" | "-") term)*`
fn sub_expr(input: ParseStream) -> syn::Result<Expr> {
    let _nested = Nested::enter(input)?;
    let mut lhs = term(input)?;
    loop {
        let (op, span) = if input.peek(Token![+]) {
            (BinOp::Add, input.parse::<Token![+]>()?.span)
        } else if input.peek(Token![-]) && !input.peek(Token![->]) {
            (BinOp::Sub, input.parse::<Token![-]>()?.span)
        } else {
            unsupported_operator(input)?;
            return Ok(lhs);
        };
        count_node(span)?;
        let rhs = term(input)?;
        lhs = binary(op, lhs, rhs, span);
    }
}

thread_local! {
    /// Set while a transformation's `require` line is read, where `>` and `<`
    /// end the operands.
    static COMPARISON: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Parses an operand of a requirement: `>` and `<` end it.
pub(super) fn comparison_operand(input: ParseStream) -> syn::Result<Expr> {
    COMPARISON.with(|c| c.set(true));
    let e = expr(input);
    COMPARISON.with(|c| c.set(false));
    e
}

/// Comparisons and logical operators after an operand: the DSL has no booleans.
fn unsupported_operator(input: ParseStream) -> syn::Result<()> {
    if COMPARISON.with(|c| c.get())
        && ((input.peek(Token![<]) && !input.peek(Token![<=]))
            || (input.peek(Token![>]) && !input.peek(Token![>=])))
    {
        return Ok(());
    }
    let op = if input.peek(Token![==]) {
        "=="
    } else if input.peek(Token![!=]) {
        "!="
    } else if input.peek(Token![<=]) {
        "<="
    } else if input.peek(Token![>=]) {
        ">="
    } else if input.peek(Token![&&]) {
        "&&"
    } else if input.peek(Token![||]) {
        "||"
    } else if input.peek(Token![<]) && !input.peek(Token![<-]) {
        "<"
    } else if input.peek(Token![>]) {
        ">"
    } else {
        return Ok(());
    };
    Err(syn::Error::new(
        input.span(),
        format!("comparisons and logical operators (`{op}`) are not supported: the DSL has no booleans; for a switch write `sign(a - b)`, `max(a, b)`, `min(a, b)` or `abs(x)`, and declare the switching function with `switching s = ...;`"),
    ))
}

/// `term := unary (("*" | "/") unary)*`
fn term(input: ParseStream) -> syn::Result<Expr> {
    let mut lhs = unary(input)?;
    loop {
        let (op, span) = if input.peek(Token![*]) {
            (BinOp::Mul, input.parse::<Token![*]>()?.span)
        } else if input.peek(Token![/]) {
            (BinOp::Div, input.parse::<Token![/]>()?.span)
        } else {
            return Ok(lhs);
        };
        if op == BinOp::Mul && input.peek(Token![*]) {
            return Err(syn::Error::new(
                input.span(),
                "`**` is not an operator: write powers with `^`, e.g. `r^2`",
            ));
        }
        count_node(span)?;
        let rhs = unary(input)?;
        lhs = binary(op, lhs, rhs, span);
    }
}

/// `unary := "-" unary | power` (so `-x^2` is `-(x^2)`, as in the papers)
fn unary(input: ParseStream) -> syn::Result<Expr> {
    if input.peek(Token![-]) {
        let _nested = Nested::enter(input)?;
        let minus = input.parse::<Token![-]>()?;
        count_node(minus.span)?;
        let arg = unary(input)?;
        let loc = Loc::at(minus.span).to(arg.loc());
        return Ok(Expr::Neg {
            arg: Box::new(arg),
            loc,
        });
    }
    power(input)
}

/// `power := postfix ("^" unary)?`, right-associative.
fn power(input: ParseStream) -> syn::Result<Expr> {
    let base = postfix(input)?;
    if input.peek(Token![^]) {
        let _nested = Nested::enter(input)?;
        let caret = input.parse::<Token![^]>()?;
        count_node(caret.span)?;
        let exponent = unary(input)?;
        return Ok(binary(BinOp::Pow, base, exponent, caret.span));
    }
    Ok(base)
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr, span: Span) -> Expr {
    Expr::Binary {
        op,
        lhs: Box::new(lhs),
        rhs: Box::new(rhs),
        op_loc: Loc::at(span),
    }
}

/// `postfix := primary ("[" integer "]")*`
fn postfix(input: ParseStream) -> syn::Result<Expr> {
    let mut e = primary(input)?;
    loop {
        if input.peek(Token![.]) && !input.peek(Token![..]) {
            return Err(method_call(input));
        }
        if !input.peek(syn::token::Bracket) {
            break;
        }
        let content;
        let brackets = bracketed!(content in input);
        let lit: LitInt = content.parse().map_err(|err| {
            syn::Error::new(
                err.span(),
                "a component index must be the literal 0, 1 or 2",
            )
        })?;
        if !content.is_empty() {
            return Err(syn::Error::new(
                content.span(),
                "a component index must be the literal 0, 1 or 2",
            ));
        }
        let index = lit.base10_parse::<u64>().map_err(|_| {
            syn::Error::new(
                lit.span(),
                "a component index must be the literal 0, 1 or 2",
            )
        })?;
        count_node(lit.span())?;
        let loc = e.loc().to(Loc::at(brackets.span.close()));
        e = Expr::Index {
            base: Box::new(e),
            index,
            index_loc: Loc::at(lit.span()),
            loc,
        };
    }
    Ok(e)
}

/// `x.sqrt()`, `r.norm()`, `v.0`: the DSL has functions, not methods.
fn method_call(input: ParseStream) -> syn::Error {
    let span = input.span();
    let fork = input.fork();
    let _ = fork.parse::<Token![.]>();
    let method = fork.parse::<Ident>().ok().map(|i| i.to_string());
    let message = match method.as_deref() {
        Some(m) if super::builtins::Builtin::lookup(m).is_some() => format!(
            "method calls such as `x.{m}()` are not supported: call the function, `{m}(x)`"
        ),
        Some(m) => format!(
            "method calls and fields (`.{m}`) are not supported: call a function such as `sqrt(x)` or take a component with `v[0]`"
        ),
        None => "`.` is not supported after an operand: call a function such as `sqrt(x)` or take a component with `v[0]`".to_string(),
    };
    syn::Error::new(span, message)
}

fn number(digits: &str, suffix: &str, span: Span, integer: bool) -> syn::Result<Expr> {
    if !suffix.is_empty() {
        return Err(syn::Error::new(
            span,
            format!("number suffixes such as `{suffix}` are not allowed: every number is an f64, write `2` or `2.0`"),
        ));
    }
    let value: f64 = digits
        .parse()
        .map_err(|_| syn::Error::new(span, "this number cannot be read as an f64"))?;
    if !value.is_finite() {
        return Err(syn::Error::new(span, "this number is too large for an f64"));
    }
    Ok(Expr::Number {
        value,
        integer,
        loc: Loc::at(span),
    })
}

fn primary(input: ParseStream) -> syn::Result<Expr> {
    count_node(input.span())?;
    if input.peek(LitInt) {
        let lit: LitInt = input.parse()?;
        return number(lit.base10_digits(), lit.suffix(), lit.span(), true);
    }
    if input.peek(LitFloat) {
        let lit: LitFloat = input.parse()?;
        return number(lit.base10_digits(), lit.suffix(), lit.span(), false);
    }
    if input.peek(syn::token::Paren) {
        let content;
        parenthesized!(content in input);
        let e = sub_expr(&content)?;
        if !content.is_empty() {
            return Err(content.error("expected `)`: an operator is missing or misplaced"));
        }
        return Ok(e);
    }
    if input.peek(syn::token::Bracket) {
        let content;
        let brackets = bracketed!(content in input);
        let items = list(&content)?;
        return Ok(Expr::Vector {
            items,
            loc: Loc {
                start: brackets.span.open(),
                end: brackets.span.close(),
            },
        });
    }
    if input.peek(Ident) {
        let ident: Ident = input.parse()?;
        if input.peek(syn::token::Paren) {
            let content;
            let parens = parenthesized!(content in input);
            let args = list(&content)?;
            return Ok(Expr::Call {
                func: name(&ident),
                args,
                loc: Loc {
                    start: ident.span(),
                    end: parens.span.close(),
                },
            });
        }
        return Ok(Expr::Name(name(&ident)));
    }
    if input.peek(Token![|]) || input.peek(Token![||]) {
        return Err(input.error(
            "closures (`|x| ...`) are not supported: name the expression with `let` and use the name",
        ));
    }
    if let Some((keyword, _)) = input.cursor().ident() {
        let advice = match keyword.to_string().as_str() {
            "if" | "else" | "match" => "the DSL has no branches: a Hamiltonian is one expression; for a switch write `sign(s)`, `max(a, b)`, `min(a, b)` or `abs(x)`, and declare the switching function with `switching s = ...;`",
            "let" => "`let` is a declaration of its own (`let p = ...;`), not part of an expression",
            _ => "write an expression of numbers, names, operators and the DSL's functions",
        };
        return Err(syn::Error::new(
            keyword.span(),
            format!("`{keyword}` is not supported in an expression: {advice}"),
        ));
    }
    Err(input.error(
        "expected an expression: a number, a name, a call such as `sqrt(x)`, a parenthesised expression or a vector `[a, b, c]`",
    ))
}

/// Comma-separated expressions (a trailing comma is allowed).
fn list(content: ParseStream) -> syn::Result<Vec<Expr>> {
    let mut items = Vec::new();
    while !content.is_empty() {
        items.push(sub_expr(content)?);
        if content.is_empty() {
            break;
        }
        content
            .parse::<Token![,]>()
            .map_err(|e| syn::Error::new(e.span(), "expected `,` between items"))?;
    }
    Ok(items)
}

/// A whole expression, as the macro would read it.
pub struct ParsedExpr(pub Expr);

impl Parse for ParsedExpr {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let e = expr(input)?;
        if !input.is_empty() {
            return Err(input.error(
                "unexpected text after the expression: an operator is missing or misplaced",
            ));
        }
        Ok(ParsedExpr(e))
    }
}

/// A syntax error in text, located by line and column (1-based line, 0-based
/// column in characters, as `proc_macro2` counts them) within that text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl std::fmt::Display for TextError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column + 1, self.message)
    }
}

/// Where a span of run-time-parsed text starts (line 1-based, column 0-based).
pub fn line_column(span: Span) -> (usize, usize) {
    let start = span.start();
    (start.line, start.column)
}

/// Parses `text` as one DSL expression (`v - sqrt(gm/r)`, `norm(r) - r_target`).
/// Text that Rust's lexer cannot tokenize (an unclosed parenthesis, a stray
/// quote) is an error at line 1, column 0.
///
/// Runs on a deep stack ([`super::deep`]); nesting past
/// [`MAX_NESTING`] or more than [`MAX_EXPRESSION_NODES`] nodes is an error at
/// the token where the limit is reached.
pub fn parse_expr_str(text: &str) -> Result<Expr, TextError> {
    super::deep::with_deep_stack(|| parse_expr_here(text))
}

fn parse_expr_here(text: &str) -> Result<Expr, TextError> {
    let tokens: proc_macro2::TokenStream = text.parse().map_err(|e: proc_macro2::LexError| {
        let (line, column) = line_column(e.span());
        TextError {
            line,
            column,
            message: format!("cannot read the text as tokens ({e}): check brackets and quotes"),
        }
    })?;
    if tokens.is_empty() {
        return Err(TextError {
            line: 1,
            column: 0,
            message: "empty expression".into(),
        });
    }
    syn::parse2::<ParsedExpr>(tokens).map(|p| p.0).map_err(|e| {
        let (line, column) = line_column(e.span());
        TextError {
            line,
            column,
            message: e.to_string(),
        }
    })
}

#[cfg(test)]
mod tests {
    //! Precedence and associativity of the expression grammar, read back
    //! through the fully parenthesising printer of `Expr`.
    use super::Parsed;
    use crate::model::spec::Decl;

    fn hamiltonian_of(expr: &str) -> String {
        let src = format!("model M = \"m\"; independent t; state x -> l; hamiltonian = {expr};");
        let parsed: Parsed = syn::parse_str(&src).unwrap();
        parsed
            .0
            .decls
            .iter()
            .find_map(|d| match d {
                Decl::Hamiltonian { value, .. } => Some(value.to_string()),
                _ => None,
            })
            .unwrap()
    }

    #[test]
    fn precedence_follows_the_papers() {
        assert_eq!(hamiltonian_of("-x^2"), "-x^2");
        assert_eq!(hamiltonian_of("(-x)^2"), "(-x)^2");
        assert_eq!(hamiltonian_of("a - b - c"), "a - b - c");
        assert_eq!(hamiltonian_of("a - (b - c)"), "a - (b - c)");
        assert_eq!(hamiltonian_of("a / b * c"), "a / b * c");
        assert_eq!(hamiltonian_of("a / (b * c)"), "a / (b * c)");
        assert_eq!(hamiltonian_of("x^-3"), "x^(-3)");
        assert_eq!(hamiltonian_of("2^3^2"), "2^3^2");
        assert_eq!(hamiltonian_of("(2^3)^2"), "(2^3)^2");
        assert_eq!(hamiltonian_of("a + b*c^2"), "a + b * c^2");
        assert_eq!(hamiltonian_of("dot(u, v)[0]"), "dot(u, v)[0]");
        assert_eq!(hamiltonian_of("[a, b, -c][2]"), "[a, b, -c][2]");
        assert_eq!(hamiltonian_of("1e-3*x + 0.5"), "0.001 * x + 0.5");
    }

    #[test]
    fn declarations_are_read_in_order() {
        let src = "/// Doc.\nmodel M = \"m\"; independent phi; param a, n: vec3; input w; \
                   state r: vec3 -> mu, m -> lam_m; let p = 1; control f: vec3 = unit(mu); \
                   hamiltonian = dot(mu, f); boundary b = m; switching s = m - 1; sample m in 0.5..1.0, t in 0..2; \
                   control u in 0..1; constraint c = m - 2;";
        let parsed: Parsed = syn::parse_str(src).unwrap();
        let spec = parsed.0;
        assert_eq!(spec.doc, vec![" Doc.".to_string()]);
        assert_eq!(spec.name, "m");
        let kinds: Vec<&str> = spec
            .decls
            .iter()
            .map(|d| match d {
                Decl::Independent { .. } => "independent",
                Decl::Param { .. } => "param",
                Decl::Input { .. } => "input",
                Decl::State { .. } => "state",
                Decl::Let { .. } => "let",
                Decl::Control { .. } => "control",
                Decl::Hamiltonian { .. } => "hamiltonian",
                Decl::Function { .. } => "function",
                Decl::Sample(_) => "sample",
                Decl::AffineControl { .. } => "bounded control",
                Decl::Constraint { .. } => "constraint",
                Decl::ExportSource { .. } => "export",
                Decl::Transformation(_) => "transformation",
            })
            .collect();
        assert_eq!(
            kinds,
            [
                "independent",
                "param",
                "param",
                "input",
                "state",
                "state",
                "let",
                "control",
                "hamiltonian",
                "function",
                "function",
                "sample",
                "sample",
                "bounded control",
                "constraint"
            ]
        );
    }

    /// Deep and long expressions parse on an ordinary test thread's stack (the
    /// parser switches to a deep one), and past the limits the error is located.
    #[test]
    fn deep_and_long_expressions_parse_or_fail_at_a_located_limit() {
        use super::{parse_expr_str, MAX_EXPRESSION_NODES, MAX_NESTING};
        let parens = format!("{}x{}", "(".repeat(5000), ")".repeat(5000));
        assert_eq!(parse_expr_str(&parens).unwrap().to_string(), "x");
        let sines = format!("{}x{}", "sin(".repeat(5000), ")".repeat(5000));
        let e = super::super::deep::with_deep_stack(|| {
            parse_expr_str(&sines).map(|e| e.to_string().len())
        });
        assert_eq!(e.unwrap(), 5000 * 5 + 1);
        let sum = vec!["x"; 20_000].join(" + ");
        let e = parse_expr_str(&sum).unwrap();
        super::super::deep::with_deep_stack(|| assert_eq!(e.to_string().len(), sum.len()));
        let minus = format!("{}x", "-".repeat(5000));
        assert!(parse_expr_str(&minus).is_ok());

        let too_deep = format!(
            "{}x{}",
            "(".repeat(MAX_NESTING + 1),
            ")".repeat(MAX_NESTING + 1)
        );
        let err = parse_expr_str(&too_deep).unwrap_err();
        assert!(err.message.contains("nests deeper than"), "{err}");
        assert_eq!((err.line, err.column), (1, MAX_NESTING));
        let too_long = vec!["x"; MAX_EXPRESSION_NODES].join("\n+ ");
        let err = parse_expr_str(&too_long).unwrap_err();
        assert!(err.message.contains("more than"), "{err}");
        assert_eq!(err.line, MAX_EXPRESSION_NODES / 2 + 1, "{err}");
        // The limit counts per expression: a short one after a failed one parses.
        assert!(parse_expr_str("a + b").is_ok());
    }

    #[test]
    fn syntax_errors_say_what_was_expected() {
        let err = |src: &str| {
            syn::parse_str::<Parsed>(src)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(err("model M = \"m\"; state x -> ;").contains("costate of `x`"));
        assert!(err("model M = \"m\"; hamiltonian = x +;").contains("expected an expression"));
        assert!(err("model M = \"m\"; hamiltonian = r[i];").contains("literal 0, 1 or 2"));
        assert!(err("modl M = \"m\";").contains("expected `model`"));
        assert!(err("#[derive(Debug)] model M = \"m\";").contains("doc comments"));
    }

    /// Every operator and function of the language, lowered to the graph and
    /// evaluated by its interpreter, against the same formula in plain Rust
    /// (argument order of `atan2`, sign of `cross`, `^` with integer, negative
    /// and real exponents, unary minus, components, vector literals).
    #[test]
    fn every_function_lowers_to_its_meaning() {
        use crate::model::{derive, validate};
        let src = "model M = \"m\"; independent t; param k, n: vec3; input a; \
                   state r: vec3 -> mu, m -> lam; \
                   let w = cross(r, n) / norm(r) + [m, -m, 2]*k - r; \
                   control f: vec3 = unit(mu); \
                   hamiltonian = dot(mu, w) + lam*(a*sign(m - 0.5) + abs(r[1]) + min(m, k) + max(m, k) \
                       + atan2(r[0], r[1]) + m^0.5 + m^k + exp(ln(m)) + sin(t)*cos(t) + tan(m) \
                       + asin(m/2) + acos(m/2) + atan(m) + sinh(m) + cosh(m) + tanh(m) - -m \
                       + dot(f, r) + r[2]^-2 + sqrt(m)^3);";
        let parsed: Parsed = syn::parse_str(src).unwrap();
        let checked = validate::validate(&parsed.0).unwrap();
        let d = derive::derive(&checked);
        let g = &d.lowered.g;
        let (r, n, mu, f) = (
            [0.3, -0.8, 0.5],
            [0.2, 0.4, -0.9],
            [0.7, -0.1, 0.4],
            [0.6, 0.0, 0.8],
        );
        let (m, lam, k, a, t) = (0.9, 1.7, 1.3, 0.25, 0.4);
        let value = |name: &str| -> f64 {
            let comp = |v: [f64; 3]| v[name.as_bytes()[name.len() - 2] as usize - b'0' as usize];
            match name {
                "m" => m,
                "lam" => lam,
                "k" => k,
                "a" => a,
                "t" => t,
                _ if name.starts_with("r[") => comp(r),
                _ if name.starts_with("n[") => comp(n),
                _ if name.starts_with("mu[") => comp(mu),
                _ if name.starts_with("f[") => comp(f),
                _ => f64::NAN,
            }
        };
        let env = |s| value(g.sym_name(s));
        let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        let norm_r = dot(r, r).sqrt();
        let cross = [
            r[1] * n[2] - r[2] * n[1],
            r[2] * n[0] - r[0] * n[2],
            r[0] * n[1] - r[1] * n[0],
        ];
        let lit = [m, -m, 2.0];
        let w: Vec<f64> = (0..3)
            .map(|i| cross[i] / norm_r + lit[i] * k - r[i])
            .collect();
        let sign = |x: f64| x.signum();
        let expected = dot(mu, [w[0], w[1], w[2]])
            + lam
                * (a * sign(m - 0.5)
                    + r[1].abs()
                    + m.min(k)
                    + m.max(k)
                    + r[0].atan2(r[1])
                    + m.powf(0.5)
                    + m.powf(k)
                    + m.ln().exp()
                    + t.sin() * t.cos()
                    + m.tan()
                    + (m / 2.0).asin()
                    + (m / 2.0).acos()
                    + m.atan()
                    + m.sinh()
                    + m.cosh()
                    + m.tanh()
                    + m
                    + dot(f, r)
                    + r[2].powi(-2)
                    + m.sqrt().powi(3));
        let got = g.eval(d.lowered.h, &env);
        assert!(
            (got - expected).abs() < 1e-13 * expected.abs(),
            "{got} vs {expected}"
        );
        // The control law, closed: unit(mu).
        let norm_mu = dot(mu, mu).sqrt();
        for (i, (_, law)) in d.control_map.iter().enumerate() {
            assert!((g.eval(*law, &env) - mu[i] / norm_mu).abs() < 1e-15);
        }
    }
}
