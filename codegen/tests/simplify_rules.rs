//! One test per simplification rule of `costate_codegen::simplify`: the rule
//! fires (the simplified node is the expected one) and keeps values: wherever
//! the unsimplified expression is finite, both agree (to rounding), on a grid
//! that includes the points where the rule's domain note matters (0, negative).

use costate_codegen::{ExprId, Func, Graph, Node, Op2, Sym, SymKind};

struct R {
    g: Graph,
    x: ExprId,
    y: ExprId,
}

impl R {
    fn new() -> R {
        let mut g = Graph::new();
        let x = g.symbol("x", SymKind::State);
        let y = g.symbol("y", SymKind::State);
        R { g, x, y }
    }
    fn c(&mut self, v: f64) -> ExprId {
        self.g.constant(v)
    }
    fn bin(&mut self, op: Op2, a: ExprId, b: ExprId) -> ExprId {
        self.g.raw(Node::Bin(op, a, b))
    }
    fn neg(&mut self, a: ExprId) -> ExprId {
        self.g.raw(Node::Neg(a))
    }
    fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        self.g.raw(Node::Powi(a, n))
    }
    fn call(&mut self, f: Func, a: ExprId) -> ExprId {
        self.g.raw(Node::Call(f, a))
    }
}

const GRID: [f64; 7] = [-2.5, -1.0, -0.3, 0.0, 0.7, 1.0, 2.0];

/// `build` returns (unsimplified expression, expected simplified node).
fn rule(name: &str, build: impl Fn(&mut R) -> (ExprId, ExprId)) {
    let mut r = R::new();
    let (lhs, expected) = build(&mut r);
    let got = r.g.simplify(lhs);
    assert_eq!(
        r.g.simplify(got),
        got,
        "rule {name}: the result is not a fixed point"
    );
    assert_eq!(
        got,
        expected,
        "rule {name}: got {:?}, want {:?}",
        r.g.node(got),
        r.g.node(expected)
    );
    let mut checked = 0;
    for x in GRID {
        for y in GRID {
            let env = |s: Sym| if s.index() == 0 { x } else { y };
            let (a, b) = (r.g.eval(lhs, &env), r.g.eval(got, &env));
            if a.is_finite() {
                checked += 1;
                assert!(
                    (a - b).abs() <= 1e-14 * a.abs().max(1.0),
                    "rule {name} at x = {x}, y = {y}: {a} became {b}"
                );
            }
        }
    }
    assert!(checked > 0, "rule {name} never defined on the grid");
}

#[test]
fn constants_fold() {
    rule("2 + 3", |r| {
        let (a, b) = (r.c(2.0), r.c(3.0));
        (r.bin(Op2::Add, a, b), r.c(5.0))
    });
    rule("2^-2", |r| {
        let a = r.c(2.0);
        (r.powi(a, -2), r.c(0.25))
    });
    rule("atan2(1, -1)", |r| {
        let (a, b) = (r.c(1.0), r.c(-1.0));
        let want = r.c(1.0f64.atan2(-1.0));
        (r.bin(Op2::Atan2, a, b), want)
    });
    rule("sin(0.5)", |r| {
        let a = r.c(0.5);
        let want = r.c(0.5f64.sin());
        (r.call(Func::Sin, a), want)
    });
    rule("-(3)", |r| {
        let a = r.c(3.0);
        (r.neg(a), r.c(-3.0))
    });
}

#[test]
fn zero_is_neutral_for_sums() {
    rule("0 + x", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Add, z, r.x), r.x)
    });
    rule("x + 0", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Add, r.x, z), r.x)
    });
    rule("x - 0", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Sub, r.x, z), r.x)
    });
    rule("0 - x", |r| {
        let z = r.c(0.0);
        let want = r.neg(r.x);
        (r.bin(Op2::Sub, z, r.x), want)
    });
}

#[test]
fn x_plus_x_is_two_x_and_x_minus_x_is_zero() {
    rule("x + x", |r| {
        let two = r.c(2.0);
        let want = r.bin(Op2::Mul, two, r.x);
        (r.bin(Op2::Add, r.x, r.x), want)
    });
    rule("x - x", |r| (r.bin(Op2::Sub, r.x, r.x), r.c(0.0)));
}

