//! Where a mission's expressions are read: the file they come from (for
//! messages) and the names they may use (for lowering into the graph).
//!
//! A [`Scope`] is a codegen graph whose symbols are the slots of an input
//! vector, plus the namespace that says which names exist. Names resolve in
//! this order: the model's variables (independent, states, costates,
//! parameters), then the unknowns (where the context allows them), then the
//! settings.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use costate_codegen::model::lower::Value;
use costate_codegen::model::namespace::{lower_expr, Namespace};
use costate_codegen::model::parse::{line_column, parse_expr_str};
use costate_codegen::model::spec::{BinOp, Expr, Shape};
use costate_codegen::{ExprId, FastMap, Graph, Sym, SymKind, Vec3};
use costate_runtime::Model;

use crate::error::line_of;

use crate::spec::Text;
use crate::tape::Tape;
use crate::MissionError;

/// The mission file's name and text.
#[derive(Debug, Clone)]
pub struct Source {
    pub file: String,
    pub text: String,
    /// The mission's `[define]` entries, parsed and expanded in order (see
    /// [`Source::define`]).
    pub defines: Vec<(String, Expr)>,
    /// Every expression text parsed so far, by its text: a plan is built for
    /// every solve and continuation step from the same texts, and parsing
    /// them again was a large part of a plan build.
    parsed: RefCell<HashMap<String, Rc<Expr>>>,
}

/// `e` with every name that `defines` lists replaced by its expression.
fn expand(e: Expr, defines: &[(String, Expr)]) -> Expr {
    if defines.is_empty() {
        return e;
    }
    match e {
        Expr::Name(n) => match defines.iter().find(|(d, _)| *d == n.text) {
            Some((_, x)) => x.clone(),
            None => Expr::Name(n),
        },
        Expr::Number { .. } => e,
        Expr::Neg { arg, loc } => Expr::Neg {
            arg: Box::new(expand(*arg, defines)),
            loc,
        },
        Expr::Binary {
            op,
            lhs,
            rhs,
            op_loc,
        } => Expr::Binary {
            op,
            lhs: Box::new(expand(*lhs, defines)),
            rhs: Box::new(expand(*rhs, defines)),
            op_loc,
        },
        Expr::Call { func, args, loc } => Expr::Call {
            func,
            args: args.into_iter().map(|a| expand(a, defines)).collect(),
            loc,
        },
        Expr::Index {
            base,
            index,
            index_loc,
            loc,
        } => Expr::Index {
            base: Box::new(expand(*base, defines)),
            index,
            index_loc,
            loc,
        },
        Expr::Vector { items, loc } => Expr::Vector {
            items: items.into_iter().map(|a| expand(a, defines)).collect(),
            loc,
        },
    }
}

impl Source {
    /// Line of a declared item in the file (0 for items built in Rust).
    pub fn line(&self, t: &Text) -> usize {
        let span = t.span();
        if span.end == 0 {
            0
        } else {
            line_of(&self.text, span.start)
        }
    }

    pub fn error(&self, t: &Text, item: &str, message: impl Into<String>) -> MissionError {
        MissionError::at(&self.file, self.line(t), item, message)
    }

    /// A source without definitions.
    pub fn new(file: impl Into<String>, text: impl Into<String>) -> Source {
        Source {
            file: file.into(),
            text: text.into(),
            defines: Vec::new(),
            parsed: RefCell::default(),
        }
    }

    /// Adds the definition `name = t` (which may use the earlier ones).
    pub fn define(&mut self, name: &str, t: &Text) -> Result<(), MissionError> {
        let item = format!("define {}", short(name));
        if t.get_ref().contains('=') {
            return Err(self.error(t, &item, "a definition is an expression, without `=`"));
        }
        let e = self.parse(t, &item)?;
        self.defines.push((name.to_string(), e));
        Ok(())
    }

    /// Parses an expression; `a = b` is read as `a - (b)`. Names that
    /// [`Source::define`] defined are replaced by their expressions.
    pub fn parse(&self, t: &Text, item: &str) -> Result<Expr, MissionError> {
        self.parse_shared(t, item).map(|e| (*e).clone())
    }

