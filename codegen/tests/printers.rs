//! The audit printers, the operation count, and the shape of emitted tokens.

#[path = "support/sources.rs"]
mod sources;

use costate_codegen::pretty::pretty;
use costate_codegen::print::latex_name;
use costate_codegen::{ExprId, Graph, Node, Op2, OpCount, Program, Sym, SymKind};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// `n = sqrt(x^2 + y)` used three times: `[n, x / n, -(y n)]`.
fn small() -> (Graph, Vec<ExprId>) {
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let y = g.symbol("y", SymKind::Costate);
    let x2 = g.powi(x, 2);
    let s = g.add(x2, y);
    let n = g.sqrt(s);
    let q = g.div(x, n);
    let m = g.mul(n, y);
    let m = g.neg(m);
    (g, vec![n, q, m])
}

fn names() -> Vec<String> {
    ["n", "q", "m"].map(String::from).to_vec()
}

#[test]
fn text_lists_temporaries_before_use_one_equation_per_line() {
    let (g, out) = small();
    let p = Program::new(&g, &out);
    assert_eq!(p.len_temps(), 1);
    assert_eq!(
        p.to_text(&names()),
        "t0 = sqrt(y + x^2)\nn = t0\nq = x/t0\nm = -(y*t0)\n"
    );
    // missing names fall back to out[i]
    assert!(p.to_text(&[]).ends_with("out[2] = -(y*t0)\n"));
}

#[test]
fn latex_is_an_aligned_block_one_equation_per_line() {
    let (g, out) = small();
    let p = Program::new(&g, &out);
    assert_eq!(
        p.to_latex(&names()),
        "\\begin{aligned}\n\
         t_{0} &= \\sqrt{y + {x}^{2}} \\\\\n\
         n &= t_{0} \\\\\n\
         q &= \\frac{x}{t_{0}} \\\\\n\
         m &= -y \\cdot t_{0} \\\\\n\
         \\end{aligned}\n"
    );
}

#[test]
fn latex_names_follow_the_papers_symbols() {
    assert_eq!(latex_name("lambda[0]"), "\\lambda_{0}");
    assert_eq!(latex_name("omega_max"), "\\omega_{\\mathrm{max}}");
    assert_eq!(latex_name("gm"), "\\mathrm{gm}");
    assert_eq!(latex_name("r"), "r");
    assert_eq!(latex_name("lam_r"), "\\lambda_{r}");
    assert_eq!(latex_name("cap_lam_theta"), "\\Lambda_{\\theta}");
    assert_eq!(latex_name("lam_utheta"), "\\lambda_{u_{\\theta}}");
    assert_eq!(latex_name("lam_ur"), "\\lambda_{u_{r}}");
    assert_eq!(latex_name("sin_psi"), "\\sin\\psi");
    assert_eq!(latex_name("lam_hat[2]"), "\\hat{\\lambda}_{2}");
    assert_eq!(latex_name("a_orb"), "a_{\\mathrm{orb}}");
    assert_eq!(
        latex_name("flight_path_sine"),
        "\\mathrm{flight\\_path\\_sine}"
    );
    assert_eq!(latex_name("u_theta"), "u_{\\theta}");
}

#[test]
fn text_parenthesizes_by_precedence_only_where_needed() {
    let mut g = Graph::new();
    let [a, b, c] = ["a", "b", "c"].map(|n| g.symbol(n, SymKind::Param));
    let raw = |g: &mut Graph, op, x, y| g.raw(Node::Bin(op, x, y));
    let bc = raw(&mut g, Op2::Sub, b, c);
    let e1 = raw(&mut g, Op2::Sub, a, bc); // a - (b - c)
    let ab = raw(&mut g, Op2::Sub, a, b);
    let e2 = raw(&mut g, Op2::Sub, ab, c); // a - b - c
    let m = raw(&mut g, Op2::Mul, b, c);
    let e3 = raw(&mut g, Op2::Div, a, m); // a / (b c)
    let s = raw(&mut g, Op2::Add, a, b);
    let e4 = g.raw(Node::Powi(s, -2)); // (a + b)^(-2)
    let n = g.raw(Node::Neg(a));
    let e5 = g.raw(Node::Powi(n, 2)); // (-a)^2
    let p = Program::new(&g, &[e1, e2, e3, e4, e5]);
    assert_eq!(
        p.to_text(&[]),
        "out[0] = a - (b - c)\nout[1] = a - b - c\nout[2] = a/(b*c)\nout[3] = (a + b)^(-2)\nout[4] = (-a)^2\n"
    );
}

#[test]
fn operation_counts() {
    let (g, out) = small();
    let c = Program::new(&g, &out).op_count();
    assert_eq!(
        c,
        OpCount {
            add: 1,
            mul: 2,
            div: 1,
            neg: 1,
            calls: 1
        }
    );
    assert_eq!(
        c.to_string(),
        "1 add, 2 mul, 1 div, 1 neg, 1 calls (6 total)"
    );
    // x^-5 = 1 / (x^4 x): two squarings, one multiplication, one division
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let e = g.powi(x, -5);
    let c = Program::new(&g, &[e]).op_count();
    assert_eq!((c.mul, c.div), (3, 1));
}