#[test]
fn negations_move_into_sums() {
    rule("x + (-y)", |r| {
        let n = r.neg(r.y);
        let want = r.bin(Op2::Sub, r.x, r.y);
        (r.bin(Op2::Add, r.x, n), want)
    });
    rule("(-x) + y", |r| {
        let n = r.neg(r.x);
        let want = r.bin(Op2::Sub, r.y, r.x);
        (r.bin(Op2::Add, n, r.y), want)
    });
    rule("x - (-y)", |r| {
        let n = r.neg(r.y);
        let want = r.bin(Op2::Add, r.x, r.y);
        (r.bin(Op2::Sub, r.x, n), want)
    });
    rule("(-x) - y", |r| {
        let n = r.neg(r.x);
        let s = r.bin(Op2::Add, r.x, r.y);
        let want = r.neg(s);
        (r.bin(Op2::Sub, n, r.y), want)
    });
}

#[test]
fn negation_rules() {
    rule("-(-x)", |r| {
        let n = r.neg(r.x);
        (r.neg(n), r.x)
    });
    rule("-(x - y)", |r| {
        let d = r.bin(Op2::Sub, r.x, r.y);
        let want = r.bin(Op2::Sub, r.y, r.x);
        (r.neg(d), want)
    });
    rule("-(3 x)", |r| {
        let c = r.c(3.0);
        let m = r.bin(Op2::Mul, c, r.x);
        let mc = r.c(-3.0);
        let want = r.bin(Op2::Mul, mc, r.x);
        (r.neg(m), want)
    });
    rule("-(3 / x)", |r| {
        let c = r.c(3.0);
        let m = r.bin(Op2::Div, c, r.x);
        let mc = r.c(-3.0);
        let want = r.bin(Op2::Div, mc, r.x);
        (r.neg(m), want)
    });
}

#[test]
fn zero_absorbs_and_one_is_neutral_for_products() {
    rule("0 x", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Mul, z, r.x), z)
    });
    rule("x 0", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Mul, r.x, z), z)
    });
    rule("1 x", |r| {
        let o = r.c(1.0);
        (r.bin(Op2::Mul, o, r.x), r.x)
    });
    rule("x (-1)", |r| {
        let m = r.c(-1.0);
        let want = r.neg(r.x);
        (r.bin(Op2::Mul, r.x, m), want)
    });
    rule("x / 1", |r| {
        let o = r.c(1.0);
        (r.bin(Op2::Div, r.x, o), r.x)
    });
    rule("x / (-1)", |r| {
        let m = r.c(-1.0);
        let want = r.neg(r.x);
        (r.bin(Op2::Div, r.x, m), want)
    });
    rule("0 / x", |r| {
        let z = r.c(0.0);
        (r.bin(Op2::Div, z, r.x), z)
    });
}

#[test]
fn negations_move_out_of_products() {
    rule("(-x) y", |r| {
        let n = r.neg(r.x);
        let m = r.bin(Op2::Mul, r.x, r.y);
        let want = r.neg(m);
        (r.bin(Op2::Mul, n, r.y), want)
    });
    rule("x (-y)", |r| {
        let n = r.neg(r.y);
        let m = r.bin(Op2::Mul, r.x, r.y);
        let want = r.neg(m);
        (r.bin(Op2::Mul, r.x, n), want)
    });
    rule("(-x) / y", |r| {
        let n = r.neg(r.x);
        let m = r.bin(Op2::Div, r.x, r.y);
        let want = r.neg(m);
        (r.bin(Op2::Div, n, r.y), want)
    });
    rule("x / (-y)", |r| {
        let n = r.neg(r.y);
        let m = r.bin(Op2::Div, r.x, r.y);
        let want = r.neg(m);
        (r.bin(Op2::Div, r.x, n), want)
    });
}

#[test]
fn constant_factors_combine() {
    rule("2 (3 x)", |r| {
        let (a, b) = (r.c(2.0), r.c(3.0));
        let m = r.bin(Op2::Mul, b, r.x);
        let six = r.c(6.0);
        let want = r.bin(Op2::Mul, six, r.x);
        (r.bin(Op2::Mul, a, m), want)
    });
}