    /// [`Source::parse`], shared with the cache: the definitions are expanded
    /// when a text is first parsed (they are fixed once the file is read), so
    /// a plan build neither parses nor expands nor copies a text it has seen.
    pub fn parse_shared(&self, t: &Text, item: &str) -> Result<Rc<Expr>, MissionError> {
        if let Some(e) = self.parsed.borrow().get(t.get_ref()) {
            return Ok(Rc::clone(e));
        }
        let e = Rc::new(expand(self.parse_text(t, item)?, &self.defines));
        self.parsed
            .borrow_mut()
            .insert(t.get_ref().clone(), Rc::clone(&e));
        Ok(e)
    }

    fn parse_text(&self, t: &Text, item: &str) -> Result<Expr, MissionError> {
        let text = t.get_ref();
        let at = |e: costate_codegen::model::parse::TextError| {
            let line = self.line(t);
            MissionError::at(
                &self.file,
                if line > 0 { line + e.line - 1 } else { 0 },
                item,
                format!("`{}`: {}", short(text), e.message),
            )
        };
        let bytes = text.as_bytes();
        let eqs: Vec<usize> = (0..bytes.len()).filter(|&i| bytes[i] == b'=').collect();
        if eqs.len() > 1 {
            return Err(self.error(
                t,
                item,
                format!(
                    "`{}`: at most one `=` (write `lhs = rhs` or an expression equal to zero)",
                    short(text)
                ),
            ));
        }
        if let Some(&i) = eqs.first() {
            let (lhs, rhs) = (&text[..i], &text[i + 1..]);
            let lhs = parse_expr_str(lhs).map_err(at)?;
            let rhs = parse_expr_str(rhs).map_err(at)?;
            let loc = lhs.loc();
            return Ok(Expr::Binary {
                op: BinOp::Sub,
                lhs: Box::new(lhs),
                rhs: Box::new(rhs),
                op_loc: loc,
            });
        }
        parse_expr_str(text).map_err(at)
    }
}

/// At most 80 characters of `s`, for messages that echo input.
pub fn short(s: &str) -> String {
    if s.chars().count() <= 80 {
        s.to_string()
    } else {
        let head: String = s.chars().take(77).collect();
        format!("{head}...")
    }
}

/// A graph whose symbols are input slots, with the names that reach them.
pub struct Scope {
    pub g: Graph,
    ns: Namespace,
    env: HashMap<String, Value>,
    slot: FastMap<Sym, usize>,
    pub n_inputs: usize,
    /// Names that exist but may not be used here, with the reason.
    forbidden: HashMap<String, String>,
    /// Values of the `grad(f, x)` calls lowered so far (hidden names).
    n_grads: usize,
}

impl Scope {
    pub fn new(owner: impl Into<String>) -> Self {
        Scope {
            g: Graph::new(),
            ns: Namespace::new(owner),
            env: HashMap::new(),
            slot: FastMap::default(),
            n_inputs: 0,
            forbidden: HashMap::new(),
            n_grads: 0,
        }
    }

    /// Declares a scalar name reading the next input slot; returns the slot.
    pub fn scalar(&mut self, name: &str, kind: SymKind) -> usize {
        let slot = self.n_inputs;
        let e = self.g.symbol(name, kind);
        let s = self.g.sym_of(e).expect("a symbol");
        self.slot.insert(s, slot);
        self.n_inputs += 1;
        self.ns.declare(name, Shape::Scalar);
        self.env.insert(name.to_string(), Value::Scalar(e));
        slot
    }

    /// Declares a 3-vector name reading the next three slots.
    pub fn vector(&mut self, name: &str, kind: SymKind) -> usize {
        let first = self.n_inputs;
        let c = [0, 1, 2].map(|i| {
            let e = self.g.symbol(&format!("{name}[{i}]"), kind);
            let s = self.g.sym_of(e).expect("a symbol");
            self.slot.insert(s, first + i);
            e
        });
        self.n_inputs += 3;
        self.ns.declare(name, Shape::Vector3);
        self.env.insert(name.to_string(), Value::Vector(Vec3(c)));
        first
    }

    /// Declares a name that exists here but may not be used (`H` in a target).
    pub fn forbid(&mut self, name: &str, why: &str) {
        self.forbidden.insert(name.to_string(), why.to_string());
        if !self.ns.contains(name) {
            self.ns.declare(name, Shape::Scalar);
            let nan = self.g.constant(f64::NAN);
            self.env.insert(name.to_string(), Value::Scalar(nan));
        }
    }

