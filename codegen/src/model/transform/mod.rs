//! Models declared as a canonical transformation of another model
//! (`transformation of SOURCE { ... }`).
//!
//! # The mechanism
//!
//! The source has coordinates `x` with momenta `lam` and independent variable
//! `t`; in the extended phase space `(x, t)` has momenta `(lam, lam_t)` and the
//! extended Hamiltonian `K = H + lam_t` vanishes along the flow (de Veubeke
//! (1.8), `lam_t = -H`). The declaration gives a point transformation of the
//! extended coordinates, `(x', s) = F(x, t)` (the new states and the new
//! independent variable, in the old variables), and its inverse
//! `(x, t) = G(x', s)` (the generator does not invert symbolically). Momenta
//! map by the transpose of the Jacobian `J = dF/d(x, t)`:
//!
//! ```text
//! (lam, lam_t) = J^T (lam', p_s)            (lam', p_s) = (dG/d(x', s))^T (lam, lam_t)
//! ```
//!
//! With `s` as the independent variable the new Hamiltonian is `-p_s` solved
//! from `K = 0`. `K` is affine in `p_s` whenever `H` is affine in the momenta
//! that `p_s` enters (as in de Veubeke, where `H = H0 + a xi mu (mu lam_mu / c
//! + ...)` and `s = Phi = c ln mu`): `K = A + B p_s` with `B = dK/dp_s = ds/dt`,
//! so `H' = A / B`. The generator forms `B` with the controls held fixed and
//! checks symbolically that it does not depend on `p_s`, and that no control
//! law does; otherwise the case is not supported (a compile error at the
//! `transformation` keyword).
//!
//! # What it generates
//!
//! An ordinary model ([`expand`] writes it as declarations, so the whole
//! pipeline applies): the new independent variable and states; the source's
//! parameters except the fixed ones (`param xi = 1;`), which become lets; the
//! old coordinates as lets (the inverse definitions, except those that are
//! the new variable of the same name); the old momenta at `p_s = 0` as lets
//! (`lam_ur = ...` from `J^T lam'`); the source's lets and control laws as
//! written; `hamiltonian = (H + lam_t) / B` with `H` the source's Hamiltonian
//! as written. Then the maps of points both ways with their Jacobians
//! ([`maps`]), and the audit section showing the derivation.

pub mod parse;

mod maps;
mod scope;

use std::collections::HashMap;

use proc_macro2::{Span, TokenStream};

use super::affine::Writer;
use super::derive::derive;
use super::error::{suggest, ModelError};
use super::lower::Value;
use super::namespace::Namespace;
use super::spec::{BinOp, Decl, Expr, Loc, ModelSpec, Name, Requirement, Shape, Transformation};
use super::validate::validate;
use crate::{ExprId, Graph, Sym, SymKind};

use scope::{lower_side, rename};

/// The model a transformation expands to, its maps and its audit section.
pub struct Expanded {
    pub spec: ModelSpec,
    /// The map type, its `impl`s and its generated checks.
    pub maps: TokenStream,
    /// Appended to the model's audit text.
    pub audit: String,
}

/// Whether the spec is a transformation of another model.
pub fn transformation(spec: &ModelSpec) -> Option<&Transformation> {
    spec.decls.iter().find_map(|d| match d {
        Decl::Transformation(t) => Some(&**t),
        _ => None,
    })
}

/// Prefix of the new variables' symbols in the working graph, where the old
/// and the new variables live side by side (`theta` and `new:theta`).
const NEW: &str = "new:";

fn err(loc: Loc, m: impl Into<String>) -> Vec<ModelError> {
    vec![ModelError::new(loc, m)]
}

fn here() -> Loc {
    Loc::at(Span::call_site())
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    Expr::Binary {
        op,
        lhs: Box::new(lhs),
        rhs: Box::new(rhs),
        op_loc: here(),
    }
}

/// A requirement lowered: `lhs > rhs` (or `<`), with its text.
pub(super) struct Required {
    pub lhs: ExprId,
    pub rhs: ExprId,
    pub greater: bool,
    pub text: String,
    pub lhs_text: String,
    pub rhs_text: String,
}