#[test]
fn powers_of_one_base_merge() {
    rule("x x", |r| {
        let want = r.powi(r.x, 2);
        (r.bin(Op2::Mul, r.x, r.x), want)
    });
    rule("x x^3", |r| {
        let p = r.powi(r.x, 3);
        let want = r.powi(r.x, 4);
        (r.bin(Op2::Mul, r.x, p), want)
    });
    rule("x^2 x^-1 (extends the domain at 0)", |r| {
        let (a, b) = (r.powi(r.x, 2), r.powi(r.x, -1));
        (r.bin(Op2::Mul, a, b), r.x)
    });
    rule("x^3 / x", |r| {
        let p = r.powi(r.x, 3);
        let want = r.powi(r.x, 2);
        (r.bin(Op2::Div, p, r.x), want)
    });
    rule("x / x (extends the domain at 0)", |r| {
        (r.bin(Op2::Div, r.x, r.x), r.c(1.0))
    });
    rule("x / x^3 = 1 / x^2", |r| {
        let p = r.powi(r.x, 3);
        let (one, x2) = (r.c(1.0), r.powi(r.x, 2));
        let want = r.bin(Op2::Div, one, x2);
        (r.bin(Op2::Div, r.x, p), want)
    });
}

#[test]
fn integer_power_rules() {
    rule("x^0", |r| (r.powi(r.x, 0), r.c(1.0)));
    rule("x^1", |r| (r.powi(r.x, 1), r.x));
    rule("(x^2)^3", |r| {
        let p = r.powi(r.x, 2);
        let want = r.powi(r.x, 6);
        (r.powi(p, 3), want)
    });
    rule("(x^-1)^-1", |r| {
        let p = r.powi(r.x, -1);
        (r.powi(p, -1), r.x)
    });
    rule("(-x)^2", |r| {
        let n = r.neg(r.x);
        let want = r.powi(r.x, 2);
        (r.powi(n, 2), want)
    });
    rule("(-x)^3", |r| {
        let n = r.neg(r.x);
        let p = r.powi(r.x, 3);
        let want = r.neg(p);
        (r.powi(n, 3), want)
    });
    rule("sqrt(x)^2 (extends the domain to x < 0)", |r| {
        let s = r.call(Func::Sqrt, r.x);
        (r.powi(s, 2), r.x)
    });
    rule("sqrt(x)^4", |r| {
        let s = r.call(Func::Sqrt, r.x);
        let want = r.powi(r.x, 2);
        (r.powi(s, 4), want)
    });
    rule("x / sqrt(x) = sqrt(x) (extends the domain to x = 0)", |r| {
        let s = r.call(Func::Sqrt, r.x);
        (r.bin(Op2::Div, r.x, s), s)
    });
    rule("x^2 / sqrt(x) = sqrt(x)^3", |r| {
        let s = r.call(Func::Sqrt, r.x);
        let x2 = r.powi(r.x, 2);
        let want = r.powi(s, 3);
        (r.bin(Op2::Div, x2, s), want)
    });
    rule("sqrt(x) / x^2 = 1 / sqrt(x)^3", |r| {
        let s = r.call(Func::Sqrt, r.x);
        let x2 = r.powi(r.x, 2);
        let (one, s3) = (r.c(1.0), r.powi(s, 3));
        let want = r.bin(Op2::Div, one, s3);
        (r.bin(Op2::Div, s, x2), want)
    });
    rule(
        "sqrt(x)^2 sqrt(x)^-1 = sqrt(x) (the powers are summed first)",
        |r| {
            let s = r.call(Func::Sqrt, r.x);
            let s2 = r.powi(s, 2);
            let one = r.c(1.0);
            let inv = r.bin(Op2::Div, one, s);
            (r.bin(Op2::Mul, s2, inv), s)
        },
    );
    // The derivative of `y r^3` with `r = sqrt(x)` in its two spellings.
    rule("2 y sqrt(x)^3 + 3 y x^2 / sqrt(x) = 5 y sqrt(x)^3", |r| {
        let s = r.call(Func::Sqrt, r.x);
        let s3 = r.powi(s, 3);
        let (two, three, five) = (r.c(2.0), r.c(3.0), r.c(5.0));
        let ys3 = r.bin(Op2::Mul, r.y, s3);
        let a = r.bin(Op2::Mul, two, ys3);
        let x2 = r.powi(r.x, 2);
        let q = r.bin(Op2::Div, x2, s);
        let yq = r.bin(Op2::Mul, r.y, q);
        let b = r.bin(Op2::Mul, three, yq);
        let five_y = r.bin(Op2::Mul, five, r.y);
        let want = r.bin(Op2::Mul, five_y, s3);
        (r.bin(Op2::Add, a, b), want)
    });
    rule("|x|^2", |r| {
        let a = r.call(Func::Abs, r.x);
        let want = r.powi(r.x, 2);
        (r.powi(a, 2), want)
    });
}

