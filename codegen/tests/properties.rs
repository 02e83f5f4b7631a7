//! Property tests over random expression trees (proptest, 1,000 accepted cases
//! each): the symbolic derivative equals the num-dual derivative; simplification
//! preserves values; substitution equals evaluation at the substituted point;
//! the CSE'd program computes exactly what the interpreter computes.
//!
//! "Away from singular points" is made precise by [`Point::dual`]: a case is
//! rejected (`prop_assume!`) when some intermediate value is within a margin of
//! a singularity or kink (a zero denominator, `sqrt`/`ln` near 0, `asin` near
//! +-1, `tan` near a pole, `abs`/`sign` near 0, `min`/`max` near a tie), is
//! huge, or is the large argument of a function that amplifies its rounding
//! (`exp`, `sin`, ...). Agreement is then required to `1e-12` relative to the largest
//! magnitude met in the computation (the scale at which its rounding happens).

use costate_codegen::{ExprId, Func, Graph, Node, Op2, Program, Sym, SymKind};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use proptest::sample::select;

/// A random expression over `x0, x1, x2`, independent of the IR.
#[derive(Debug, Clone)]
enum T {
    Var(usize),
    Const(f64),
    Neg(Box<T>),
    Powi(Box<T>, i32),
    Call(Func, Box<T>),
    Bin(Op2, Box<T>, Box<T>),
}

const OPS: [Op2; 8] = [
    Op2::Add,
    Op2::Sub,
    Op2::Mul,
    Op2::Div,
    Op2::Powf,
    Op2::Atan2,
    Op2::Min,
    Op2::Max,
];

fn tree() -> impl Strategy<Value = T> {
    let leaf = prop_oneof![
        3 => (0..3usize).prop_map(T::Var),
        1 => select(vec![0.0, 1.0, -1.0, 2.0, 0.5, -2.5, 3.0]).prop_map(T::Const),
    ];
    leaf.prop_recursive(5, 32, 2, |inner| {
        prop_oneof![
            1 => inner.clone().prop_map(|a| T::Neg(Box::new(a))),
            1 => (inner.clone(), -3..=4i32).prop_map(|(a, n)| T::Powi(Box::new(a), n)),
            2 => (select(Func::ALL.to_vec()), inner.clone())
                .prop_map(|(f, a)| T::Call(f, Box::new(a))),
            4 => (select(OPS.to_vec()), inner.clone(), inner)
                .prop_map(|(op, a, b)| T::Bin(op, Box::new(a), Box::new(b))),
        ]
    })
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-2.0..2.0f64)
}

/// Builds `t` with the simplifying constructors (`raw = false`) or node by node.
fn build(g: &mut Graph, t: &T, x: &[ExprId; 3], raw: bool) -> ExprId {
    let node = match t {
        T::Var(i) => return x[*i],
        T::Const(c) => Node::Const(*c),
        T::Neg(a) => Node::Neg(build(g, a, x, raw)),
        T::Powi(a, n) => Node::Powi(build(g, a, x, raw), *n),
        T::Call(f, a) => Node::Call(*f, build(g, a, x, raw)),
        T::Bin(op, a, b) => {
            let (a, b) = (build(g, a, x, raw), build(g, b, x, raw));
            Node::Bin(*op, a, b)
        }
    };
    if raw {
        return g.raw(node);
    }
    match node {
        Node::Const(c) => g.constant(c),
        Node::Neg(a) => g.neg(a),
        Node::Powi(a, n) => g.powi(a, n),
        Node::Call(f, a) => g.call(f, a),
        Node::Bin(op, a, b) => g.bin(op, a, b),
        Node::Sym(_) => unreachable!(),
    }
}

struct Point {
    /// Largest |value| or |derivative| met.
    scale: f64,
}

