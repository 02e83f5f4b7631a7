//! The source model, checked and derived, in the graph where the
//! transformation is worked out; and the parameters the transformation fixes.

use std::collections::HashMap;

use super::super::derive::derive;
use super::super::error::{suggest, ModelError};
use super::super::lower::Value;
use super::super::namespace::{lower_expr, Namespace};
use super::super::spec::{Decl, ModelSpec, Shape, Transformation};
use super::super::validate::{validate, Checked};
use super::err;
use crate::{ExprId, Graph, Sym};

/// The source, lowered: its names, its symbols and what was derived from it.
pub(super) struct Source<'a> {
    pub spec: &'a ModelSpec,
    pub checked: Checked<'a>,
    pub g: Graph,
    pub names: Vec<String>,
    pub costates: Vec<String>,
    pub independent: String,
    pub params: Vec<String>,
    pub t: Sym,
    pub x: Vec<Sym>,
    pub lam: Vec<Sym>,
    pub p: Vec<Sym>,
    /// H with the controls as symbols, and with the laws substituted.
    pub h_open: ExprId,
    pub h_closed: ExprId,
    pub control_map: Vec<(Sym, ExprId)>,
    /// Fixed parameters: slot, value, name; their substitution; their lets.
    pub fixed: Vec<(usize, f64, String)>,
    pub fixed_sub: Vec<(Sym, ExprId)>,
    pub fixed_decls: Vec<Decl>,
}

impl Source<'_> {
    /// A parameter's value in the maps: its symbol, or its fixed value.
    pub fn param_value(&self, i: usize) -> ExprId {
        self.fixed_sub
            .iter()
            .find(|f| f.0 == self.p[i])
            .map_or(self.g.sym_expr(self.p[i]), |f| f.1)
    }
}

/// Checks and derives the source handed over to `t`.
pub(super) fn open<'a>(
    source: &'a ModelSpec,
    t: &Transformation,
) -> Result<Source<'a>, Vec<ModelError>> {
    if source.name != t.source_name.text {
        return Err(err(
            t.source_name.loc,
            format!(
                "the source macro handed over model `{}`, not `{}`",
                source.name, t.source_name.text
            ),
        ));
    }
    if super::super::affine::has_affine(source) {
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
    let n = checked.states.len();
    let l = d.lowered;
    let mut s = Source {
        spec: source,
        names: checked.states.iter().map(|s| s.name.text.clone()).collect(),
        costates: checked
            .states
            .iter()
            .map(|s| s.costate.text.clone())
            .collect(),
        independent: checked.independent.text.clone(),
        params: checked.params.iter().map(|p| p.0.text.clone()).collect(),
        checked,
        g: l.g,
        t: l.t,
        x: l.y[..n].to_vec(),
        lam: l.y[n..].to_vec(),
        p: l.p,
        h_open: l.h,
        h_closed: d.hamiltonian,
        control_map: d.control_map,
        fixed: Vec::new(),
        fixed_sub: Vec::new(),
        fixed_decls: Vec::new(),
    };
    fix_params(&mut s, t)?;
    Ok(s)
}

/// `param xi = 1;`: a source parameter replaced by a constant.
fn fix_params(s: &mut Source, t: &Transformation) -> Result<(), Vec<ModelError>> {
    for (name, value) in &t.fixed {
        let Some(slot) = s.params.iter().position(|p| *p == name.text) else {
            let mut m = format!("`{}` is not a parameter of `{}`", name.text, s.spec.name);
            if let Some(c) = suggest(&name.text, s.params.iter().map(String::as_str)) {
                m.push_str(&format!("; did you mean `{c}`?"));
            }
            return Err(err(name.loc, m));
        };
        Namespace::new("a fixed parameter value (a constant)").check(value)?;
        let Value::Scalar(v) = lower_expr(&mut s.g, &HashMap::new(), value) else {
            unreachable!("checked scalar")
        };
        let Some(c) = s.g.as_const(v) else {
            return Err(err(
                value.loc(),
                "a fixed parameter's value must be a constant number",
            ));
        };
        s.fixed.push((slot, c, name.text.clone()));
        s.fixed_sub.push((s.p[slot], v));
        s.fixed_decls.push(Decl::Let {
            name: name.clone(),
            value: value.clone(),
        });
    }
    Ok(())
}