#[test]
fn real_powers_with_special_exponents() {
    rule("x^3.0", |r| {
        let c = r.c(3.0);
        let want = r.powi(r.x, 3);
        (r.bin(Op2::Powf, r.x, c), want)
    });
    rule("x^-2.0 = 1 / x^2", |r| {
        let c = r.c(-2.0);
        let (one, x2) = (r.c(1.0), r.powi(r.x, 2));
        let want = r.bin(Op2::Div, one, x2);
        (r.bin(Op2::Powf, r.x, c), want)
    });
    rule("x^0.5", |r| {
        let c = r.c(0.5);
        let want = r.call(Func::Sqrt, r.x);
        (r.bin(Op2::Powf, r.x, c), want)
    });
}

#[test]
fn square_roots_of_even_powers_keep_the_sign() {
    rule("sqrt(x^2) = |x|", |r| {
        let p = r.powi(r.x, 2);
        let want = r.call(Func::Abs, r.x);
        (r.call(Func::Sqrt, p), want)
    });
    rule("sqrt(x^4) = x^2", |r| {
        let p = r.powi(r.x, 4);
        let want = r.powi(r.x, 2);
        (r.call(Func::Sqrt, p), want)
    });
    rule("sqrt(x^6) = |x^3|", |r| {
        let p = r.powi(r.x, 6);
        let c = r.powi(r.x, 3);
        let want = r.call(Func::Abs, c);
        (r.call(Func::Sqrt, p), want)
    });
}

#[test]
fn absolute_value_rules() {
    rule("|-x|", |r| {
        let n = r.neg(r.x);
        let want = r.call(Func::Abs, r.x);
        (r.call(Func::Abs, n), want)
    });
    for f in [Func::Abs, Func::Sqrt, Func::Exp, Func::Cosh] {
        rule(&format!("|{}(x)|", f.name()), |r| {
            let inner = r.call(f, r.x);
            (r.call(Func::Abs, inner), inner)
        });
    }
    rule("|x^2|", |r| {
        let p = r.powi(r.x, 2);
        (r.call(Func::Abs, p), p)
    });
    rule("sign(sign x)", |r| {
        let s = r.call(Func::Sign, r.x);
        (r.call(Func::Sign, s), s)
    });
}

#[test]
fn odd_and_even_functions_of_a_negation() {
    for f in [
        Func::Sin,
        Func::Tan,
        Func::Asin,
        Func::Atan,
        Func::Sinh,
        Func::Tanh,
    ] {
        rule(&format!("{}(-x) = -{}(x)", f.name(), f.name()), |r| {
            let n = r.neg(r.x);
            let fx = r.call(f, r.x);
            let want = r.neg(fx);
            (r.call(f, n), want)
        });
    }
    for f in [Func::Cos, Func::Cosh] {
        rule(&format!("{}(-x) = {}(x)", f.name(), f.name()), |r| {
            let n = r.neg(r.x);
            let want = r.call(f, r.x);
            (r.call(f, n), want)
        });
    }
}

#[test]
fn min_and_max_of_equal_operands() {
    rule("min(x, x)", |r| (r.bin(Op2::Min, r.x, r.x), r.x));
    rule("max(x, x)", |r| (r.bin(Op2::Max, r.x, r.x), r.x));
}