fn read(s: Sym) -> TokenStream {
    let i = Literal::usize_unsuffixed(s.index());
    quote!(y[#i])
}

fn write(i: usize) -> TokenStream {
    let i = Literal::usize_unsuffixed(i);
    quote!(out[#i])
}

#[test]
fn f64_emission_is_let_bindings_then_assignments() {
    let (g, out) = small();
    let p = Program::new(&g, &out);
    assert_eq!(
        pretty(&p.emit_f64(&read, &write), 0),
        "let t0 = (y[1] + y[0].powi(2)).sqrt();\n\
         out[0] = t0;\n\
         out[1] = y[0] / t0;\n\
         out[2] = -(y[1] * t0);\n"
    );
}

#[test]
fn dual_emission_uses_f64_operands_and_from_for_constants() {
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let two = g.constant(2.0);
    let one = g.constant(1.0);
    let e1 = g.mul(two, x);
    let e2 = g.sub(one, x);
    let e3 = g.sign(x);
    let d = quote!(D);
    let p = Program::new(&g, &[e1, e2, e3, one]);
    assert_eq!(
        pretty(&p.emit_dual(&read, &write, &d), 0),
        "out[0] = y[0] * 2f64;\n\
         out[1] = D::from(1f64) - y[0];\n\
         out[2] = D::from(y[0].re().signum());\n\
         out[3] = D::from(1f64);\n"
    );
    // a scalar given as a path is wrapped in angle brackets
    let path = quote!(num_dual::Dual64);
    let s = p.emit_dual(&read, &write, &path).to_string();
    assert!(s.contains("< num_dual :: Dual64 > :: from"), "{s}");
}

#[test]
fn reads_that_are_not_simple_places_are_parenthesized() {
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let e = g.sqrt(x);
    let p = Program::new(&g, &[e]);
    let body = p.emit_f64(&|_| quote!(*px), &write);
    assert_eq!(pretty(&body, 0), "out[0] = (*px).sqrt();\n");
}

#[test]
fn pretty_layout_parses_back_to_the_same_tokens() {
    let mut g = Graph::new();
    let [a, b] = ["a", "b"].map(|n| g.symbol(n, SymKind::State));
    let m = g.min(a, b);
    let t = g.atan2(a, b);
    let n = g.neg(m);
    let e = g.powf(t, n);
    let p = Program::new(&g, &[e, m]);
    let d = quote!(D);
    for ts in [p.emit_f64(&read, &write), p.emit_dual(&read, &write, &d)] {
        let text = pretty(&ts, 2);
        assert!(text.lines().all(|l| l.starts_with("        ")), "{text}");
        let back: TokenStream = text.parse().unwrap();
        assert_eq!(back.to_string(), ts.to_string());
    }
}

#[test]
fn long_single_use_chains_are_cut_into_temporaries() {
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let terms: Vec<ExprId> = (1..=40)
        .map(|k| {
            let c = g.constant(f64::from(k));
            let p = g.mul(c, x);
            g.sin(p)
        })
        .collect();
    let s = g.sum(&terms);
    let p = Program::new(&g, &[s]);
    assert!(p.len_temps() >= 2, "{}", p.to_text(&[]));
    let text = p.to_text(&[]);
    assert!(text.lines().all(|l| l.matches('(').count() <= 32), "{text}");
    let want: f64 = (1..=40).map(|k| (f64::from(k) * 0.3).sin()).sum();
    assert!((p.eval(&|_| 0.3)[0] - want).abs() < 1e-13);
}

/// Temporaries `tK` referenced on a line (text printer spelling).
fn temps_used(line: &str) -> Vec<usize> {
    line.split(|c: char| !c.is_alphanumeric())
        .filter_map(|w| w.strip_prefix('t').and_then(|k| k.parse().ok()))
        .collect()
}

#[test]
fn printers_define_every_temporary_before_use_and_balance_delimiters() {
    for a in [sources::all_ops_graph(), sources::random_graph()] {
        let p = Program::new(&a.g, &a.outputs);
        let text = p.to_text(&[]);
        let mut defined = 0;
        for line in text.lines() {
            let (lhs, rhs) = line.split_once(" = ").expect("one equation per line");
            assert!(temps_used(rhs).iter().all(|&k| k < defined), "{line}");
            if lhs.starts_with('t') {
                assert_eq!(lhs, format!("t{defined}"));
                defined += 1;
            }
            assert_eq!(rhs.matches('(').count(), rhs.matches(')').count(), "{line}");
        }
        assert_eq!(defined, p.len_temps());
        assert_eq!(text.lines().count(), p.len_temps() + p.len_outputs());
        let latex = p.to_latex(&[]);
        for line in latex.lines() {
            assert_eq!(
                line.matches('{').count(),
                line.matches('}').count(),
                "{line}"
            );
            assert_eq!(
                line.matches("\\left").count(),
                line.matches("\\right").count(),
                "{line}"
            );
        }
        assert_eq!(latex.lines().count(), p.len_temps() + p.len_outputs() + 2);
    }
}