/// The old and the new variables as graph symbols, and the derived maps.
pub(super) struct Derivation {
    pub g: Graph,
    /// Old: independent, states, costates, parameters (source layout).
    pub old_t: Sym,
    pub old_x: Vec<Sym>,
    pub old_lam: Vec<Sym>,
    pub params: Vec<Sym>,
    /// New: independent, states, costates, and `p_s`.
    pub new_s: Sym,
    pub new_x: Vec<Sym>,
    pub new_lam: Vec<Sym>,
    /// Fixed parameters: slot in the source's `p`, value, name.
    pub fixed: Vec<(usize, f64, String)>,
    /// `[s, x', lam']` in the old variables.
    pub forward: Vec<ExprId>,
    /// `[t, x, lam]` in the new variables.
    pub backward: Vec<ExprId>,
    /// Requirements of each side.
    pub forward_requires: Vec<Required>,
    pub backward_requires: Vec<Required>,
}

/// Expands a transformation whose source has been handed over.
pub fn expand(target: &ModelSpec) -> Result<Expanded, Vec<ModelError>> {
    let t = transformation(target).expect("called on a transformation");
    let Some(source) = t.source.as_deref() else {
        return Err(err(
            t.keyword,
            "the source model was not handed over (its `_source!` macro expands this declaration); this is a bug of the generator",
        ));
    };
    check_target(target, t)?;
    if source.name != t.source_name.text {
        return Err(err(
            t.source_name.loc,
            format!(
                "the source macro handed over model `{}`, not `{}`",
                source.name, t.source_name.text
            ),
        ));
    }
    if super::affine::has_affine(source) {
        return Err(err(
            t.source_name.loc,
            format!("`{}` has a bounded control (singular arcs): a transformation of it is not supported", source.name),
        ));
    }
    let checked = validate(source).map_err(|es| {
        let mut e = ModelError::new(
            t.source_name.loc,
            format!("the source model `{}` does not check", source.name),
        );
        for x in es {
            e = e.note(x.loc, x.message);
        }
        vec![e]
    })?;
    if !checked.inputs.is_empty() {
        return Err(err(t.source_name.loc, format!("`{}` has time-dependent inputs: a transformation of it is not supported (the inputs are functions of the old independent variable)", source.name)));
    }
    if checked.states.iter().any(|s| s.shape != Shape::Scalar)
        || checked.params.iter().any(|p| p.1 != Shape::Scalar)
    {
        return Err(err(
            t.source_name.loc,
            format!(
                "`{}` has 3-vector states or parameters: a transformation maps scalar models only",
                source.name
            ),
        ));
    }
    let d = derive(&checked);
    let old_names: Vec<String> = checked.states.iter().map(|s| s.name.text.clone()).collect();
    let old_costates: Vec<String> = checked
        .states
        .iter()
        .map(|s| s.costate.text.clone())
        .collect();
    let old_t_name = checked.independent.text.clone();
    let param_names: Vec<String> = checked.params.iter().map(|p| p.0.text.clone()).collect();
    let n = old_names.len();
    let control_map = d.control_map.clone();
    let h_closed = d.hamiltonian;
    let l = d.lowered;
    let h_open = l.h;
    let mut g = l.g;
    let (old_x, old_lam) = (l.y[..n].to_vec(), l.y[n..].to_vec());
    let params = l.p.clone();
    let old_t = l.t;

    // Fixed parameters.
    let mut fixed: Vec<(usize, f64, String)> = Vec::new();
    let mut fixed_sub: Vec<(Sym, ExprId)> = Vec::new();
    let mut fixed_decls = Vec::new();
    for (name, value) in &t.fixed {
        let Some(slot) = param_names.iter().position(|p| *p == name.text) else {
            let mut m = format!("`{}` is not a parameter of `{}`", name.text, source.name);
            if let Some(s) = suggest(&name.text, param_names.iter().map(String::as_str)) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            return Err(err(name.loc, m));
        };
        Namespace::new("a fixed parameter value (a constant)").check(value)?;
        let v = super::namespace::lower_expr(&mut g, &HashMap::new(), value);
        let Value::Scalar(v) = v else {
            unreachable!("checked scalar")
        };
        let Some(c) = g.as_const(v) else {
            return Err(err(
                value.loc(),
                "a fixed parameter's value must be a constant number",
            ));
        };
        fixed.push((slot, c, name.text.clone()));
        fixed_sub.push((params[slot], v));
        fixed_decls.push(Decl::Let {
            name: name.clone(),
            value: value.clone(),
        });
    }

    // New variables.
    let Some((s_name, s_def)) = &t.independent else {
        return Err(err(t.keyword, "declare the new independent variable in the old variables: `independent phi = c*ln(mu);`"));
    };
    if t.states.len() != n {
        return Err(err(
            t.keyword,
            format!(
                "`{}` has {n} states, so the new model needs {n} (the old independent variable `{old_t_name}` and {} of the old states, or functions of them, plus the new independent variable `{}`); declared: {}",
                source.name,
                n - 1,
                s_name.text,
                t.states.len()
            ),
        ));
    }
    let mut new_states = Vec::new();
    for (st, co) in &t.states {
        let Some(co) = co else {
            return Err(err(
                st.loc,
                format!(
                    "state `{0}` has no costate: write `{0} -> lam_{0}`",
                    st.text
                ),
            ));
        };
        new_states.push((st.clone(), co.clone()));
    }
    let sym = |g: &mut Graph, name: &str, kind| {
        let e = g.symbol(&format!("{NEW}{name}"), kind);
        g.sym_of(e).expect("a symbol")
    };
    let new_s = sym(&mut g, &s_name.text, SymKind::Independent);
    let new_x: Vec<Sym> = new_states
        .iter()
        .map(|(s, _)| sym(&mut g, &s.text, SymKind::State))
        .collect();
    let new_lam: Vec<Sym> = new_states
        .iter()
        .map(|(_, c)| sym(&mut g, &c.text, SymKind::Costate))
        .collect();
    let p_s = sym(&mut g, "p_s", SymKind::Costate);

    // Forward side: old variables -> new coordinates.
    let mut env: HashMap<String, Value> = HashMap::new();
    env.insert(old_t_name.clone(), Value::Scalar(g.sym_expr(old_t)));
    for (i, name) in old_names.iter().enumerate() {
        env.insert(name.clone(), Value::Scalar(g.sym_expr(old_x[i])));
        env.insert(
            old_costates[i].clone(),
            Value::Scalar(g.sym_expr(old_lam[i])),
        );
    }
    for (i, name) in param_names.iter().enumerate() {
        let v = fixed_sub
            .iter()
            .find(|f| f.0 == params[i])
            .map_or(g.sym_expr(params[i]), |f| f.1);
        env.insert(name.clone(), Value::Scalar(v));
    }
    let mut items: Vec<(&Name, &Expr)> = t.forward.lets.iter().map(|(n, e)| (n, e)).collect();
    items.push((s_name, s_def));
    items.extend(t.forward.definitions.iter().map(|(n, e)| (n, e)));
    let owner = format!(
        "the old variables of `{}` (or the transformation's forward definitions)",
        source.name
    );
    let fwd = lower_side(&mut g, env, &items, &owner)?;
    let new_names: Vec<&str> = new_states.iter().map(|(s, _)| s.text.as_str()).collect();
    for (n, _) in &t.forward.definitions {
        if !new_names.contains(&n.text.as_str()) {
            let mut m = format!("`{}` is not a new state: the forward definitions give each new state (declared with `state`) in the old variables", n.text);
            if let Some(s) = suggest(&n.text, new_names.iter().copied()) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            return Err(err(n.loc, m));
        }
    }
    let mut f_of = Vec::new();
    for (st, _) in &new_states {
        let Some(&v) = fwd
            .defined
            .get(&st.text)
            .filter(|_| t.forward.definitions.iter().any(|(n, _)| n.text == st.text))
        else {
            return Err(err(
                st.loc,
                format!(
                    "the new state `{0}` has no definition in the old variables: add `{0} = ...;`",
                    st.text
                ),
            ));
        };
        f_of.push(v);
    }
    f_of.push(fwd.defined[&s_name.text]);

    // Inverse side: new variables -> old coordinates.
    let Some((inv_loc, inverse)) = &t.inverse else {
        return Err(err(t.keyword, "missing `inverse { ... }`: give every old coordinate (the states and the old independent variable) in the new variables; the generator does not invert symbolically"));
    };
    let mut env: HashMap<String, Value> = HashMap::new();
    env.insert(s_name.text.clone(), Value::Scalar(g.sym_expr(new_s)));
    for (i, (st, co)) in new_states.iter().enumerate() {
        env.insert(st.text.clone(), Value::Scalar(g.sym_expr(new_x[i])));
        env.insert(co.text.clone(), Value::Scalar(g.sym_expr(new_lam[i])));
    }
    for (i, name) in param_names.iter().enumerate() {
        let v = fixed_sub
            .iter()
            .find(|f| f.0 == params[i])
            .map_or(g.sym_expr(params[i]), |f| f.1);
        env.insert(name.clone(), Value::Scalar(v));
    }
    let mut items: Vec<(&Name, &Expr)> = inverse.lets.iter().map(|(n, e)| (n, e)).collect();
    items.extend(inverse.definitions.iter().map(|(n, e)| (n, e)));
    let owner = "the new variables (or the inverse's definitions)".to_string();
    let inv = lower_side(&mut g, env, &items, &owner)?;
    let mut old_coord_names = old_names.clone();
    old_coord_names.push(old_t_name.clone());
    for (n, _) in &inverse.definitions {
        if !old_coord_names.contains(&n.text) {
            let mut m = format!("`{}` is not a coordinate of `{}`: the inverse gives each old state and the old independent variable `{old_t_name}` in the new variables", n.text, source.name);
            if let Some(s) = suggest(&n.text, old_coord_names.iter().map(String::as_str)) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            return Err(err(n.loc, m));
        }
    }
    let mut g_of = Vec::new();
    for name in &old_coord_names {
        let Some(&v) = inverse
            .definitions
            .iter()
            .find(|(n, _)| n.text == *name)
            .map(|_| &inv.defined[name])
        else {
            return Err(err(*inv_loc, format!("the inverse does not define the old coordinate `{name}`: add `{name} = ...;` (in the new variables)")));
        };
        g_of.push(v);
    }
    // A new variable may share an old variable's name only when the map
    // leaves it alone both ways: in the new model the name means both.
    let identity = |name: &str| {
        let fwd_same = t
            .forward
            .definitions
            .iter()
            .chain(std::iter::once(&(s_name.clone(), s_def.clone())))
            .any(|(n, e)| n.text == name && matches!(e, Expr::Name(m) if m.text == name));
        let inv_same = inverse
            .definitions
            .iter()
            .any(|(n, e)| n.text == name && matches!(e, Expr::Name(m) if m.text == name));
        fwd_same && inv_same
    };
    let mut all_new: Vec<&Name> = new_states.iter().map(|(s, _)| s).collect();
    all_new.push(s_name);
    for nn in &all_new {
        if (old_coord_names.contains(&nn.text) || old_costates.contains(&nn.text))
            && !identity(&nn.text)
        {
            return Err(err(nn.loc, format!("`{}` is also a variable of `{}` with another value: a new variable may keep an old name only when the transformation leaves it unchanged (`{0} = {0};` both ways); give it another name", nn.text, source.name)));
        }
    }

    // The Jacobians of both maps: rows are the mapped coordinates
    // `[x'.., s]` / `[x.., t]`, columns the variables they are functions of.
    let mut x_ext = old_x.clone();
    x_ext.push(old_t);
    let mut y_ext = new_x.clone();
    y_ext.push(new_s);
    let jf = g.jacobian(&f_of, &x_ext); // d(x', s)/d(x, t), old variables
    let jg = g.jacobian(&g_of, &y_ext); // d(x, t)/d(x', s), new variables
    let to_old: Vec<(Sym, ExprId)> = y_ext.iter().copied().zip(f_of.iter().copied()).collect();
    let to_new: Vec<(Sym, ExprId)> = x_ext.iter().copied().zip(g_of.iter().copied()).collect();

    // Old momenta: Lambda_i = sum_j jf[j][i] lam'_j + jf[s][i] p_s, old variables.
    let mut lam0 = Vec::new();
    let mut coef = Vec::new();
    for i in 0..=n {
        let mut acc = g.constant(0.0);
        for (row, &l) in jf.iter().zip(&new_lam) {
            let lj = g.sym_expr(l);
            let term = g.mul(row[i], lj);
            acc = g.add(acc, term);
        }
        lam0.push(acc);
        coef.push(jf[n][i]);
    }
    // B = dK/dp_s with the controls held fixed, K = H + lam_t.
    let mut b = coef[n];
    for i in 0..n {
        let dh = g.derivative(h_open, old_lam[i]);
        let term = g.mul(dh, coef[i]);
        b = g.add(b, term);
    }
    let b = g.substitute(b, &fixed_sub);
    // The old variables in the new ones, p_s kept: to check that nothing
    // the new Hamiltonian is made of depends on p_s.
    let mut with_ps = to_new.clone();
    for i in 0..n {
        let ps = g.sym_expr(p_s);
        let t2 = g.mul(coef[i], ps);
        let li = g.add(lam0[i], t2);
        let li = g.substitute(li, &to_new);
        with_ps.push((old_lam[i], li));
    }
    with_ps.extend(fixed_sub.iter().copied());
    let b_new = g.substitute(b, &with_ps);
    let db = g.derivative(b_new, p_s);
    if g.as_const(db) != Some(0.0) {
        return Err(err(t.keyword, format!(
            "not supported: the extended Hamiltonian H + lam_{old_t_name} of `{}` is not affine in p_{} (the momentum of the new independent variable): dK/dp_{} = d{}/d{old_t_name} depends on p_{}, so the new Hamiltonian cannot be solved for in closed form",
            source.name, s_name.text, s_name.text, s_name.text, s_name.text)));
    }
    if g.as_const(b_new) == Some(0.0) {
        return Err(err(s_def.loc(), format!("d{}/d{old_t_name} is zero along the flow of `{}`: `{}` cannot be the independent variable", s_name.text, source.name, s_name.text)));
    }
    for (u, law) in &control_map {
        let lw = g.substitute(*law, &with_ps);
        let dl = g.derivative(lw, p_s);
        if g.as_const(dl) != Some(0.0) {
            return Err(err(t.keyword, format!(
                "not supported: the control law of `{}` depends on p_{} (the momentum of the new independent variable) once written in the new variables",
                g.sym_name(*u), s_name.text)));
        }
    }

    // A new costate may keep an old costate's name only when the costate
    // map makes them equal (the coordinate is left alone and no other new
    // coordinate depends on it): in the new model the name means both.
    for (j, (_, co)) in new_states.iter().enumerate() {
        if let Some(i) = old_costates.iter().position(|c| *c == co.text) {
            let same = lam0[i] == g.sym_expr(new_lam[j]) && g.as_const(coef[i]) == Some(0.0);
            if !same {
                return Err(err(co.loc, format!("`{}` is a costate of `{}` with another value in the new variables (the costate map mixes it with the others): give the new costate another name", co.text, source.name)));
            }
        }
    }

    // The new model as declarations.
    let rename_new = |s: &str| s.strip_prefix(NEW).map(str::to_owned);
    let mut w = Writer::with_prefix(&g, "tr");
    let written = |w: &mut Writer, e: ExprId| {
        let mut x = w.expr(e);
        rename(&mut x, &rename_new);
        x
    };
    let lam0_fixed: Vec<ExprId> = lam0.clone();
    let lam_exprs: Vec<Expr> = (0..n).map(|i| written(&mut w, lam0_fixed[i])).collect();
    let lam_t_expr = written(&mut w, lam0_fixed[n]);
    let b_expr = written(&mut w, b);
    let mut tr_lets = w.lets();
    for d in &mut tr_lets {
        if let Decl::Let { value, .. } = d {
            rename(value, &rename_new);
        }
    }

    let mut decls = vec![Decl::Independent {
        name: s_name.clone(),
        keyword: t.keyword,
    }];
    for (i, (name, shape)) in checked.params.iter().enumerate() {
        if !fixed.iter().any(|f| f.0 == i) {
            decls.push(Decl::Param {
                name: name.clone(),
                shape: *shape,
            });
        }
    }
    for (st, co) in &new_states {
        decls.push(Decl::State {
            name: st.clone(),
            costate: Some(co.clone()),
            shape: Shape::Scalar,
        });
    }
    decls.extend(fixed_decls);
    for (n, e) in &inverse.lets {
        decls.push(Decl::Let {
            name: n.clone(),
            value: e.clone(),
        });
    }
    for (n, e) in &inverse.definitions {
        if !identity(&n.text) {
            decls.push(Decl::Let {
                name: n.clone(),
                value: e.clone(),
            });
        }
    }
    decls.extend(tr_lets.iter().cloned());
    for (i, name) in old_costates.iter().enumerate() {
        if new_states.iter().any(|(_, co)| co.text == *name) {
            continue;
        }
        decls.push(Decl::Let {
            name: Name::new(name.clone(), Span::call_site()),
            value: lam_exprs[i].clone(),
        });
    }
    let mut h_src = None;
    for d in &source.decls {
        match d {
            Decl::Let { .. } | Decl::Control { .. } => decls.push(d.clone()),
            Decl::Hamiltonian { value, .. } => h_src = Some(value.clone()),
            _ => {}
        }
    }
    let h_src = h_src.expect("a checked source has a Hamiltonian");
    let h_new = binary(
        BinOp::Div,
        binary(BinOp::Add, h_src.clone(), lam_t_expr.clone()),
        b_expr.clone(),
    );
    decls.push(Decl::Hamiltonian {
        keyword: t.keyword,
        value: h_new.clone(),
    });
    for d in &target.decls {
        if !matches!(d, Decl::Transformation(_)) {
            decls.push(d.clone());
        }
    }
    let mut doc = target.doc.clone();
    doc.push(String::new());
    doc.push(format!(
        " Generated from `{}` by the declared transformation (`transformation of {}`): the Hamiltonian is `(H + lam_{}) / (d{}/d{})` with the old variables written in the new ones.",
        source.name, source.name, old_t_name, s_name.text, old_t_name
    ));
    let spec = ModelSpec {
        doc,
        decls,
        ..target.clone()
    };

    // The maps of points, in the working graph.
    let mut fwd_lam = Vec::new();
    let h_closed_fixed = g.substitute(h_closed, &fixed_sub);
    let lam_t_old = g.neg(h_closed_fixed); // (1.8): lam_t = -H on K = 0
    for j in 0..n {
        // lam'_j = sum_i dG_i/dY_j Lambda_i, evaluated at Y = F(X).
        let mut acc = g.constant(0.0);
        for (i, row) in jg.iter().enumerate() {
            let li = if i < n {
                g.sym_expr(old_lam[i])
            } else {
                lam_t_old
            };
            let entry = g.substitute(row[j], &to_old);
            let term = g.mul(entry, li);
            acc = g.add(acc, term);
        }
        fwd_lam.push(acc);
    }
    let mut forward = vec![f_of[n]];
    forward.extend_from_slice(&f_of[..n]);
    forward.extend(fwd_lam);
    let forward = g.substitute_all(&forward, &fixed_sub);
    // Backward: p_s = -H' at the point, with the laws in the new variables.
    let mut no_ps = to_new.clone();
    for i in 0..n {
        let li = g.substitute(lam0[i], &to_new);
        no_ps.push((old_lam[i], li));
    }
    no_ps.extend(fixed_sub.iter().copied());
    let a_old = g.add(h_closed, lam0[n]);
    let b_closed = g.substitute(b, &control_map);
    let a_new = g.substitute(a_old, &no_ps);
    let b_new = g.substitute(b_closed, &no_ps);
    let h_prime = g.div(a_new, b_new);
    let ps_value = g.neg(h_prime);
    let mut backward = vec![g_of[n]];
    backward.extend_from_slice(&g_of[..n]);
    for i in 0..n {
        let ps = g.sym_expr(p_s);
        let t2 = g.mul(coef[i], ps);
        let li = g.add(lam0[i], t2);
        let li = g.substitute(li, &with_ps);
        let li = g.substitute(li, &[(p_s, ps_value)]);
        backward.push(li);
    }
    let backward = g.substitute_all(&backward, &fixed_sub);
    let requires = |g: &mut Graph, side: &scope::Side, reqs: &[Requirement]| -> Vec<Required> {
        let mut scope_env = side.env.clone();
        for (k, v) in &side.defined {
            scope_env.entry(k.clone()).or_insert(Value::Scalar(*v));
        }
        reqs.iter()
            .map(|r| {
                let lhs = super::namespace::lower_expr(g, &scope_env, &r.lhs);
                let rhs = super::namespace::lower_expr(g, &scope_env, &r.rhs);
                let (Value::Scalar(a), Value::Scalar(b)) = (lhs, rhs) else {
                    unreachable!("scalars")
                };
                Required {
                    lhs: g.substitute(a, &fixed_sub),
                    rhs: g.substitute(b, &fixed_sub),
                    greater: r.greater,
                    text: r.text(),
                    lhs_text: r.lhs.to_string(),
                    rhs_text: r.rhs.to_string(),
                }
            })
            .collect()
    };
    check_requirements(
        &fwd,
        &t.forward.requires,
        &format!("the old variables of `{}`", source.name),
    )?;
    check_requirements(&inv, &inverse.requires, "the new variables")?;
    let forward_requires = requires(&mut g, &fwd, &t.forward.requires);
    let backward_requires = requires(&mut g, &inv, &inverse.requires);

    let der = Derivation {
        g,
        old_t,
        old_x,
        old_lam,
        params,
        new_s,
        new_x,
        new_lam,
        fixed,
        forward,
        backward,
        forward_requires,
        backward_requires,
    };
    let audit = audit_section(source, &old_t_name, t, &spec, &old_costates, &h_new);
    let maps = maps::emit(der, source, &checked, &spec);
    Ok(Expanded { spec, maps, audit })
}