#[test]
fn commutative_operands_are_ordered_constant_first() {
    let mut r = R::new();
    let two = r.c(2.0);
    for op in [Op2::Add, Op2::Mul, Op2::Min, Op2::Max] {
        let (a, b) = (r.g.bin(op, r.x, r.y), r.g.bin(op, r.y, r.x));
        assert_eq!(a, b, "{op:?} is one node either way");
        let c = r.g.bin(op, r.x, two);
        assert!(
            matches!(r.g.node(c), Node::Bin(_, k, _) if k == two),
            "{op:?}: constant first"
        );
    }
    for op in [Op2::Sub, Op2::Div, Op2::Powf, Op2::Atan2] {
        assert_ne!(
            r.g.bin(op, r.x, r.y),
            r.g.bin(op, r.y, r.x),
            "{op:?} does not commute"
        );
    }
}

#[test]
fn hash_consing_shares_identical_expressions() {
    let mut r = R::new();
    let a = r.g.sin(r.x);
    let b = r.g.sin(r.x);
    assert_eq!(a, b);
    let n = r.g.len();
    let s1 = r.g.add(a, r.y);
    let s2 = r.g.add(b, r.y);
    assert_eq!(s1, s2);
    assert_eq!(r.g.len(), n + 1);
    // -0.0 and 0.0 are one constant; so are all NaNs
    assert_eq!(r.g.constant(-0.0), r.g.constant(0.0));
    assert_eq!(r.g.constant(f64::NAN), r.g.constant(-f64::NAN));
}

/// Products and quotients: one coefficient, merged bases, `c * num / den`.
#[test]
fn products_merge_equal_bases_across_quotients() {
    rule("x / y / y = x / y^2", |r| {
        let q = r.bin(Op2::Div, r.x, r.y);
        let y2 = r.powi(r.y, 2);
        (r.bin(Op2::Div, q, r.y), r.bin(Op2::Div, r.x, y2))
    });
    rule("(2 y) / y^2 = 2 / y (extends at y = 0)", |r| {
        let two = r.c(2.0);
        let t = r.bin(Op2::Mul, two, r.y);
        let y2 = r.powi(r.y, 2);
        (r.bin(Op2::Div, t, y2), r.bin(Op2::Div, two, r.y))
    });
    rule("(x / y^2) (2 y) / y^2 = 2 x / y^3", |r| {
        let (two, y2) = (r.c(2.0), r.powi(r.y, 2));
        let a = r.bin(Op2::Div, r.x, y2);
        let b = r.bin(Op2::Mul, two, r.y);
        let ab = r.bin(Op2::Mul, a, b);
        let num = r.bin(Op2::Mul, two, r.x);
        let y3 = r.powi(r.y, 3);
        (r.bin(Op2::Div, ab, y2), r.bin(Op2::Div, num, y3))
    });
    rule("(-1) (x (y z)) = -(x (y z)) without flattening", |r| {
        let z = r.g.symbol("z", SymKind::State);
        let m1 = r.c(-1.0);
        let yz = r.bin(Op2::Mul, r.y, z);
        let p = r.bin(Op2::Mul, yz, r.x);
        let want = r.neg(p);
        (r.bin(Op2::Mul, m1, p), want)
    });
    rule("x x^-1 = 1 (extends at x = 0)", |r| {
        let p = r.powi(r.x, -1);
        (r.bin(Op2::Mul, r.x, p), r.c(1.0))
    });
    rule("x^-2 = 1 / x^2", |r| {
        let (one, x2) = (r.c(1.0), r.powi(r.x, 2));
        let want = r.bin(Op2::Div, one, x2);
        (r.powi(r.x, -2), want)
    });
    rule("(x / 2) 4 = 2 x", |r| {
        let (two, four) = (r.c(2.0), r.c(4.0));
        let h = r.bin(Op2::Div, r.x, two);
        (r.bin(Op2::Mul, h, four), r.bin(Op2::Mul, two, r.x))
    });
    rule("(x / 4) 2 = x / 2", |r| {
        let (two, four) = (r.c(2.0), r.c(4.0));
        let h = r.bin(Op2::Div, r.x, four);
        (r.bin(Op2::Mul, h, two), r.bin(Op2::Div, r.x, two))
    });
    rule("(x y) (x / y) = x^2 (extends at y = 0)", |r| {
        let (p, q) = (r.bin(Op2::Mul, r.x, r.y), r.bin(Op2::Div, r.x, r.y));
        (r.bin(Op2::Mul, p, q), r.powi(r.x, 2))
    });
}