    /// Declares the variables of `model` (independent, y slots, p slots) in
    /// the layout `[t, y..., p...]` starting at the next slot.
    pub fn model(&mut self, model: &dyn Model) {
        self.scalar(model.independent(), SymKind::Independent);
        for kind in [SymKind::State, SymKind::Costate] {
            for s in model.states() {
                let name = if kind == SymKind::State {
                    s.name
                } else {
                    s.costate
                };
                match s.shape {
                    costate_runtime::model::Shape::Scalar => self.scalar(name, kind),
                    costate_runtime::model::Shape::Vector3 => self.vector(name, kind),
                };
            }
        }
        for q in model
            .parameters()
            .iter()
            .filter(|q| q.kind == costate_runtime::model::ParamKind::Constant)
            .chain(
                model
                    .parameters()
                    .iter()
                    .filter(|q| q.kind == costate_runtime::model::ParamKind::Input),
            )
        {
            match q.shape {
                costate_runtime::model::Shape::Scalar => self.scalar(q.name, SymKind::Param),
                costate_runtime::model::Shape::Vector3 => self.vector(q.name, SymKind::Param),
            };
        }
    }

    /// Reads `t` as a scalar expression of this scope's names.
    pub fn scalar_expr(
        &mut self,
        src: &Source,
        t: &Text,
        item: &str,
    ) -> Result<ExprId, MissionError> {
        match self.expr(src, t, item)? {
            Value::Scalar(e) => Ok(e),
            Value::Vector(_) => Err(src.error(
                t,
                item,
                format!(
                    "`{}` is a 3-vector; a scalar is needed here",
                    short(t.get_ref())
                ),
            )),
        }
    }

    /// Reads `t` as an expression of this scope's names.
    ///
    /// `grad(f, x)` is the derivative of the scalar expression `f` with respect
    /// to the variable `x` of this scope (a scalar, or a 3-vector whose gradient
    /// is a 3-vector), formed exactly in the graph.
    pub fn expr(&mut self, src: &Source, t: &Text, item: &str) -> Result<Value, MissionError> {
        let e = src.parse_shared(t, item)?;
        if let Some((name, why)) = first_forbidden(&e, &self.forbidden) {
            return Err(src.error(t, item, format!("`{name}` cannot be used here: {why}")));
        }
        if !has_grad(&e) {
            return self.lower_checked(&e, src, t, item);
        }
        let e = self.lower_grads((*e).clone(), src, t, item)?;
        self.lower_checked(&e, src, t, item)
    }

    /// Replaces every `grad(f, x)` in `e` (innermost first) by a hidden name
    /// bound to its value.
    fn lower_grads(
        &mut self,
        e: Expr,
        src: &Source,
        t: &Text,
        item: &str,
    ) -> Result<Expr, MissionError> {
        Ok(match e {
            Expr::Call { func, args, loc } if func.text == "grad" => {
                let mut args = args
                    .into_iter()
                    .map(|a| self.lower_grads(a, src, t, item))
                    .collect::<Result<Vec<_>, _>>()?;
                let bad = |why: &str| {
                    src.error(
                        t,
                        item,
                        format!("`{}`: grad(f, x): {why}", short(t.get_ref())),
                    )
                };
                if args.len() != 2 {
                    return Err(bad("two arguments, a scalar expression and a variable"));
                }
                let x = match args.pop() {
                    Some(Expr::Name(n)) => n.text,
                    _ => return Err(bad("the second argument is a variable's name")),
                };
                let f = args.pop().expect("two arguments");
                let syms: Vec<Sym> = match self.env.get(&x) {
                    Some(Value::Scalar(e)) => self.g.sym_of(*e).into_iter().collect(),
                    Some(Value::Vector(v)) => {
                        v.0.iter().filter_map(|&c| self.g.sym_of(c)).collect()
                    }
                    None => Vec::new(),
                };
                let vector = matches!(self.env.get(&x), Some(Value::Vector(_)));
                if syms.len() != if vector { 3 } else { 1 } {
                    return Err(bad(&format!("`{}` is not a variable here", short(&x))));
                }
                let fv = match self.lower_checked(&f, src, t, item)? {
                    Value::Scalar(e) => e,
                    Value::Vector(_) => return Err(bad("the first argument is a scalar")),
                };
                let d: Vec<ExprId> = syms.iter().map(|&s| self.g.derivative(fv, s)).collect();
                let name = format!("grad#{}", self.n_grads);
                self.n_grads += 1;
                let (value, shape) = if vector {
                    (Value::Vector(Vec3([d[0], d[1], d[2]])), Shape::Vector3)
                } else {
                    (Value::Scalar(d[0]), Shape::Scalar)
                };
                self.ns.declare(&name, shape);
                self.env.insert(name.clone(), value);
                Expr::Name(costate_codegen::model::spec::Name { text: name, loc })
            }
            Expr::Call { func, args, loc } => Expr::Call {
                func,
                args: args
                    .into_iter()
                    .map(|a| self.lower_grads(a, src, t, item))
                    .collect::<Result<Vec<_>, _>>()?,
                loc,
            },
            Expr::Neg { arg, loc } => Expr::Neg {
                arg: Box::new(self.lower_grads(*arg, src, t, item)?),
                loc,
            },
            Expr::Binary {
                op,
                lhs,
                rhs,
                op_loc,
            } => Expr::Binary {
                op,
                lhs: Box::new(self.lower_grads(*lhs, src, t, item)?),
                rhs: Box::new(self.lower_grads(*rhs, src, t, item)?),
                op_loc,
            },
            Expr::Index {
                base,
                index,
                index_loc,
                loc,
            } => Expr::Index {
                base: Box::new(self.lower_grads(*base, src, t, item)?),
                index,
                index_loc,
                loc,
            },
            Expr::Vector { items, loc } => Expr::Vector {
                items: items
                    .into_iter()
                    .map(|a| self.lower_grads(a, src, t, item))
                    .collect::<Result<Vec<_>, _>>()?,
                loc,
            },
            other => other,
        })
    }

