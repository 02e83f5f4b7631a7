//! One test per differentiation rule: `d f(u) / dx` with `u = x y` (so the
//! chain rule is exercised) against the closed form, at points inside the
//! domain; plus the structure the rules promise (sharing, memoisation).

use costate_codegen::{ExprId, Func, Graph, Program, Sym, SymKind};

struct D {
    g: Graph,
    x: ExprId,
    y: ExprId,
    sx: Sym,
    sy: Sym,
}

fn setup() -> D {
    let mut g = Graph::new();
    let x = g.symbol("x", SymKind::State);
    let y = g.symbol("y", SymKind::State);
    let (sx, sy) = (g.sym_of(x).unwrap(), g.sym_of(y).unwrap());
    D { g, x, y, sx, sy }
}

const POINTS: [(f64, f64); 4] = [(0.3, 0.7), (-0.45, 1.3), (1.2, -0.6), (0.8, 0.9)];

/// `d build(x, y) / dx` equals `want(x, y)` at every point where `want` is finite.
fn check(
    name: &str,
    build: impl Fn(&mut Graph, ExprId, ExprId) -> ExprId,
    want: impl Fn(f64, f64) -> f64,
) {
    let mut d = setup();
    let e = build(&mut d.g, d.x, d.y);
    let de = d.g.derivative(e, d.sx);
    let mut checked = 0;
    for (x, y) in POINTS {
        let w = want(x, y);
        if !w.is_finite() {
            continue;
        }
        checked += 1;
        let got = d.g.eval(de, &|s: Sym| if s.index() == 0 { x } else { y });
        assert!(
            (got - w).abs() <= 1e-14 * w.abs().max(1.0),
            "{name} at ({x}, {y}): {got} vs {w}"
        );
    }
    assert!(checked >= 2, "{name}: too few points in the domain");
}

/// `d f(x y) / dx = f'(x y) y`.
fn unary(f: Func, df: fn(f64) -> f64) {
    check(
        f.name(),
        |g, x, y| {
            let u = g.mul(x, y);
            g.call(f, u)
        },
        |x, y| df(x * y) * y,
    );
}

#[test]
fn leaves() {
    check("dc/dx = 0", |g, _, _| g.constant(4.0), |_, _| 0.0);
    check("dx/dx = 1", |_, x, _| x, |_, _| 1.0);
    check("dy/dx = 0", |_, _, y| y, |_, _| 0.0);
}

#[test]
fn arithmetic() {
    check(
        "d(-u)",
        |g, x, y| {
            let u = g.mul(x, y);
            g.neg(u)
        },
        |_, y| -y,
    );
    check(
        "d(u + v)",
        |g, x, y| {
            let u = g.sin(x);
            g.add(u, y)
        },
        |x, _| x.cos(),
    );
    check(
        "d(u - v)",
        |g, x, y| {
            let u = g.mul(x, x);
            let v = g.mul(x, y);
            g.sub(u, v)
        },
        |x, y| 2.0 * x - y,
    );
    check(
        "d(u v)",
        |g, x, y| {
            let u = g.sin(x);
            let v = g.add(x, y);
            g.mul(u, v)
        },
        |x, y| x.cos() * (x + y) + x.sin(),
    );
    check(
        "d(u / v)",
        |g, x, y| {
            let u = g.sin(x);
            let v = g.add(x, y);
            g.div(u, v)
        },
        |x, y| (x.cos() * (x + y) - x.sin()) / (x + y).powi(2),
    );
}

#[test]
fn integer_powers() {
    for n in [-3, -1, 2, 3, 5] {
        check(
            &format!("d u^{n}"),
            |g, x, y| {
                let u = g.mul(x, y);
                g.powi(u, n)
            },
            move |x, y| n as f64 * (x * y).powi(n - 1) * y,
        );
    }
}

#[test]
fn real_powers() {
    check(
        "d u^1.5",
        |g, x, y| {
            let u = g.mul(x, y);
            let c = g.constant(1.5);
            g.powf(u, c)
        },
        |x, y| 1.5 * (x * y).powf(0.5) * y,
    );
    check("d x^y", |g, x, y| g.powf(x, y), |x, y| y * x.powf(y - 1.0));
    check("d y^x", |g, x, y| g.powf(y, x), |x, y| y.powf(x) * y.ln());
    check(
        "d x^x",
        |g, x, _| g.powf(x, x),
        |x, _| x.powf(x) * (x.ln() + 1.0),
    );
}

#[test]
fn elementary_functions() {
    unary(Func::Sqrt, |u| 0.5 / u.sqrt());
    unary(Func::Exp, f64::exp);
    unary(Func::Ln, |u| 1.0 / u);
    unary(Func::Sin, f64::cos);
    unary(Func::Cos, |u| -u.sin());
    unary(Func::Tan, |u| 1.0 / u.cos().powi(2));
    unary(Func::Asin, |u| 1.0 / (1.0 - u * u).sqrt());
    unary(Func::Acos, |u| -1.0 / (1.0 - u * u).sqrt());
    unary(Func::Atan, |u| 1.0 / (1.0 + u * u));
    unary(Func::Sinh, f64::cosh);
    unary(Func::Cosh, f64::sinh);
    unary(Func::Tanh, |u| 1.0 / u.cosh().powi(2));
}

#[test]
fn atan2_in_both_arguments() {
    check(
        "d atan2(x, y)/dx",
        |g, x, y| g.atan2(x, y),
        |x, y| y / (x * x + y * y),
    );
    check(
        "d atan2(y, x)/dx",
        |g, x, y| g.atan2(y, x),
        |x, y| -y / (x * x + y * y),
    );
}

