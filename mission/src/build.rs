//! From a declaration and its settings to a [`Plan`]: names resolved to slots
//! once, expressions compiled, and the necessary conditions derived.
//!
//! # The derived conditions
//!
//! The objective is Mayer: maximize (or minimize) `Phi(x(tf), tf)`, written
//! `s Phi` with `s = +1` (maximize) or `-1`, subject to the final targets
//! `psi_i(x(tf), tf) = 0` and, when the last arc ends on an event `g = 0`,
//! to `g` as one more target. With `H` maximized by the models' control laws,
//! the first variation of `s Phi + nu . psi` gives
//!
//! * `lambda_j(tf) = s dPhi/dx_j + sum_i nu_i dpsi_i/dx_j` for every state
//!   `x_j` (a component that no function involves gets `lambda_j(tf) = 0`);
//! * `H(tf) + s dPhi/dt + sum_i nu_i dpsi_i/dt = 0` when the final time is
//!   free (an unknown end or an event);
//! * at a free initial value `x0(z)`: `sum_i lambda_i(t0) dx0_i/dz_j = 0`
//!   for every unknown `z_j` that a state's start value uses.
//!
//! **The multipliers `nu` are extra unknowns** (named `nu_<target>`), not
//! eliminated: the conditions stay linear in them, so their partials are
//! exact and constant, and no symbolic inversion of `dpsi/dx` is needed (whose
//! pivot could vanish, e.g. for `|r| = R` at `x = 0`). They need no guess:
//! before the first Newton step they are set by least squares from the
//! terminal costate conditions of the first shot ([`Plan::start_multipliers`]).
//!
//! Interior arc ends use the conditions the declared structure gives: an event
//! end is its switching condition; an unknown interior end needs a declared
//! target at that arc (a switching function equal to zero, say), and the
//! count check says so when it is missing.

use std::sync::Arc;

use costate_codegen::model::lower::Value;
use costate_codegen::{ExprId, Program, SymKind};
use costate_runtime::integrate::{Direction, Options};
use costate_runtime::model::{ParamKind, Shape};
use costate_runtime::newton::Unknown;
use costate_runtime::shooting::{Flow, Point, Select, Source as Carry};
use costate_runtime::Model;

use crate::error::Errors;
use crate::plan::{
    ArcPlan, CondKind, CondPlan, EndPlan, FigurePlan, InitialPlan, JunctionPlan, MultiplierStart,
    ObjectivePlan, Plan, TablePlan,
};
use crate::point::{
    ArcParams, ExprEvent, ExprJunction, HamiltonianTerm, InputClosure, InputFn, Layout, PointFn,
};
use crate::scope::{short, Scope, Source};
use crate::settings::Settings;
use crate::spec::{MissionSpec, Text};
use crate::MissionError;

/// Looks a model up by its registered name.
pub type Registry<'r> = &'r dyn Fn(&str) -> Option<&'static dyn Model>;

/// Looks a closed-form arc flow up by its registered name.
pub type FlowRegistry<'r> = &'r dyn Fn(&str) -> Option<&'static dyn Flow>;

pub(crate) struct Builder<'m> {
    pub spec: &'m MissionSpec,
    pub src: &'m Source,
    pub models: &'m [&'static dyn Model],
    pub flows: &'m [Option<&'static dyn Flow>],
    pub settings: &'m Settings,
    pub errors: Errors,
    /// Declared unknowns, then the multipliers.
    pub unknowns: Vec<String>,
    pub n_declared: usize,
    used: Vec<bool>,
}

/// The name an unknown's multiplier gets.
fn nu_name(target: &str) -> String {
    let clean: String = target
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("nu_{clean}")
}

pub(crate) fn target_name(spec: &MissionSpec, i: usize) -> String {
    spec.target[i]
        .name
        .as_ref()
        .map(|n| n.get_ref().clone())
        .unwrap_or_else(|| format!("target{}", i + 1))
}