    /// Checks the names and shapes of `e` and lowers it into the graph.
    fn lower_checked(
        &mut self,
        e: &Expr,
        src: &Source,
        t: &Text,
        item: &str,
    ) -> Result<Value, MissionError> {
        if let Err(errors) = self.ns.check(e) {
            let first = &errors[0];
            let (line, _) = line_column(first.loc.start);
            let base = src.line(t);
            return Err(MissionError::at(
                &src.file,
                if base > 0 {
                    base + line.saturating_sub(1)
                } else {
                    0
                },
                item,
                format!("`{}`: {}", short(t.get_ref()), first.message),
            ));
        }
        Ok(lower_expr(&mut self.g, &self.env, e))
    }

    /// Whether `e` depends on any input slot in `slots`.
    pub fn depends_on_slots(&self, e: ExprId, slots: std::ops::Range<usize>) -> bool {
        self.g
            .free_symbols(e)
            .into_iter()
            .any(|s| slots.contains(&self.slot[&s]))
    }

    /// The symbol reading input `slot`, if one was declared.
    pub fn sym_at(&self, slot: usize) -> Option<Sym> {
        self.slot.iter().find(|(_, &k)| k == slot).map(|(s, _)| *s)
    }

    /// `d e / d input[slot]` (zero when the slot is not used).
    pub fn derivative(&mut self, e: ExprId, slot: usize) -> ExprId {
        match self.sym_at(slot) {
            Some(s) => self.g.derivative(e, s),
            None => self.g.constant(0.0),
        }
    }

    /// Compiles `roots` to a tape over this scope's inputs.
    pub fn tape(&self, roots: &[ExprId]) -> Tape {
        Tape::new(&self.g, roots, &|s| self.slot[&s])
    }

    /// The value of a name declared in this scope.
    pub fn value(&self, name: &str) -> Option<Value> {
        self.env.get(name).copied()
    }
}

/// Whether `e` calls `grad` anywhere.
fn has_grad(e: &Expr) -> bool {
    match e {
        Expr::Call { func, args, .. } => func.text == "grad" || args.iter().any(has_grad),
        Expr::Neg { arg, .. } => has_grad(arg),
        Expr::Binary { lhs, rhs, .. } => has_grad(lhs) || has_grad(rhs),
        Expr::Index { base, .. } => has_grad(base),
        Expr::Vector { items, .. } => items.iter().any(has_grad),
        Expr::Number { .. } | Expr::Name(_) => false,
    }
}

fn first_forbidden(e: &Expr, forbidden: &HashMap<String, String>) -> Option<(String, String)> {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Name(n) => {
                if let Some(why) = forbidden.get(&n.text) {
                    return Some((n.text.clone(), why.clone()));
                }
            }
            Expr::Number { .. } => {}
            Expr::Neg { arg, .. } => stack.push(arg),
            Expr::Binary { lhs, rhs, .. } => {
                stack.push(lhs);
                stack.push(rhs);
            }
            Expr::Call { args, .. } | Expr::Vector { items: args, .. } => stack.extend(args),
            Expr::Index { base, .. } => stack.push(base),
        }
    }
    None
}