#[test]
fn negated_products_flip_a_difference() {
    rule("-(x (x - y)) = x (y - x)", |r| {
        let d = r.bin(Op2::Sub, r.x, r.y);
        let p = r.bin(Op2::Mul, r.x, d);
        let flipped = r.bin(Op2::Sub, r.y, r.x);
        (r.neg(p), r.bin(Op2::Mul, r.x, flipped))
    });
}

#[test]
fn sums_collect_like_terms_and_move_signs() {
    rule("2 x y + 3 x y = 5 x y", |r| {
        let (two, three, five) = (r.c(2.0), r.c(3.0), r.c(5.0));
        let xy = r.bin(Op2::Mul, r.x, r.y);
        let (a, b) = (r.bin(Op2::Mul, two, xy), r.bin(Op2::Mul, three, xy));
        let want = {
            let f = r.bin(Op2::Mul, five, r.x);
            r.bin(Op2::Mul, f, r.y)
        };
        (r.bin(Op2::Add, a, b), want)
    });
    rule("x y - 2 x y = -(x y)", |r| {
        let two = r.c(2.0);
        let xy = r.bin(Op2::Mul, r.x, r.y);
        let b = r.bin(Op2::Mul, two, xy);
        (r.bin(Op2::Sub, xy, b), r.neg(xy))
    });
    rule("x + (-2) y = x - 2 y", |r| {
        let (m2, two) = (r.c(-2.0), r.c(2.0));
        let b = r.bin(Op2::Mul, m2, r.y);
        let want = {
            let t = r.bin(Op2::Mul, two, r.y);
            r.bin(Op2::Sub, r.x, t)
        };
        (r.bin(Op2::Add, r.x, b), want)
    });
    rule("x - (-2) y = x + 2 y", |r| {
        let (m2, two) = (r.c(-2.0), r.c(2.0));
        let b = r.bin(Op2::Mul, m2, r.y);
        let want = {
            let t = r.bin(Op2::Mul, two, r.y);
            r.bin(Op2::Add, r.x, t)
        };
        (r.bin(Op2::Sub, r.x, b), want)
    });
    rule("x + (-2 y) / x^3 = x - (2 y) / x^3", |r| {
        let (m2, two) = (r.c(-2.0), r.c(2.0));
        let x3 = r.powi(r.x, 3);
        let (n, p) = (r.bin(Op2::Mul, m2, r.y), r.bin(Op2::Mul, two, r.y));
        let (b, q) = (r.bin(Op2::Div, n, x3), r.bin(Op2::Div, p, x3));
        (r.bin(Op2::Add, r.x, b), r.bin(Op2::Sub, r.x, q))
    });
    rule("-((x - y) + x y) = (y - x) - x y", |r| {
        let d = r.bin(Op2::Sub, r.x, r.y);
        let xy = r.bin(Op2::Mul, r.x, r.y);
        let s = r.bin(Op2::Add, d, xy);
        let want = {
            let f = r.bin(Op2::Sub, r.y, r.x);
            r.bin(Op2::Sub, f, xy)
        };
        (r.neg(s), want)
    });
}

#[test]
fn products_that_simplify_are_one_node_in_any_order() {
    let mut r = R::new();
    let (two, three) = (r.c(2.0), r.c(3.0));
    let (tx, ty) = (r.g.mul(two, r.x), r.g.mul(three, r.y));
    let a = r.g.mul(tx, ty);
    let six = r.g.constant(6.0);
    assert_eq!(a, r.g.mul(ty, tx), "(2 x)(3 y) and (3 y)(2 x) are one node");
    let xy = r.g.mul(r.y, r.x);
    let (b, twelve) = (r.g.mul(xy, six), r.g.constant(12.0));
    let b = r.g.mul(b, two);
    let want = {
        let tx = r.bin(Op2::Mul, twelve, r.x);
        r.bin(Op2::Mul, tx, r.y)
    };
    assert_eq!(b, want, "(6 (x y)) 2 = 12 x y");
    let want = {
        let sx = r.bin(Op2::Mul, six, r.x);
        r.bin(Op2::Mul, sx, r.y)
    };
    assert_eq!(a, want, "written 6 * x * y");
}