impl<'m> Builder<'m> {
    pub fn new(
        spec: &'m MissionSpec,
        src: &'m Source,
        models: &'m [&'static dyn Model],
        flows: &'m [Option<&'static dyn Flow>],
        settings: &'m Settings,
    ) -> Self {
        let mut unknowns: Vec<String> = spec
            .unknown
            .iter()
            .map(|u| u.name.get_ref().clone())
            .collect();
        let n_declared = unknowns.len();
        let last = spec.arc.len().saturating_sub(1);
        let derived = !spec.objective.declared();
        for (i, t) in spec.target.iter().enumerate() {
            if derived && is_final(spec, t.at.as_ref(), last) {
                unknowns.push(nu_name(&target_name(spec, i)));
            }
        }
        if derived && spec.arc.last().is_some_and(|a| a.end.event.is_some()) {
            unknowns.push(nu_name(&format!("{}_event", spec.arc[last].name.get_ref())));
        }
        Builder {
            spec,
            src,
            models,
            flows,
            settings,
            errors: Errors::default(),
            used: vec![false; n_declared],
            unknowns,
            n_declared,
        }
    }

    fn k(&self) -> usize {
        self.unknowns.len()
    }

    fn unknown_index(&self, name: &str) -> Option<usize> {
        self.unknowns[..self.n_declared]
            .iter()
            .position(|u| u == name)
    }

    fn fail(&mut self, e: MissionError) {
        self.errors.push(e);
    }

    /// A scope over the settings (and, when `with_unknowns`, the unknowns).
    fn settings_scope(&self, with_unknowns: bool) -> Scope {
        let mut s = Scope::new(if with_unknowns {
            "the settings or the unknowns"
        } else {
            "the settings"
        });
        for name in self.settings.names() {
            s.scalar(name, SymKind::Param);
        }
        if with_unknowns {
            for u in &self.unknowns {
                s.scalar(u, SymKind::Other);
            }
        }
        s
    }

    /// The value of an expression of the settings.
    pub fn setting_value(&mut self, t: &Text, item: &str) -> Option<f64> {
        let mut s = self.settings_scope(false);
        match s.scalar_expr(self.src, t, item) {
            Ok(e) => {
                let v = s.tape(&[e]).eval1(&self.settings.values());
                if !v.is_finite() {
                    self.fail(self.src.error(
                        t,
                        item,
                        format!(
                            "`{}` evaluates to {v} with these settings",
                            short(t.get_ref())
                        ),
                    ));
                    return None;
                }
                Some(v)
            }
            Err(e) => {
                self.fail(e);
                None
            }
        }
    }

    /// The scope of a point of arc `i`, in the [`Layout`] order.
    fn point_scope(&self, i: usize) -> (Scope, Layout) {
        let model = self.models[i];
        let mut s = Scope::new(format!(
            "arc `{}` (model `{}`), the unknowns or the settings",
            self.spec.arc[i].name.get_ref(),
            model.name()
        ));
        for name in self.settings.names() {
            s.scalar(name, SymKind::Param);
        }
        for u in &self.unknowns {
            s.scalar(u, SymKind::Other);
        }
        s.model(model);
        s.scalar("H", SymKind::Other);
        for c in model.controls() {
            match c.shape {
                Shape::Scalar => s.scalar(c.name, SymKind::Control),
                Shape::Vector3 => s.vector(c.name, SymKind::Control),
            };
        }
        let layout = Layout {
            ns: self.settings.0.len(),
            k: self.k(),
            dim: model.dim(),
            np: model.n_params(),
            nc: model.n_controls(),
        };
        debug_assert_eq!(s.n_inputs, layout.len());
        (s, layout)
    }

    /// Compiles `value` (with its partials in `t`, `y`, `p`, `z` when `grads`).
    fn point_fn(
        &self,
        s: &mut Scope,
        layout: Layout,
        value: ExprId,
        grads: bool,
        params: &ArcParams,
    ) -> PointFn {
        let mut roots = vec![value];
        let mut slots = Vec::new();
        if grads {
            let wrt = std::iter::once(layout.t())
                .chain(layout.y0()..layout.h())
                .chain(layout.z0()..layout.t());
            for slot in wrt {
                let d = s.derivative(value, slot);
                if s.g.as_const(d) != Some(0.0) {
                    roots.push(d);
                    slots.push(slot);
                }
            }
        }
        PointFn {
            tape: s.tape(&roots).fixing(&self.settings.values()),
            layout,
            grad_slots: slots,
            settings: self.settings.values(),
            params: params.clone(),
        }
    }

    fn params(&mut self, i: usize) -> ArcParams {
        let model = self.models[i];
        let arc = &self.spec.arc[i];
        let item = format!("arc {}", arc.name.get_ref());
        let mut values = vec![0.0; model.n_params()];
        let mut unknowns = Vec::new();
        // Time-dependent inputs: expressions of the settings and the
        // independent variable, compiled into one tape.
        let mut input_scope = self.settings_scope(false);
        input_scope.scalar(model.independent(), SymKind::Independent);
        let mut input_outs: Vec<ExprId> = Vec::new();
        let mut input_slots: Vec<usize> = Vec::new();
        for (name, t) in arc.params.iter() {
            if !model.parameters().iter().any(|q| q.name == name) {
                let known: Vec<&str> = model.parameters().iter().map(|q| q.name).collect();
                self.fail(self.src.error(
                    t,
                    &item,
                    format!(
                        "model `{}` has no parameter `{name}` (its parameters: {})",
                        model.name(),
                        known.join(", ")
                    ),
                ));
            }
        }
        for q in model.parameters() {
            let slot = model.param_slot(q.name).unwrap_or(0);
            let Some(t) = arc.params.get(q.name) else {
                self.fail(MissionError::at(
                    &self.src.file,
                    self.src.line(&arc.name),
                    &item,
                    format!(
                        "parameter `{}` of model `{}` is not given (add `{} = ...` to `params`)",
                        q.name,
                        model.name(),
                        q.name
                    ),
                ));
                continue;
            };
            if q.kind == ParamKind::Input {
                match input_scope.expr(self.src, t, &item) {
                    Ok(Value::Scalar(e)) if q.shape == Shape::Scalar => {
                        input_outs.push(e);
                        input_slots.push(slot);
                    }
                    Ok(Value::Vector(v)) if q.shape == Shape::Vector3 => {
                        input_outs.extend(v.0);
                        input_slots.extend(slot..slot + 3);
                    }
                    Ok(_) => self.fail(self.src.error(
                        t,
                        &item,
                        format!(
                            "input `{}` is {}, the value is not",
                            q.name,
                            shape_word(q.shape)
                        ),
                    )),
                    Err(e) => self.fail(e),
                }
                continue;
            }
            if let Some(j) = self.unknown_index(t.get_ref().trim()) {
                if q.shape != Shape::Scalar {
                    self.fail(self.src.error(
                        t,
                        &item,
                        format!("`{}` is a 3-vector; an unknown is a scalar", q.name),
                    ));
                }
                self.used[j] = true;
                unknowns.push((slot, j));
                continue;
            }
            let mut s = self.settings_scope(false);
            match s.expr(self.src, t, &item) {
                Ok(Value::Scalar(e)) if q.shape == Shape::Scalar => {
                    values[slot] = s.tape(&[e]).eval1(&self.settings.values());
                }
                Ok(Value::Vector(v)) if q.shape == Shape::Vector3 => {
                    let tape = s.tape(&v.0);
                    let mut out = [0.0; 3];
                    tape.eval(&self.settings.values(), &mut out);
                    values[slot..slot + 3].copy_from_slice(&out);
                }
                Ok(_) => self.fail(self.src.error(
                    t,
                    &item,
                    format!(
                        "parameter `{}` is {}, the value is not",
                        q.name,
                        shape_word(q.shape)
                    ),
                )),
                Err(e) => self.fail(e),
            }
            if let Some(bad) = values[slot..slot + q.shape.len()]
                .iter()
                .find(|v| !v.is_finite())
            {
                self.fail(self.src.error(
                    t,
                    &item,
                    format!("parameter `{}` evaluates to {bad}", q.name),
                ));
            }
        }
        // The inputs' time derivatives (the explicit t-dependence of H at a
        // free final time), differentiated on the same graph.
        let t_slot = self.settings.values().len();
        let rate_outs: Vec<ExprId> = input_outs
            .iter()
            .map(|&e| input_scope.derivative(e, t_slot))
            .collect();
        let input_rates = (!input_outs.is_empty()).then(|| {
            let f = InputFn::new(
                input_scope.tape(&rate_outs),
                input_slots.clone(),
                &self.settings.values(),
            );
            let c: InputClosure = Arc::new(move |t: f64, p: &mut [f64]| f.write(t, p));
            c
        });
        let inputs = (!input_outs.is_empty()).then(|| {
            let f = InputFn::new(
                input_scope.tape(&input_outs),
                input_slots,
                &self.settings.values(),
            );
            let c: InputClosure = Arc::new(move |t: f64, p: &mut [f64]| f.write(t, p));
            c
        });
        ArcParams {
            values,
            unknowns,
            inputs,
            input_rates,
        }
    }

    /// The arc's closed-form flow, checked against its model, parameters and
    /// end (a flow arc ends at a time and has constant parameters).
    fn flow(
        &mut self,
        i: usize,
        params: &ArcParams,
        end: &Option<EndPlan>,
    ) -> Option<&'static dyn Flow> {
        let flow = self.flows.get(i).copied().flatten()?;
        let arc = &self.spec.arc[i];
        let item = format!("arc {}", arc.name.get_ref());
        let at = arc.flow.as_ref().expect("a resolved flow was named");
        let problem = if matches!(end, Some(EndPlan::Event { .. })) {
            Some("an arc with a closed-form flow ends at a time (`end = { at = ... }`), not on an event".to_string())
        } else if !params.unknowns.is_empty() || params.inputs.is_some() {
            Some("an arc with a closed-form flow takes constant parameters (no unknown, no input of t)".to_string())
        } else {
            flow.check(self.models[i], &params.values).err()
        };
        match problem {
            Some(m) => {
                self.fail(self.src.error(at, &item, m));
                None
            }
            None => Some(flow),
        }
    }

    fn end(&mut self, i: usize, params: &ArcParams) -> Option<EndPlan> {
        let arc = &self.spec.arc[i];
        let item = format!("arc {} end", arc.name.get_ref());
        let e = &arc.end;
        match (&e.at, &e.event) {
            (Some(at), None) => {
                if let Some(j) = self.unknown_index(at.get_ref().trim()) {
                    self.used[j] = true;
                    return Some(EndPlan::Unknown(j));
                }
                self.setting_value(at, &item).map(EndPlan::At)
            }
            (None, Some(ev)) => {
                let direction = match e.direction.as_ref().map(|d| d.get_ref().as_str()) {
                    None | Some("either") => Direction::Either,
                    Some("rising") => Direction::Rising,
                    Some("falling") => Direction::Falling,
                    Some(other) => {
                        let d = e.direction.as_ref().expect("present");
                        self.fail(self.src.error(
                            d,
                            &item,
                            format!(
                                "direction `{}`: write `rising`, `falling` or `either`",
                                short(other)
                            ),
                        ));
                        return None;
                    }
                };
                let t_max = match &e.max {
                    Some(m) => self.setting_value(m, &item)?,
                    None => {
                        self.fail(self.src.error(ev, &item, "an event end needs `max`, the value of the independent variable after which the event counts as not reached"));
                        return None;
                    }
                };
                let (mut s, layout) = self.point_scope(i);
                forbid_derived(
                    &mut s,
                    self.models[i],
                    "an event surface is a function of the arc's variables",
                );
                for u in &self.unknowns {
                    s.forbid(u, "an event surface may not use unknowns (use a parameter unknown of the arc)");
                }
                let g = match s.scalar_expr(self.src, ev, &item) {
                    Ok(g) => g,
                    Err(err) => {
                        self.fail(err);
                        return None;
                    }
                };
                let value = self.point_fn(&mut s, layout, g, false, params);
                let gradient = self.point_fn(&mut s, layout, g, true, params);
                Some(EndPlan::Event {
                    surface: Box::new(ExprEvent::new(value, gradient)),
                    direction,
                    t_max,
                })
            }
            _ => {
                self.fail(MissionError::at(
                    &self.src.file,
                    self.src.line(&arc.name),
                    &item,
                    "give exactly one of `at` (a value or an unknown) and `event` (an expression)",
                ));
                None
            }
        }
    }

    /// The start of arc `i > 0` from the end of arc `i - 1`.
    fn junction(&mut self, i: usize, prev_params: &ArcParams) -> Option<JunctionPlan> {
        let (prev, next) = (self.models[i - 1], self.models[i]);
        let arc = &self.spec.arc[i];
        let item = format!("arc {} junction", arc.name.get_ref());
        for (name, t) in arc.junction.iter() {
            if next.slot(name).is_none() {
                self.fail(self.src.error(
                    t,
                    &item,
                    format!("model `{}` has no state or costate `{name}`", next.name()),
                ));
            }
        }
        let mut sources = Vec::new();
        let mut plain = arc.junction.is_empty();
        for (slot_name, shape) in variables(next) {
            if arc.junction.get(slot_name).is_some() {
                plain = false;
                continue;
            }
            match prev.slot(slot_name) {
                Some(k)
                    if variables(prev)
                        .iter()
                        .any(|(n, s)| *n == slot_name && *s == shape) =>
                {
                    sources.extend((0..shape.len()).map(|c| Carry::Slot(k + c)));
                }
                _ => {
                    self.fail(MissionError::at(
                        &self.src.file,
                        self.src.line(&arc.name),
                        &item,
                        format!(
                            "`{slot_name}` of model `{}` has no value at the start of arc `{}`: the previous model `{}` has no such variable; give it in `junction`",
                            next.name(),
                            arc.name.get_ref(),
                            prev.name()
                        ),
                    ));
                    return None;
                }
            }
        }
        if plain {
            return Some(JunctionPlan::Select(Select { sources }));
        }
        let (mut s, layout) = self.point_scope(i - 1);
        forbid_derived(&mut s, self.models[i - 1], "a junction maps variables");
        let mut outs: Vec<ExprId> = Vec::new();
        for (slot_name, shape) in variables(next) {
            let v = match arc.junction.get(slot_name) {
                Some(t) => match s.expr(self.src, t, &item) {
                    Ok(v) => {
                        for u in 0..self.n_declared {
                            let slot = layout.z0() + u;
                            let used = match v {
                                Value::Scalar(e) => s.depends_on_slots(e, slot..slot + 1),
                                Value::Vector(w) => {
                                    w.0.iter().any(|&e| s.depends_on_slots(e, slot..slot + 1))
                                }
                            };
                            if used {
                                self.used[u] = true;
                            }
                        }
                        v
                    }
                    Err(e) => {
                        self.fail(e);
                        return None;
                    }
                },
                None => s
                    .value(slot_name)
                    .expect("carried names exist in the previous model"),
            };
            match (v, shape) {
                (Value::Scalar(e), Shape::Scalar) => outs.push(e),
                (Value::Vector(w), Shape::Vector3) => outs.extend(w.0),
                _ => {
                    let t = arc
                        .junction
                        .get(slot_name)
                        .expect("only given values can mismatch");
                    self.fail(self.src.error(
                        t,
                        &item,
                        format!("`{slot_name}` is {}, the value is not", shape_word(shape)),
                    ));
                    return None;
                }
            }
        }
        let slots: Vec<usize> = std::iter::once(layout.t())
            .chain(layout.y0()..layout.h())
            .chain(layout.z0()..layout.t())
            .collect();
        let mut roots = outs.clone();
        for &o in &outs {
            for &slot in &slots {
                roots.push(s.derivative(o, slot));
            }
        }
        Some(JunctionPlan::Expr(Box::new(ExprJunction {
            map: PointFn {
                tape: s.tape(&roots).fixing(&self.settings.values()),
                layout,
                grad_slots: slots,
                settings: self.settings.values(),
                params: prev_params.clone(),
            },
            out_dim: next.dim(),
        })))
    }

    fn initial(&mut self) -> Option<(InitialPlan, Vec<CondPlan>)> {
        let model = self.models[0];
        let start = &self.spec.start;
        let item = "start";
        for (name, t) in start.values.iter() {
            if model.slot(name).is_none() {
                self.fail(self.src.error(
                    t,
                    item,
                    format!("model `{}` has no state or costate `{name}`", model.name()),
                ));
            }
        }
        let mut s = self.settings_scope(true);
        let ns = self.settings.0.len();
        let k = self.k();
        let n = model.n_states();
        let mut y0: Vec<ExprId> = Vec::new();
        let mut ok = true;
        for (name, shape) in variables(model) {
            let Some(t) = start.values.get(name) else {
                self.fail(MissionError::at(
                    &self.src.file,
                    0,
                    item,
                    format!("the initial value of `{name}` is not given: add `{name} = ...` (a number, a setting, or an unknown) to `start.values`"),
                ));
                ok = false;
                continue;
            };
            match (s.expr(self.src, t, item), shape) {
                (Ok(Value::Scalar(e)), Shape::Scalar) => y0.push(e),
                (Ok(Value::Vector(v)), Shape::Vector3) => y0.extend(v.0),
                (Ok(_), _) => {
                    self.fail(self.src.error(
                        t,
                        item,
                        format!("`{name}` is {}, the value is not", shape_word(shape)),
                    ));
                    ok = false;
                }
                (Err(e), _) => {
                    self.fail(e);
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        let mut roots = y0.clone();
        for &e in &y0 {
            for j in 0..k {
                roots.push(s.derivative(e, ns + j));
            }
        }
        for (j, used) in self.used.iter_mut().enumerate() {
            if y0
                .iter()
                .any(|&e| s.depends_on_slots(e, ns + j..ns + j + 1))
            {
                *used = true;
            }
        }
        let plan = InitialPlan {
            tape: s.tape(&roots).fixing(&self.settings.values()),
            values: s.tape(&y0).fixing(&self.settings.values()),
            settings: self.settings.values(),
            dim: model.dim(),
        };
        // Matching conditions of free initial states.
        let mut conds = Vec::new();
        for j in 0..self.n_declared {
            let slot = ns + j;
            if !y0[..n]
                .iter()
                .any(|&e| s.depends_on_slots(e, slot..slot + 1))
            {
                continue;
            }
            let col: Vec<ExprId> = y0[..n].iter().map(|&e| s.derivative(e, slot)).collect();
            let mut roots = col.clone();
            for &c in &col {
                for m in 0..k {
                    roots.push(s.derivative(c, ns + m));
                }
            }
            let name = format!("matching {}", self.unknowns[j]);
            let order = model.order();
            let terms: Vec<String> = (0..n)
                .filter(|&i| s.g.as_const(col[i]) != Some(0.0))
                .map(|i| format!("{}(t0) * ({})", order[n + i], expr_text(&s, col[i])))
                .collect();
            conds.push(CondPlan {
                text: format!("{name}: {} = 0", terms.join(" + ")),
                name,
                scale: 1.0,
                at: Point::Start(0),
                kind: Arc::new(CondKind::InitialMatching {
                    tape: s.tape(&roots),
                    settings: self.settings.values(),
                    n_states: n,
                    k,
                }),
            });
        }
        Some((plan, conds))
    }
}

/// `H` and the model's controls exist in a point's scope for figures and
/// tables; conditions, events and junctions, whose gradients are derived,
/// may not use them.
fn forbid_derived(s: &mut Scope, model: &dyn Model, why: &str) {
    s.forbid("H", why);
    for c in model.controls() {
        s.forbid(c.name, why);
    }
}

/// Whether a target at `at` is at the end of the last arc.
fn is_final(spec: &MissionSpec, at: Option<&Text>, last: usize) -> bool {
    match at {
        None => true,
        Some(a) => spec
            .arc
            .get(last)
            .is_some_and(|arc| arc.name.get_ref() == a.get_ref()),
    }
}

fn shape_word(s: Shape) -> &'static str {
    match s {
        Shape::Scalar => "a scalar",
        Shape::Vector3 => "a 3-vector",
    }
}

/// The states and costates of a model by name, in `y` order.
fn variables(model: &dyn Model) -> Vec<(&'static str, Shape)> {
    let mut v: Vec<(&'static str, Shape)> =
        model.states().iter().map(|s| (s.name, s.shape)).collect();
    v.extend(model.states().iter().map(|s| (s.costate, s.shape)));
    v
}

/// An expression as text (temporaries inlined into one line when small).
pub(crate) fn expr_text(s: &Scope, e: ExprId) -> String {
    let text = Program::new(&s.g, &[e]).to_text(&["=".to_string()]);
    let mut lines: Vec<&str> = text.lines().collect();
    let last = lines.pop().unwrap_or("");
    let body = last.trim_start_matches("= ").to_string();
    if lines.is_empty() {
        body
    } else {
        format!("{body}  where {}", lines.join("; "))
    }
}

/// Builds the plan; every mistake is collected.
pub(crate) fn build(b: &mut Builder<'_>) -> Option<Plan> {
    let spec = b.spec;
    let src = b.src;
    if spec.arc.is_empty() {
        b.fail(MissionError::at(
            &src.file,
            0,
            "arc",
            "a mission needs at least one `[[arc]]`",
        ));
        return None;
    }
    // Arc names are unique (targets and figures refer to them).
    for (i, a) in spec.arc.iter().enumerate() {
        if spec.arc[..i]
            .iter()
            .any(|p| p.name.get_ref() == a.name.get_ref())
        {
            b.fail(src.error(
                &a.name,
                "arc",
                format!("two arcs are called `{}`", a.name.get_ref()),
            ));
        }
    }
    let t0 = b.setting_value(&spec.start.t, "start t");
    let mut arc_plans = Vec::new();
    let mut all_params = Vec::new();
    for i in 0..spec.arc.len() {
        let params = b.params(i);
        all_params.push(params.clone());
        let end = b.end(i, &params);
        let junction = if i > 0 {
            b.junction(i, &all_params[i - 1])
        } else {
            None
        };
        let flow = b.flow(i, &params, &end);
        if let Some(end) = end {
            arc_plans.push(ArcPlan {
                name: spec.arc[i].name.get_ref().clone(),
                model: b.models[i],
                params,
                end,
                junction,
                flow,
            });
        }
    }
    let initial = b.initial();
    let last = spec.arc.len() - 1;
    let model = b.models[last];
    let n = model.n_states();
    let k = b.k();
    let params = all_params[last].clone();

    // Objective and final targets, in the last arc's scope.
    let (mut s, layout) = b.point_scope(last);
    forbid_derived(&mut s, model, "the Hamiltonian and the controls are not functions a target or objective may use (the conditions on H are derived; a control's law is a function of the variables)");
    let (sign, objective) = match (&spec.objective.maximize, &spec.objective.minimize) {
        (Some(t), None) => (1.0, Some(t)),
        (None, Some(t)) => (-1.0, Some(t)),
        _ => {
            b.fail(MissionError::at(
                &src.file,
                0,
                "objective",
                "give exactly one of `maximize` and `minimize`",
            ));
            (1.0, None)
        }
    };
    let phi = objective.and_then(|t| match s.scalar_expr(src, t, "objective") {
        Ok(e) => {
            let costates = layout.y0() + n..layout.p0();
            let unknowns = layout.z0()..layout.t();
            if s.depends_on_slots(e, costates)
                || (!spec.objective.declared() && s.depends_on_slots(e, unknowns))
            {
                b.fail(src.error(
                    t,
                    "objective",
                    "the objective is a function of the final states and time only",
                ));
            }
            Some(e)
        }
        Err(err) => {
            b.fail(err);
            None
        }
    });
    // The objective's value at the final point, for ranking the solutions of
    // a multi-start (`multistart`); `sign` makes larger better.
    let objective_plan = phi.map(|e| ObjectivePlan {
        sign,
        f: b.point_fn(&mut s, layout, e, false, &params),
    });
    let mut conditions: Vec<CondPlan> = Vec::new();
    let mut psi: Vec<ExprId> = Vec::new();
    for (i, t) in spec.target.iter().enumerate() {
        let name = target_name(spec, i);
        let item = format!("target {name}");
        let at_arc = match &t.at {
            None => last,
            Some(a) => match spec
                .arc
                .iter()
                .position(|arc| arc.name.get_ref() == a.get_ref())
            {
                Some(j) => j,
                None => {
                    let names: Vec<&str> =
                        spec.arc.iter().map(|a| a.name.get_ref().as_str()).collect();
                    b.fail(src.error(
                        a,
                        &item,
                        format!(
                            "no arc `{}` (arcs: {})",
                            short(a.get_ref()),
                            names.join(", ")
                        ),
                    ));
                    continue;
                }
            },
        };
        if at_arc == last {
            match s.scalar_expr(src, &t.expr, &item) {
                Ok(e) => {
                    psi.push(e);
                    let f = b.point_fn(&mut s, layout, e, true, &params);
                    conditions.push(CondPlan {
                        text: format!("{name}: {} = 0", expr_text(&s, e)),
                        name,
                        scale: t.scale.unwrap_or(1.0),
                        at: Point::End(last),
                        kind: Arc::new(CondKind::Expr(f)),
                    });
                }
                Err(e) => b.fail(e),
            }
        } else {
            let model_i = b.models[at_arc];
            let fname = t.expr.get_ref().trim();
            if let Some(k) = model_i
                .function_index(fname)
                .filter(|_| model_i.slot(fname).is_none())
            {
                // A declared function of the model (a switching function,
                // a Poisson bracket of a bounded control): its generated
                // value and gradient.
                conditions.push(CondPlan {
                    text: format!(
                        "{name} (end of arc {}): {fname} = 0 (function of model {})",
                        spec.arc[at_arc].name.get_ref(),
                        model_i.name()
                    ),
                    name,
                    scale: t.scale.unwrap_or(1.0),
                    at: Point::End(at_arc),
                    kind: Arc::new(CondKind::ModelFunction {
                        model: model_i,
                        k,
                        params: all_params[at_arc].clone(),
                    }),
                });
                continue;
            }
            let (mut si, li) = b.point_scope(at_arc);
            forbid_derived(
                &mut si,
                b.models[at_arc],
                "a target may not use the Hamiltonian or the controls",
            );
            match si.scalar_expr(src, &t.expr, &item) {
                Ok(e) => {
                    let f = b.point_fn(&mut si, li, e, true, &all_params[at_arc]);
                    conditions.push(CondPlan {
                        text: format!(
                            "{name} (end of arc {}): {} = 0",
                            spec.arc[at_arc].name.get_ref(),
                            expr_text(&si, e)
                        ),
                        name,
                        scale: t.scale.unwrap_or(1.0),
                        at: Point::End(at_arc),
                        kind: Arc::new(CondKind::Expr(f)),
                    });
                }
                Err(e) => b.fail(e),
            }
        }
    }
    let event_final = spec.arc[last].end.event.as_ref();
    if let Some(ev) = event_final {
        match s.scalar_expr(src, ev, "last arc event") {
            Ok(g) => psi.push(g),
            Err(e) => b.fail(e),
        }
    }
    let free_time = matches!(
        arc_plans.get(last).map(|a| &a.end),
        Some(EndPlan::Unknown(_))
    ) || event_final.is_some();
    if free_time && !params.unknowns.is_empty() {
        b.fail(MissionError::at(&src.file, src.line(&spec.arc[last].name), "objective", "a free final time with an unknown parameter on the last arc is not supported (the H condition would need dH/dp)"));
    }
    let mut multipliers = None;
    let declared = spec.objective.declared();
    if let Some(c) = &spec.objective.conditions {
        if !matches!(c.get_ref().trim(), "declared" | "derived") {
            b.fail(src.error(
                c,
                "objective",
                "conditions: write `derived` (the default) or `declared`",
            ));
        }
    }
    if let (Some(phi), true, false) = (phi, psi.len() == k - b.n_declared, declared) {
        let q = psi.len();
        let nu = |i: usize| layout.z0() + b.n_declared + i;
        let order = model.order();
        let mut ls_roots = Vec::new();
        for &p in &psi {
            for j in 0..n {
                ls_roots.push(s.derivative(p, layout.y0() + j));
            }
        }
        for j in 0..n {
            let lam =
                s.g.sym_expr(s.sym_at(layout.y0() + n + j).expect("costate"));
            let dphi = s.derivative(phi, layout.y0() + j);
            let c = s.g.constant(sign);
            let sdphi = s.g.mul(c, dphi);
            let mut r = s.g.sub(lam, sdphi);
            ls_roots.push(r);
            for (i, &p) in psi.iter().enumerate() {
                let dpsi = s.derivative(p, layout.y0() + j);
                let nu_i = s.g.sym_expr(s.sym_at(nu(i)).expect("multiplier"));
                let term = s.g.mul(nu_i, dpsi);
                r = s.g.sub(r, term);
            }
            let f = b.point_fn(&mut s, layout, r, true, &params);
            let name = format!("{}(tf)", order[n + j]);
            conditions.push(CondPlan {
                text: format!("transversality {name}: {} = 0", expr_text(&s, r)),
                name: format!("transversality {name}"),
                scale: 1.0,
                at: Point::End(last),
                kind: Arc::new(CondKind::Expr(f)),
            });
        }
        let dphit = s.derivative(phi, layout.t());
        let c = s.g.constant(sign);
        let mut rt = s.g.mul(c, dphit);
        let mut dpsit = Vec::new();
        for (i, &p) in psi.iter().enumerate() {
            let d = s.derivative(p, layout.t());
            dpsit.push(d);
            let nu_i = s.g.sym_expr(s.sym_at(nu(i)).expect("multiplier"));
            let term = s.g.mul(nu_i, d);
            rt = s.g.add(rt, term);
        }
        ls_roots.extend(dpsit);
        let sdphit = s.g.mul(c, dphit);
        ls_roots.push(sdphit);
        if free_time {
            let f = b.point_fn(&mut s, layout, rt, true, &params);
            let minus_rt = s.g.neg(rt);
            conditions.push(CondPlan {
                text: format!("H(tf): H = {}", expr_text(&s, minus_rt)),
                name: "H(tf)".into(),
                scale: 1.0,
                at: Point::End(last),
                kind: Arc::new(CondKind::Hamiltonian(
                    HamiltonianTerm {
                        model,
                        params: params.clone(),
                    },
                    f,
                )),
            });
        }
        if q > 0 {
            multipliers = Some(MultiplierStart {
                f: PointFn {
                    tape: s.tape(&ls_roots).fixing(&b.settings.values()),
                    layout,
                    grad_slots: Vec::new(),
                    settings: b.settings.values(),
                    params: params.clone(),
                },
                first: b.n_declared,
                count: q,
                n_states: n,
                free_time,
            });
        }
    }
    let (initial, matching) = initial?;
    if !declared {
        conditions.extend(matching);
    }
    for (j, used) in b.used.clone().iter().enumerate() {
        if !used {
            let u = &spec.unknown[j];
            b.fail(src.error(&u.name, &format!("unknown {}", u.name.get_ref()), "this unknown is used nowhere (not in a start value, an arc end, a parameter or a junction)"));
        }
    }
    if b.errors.is_empty() && conditions.len() != k {
        let names: Vec<&str> = conditions.iter().map(|c| c.name.as_str()).collect();
        b.fail(MissionError::at(
            &src.file,
            0,
            "unknowns",
            format!(
                "{} unknowns ({}) but {} conditions ({}): declare as many unknowns as the targets and derived conditions need",
                k,
                b.unknowns.join(", "),
                conditions.len(),
                names.join(", ")
            ),
        ));
    }

    // Figures and the table.
    let mut figures = Vec::new();
    for f in &spec.figure {
        let item = format!("figure {}", f.name.get_ref());
        let (arc_i, at) = match f.at.as_ref().map(|a| a.get_ref().as_str()) {
            None => (last, Point::End(last)),
            Some("start") => (0, Point::Start(0)),
            Some(a) => match spec.arc.iter().position(|arc| arc.name.get_ref() == a) {
                Some(j) => (j, Point::End(j)),
                None => {
                    b.fail(src.error(
                        f.at.as_ref().expect("some"),
                        &item,
                        format!("no arc `{}`", short(a)),
                    ));
                    continue;
                }
            },
        };
        let (mut sf, lf) = b.point_scope(arc_i);
        match sf.scalar_expr(src, &f.expr, &item) {
            Ok(e) => figures.push(FigurePlan {
                name: f.name.get_ref().clone(),
                at,
                f: b.point_fn(&mut sf, lf, e, false, &all_params[arc_i]),
                unit: f.unit.clone(),
                require: f.require.clone(),
            }),
            Err(e) => b.fail(e),
        }
    }
    let table = spec.table.as_ref().map(|t| {
        let columns: Vec<String> = t.columns.iter().map(|(n, _)| n.to_string()).collect();
        let mut per_arc = Vec::new();
        for (i, params_i) in all_params.iter().enumerate() {
            let (mut st, lt) = b.point_scope(i);
            let mut outs = Vec::new();
            for (name, e) in t.columns.iter() {
                let e = spec.arc[i].table.get(name).unwrap_or(e);
                match st.scalar_expr(src, e, &format!("table column {name}")) {
                    Ok(x) => outs.push(x),
                    Err(err) => {
                        b.fail(err);
                        outs.push(st.g.constant(f64::NAN));
                    }
                }
            }
            per_arc.push(PointFn {
                tape: st.tape(&outs).fixing(&b.settings.values()),
                layout: lt,
                grad_slots: Vec::new(),
                settings: b.settings.values(),
                params: params_i.clone(),
            });
        }
        for arc in &spec.arc {
            for (name, e) in arc.table.iter() {
                if !columns.iter().any(|c| c == name) {
                    b.fail(src.error(
                        e,
                        &format!("arc {} table", arc.name.get_ref()),
                        format!("`{}` is not a column of `[table]`", short(name)),
                    ));
                }
            }
        }
        for u in &t.unwrap_degrees {
            if !columns.contains(u) {
                b.fail(MissionError::at(
                    &src.file,
                    0,
                    "table",
                    format!(
                        "`unwrap_degrees` names `{}`, which is not a column",
                        short(u)
                    ),
                ));
            }
        }
        TablePlan {
            unwrap: columns
                .iter()
                .map(|c| t.unwrap_degrees.contains(c))
                .collect(),
            columns,
            per_arc,
            per_step: t.per_step.unwrap_or(8).clamp(1, 1000),
        }
    });

    // Integration tolerances.
    let rtol = match &spec.integrator.rtol {
        Some(t) => b.setting_value(t, "integrator rtol"),
        None => Some(1e-12),
    };
    let atol = match &spec.integrator.atol {
        Some(t) => b.setting_value(t, "integrator atol"),
        None => rtol,
    };
    let (rtol, atol) = (rtol.unwrap_or(1e-12), atol.unwrap_or(1e-12));
    if !((1e-15..=1e-2).contains(&rtol) && atol > 0.0 && atol.is_finite()) {
        b.fail(MissionError::at(&src.file, 0, "integrator", format!("rtol = {rtol} must be in [1e-15, 1e-2] and atol = {atol} must be positive (a zero atol fails on any component that is exactly zero)")));
    }

    let unknowns: Vec<Unknown> = b
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let scale = spec.unknown.get(j).map_or(1.0, |u| u.scale);
            Unknown::new(name.clone(), scale)
        })
        .collect();
    let guess: Vec<f64> = spec
        .unknown
        .iter()
        .map(|u| b.settings.get(u.name.get_ref()).unwrap_or(u.guess))
        .collect();
    if !b.errors.is_empty() || arc_plans.len() != spec.arc.len() {
        return None;
    }
    Some(Plan {
        t0: t0?,
        initial: Arc::new(initial),
        arcs: arc_plans,
        unknowns,
        guess,
        n_declared: b.n_declared,
        conditions,
        multipliers,
        figures,
        objective: objective_plan,
        table,
        options: Options::new(rtol, atol),
    })
}