impl Point {
    /// `t` in dual numbers, or `None` near a singular point (module docs).
    fn dual(&mut self, t: &T, x: &[Dual64; 3]) -> Option<Dual64> {
        let v = match t {
            T::Var(i) => x[*i],
            T::Const(c) => Dual64::from(*c),
            T::Neg(a) => -self.dual(a, x)?,
            T::Powi(a, n) => {
                let a = self.dual(a, x)?;
                if *n < 0 && a.re.abs() < 1e-2 {
                    return None;
                }
                a.powi(*n)
            }
            T::Call(f, a) => {
                let a = self.dual(a, x)?;
                let r = a.re;
                let ok = match f {
                    Func::Sqrt | Func::Ln => r > 1e-2,
                    Func::Asin | Func::Acos => r.abs() < 0.95,
                    Func::Tan => r.cos().abs() > 0.05 && r.abs() < 50.0,
                    Func::Exp | Func::Sinh | Func::Cosh | Func::Tanh => r.abs() < 20.0,
                    // rounding in a large argument is amplified by its size
                    Func::Sin | Func::Cos => r.abs() < 50.0,
                    Func::Abs | Func::Sign => r.abs() > 1e-6,
                    _ => true,
                };
                if !ok {
                    return None;
                }
                match f {
                    Func::Sqrt => a.sqrt(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.ln(),
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Asin => a.asin(),
                    Func::Acos => a.acos(),
                    Func::Atan => a.atan(),
                    Func::Sinh => a.sinh(),
                    Func::Cosh => a.cosh(),
                    Func::Tanh => a.tanh(),
                    Func::Abs => {
                        if r > 0.0 {
                            a
                        } else {
                            -a
                        }
                    }
                    Func::Sign => Dual64::from(r.signum()),
                }
            }
            T::Bin(op, a, b) => {
                let (a, b) = (self.dual(a, x)?, self.dual(b, x)?);
                let ok = match op {
                    Op2::Div => b.re.abs() > 1e-2,
                    Op2::Powf => a.re > 1e-2 && (b.re * a.re.ln()).abs() < 20.0,
                    // num-dual differentiates atan2 through atan(y/x), singular at x = 0;
                    // y = +-0 with x < 0 is atan2's branch cut, where the sign of a zero decides.
                    Op2::Atan2 => b.re.abs() > 1e-2 && (a.re.abs() > 1e-6 || b.re > 0.0),
                    Op2::Min | Op2::Max => (a.re - b.re).abs() > 1e-6,
                    _ => true,
                };
                if !ok {
                    return None;
                }
                match op {
                    Op2::Add => a + b,
                    Op2::Sub => a - b,
                    Op2::Mul => a * b,
                    Op2::Div => a / b,
                    Op2::Powf => a.powd(b),
                    Op2::Atan2 => a.atan2(b),
                    Op2::Min => {
                        if b.re < a.re {
                            b
                        } else {
                            a
                        }
                    }
                    Op2::Max => {
                        if b.re > a.re {
                            b
                        } else {
                            a
                        }
                    }
                }
            }
        };
        let m = v.re.abs().max(v.eps.abs());
        if !(v.re.is_finite() && v.eps.is_finite()) || m > 1e8 {
            return None;
        }
        self.scale = self.scale.max(m);
        Some(v)
    }
}

/// The tree in `f64`, operation by operation (what the unsimplified graph must give).
fn direct(t: &T, p: &[f64; 3]) -> f64 {
    match t {
        T::Var(i) => p[*i],
        T::Const(c) => *c,
        T::Neg(a) => -direct(a, p),
        T::Powi(a, n) => direct(a, p).powi(*n),
        T::Call(f, a) => f.apply(direct(a, p)),
        T::Bin(op, a, b) => op.apply(direct(a, p), direct(b, p)),
    }
}

/// The tree at `p` with `d/dx_j` seeded, and the scale of the computation.
fn reference(t: &T, p: &[f64; 3], j: usize) -> Option<(Dual64, f64)> {
    let x = std::array::from_fn(|i| {
        let d = Dual64::from(p[i]);
        if i == j {
            d.derivative()
        } else {
            d
        }
    });
    let mut pt = Point { scale: 1.0 };
    let v = pt.dual(t, &x)?;
    Some((v, pt.scale))
}

fn graph() -> (Graph, [ExprId; 3], [Sym; 3]) {
    let mut g = Graph::new();
    let x = [0, 1, 2].map(|i| g.symbol(&format!("x{i}"), SymKind::State));
    let s = x.map(|e| g.sym_of(e).unwrap());
    (g, x, s)
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 1000,
        max_global_rejects: 1_000_000,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn derivative_equals_num_dual(t in tree(), p in point()) {
        let refs: Vec<_> = (0..3).filter_map(|j| reference(&t, &p, j)).collect();
        prop_assume!(refs.len() == 3);
        let (mut g, x, s) = graph();
        let simplified = build(&mut g, &t, &x, false);
        let raw = build(&mut g, &t, &x, true);
        let env = |q: Sym| p[q.index()];
        for (j, (want, scale)) in refs.into_iter().enumerate() {
            for e in [simplified, raw] {
                let d = g.derivative(e, s[j]);
                let got = g.eval(d, &env);
                prop_assert!(close(got, want.eps, scale),
                    "d/dx{j} of {t:?} at {p:?}: {got} vs num-dual {}", want.eps);
            }
        }
    }

    #[test]
    fn simplification_preserves_values(t in tree(), p in point()) {
        let r = reference(&t, &p, 0);
        prop_assume!(r.is_some());
        let (want, scale) = r.unwrap();
        let (mut g, x, _) = graph();
        let raw = build(&mut g, &t, &x, true);
        let env = |q: Sym| p[q.index()];
        // the unsimplified graph is the tree itself (up to the sign of a zero constant)
        let (r, d) = (g.eval(raw, &env), direct(&t, &p));
        prop_assert!(r == d || (r.is_nan() && d.is_nan()), "{r} vs {d}");
        let simplified = build(&mut g, &t, &x, false);
        let resimplified = g.simplify(raw);
        prop_assert_eq!(simplified, resimplified);
        let got = g.eval(simplified, &env);
        prop_assert!(close(got, want.re, scale), "{t:?} at {p:?}: {got} vs {}", want.re);
    }

    #[test]
    fn substitution_equals_evaluation_at_the_substituted_point(
        t in tree(), p in point(), c in -1.0..1.0f64
    ) {
        // x0 := x1 * x2 + c
        let q = [p[1] * p[2] + c, p[1], p[2]];
        let r = reference(&t, &q, 0);
        prop_assume!(r.is_some());
        let (want, scale) = r.unwrap();
        let (mut g, x, s) = graph();
        let e = build(&mut g, &t, &x, false);
        let cc = g.constant(c);
        let prod = g.mul(x[1], x[2]);
        let repl = g.add(prod, cc);
        let sub = g.substitute(e, &[(s[0], repl)]);
        prop_assert!(!g.depends_on(sub, s[0]));
        let got = g.eval(sub, &|v: Sym| p[v.index()]);
        prop_assert!(close(got, want.re, scale), "{t:?}: {got} vs {}", want.re);
    }

    #[test]
    fn program_evaluates_exactly_like_the_interpreter(t in tree(), p in point()) {
        let (mut g, x, s) = graph();
        let e = build(&mut g, &t, &x, false);
        let mut outs = vec![e];
        outs.extend(g.gradient(e, &s));
        let raw = build(&mut g, &t, &x, true);
        outs.push(raw);
        let env = |q: Sym| p[q.index()];
        let direct = g.eval_all(&outs, &env);
        let prog = Program::new(&g, &outs);
        let scheduled = prog.eval(&env);
        for (a, b) in direct.iter().zip(&scheduled) {
            prop_assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
        }
        prop_assert!(prog.len_ops() <= g.dag_size(&outs));
    }
}
