//! The closed-loop system of `launch_singular_free` (NASA TN D-5117, phase 4),
//! built directly with the codegen API; shared by the benchmark and the tests
//! (`#[path]`-included) so both measure and check the same expressions.
//!
//! Variables: states `r`, `v`, costates `mu` (of `r`), `lambda` (of `v`);
//! parameters `gm` (gravitational parameter), `a` (thrust acceleration).
//! With the thrust direction `f` held fixed,
//! `H = lambda . (-gm r/|r|^3 + a f) + mu . v`, the canonical equations are
//! `r' = dH/dmu = v`, `v' = dH/dlambda`, `mu' = -dH/dr`, `lambda' = -dH/dv = -mu`;
//! then the control law `f = lambda/|lambda|` (eq. (12)) is substituted, and
//! the Jacobian of the closed loop keeps `d(a lambda/|lambda|)/d lambda` in the
//! `v'` rows (the `a delta-f` term of (B2)).

#![allow(dead_code)]

use costate_codegen::{ExprId, Graph, Sym, SymKind};

/// The graph, the 12 variables `y = (r, v, mu, lambda)`, the parameters
/// `p = (gm, a)`, the closed-loop right-hand side and its Jacobian `[row][col]`.
pub struct Launch {
    pub g: Graph,
    pub y: Vec<Sym>,
    pub p: Vec<Sym>,
    pub rhs: Vec<ExprId>,
    pub jac: Vec<Vec<ExprId>>,
}

pub fn launch_singular_free() -> Launch {
    let mut g = Graph::new();
    let r = g.vector_symbol("r", SymKind::State);
    let v = g.vector_symbol("v", SymKind::State);
    let mu = g.vector_symbol("mu", SymKind::Costate);
    let lambda = g.vector_symbol("lambda", SymKind::Costate);
    let gm = g.symbol("gm", SymKind::Param);
    let a = g.symbol("a", SymKind::Param);
    let f = g.vector_symbol("f", SymKind::Control);

    let rn = g.norm(r);
    let r3 = g.powi(rn, 3);
    let k = g.div(gm, r3);
    let nk = g.neg(k);
    let gravity = g.scale(nk, r);
    let thrust = g.scale(a, f);
    let accel = g.vadd(gravity, thrust);
    let h1 = g.dot(lambda, accel);
    let h2 = g.dot(mu, v);
    let h = g.add(h1, h2);

    let syms = |g: &Graph, v: costate_codegen::Vec3| v.0.map(|e| g.sym_of(e).unwrap());
    let (rs, vs, mus, ls, fs) = (
        syms(&g, r),
        syms(&g, v),
        syms(&g, mu),
        syms(&g, lambda),
        syms(&g, f),
    );
    let mut rhs = Vec::new();
    for s in mus.iter().chain(&ls) {
        rhs.push(g.derivative(h, *s));
    }
    for s in rs.iter().chain(&vs) {
        let d = g.derivative(h, *s);
        rhs.push(g.neg(d));
    }
    let law = g.unit(lambda);
    let map: Vec<(Sym, ExprId)> = fs.iter().copied().zip(law.0).collect();
    let rhs = g.substitute_all(&rhs, &map);
    let y: Vec<Sym> = [rs, vs, mus, ls].concat();
    let jac = g.jacobian(&rhs, &y);
    let p = vec![g.sym_of(gm).unwrap(), g.sym_of(a).unwrap()];
    Launch { g, y, p, rhs, jac }
}

/// A representative point: low Earth orbit in km and km/s, thrust along `lambda`.
pub const Y0: [f64; 12] = [
    6678.0, 120.0, -35.0, -0.2, 7.72, 0.9, 1.0e-3, -2.0e-4, 3.0e-4, 0.3, 0.95, 0.1,
];
pub const P0: [f64; 2] = [398_600.441_8, 0.02];
