//! The maps of points, as graph expressions: forward `[s, x', lam']` in the
//! old variables (the old independent variable's momentum `lam_t = -H`, (1.8)
//! in de Veubeke), backward `[t, x, lam]` in the new ones (`p_s = -H'`), and
//! the declared requirements of each side.

use super::super::error::ModelError;
use super::super::lower::Value;
use super::super::namespace::{lower_expr, Namespace};
use super::super::spec::{Requirement, Shape, Transformation};
use super::momenta::Momenta;
use super::scope::Side;
use super::sides::Sides;
use super::source::Source;
use super::Required;
use crate::{ExprId, Graph, Sym};

pub(super) struct Points {
    pub forward: Vec<ExprId>,
    pub backward: Vec<ExprId>,
    pub forward_requires: Vec<Required>,
    pub backward_requires: Vec<Required>,
}

pub(super) fn derive(
    src: &mut Source,
    sd: &Sides,
    m: &Momenta,
    t: &Transformation,
) -> Result<Points, Vec<ModelError>> {
    let n = src.names.len();
    let fixed_sub = src.fixed_sub.clone();
    let g = &mut src.g;
    // Forward: lam'_j = sum_i dG_i/dY_j Lambda_i at Y = F(X), Lambda_t = -H.
    let h = g.substitute(src.h_closed, &fixed_sub);
    let lam_t = g.neg(h);
    let mut forward = vec![sd.f_of[n]];
    forward.extend_from_slice(&sd.f_of[..n]);
    for j in 0..n {
        let mut acc = g.constant(0.0);
        for (i, row) in m.jg.iter().enumerate() {
            let li = if i < n { g.sym_expr(src.lam[i]) } else { lam_t };
            let entry = g.substitute(row[j], &m.to_old);
            let term = g.mul(entry, li);
            acc = g.add(acc, term);
        }
        forward.push(acc);
    }
    let forward = g.substitute_all(&forward, &fixed_sub);

    // Backward: p_s = -H' at the point, the laws in the new variables.
    let mut no_ps: Vec<(Sym, ExprId)> = m.to_new.clone();
    for i in 0..n {
        let li = g.substitute(m.lam0[i], &m.to_new);
        no_ps.push((src.lam[i], li));
    }
    no_ps.extend(fixed_sub.iter().copied());
    let a_old = g.add(src.h_closed, m.lam0[n]);
    let b_closed = g.substitute(m.b, &src.control_map);
    let a_new = g.substitute(a_old, &no_ps);
    let b_new = g.substitute(b_closed, &no_ps);
    let h_prime = g.div(a_new, b_new);
    let ps_value = g.neg(h_prime);
    let mut backward = vec![sd.g_of[n]];
    backward.extend_from_slice(&sd.g_of[..n]);
    for i in 0..n {
        let ps = g.sym_expr(sd.p_s);
        let t2 = g.mul(m.coef[i], ps);
        let li = g.add(m.lam0[i], t2);
        let li = g.substitute(li, &m.with_ps);
        let li = g.substitute(li, &[(sd.p_s, ps_value)]);
        backward.push(li);
    }
    let backward = g.substitute_all(&backward, &fixed_sub);

    let owner = format!("the old variables of `{}`", src.spec.name);
    let forward_requires = requirements(g, &sd.fwd, &t.forward.requires, &owner, &fixed_sub)?;
    let backward_requires = requirements(
        g,
        &sd.inv,
        &sd.inverse.requires,
        "the new variables",
        &fixed_sub,
    )?;
    Ok(Points {
        forward,
        backward,
        forward_requires,
        backward_requires,
    })
}

/// Checks and lowers a side's requirements over its variables and definitions.
fn requirements(
    g: &mut Graph,
    side: &Side,
    reqs: &[Requirement],
    owner: &str,
    fixed_sub: &[(Sym, ExprId)],
) -> Result<Vec<Required>, Vec<ModelError>> {
    let mut env = side.env.clone();
    for (k, v) in &side.defined {
        env.entry(k.clone()).or_insert(Value::Scalar(*v));
    }
    let mut ns = Namespace::new(owner);
    for k in env.keys() {
        ns.declare(k, Shape::Scalar);
    }
    let mut errors = Vec::new();
    for r in reqs {
        for e in [&r.lhs, &r.rhs] {
            if let Err(es) = ns.check(e) {
                errors.extend(es);
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(reqs
        .iter()
        .map(|r| {
            let (Value::Scalar(a), Value::Scalar(b)) =
                (lower_expr(g, &env, &r.lhs), lower_expr(g, &env, &r.rhs))
            else {
                unreachable!("checked scalars")
            };
            Required {
                lhs: g.substitute(a, fixed_sub),
                rhs: g.substitute(b, fixed_sub),
                greater: r.greater,
                text: r.text(),
                lhs_text: r.lhs.to_string(),
                rhs_text: r.rhs.to_string(),
            }
        })
        .collect())
}
