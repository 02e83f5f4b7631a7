//! The momenta: `(lam, lam_t) = J^T (lam', p_s)` with `J = dF/d(x, t)`, the
//! coefficient `B = dK/dp_s` of the extended Hamiltonian `K = H + lam_t`, and
//! the checks that make `H' = (K at p_s = 0) / B` exact: `B` and the control
//! laws do not depend on `p_s` once written in the new variables.

use super::super::error::ModelError;
use super::super::spec::Transformation;
use super::err;
use super::sides::Sides;
use super::source::Source;
use crate::{ExprId, Sym};

pub(super) struct Momenta {
    /// `dG/d(x', s)`, rows `[x.., t]`, in the new variables.
    pub jg: Vec<Vec<ExprId>>,
    /// The new symbols `[x'.., s]` to `F`, and the old `[x.., t]` to `G`.
    pub to_old: Vec<(Sym, ExprId)>,
    pub to_new: Vec<(Sym, ExprId)>,
    /// Per old momentum `[lam.., lam_t]`: its part without `p_s` and the
    /// coefficient of `p_s` (old coordinates, new momenta).
    pub lam0: Vec<ExprId>,
    pub coef: Vec<ExprId>,
    /// `B = dK/dp_s`, controls held fixed, fixed parameters substituted.
    pub b: ExprId,
    /// Every old variable in the new ones, `p_s` kept.
    pub with_ps: Vec<(Sym, ExprId)>,
}

pub(super) fn derive(
    src: &mut Source,
    sd: &Sides,
    t: &Transformation,
) -> Result<Momenta, Vec<ModelError>> {
    let n = src.names.len();
    let g = &mut src.g;
    let mut x_ext = src.x.clone();
    x_ext.push(src.t);
    let mut y_ext = sd.x.clone();
    y_ext.push(sd.s);
    let jf = g.jacobian(&sd.f_of, &x_ext);
    let jg = g.jacobian(&sd.g_of, &y_ext);
    let to_old: Vec<(Sym, ExprId)> = y_ext.iter().copied().zip(sd.f_of.iter().copied()).collect();
    let to_new: Vec<(Sym, ExprId)> = x_ext.iter().copied().zip(sd.g_of.iter().copied()).collect();

    // Lambda_i = sum_j jf[j][i] lam'_j + jf[s][i] p_s.
    let mut lam0 = Vec::new();
    let mut coef = Vec::new();
    for i in 0..=n {
        let mut acc = g.constant(0.0);
        for (row, &l) in jf.iter().zip(&sd.lam) {
            let lj = g.sym_expr(l);
            let term = g.mul(row[i], lj);
            acc = g.add(acc, term);
        }
        lam0.push(acc);
        coef.push(jf[n][i]);
    }
    let mut b = coef[n];
    for (&l, &c) in src.lam.iter().zip(&coef) {
        let dh = g.derivative(src.h_open, l);
        let term = g.mul(dh, c);
        b = g.add(b, term);
    }
    let b = g.substitute(b, &src.fixed_sub);
    let mut with_ps = to_new.clone();
    for i in 0..n {
        let ps = g.sym_expr(sd.p_s);
        let t2 = g.mul(coef[i], ps);
        let li = g.add(lam0[i], t2);
        let li = g.substitute(li, &to_new);
        with_ps.push((src.lam[i], li));
    }
    with_ps.extend(src.fixed_sub.iter().copied());

    let (old_t, s) = (&src.independent, &sd.s_name.text);
    let b_new = g.substitute(b, &with_ps);
    let db = g.derivative(b_new, sd.p_s);
    if g.as_const(db) != Some(0.0) {
        return Err(err(t.keyword, format!(
            "not supported: the extended Hamiltonian H + lam_{old_t} of `{}` is not affine in p_{s} (the momentum of the new independent variable): dK/dp_{s} = d{s}/d{old_t} depends on p_{s}, so the new Hamiltonian cannot be solved for in closed form",
            src.spec.name)));
    }
    if g.as_const(b_new) == Some(0.0) {
        return Err(err(sd.s_def.loc(), format!("d{s}/d{old_t} is zero along the flow of `{}`: `{s}` cannot be the independent variable", src.spec.name)));
    }
    for (u, law) in &src.control_map {
        let lw = g.substitute(*law, &with_ps);
        let dl = g.derivative(lw, sd.p_s);
        if g.as_const(dl) != Some(0.0) {
            return Err(err(t.keyword, format!(
                "not supported: the control law of `{}` depends on p_{s} (the momentum of the new independent variable) once written in the new variables",
                g.sym_name(*u))));
        }
    }
    // A new costate may keep an old costate's name only when the costate map
    // makes them equal (the coordinate is left alone and no other new
    // coordinate depends on it): in the new model the name means both.
    for (j, (_, co)) in sd.states.iter().enumerate() {
        if let Some(i) = src.costates.iter().position(|c| *c == co.text) {
            let same = lam0[i] == g.sym_expr(sd.lam[j]) && g.as_const(coef[i]) == Some(0.0);
            if !same {
                return Err(err(co.loc, format!("`{}` is a costate of `{}` with another value in the new variables (the costate map mixes it with the others): give the new costate another name", co.text, src.spec.name)));
            }
        }
    }
    Ok(Momenta {
        jg,
        to_old,
        to_new,
        lam0,
        coef,
        b,
        with_ps,
    })
}