#[test]
fn non_smooth_functions_away_from_their_kinks() {
    unary(Func::Abs, f64::signum);
    unary(Func::Sign, |_| 0.0);
    // the one-sided value is selected exactly, without rounding
    check(
        "d min(x, y)",
        |g, x, y| {
            let s = g.sin(x);
            g.min(s, y)
        },
        |x, y| if x.sin() < y { x.cos() } else { 0.0 },
    );
    check(
        "d max(x, y)",
        |g, x, y| {
            let s = g.sin(x);
            g.max(s, y)
        },
        |x, y| if x.sin() > y { x.cos() } else { 0.0 },
    );
    let mut d = setup();
    let s = d.g.sin(d.x);
    let m = d.g.min(s, d.y);
    let dm = d.g.derivative(m, d.sx);
    assert_eq!(d.g.eval(dm, &|v: Sym| [0.3, 0.7][v.index()]), 0.3f64.cos());
}

#[test]
fn derivatives_are_memoised_and_reuse_the_node() {
    let mut d = setup();
    let r2 = d.g.powi(d.x, 2);
    let s = d.g.add(r2, d.y);
    let n = d.g.sqrt(s);
    let dn = d.g.derivative(n, d.sx);
    assert_eq!(d.g.derivative(n, d.sx), dn, "memoised");
    // d sqrt(s)/dx = x / sqrt(s): the sqrt node itself appears, not a new one
    assert_eq!(dn, d.g.div(d.x, n));
    // d (x^3)/dx = 3 x^2
    let c = d.g.powi(d.x, 3);
    let dc = d.g.derivative(c, d.sx);
    let three = d.g.constant(3.0);
    assert_eq!(dc, d.g.mul(three, r2));
    // a node not depending on x has derivative 0 and creates no nodes
    let len = d.g.len();
    let e = d.g.exp(d.y);
    let z = d.g.derivative(e, d.sx);
    assert_eq!(d.g.as_const(z), Some(0.0));
    assert_eq!(d.g.len(), len + 1, "only exp(y) itself was added");
}

#[test]
fn jacobian_of_shared_subexpressions_stays_small() {
    // u = r / |r|^3 for r in R^3: the 9 entries share |r| and |r|^3.
    let mut g = Graph::new();
    let r = g.vector_symbol("r", SymKind::State);
    let n = g.norm(r);
    let n3 = g.powi(n, 3);
    let u = [0, 1, 2].map(|i| g.div(r[i], n3));
    let syms: Vec<Sym> = r.0.iter().map(|&e| g.sym_of(e).unwrap()).collect();
    let jac = g.jacobian(&u, &syms).concat();
    let tree = g.tree_size(&jac);
    let dag = g.dag_size(&jac);
    assert!(
        dag * 4 < tree as usize,
        "shared: {dag} nodes vs {tree} as trees"
    );
    let prog = Program::new(&g, &jac);
    assert_eq!(prog.op_count().calls, 1, "one sqrt for all nine entries");
    // and the values: d u_i / d r_j = delta_ij / |r|^3 - 3 r_i r_j / |r|^5
    let p = [1.0, -2.0, 0.5];
    let v = prog.eval(&|s: Sym| p[s.index()]);
    let rn: f64 = p.iter().map(|x| x * x).sum::<f64>().sqrt();
    for i in 0..3 {
        for j in 0..3 {
            let want = f64::from(u8::from(i == j)) / rn.powi(3) - 3.0 * p[i] * p[j] / rn.powi(5);
            assert!((v[3 * i + j] - want).abs() < 1e-14, "({i}, {j})");
        }
    }
}

#[test]
fn gradient_and_directional_derivative_agree() {
    let mut d = setup();
    let p = d.g.mul(d.x, d.y);
    let e = d.g.sin(p);
    let grad = d.g.gradient(e, &[d.sx, d.sy]);
    let (a, b) = (d.g.constant(0.25), d.g.constant(-3.0));
    let dir = d.g.directional(e, &[d.sx, d.sy], &[a, b]);
    let env = |s: Sym| [0.4, 1.1][s.index()];
    let (gx, gy) = (d.g.eval(grad[0], &env), d.g.eval(grad[1], &env));
    assert!((gx - (0.44f64).cos() * 1.1).abs() < 1e-15);
    assert!((gy - (0.44f64).cos() * 0.4).abs() < 1e-15);
    assert!((d.g.eval(dir, &env) - (0.25 * gx - 3.0 * gy)).abs() < 1e-15);
    let jac = d.g.jacobian(&[e, p], &[d.sx, d.sy]);
    assert_eq!(jac[0], grad);
    assert_eq!(jac[1], vec![d.y, d.x]);
}

#[test]
fn substitution_then_differentiation_is_the_chain_rule() {
    // The control-law pattern: H(f) with f := g(lambda) substituted after forming dH/d...
    let mut d = setup();
    let f = d.g.symbol("f", SymKind::Control);
    let sf = d.g.sym_of(f).unwrap();
    let h = d.g.mul(f, d.x);
    let law = d.g.sin(d.y);
    let closed = d.g.substitute(h, &[(sf, law)]);
    assert!(!d.g.depends_on(closed, sf));
    assert_eq!(d.g.free_symbols(closed), vec![d.sx, d.sy]);
    let dy = d.g.derivative(closed, d.sy);
    let env = |s: Sym| [2.0, 0.3, f64::NAN][s.index()];
    assert!((d.g.eval(dy, &env) - 2.0 * 0.3f64.cos()).abs() < 1e-15);
}
