//! The two sides of the declaration, lowered: the new variables as
//! symbols, the new coordinates in the old variables (`F`), the old
//! coordinates in the new ones (`G`), and the naming rules between them.

use std::collections::HashMap;

use super::super::error::{suggest, ModelError};
use super::super::lower::Value;
use super::super::spec::{Expr, MapSide, Name, Transformation};
use super::scope::{lower_side, Side};
use super::source::Source;
use super::{err, NEW};
use crate::{ExprId, Graph, Sym, SymKind};

/// The lowered declaration.
pub(super) struct Sides<'t> {
    pub s_name: &'t Name,
    pub s_def: &'t Expr,
    pub states: Vec<(Name, Name)>,
    pub inverse: &'t MapSide,
    /// New symbols: independent, states, costates, and `p_s`.
    pub s: Sym,
    pub x: Vec<Sym>,
    pub lam: Vec<Sym>,
    pub p_s: Sym,
    pub fwd: Side,
    pub inv: Side,
    /// `F`: `[x'.., s]` in the old variables.
    pub f_of: Vec<ExprId>,
    /// `G`: `[x.., t]` in the new variables.
    pub g_of: Vec<ExprId>,
    /// Names the map leaves alone both ways (`theta = theta;`).
    pub identities: Vec<String>,
}

fn symbol(g: &mut Graph, name: &str, kind: SymKind) -> Sym {
    let e = g.symbol(&format!("{NEW}{name}"), kind);
    g.sym_of(e).expect("a symbol")
}

/// The source's parameters, fixed ones at their value.
fn params(src: &Source, env: &mut HashMap<String, Value>) {
    for (i, name) in src.params.iter().enumerate() {
        env.insert(name.clone(), Value::Scalar(src.param_value(i)));
    }
}

fn not_one_of(n: &Name, what: String, candidates: &[&str]) -> Vec<ModelError> {
    let mut m = format!("`{}` is not {what}", n.text);
    if let Some(s) = suggest(&n.text, candidates.iter().copied()) {
        m.push_str(&format!("; did you mean `{s}`?"));
    }
    err(n.loc, m)
}

