//! Derivation semantics and checker messages on specifications built by hand
//! (the DSL parser lives in `costate-macros`; its tests cover the text form).

use proc_macro2::{Ident, Span};

use super::spec::*;
use super::*;

fn loc() -> Loc {
    Loc::at(Span::call_site())
}
fn name(s: &str) -> Name {
    Name::new(s, Span::call_site())
}
fn num(v: f64) -> Expr {
    Expr::Number {
        value: v,
        integer: v.fract() == 0.0,
        loc: loc(),
    }
}
fn var(s: &str) -> Expr {
    Expr::Name(name(s))
}
fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
    Expr::Binary {
        op,
        lhs: Box::new(a),
        rhs: Box::new(b),
        op_loc: loc(),
    }
}
fn call(f: &str, args: Vec<Expr>) -> Expr {
    Expr::Call {
        func: name(f),
        args,
        loc: loc(),
    }
}

fn spec(decls: Vec<Decl>) -> ModelSpec {
    ModelSpec {
        doc: vec![" A test model.".into()],
        type_name: Ident::new("Test", Span::call_site()),
        name: "test".into(),
        name_loc: loc(),
        decls,
        header_loc: loc(),
    }
}

/// independent t; param k; state x -> lam; control u = 2*lam;
/// H = lam*(u - k*x) - u^2/2
fn not_a_maximizer() -> ModelSpec {
    use BinOp::*;
    spec(vec![
        Decl::Independent {
            name: name("t"),
            keyword: loc(),
        },
        Decl::Param {
            name: name("k"),
            shape: Shape::Scalar,
        },
        Decl::State {
            name: name("x"),
            costate: Some(name("lam")),
            shape: Shape::Scalar,
        },
        Decl::Control {
            name: name("u"),
            shape: None,
            value: bin(Mul, num(2.0), var("lam")),
        },
        Decl::Hamiltonian {
            keyword: loc(),
            value: bin(
                Sub,
                bin(
                    Mul,
                    var("lam"),
                    bin(Sub, var("u"), bin(Mul, var("k"), var("x"))),
                ),
                bin(Div, bin(Pow, var("u"), num(2.0)), num(2.0)),
            ),
        },
        Decl::Function {
            kind: FunctionKind::Switching,
            name: name("s"),
            value: bin(Sub, var("u"), var("t")),
        },
    ])
}

#[test]
fn controls_are_substituted_after_the_canonical_equations_are_formed() {
    let spec = not_a_maximizer();
    let checked = validate::validate(&spec).unwrap();
    let d = derive::derive(&checked);
    let g = &d.lowered.g;
    let (x, lam, k, t) = (d.lowered.y[0], d.lowered.y[1], d.lowered.p[0], d.lowered.t);
    let (xv, lv, kv, tv) = (0.7, 1.3, 2.0, 0.25);
    let env = |s| {
        if s == x {
            xv
        } else if s == lam {
            lv
        } else if s == k {
            kv
        } else if s == t {
            tv
        } else {
            f64::NAN
        }
    };
    // x' = dH/dlam at fixed u = u - k x, then u = 2 lam. Substituting first
    // would give x' = -k x instead.
    assert_eq!(g.eval(d.rhs[0], &env), 2.0 * lv - kv * xv);
    assert_eq!(g.eval(d.rhs[1], &env), kv * lv);
    // Closed-loop Jacobian of the closed-loop rhs.
    assert_eq!(g.eval(d.jacobian[0][0], &env), -kv);
    assert_eq!(g.eval(d.jacobian[0][1], &env), 2.0);
    assert_eq!(g.eval(d.param_jacobian[0][0], &env), -xv);
    // H with the law: lam (2 lam - k x) - 2 lam^2.
    let h = lv * (2.0 * lv - kv * xv) - 2.0 * lv * lv;
    assert!((g.eval(d.hamiltonian, &env) - h).abs() < 1e-15);
    // Switching function 2 lam - t: gradient (0, 2), partial in t = -1.
    let grad: Vec<f64> = d.function_gradients[0]
        .iter()
        .map(|&e| g.eval(e, &env))
        .collect();
    assert_eq!(grad, vec![0.0, 2.0, -1.0]);
}

#[test]
fn audit_lists_equations_and_counts() {
    let (_, audit) = derive_audit(&not_a_maximizer()).unwrap();
    assert!(
        audit
            .text
            .contains("model test (Test), independent variable t"),
        "{}",
        audit.text
    );
    assert!(audit.text.contains("control u = 2 * lam"), "{}", audit.text);
    assert!(audit.text.contains("Operation counts:"), "{}", audit.text);
    assert!(audit.rhs_ops.total() > 0);
}

fn messages(spec: &ModelSpec) -> Vec<String> {
    match validate::validate(spec) {
        Ok(_) => Vec::new(),
        Err(e) => e.into_iter().map(|e| e.message).collect(),
    }
}

#[test]
fn a_cycle_through_a_let_is_reported_with_its_path() {
    use BinOp::*;
    let mut s = not_a_maximizer();
    s.decls[3] = Decl::Control {
        name: name("u"),
        shape: None,
        value: bin(Mul, num(2.0), var("q")),
    };
    s.decls.push(Decl::Let {
        name: name("q"),
        value: bin(Add, var("u"), var("lam")),
    });
    let m = messages(&s);
    assert_eq!(m.len(), 1, "{m:?}");
    assert!(m[0].contains("depends on itself (u -> q -> u)"), "{m:?}");
}

#[test]
fn shape_errors_say_how_to_fix_them() {
    let mut s = not_a_maximizer();
    s.decls.push(Decl::Let {
        name: name("bad"),
        value: call("cross", vec![var("x"), var("lam")]),
    });
    let m = messages(&s);
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(
        m[0].contains("`cross` takes 3-vectors, but `x` is a scalar"),
        "{m:?}"
    );
}
