//! The 3-vector helpers, evaluated against hand-computed values.

use costate_codegen::{Graph, Sym, SymKind, Vec3};

fn setup() -> (Graph, Vec3, Vec3) {
    let mut g = Graph::new();
    let u = g.vector_symbol("u", SymKind::State);
    let v = g.vector_symbol("v", SymKind::Costate);
    (g, u, v)
}

const U: [f64; 3] = [1.0, -2.0, 0.5];
const V: [f64; 3] = [3.0, 0.25, -1.0];

fn env(s: Sym) -> f64 {
    let i = s.index();
    if i < 3 {
        U[i]
    } else {
        V[i - 3]
    }
}

fn eval3(g: &Graph, w: Vec3) -> [f64; 3] {
    w.0.map(|e| g.eval(e, &env))
}

#[test]
fn components_are_named_symbols() {
    let (g, u, _) = setup();
    assert_eq!(g.sym_name(g.sym_of(u[2]).unwrap()), "u[2]");
    assert_eq!(g.sym("u[1]").map(|s| g.sym_expr(s)), Some(u.at(1)));
    assert_eq!(g.sym_kind(g.sym("v[0]").unwrap()), SymKind::Costate);
}

#[test]
fn dot_cross_norm_unit() {
    let (mut g, u, v) = setup();
    let d = g.dot(u, v);
    assert_eq!(g.eval(d, &env), 3.0 - 0.5 - 0.5);
    let c = g.cross(u, v);
    assert_eq!(eval3(&g, c), [2.0 - 0.125, 1.5 + 1.0, 0.25 + 6.0]);
    // u x u = 0 exactly, by x - x = 0
    let cc = g.cross(u, u);
    assert!(cc.0.iter().all(|&e| g.as_const(e) == Some(0.0)));
    let n = g.norm(u);
    assert_eq!(g.eval(n, &env), 5.25f64.sqrt());
    let e = g.unit(u);
    let un = eval3(&g, e);
    assert!((un.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-15);
    assert_eq!(un[1], -2.0 / 5.25f64.sqrt());
}

#[test]
fn linear_combinations() {
    let (mut g, u, v) = setup();
    let two = g.constant(2.0);
    let s = g.scale(two, u);
    let a = g.vadd(s, v);
    assert_eq!(eval3(&g, a), [5.0, -3.75, 0.0]);
    let b = g.vsub(u, v);
    assert_eq!(eval3(&g, b), [-2.0, -2.25, 1.5]);
    let n = g.vneg(u);
    assert_eq!(eval3(&g, n), [-1.0, 2.0, -0.5]);
    let k = g.vconst([1.0, 0.0, -4.0]);
    let z = g.vsub(k, k);
    assert_eq!(eval3(&g, z), [0.0; 3]);
}