/// Lowers both sides of `t` beside the source in `src.g`.
pub(super) fn lower<'t>(
    src: &mut Source,
    t: &'t Transformation,
) -> Result<Sides<'t>, Vec<ModelError>> {
    let n = src.names.len();
    let old_t = &src.independent;
    let Some((s_name, s_def)) = &t.independent else {
        return Err(err(t.keyword, "declare the new independent variable in the old variables: `independent phi = c*ln(mu);`"));
    };
    if t.states.len() != n {
        return Err(err(
            t.keyword,
            format!(
                "`{}` has {n} states, so the new model needs {n} (the old independent variable `{old_t}` and {} of the old states, or functions of them, plus the new independent variable `{}`); declared: {}",
                src.spec.name,
                n - 1,
                s_name.text,
                t.states.len()
            ),
        ));
    }
    let mut states = Vec::new();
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
        states.push((st.clone(), co.clone()));
    }
    let g = &mut src.g;
    let s = symbol(g, &s_name.text, SymKind::Independent);
    let x: Vec<Sym> = states
        .iter()
        .map(|(v, _)| symbol(g, &v.text, SymKind::State))
        .collect();
    let lam: Vec<Sym> = states
        .iter()
        .map(|(_, c)| symbol(g, &c.text, SymKind::Costate))
        .collect();
    let p_s = symbol(g, "p_s", SymKind::Costate);

    // Forward side: the old variables and parameters, then the definitions.
    let mut env: HashMap<String, Value> = HashMap::new();
    env.insert(old_t.clone(), Value::Scalar(src.g.sym_expr(src.t)));
    for i in 0..n {
        env.insert(
            src.names[i].clone(),
            Value::Scalar(src.g.sym_expr(src.x[i])),
        );
        env.insert(
            src.costates[i].clone(),
            Value::Scalar(src.g.sym_expr(src.lam[i])),
        );
    }
    params(src, &mut env);
    let mut items: Vec<(&Name, &Expr)> = t.forward.lets.iter().map(|(n, e)| (n, e)).collect();
    items.push((s_name, s_def));
    items.extend(t.forward.definitions.iter().map(|(n, e)| (n, e)));
    let owner = format!(
        "the old variables of `{}` (or the transformation's forward definitions)",
        src.spec.name
    );
    let fwd = lower_side(&mut src.g, env, &items, &owner)?;
    let new_names: Vec<&str> = states.iter().map(|(v, _)| v.text.as_str()).collect();
    for (d, _) in &t.forward.definitions {
        if !new_names.contains(&d.text.as_str()) {
            return Err(not_one_of(d, "a new state: the forward definitions give each new state (declared with `state`) in the old variables".into(), &new_names));
        }
    }
    let mut f_of = Vec::new();
    for (st, _) in &states {
        if !t.forward.definitions.iter().any(|(d, _)| d.text == st.text) {
            return Err(err(
                st.loc,
                format!(
                    "the new state `{0}` has no definition in the old variables: add `{0} = ...;`",
                    st.text
                ),
            ));
        }
        f_of.push(fwd.defined[&st.text]);
    }
    f_of.push(fwd.defined[&s_name.text]);

    // Inverse side: the new variables and parameters, then the definitions.
    let Some((inv_loc, inverse)) = &t.inverse else {
        return Err(err(t.keyword, "missing `inverse { ... }`: give every old coordinate (the states and the old independent variable) in the new variables; the generator does not invert symbolically"));
    };
    let mut env: HashMap<String, Value> = HashMap::new();
    env.insert(s_name.text.clone(), Value::Scalar(src.g.sym_expr(s)));
    for (i, (st, co)) in states.iter().enumerate() {
        env.insert(st.text.clone(), Value::Scalar(src.g.sym_expr(x[i])));
        env.insert(co.text.clone(), Value::Scalar(src.g.sym_expr(lam[i])));
    }
    params(src, &mut env);
    let mut items: Vec<(&Name, &Expr)> = inverse.lets.iter().map(|(n, e)| (n, e)).collect();
    items.extend(inverse.definitions.iter().map(|(n, e)| (n, e)));
    let inv = lower_side(
        &mut src.g,
        env,
        &items,
        "the new variables (or the inverse's definitions)",
    )?;
    let mut coords: Vec<&str> = src.names.iter().map(String::as_str).collect();
    coords.push(old_t);
    for (d, _) in &inverse.definitions {
        if !coords.contains(&d.text.as_str()) {
            let what = format!("a coordinate of `{}`: the inverse gives each old state and the old independent variable `{old_t}` in the new variables", src.spec.name);
            return Err(not_one_of(d, what, &coords));
        }
    }
    let mut g_of = Vec::new();
    for name in &coords {
        if !inverse.definitions.iter().any(|(d, _)| d.text == *name) {
            return Err(err(*inv_loc, format!("the inverse does not define the old coordinate `{name}`: add `{name} = ...;` (in the new variables)")));
        }
        g_of.push(inv.defined[*name]);
    }

    let identities = identities(t, s_name, s_def, inverse);
    let mut all_new: Vec<&Name> = states.iter().map(|(v, _)| v).collect();
    all_new.push(s_name);
    for v in all_new {
        let old = coords.contains(&v.text.as_str()) || src.costates.contains(&v.text);
        if old && !identities.contains(&v.text) {
            return Err(err(v.loc, format!("`{}` is also a variable of `{}` with another value: a new variable may keep an old name only when the transformation leaves it unchanged (`{0} = {0};` both ways); give it another name", v.text, src.spec.name)));
        }
    }
    Ok(Sides {
        s_name,
        s_def,
        states,
        inverse,
        s,
        x,
        lam,
        p_s,
        fwd,
        inv,
        f_of,
        g_of,
        identities,
    })
}

/// A new variable may share an old variable's name only when the map leaves
/// it alone both ways: in the new model the name means both.
fn identities(t: &Transformation, s_name: &Name, s_def: &Expr, inverse: &MapSide) -> Vec<String> {
    let same = |n: &Name, e: &Expr| matches!(e, Expr::Name(m) if m.text == n.text);
    let forward: Vec<&str> = t
        .forward
        .definitions
        .iter()
        .map(|(n, e)| (n, e))
        .chain(std::iter::once((s_name, s_def)))
        .filter(|(n, e)| same(n, e))
        .map(|(n, _)| n.text.as_str())
        .collect();
    inverse
        .definitions
        .iter()
        .filter(|(n, e)| same(n, e) && forward.contains(&n.text.as_str()))
        .map(|(n, _)| n.text.clone())
        .collect()
}