/// The names a requirement may use: the side's variables and definitions.
fn check_requirements(
    side: &scope::Side,
    reqs: &[Requirement],
    owner: &str,
) -> Result<(), Vec<ModelError>> {
    let mut ns = Namespace::new(owner);
    for k in side.env.keys().chain(side.defined.keys()) {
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
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// What the transformation declares for the new model; the target may not
/// declare it again.
fn check_target(target: &ModelSpec, t: &Transformation) -> Result<(), Vec<ModelError>> {
    let mut errors = Vec::new();
    let mut count = 0;
    for d in &target.decls {
        let (loc, what) = match d {
            Decl::Transformation(x) => {
                count += 1;
                if count > 1 {
                    errors.push(ModelError::new(
                        x.keyword,
                        "a second `transformation`: a model is a transformation of one model",
                    ));
                }
                continue;
            }
            Decl::Independent { keyword, .. } => (*keyword, "the independent variable"),
            Decl::State { name, .. } => (name.loc, "the states"),
            Decl::Param { name, .. } | Decl::Input { name, .. } => (name.loc, "the parameters"),
            Decl::Hamiltonian { keyword, .. } => (*keyword, "the Hamiltonian"),
            Decl::AffineControl { name, .. } | Decl::Constraint { name, .. } => {
                (name.loc, "the controls")
            }
            _ => continue,
        };
        errors.push(ModelError::new(loc, format!("{what} of a transformed model come from the `transformation of {}` declaration; remove this line", t.source_name.text)));
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// The audit's account of the derivation: the maps as declared, the old
/// momenta and the Hamiltonian as derived.
fn audit_section(
    source: &ModelSpec,
    old_t: &str,
    t: &Transformation,
    spec: &ModelSpec,
    old_costates: &[String],
    h_new: &Expr,
) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "\nTransformation of {} (declared)\n\n",
        source.name
    ));
    if let Some((n, e)) = &t.independent {
        s.push_str(&format!("  independent {} = {e}\n", n.text));
    }
    for (n, e) in t.forward.lets.iter().chain(&t.forward.definitions) {
        s.push_str(&format!("  {} = {e}\n", n.text));
    }
    for (k, v) in &t.fixed {
        s.push_str(&format!("  fixed {} = {v}\n", k.text));
    }
    if let Some((_, inv)) = &t.inverse {
        s.push_str("  inverse:\n");
        for (n, e) in inv.lets.iter().chain(&inv.definitions) {
            s.push_str(&format!("    {} = {e}\n", n.text));
        }
    }
    s.push_str(&format!(
        "\nDerived: old momenta in the new variables ((lam, lam_{old_t}) = J^T (lam', p_s), at p_s = 0)\n\n"
    ));
    for d in &spec.decls {
        if let Decl::Let { name, value } = d {
            if name.text.starts_with("tr") && name.text[2..].chars().all(|c| c.is_ascii_digit()) {
                s.push_str(&format!("  {} = {value}\n", name.text));
            }
        }
    }
    for d in &spec.decls {
        if let Decl::Let { name, value } = d {
            if old_costates.contains(&name.text) {
                s.push_str(&format!("  {} = {value}\n", name.text));
            }
        }
    }
    s.push_str(&format!(
        "\nDerived Hamiltonian ((H + lam_{old_t}) / (ds/d{old_t}))\n\n  H' = {h_new}\n"
    ));
    s
}
