//! The expression arena: nodes, symbols and hash-consing.
//!
//! Every node is stored once (`Graph::intern` looks it up before adding it), so
//! two structurally identical expressions are the same [`ExprId`]. Children are
//! always interned before their parents, hence **a child's id is smaller than
//! its parent's**: ascending id order is a topological order, which lets every
//! pass (differentiation, substitution, evaluation, scheduling) run as a plain
//! loop instead of a recursion.

use crate::fast_hash::FastMap;
use std::hash::{Hash, Hasher};

/// Handle of an expression node in a [`Graph`] (a `Copy` index).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub(crate) u32);

impl ExprId {
    /// Position of the node in its graph's arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Handle of a named scalar symbol in a [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub(crate) u32);

impl Sym {
    /// Position of the symbol in its graph's symbol table (declaration order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a symbol stands for; codegen only records it (for readers, printers and
/// `free_symbols` filters), it does not change any rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SymKind {
    /// The independent variable (`t`, `phi`).
    Independent,
    State,
    Costate,
    /// Constant along an arc.
    Param,
    /// Supplied by the runtime as a function of the independent variable.
    Input,
    /// Held fixed while the canonical equations are formed, then replaced by its law.
    Control,
    Other,
}

/// Unary functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    Sqrt,
    Exp,
    Ln,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Abs,
    /// `f64::signum`: `+1` for `+0.0` and positive numbers, `-1` for `-0.0` and negative ones.
    Sign,
}

impl Func {
    /// All unary functions (for tests and generators).
    pub const ALL: [Func; 14] = [
        Func::Sqrt,
        Func::Exp,
        Func::Ln,
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Abs,
        Func::Sign,
    ];

    /// The Rust method name, also used by the text printer.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Abs => "abs",
            Func::Sign => "signum",
        }
    }

    /// Reference semantics (the emitted `f64` code calls the same methods).
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Abs => x.abs(),
            Func::Sign => x.signum(),
        }
    }
}

/// Binary operators and functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Op2 {
    Add,
    Sub,
    Mul,
    Div,
    /// Real power `a^b` (`f64::powf`).
    Powf,
    /// `atan2(y, x)` with the first operand `y`.
    Atan2,
    /// `f64::min`.
    Min,
    /// `f64::max`.
    Max,
}

impl Op2 {
    /// Reference semantics.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Op2::Add => a + b,
            Op2::Sub => a - b,
            Op2::Mul => a * b,
            Op2::Div => a / b,
            Op2::Powf => a.powf(b),
            Op2::Atan2 => a.atan2(b),
            Op2::Min => a.min(b),
            Op2::Max => a.max(b),
        }
    }

    /// Whether `a op b == b op a`, so that operands can be put in a canonical order.
    pub fn commutes(self) -> bool {
        matches!(self, Op2::Add | Op2::Mul | Op2::Min | Op2::Max)
    }
}

/// One node of the DAG. Constants compare by bit pattern (after `-0.0` and NaN
/// are normalized by [`Graph::constant`]).
#[derive(Debug, Clone, Copy)]
pub enum Node {
    Const(f64),
    Sym(Sym),
    Neg(ExprId),
    /// Integer power `x^n` (`powi`).
    Powi(ExprId, i32),
    Call(Func, ExprId),
    Bin(Op2, ExprId, ExprId),
}

impl Node {
    fn key(&self) -> (u8, u64, u64) {
        match *self {
            Node::Const(c) => (0, c.to_bits(), 0),
            Node::Sym(s) => (1, s.0 as u64, 0),
            Node::Neg(a) => (2, a.0 as u64, 0),
            Node::Powi(a, n) => (3, a.0 as u64, n as u32 as u64),
            Node::Call(f, a) => (16 + f as u8, a.0 as u64, 0),
            Node::Bin(op, a, b) => (64 + op as u8, a.0 as u64, b.0 as u64),
        }
    }

    /// The operands, in order.
    pub fn children(&self) -> impl Iterator<Item = ExprId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Sym(_) => (None, None),
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => (Some(a), None),
            Node::Bin(_, a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    /// Constants and symbols.
    pub fn is_leaf(&self) -> bool {
        matches!(self, Node::Const(_) | Node::Sym(_))
    }
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl Eq for Node {}

impl Hash for Node {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.key().hash(state)
    }
}

#[derive(Debug, Clone)]
pub(crate) struct SymInfo {
    pub name: String,
    pub kind: SymKind,
    pub expr: ExprId,
}

/// Hash-consed arena of expression nodes over named symbols.
///
/// All constructors (`add`, `mul`, `sin`, ... in [`crate::ops`]) apply the local
/// rewrite rules of [`crate::simplify`] before interning.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: FastMap<Node, ExprId>,
    pub(crate) syms: Vec<SymInfo>,
    sym_index: FastMap<String, Sym>,
    /// `(node, wrt) -> derivative`; valid forever because nodes never change.
    pub(crate) diff_memo: FastMap<(ExprId, Sym), ExprId>,
}

impl Graph {
    pub fn new() -> Self {
        Self::default()
    }

    /// Interns `node` exactly as given, without simplification. The public
    /// constructors should be preferred; this exists so that tests can build
    /// unsimplified trees and check the rewrite rules against them.
    pub fn raw(&mut self, node: Node) -> ExprId {
        let node = match node {
            Node::Const(c) => Node::Const(normalize(c)),
            n => n,
        };
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        debug_assert!(node.children().all(|c| c.index() < self.nodes.len()));
        let id = ExprId(u32::try_from(self.nodes.len()).expect("more than 2^32 nodes"));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// Whether `node` is already interned.
    pub(crate) fn index_has(&self, node: &Node) -> bool {
        self.index.contains_key(node)
    }

    /// The id of `node` if it is already interned.
    pub(crate) fn index_get(&self, node: &Node) -> Option<ExprId> {
        self.index.get(node).copied()
    }

    /// The node behind `e`.
    pub fn node(&self, e: ExprId) -> Node {
        self.nodes[e.index()]
    }

    /// Number of nodes in the arena (including unreachable ones).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the arena is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// A numeric constant (`-0.0` is stored as `0.0` and every NaN as one NaN).
    pub fn constant(&mut self, c: f64) -> ExprId {
        self.raw(Node::Const(c))
    }

    /// The constant value of `e`, if it is a constant.
    pub fn as_const(&self, e: ExprId) -> Option<f64> {
        match self.node(e) {
            Node::Const(c) => Some(c),
            _ => None,
        }
    }

    pub(crate) fn is_const(&self, e: ExprId, c: f64) -> bool {
        self.as_const(e) == Some(c)
    }

    /// The scalar symbol `name`; declaring an existing name again returns the
    /// existing symbol (its kind stays the first one given).
    pub fn symbol(&mut self, name: &str, kind: SymKind) -> ExprId {
        if let Some(&s) = self.sym_index.get(name) {
            return self.syms[s.index()].expr;
        }
        let s = Sym(self.syms.len() as u32);
        let expr = self.raw(Node::Sym(s));
        self.syms.push(SymInfo {
            name: name.to_owned(),
            kind,
            expr,
        });
        self.sym_index.insert(name.to_owned(), s);
        expr
    }

    /// The symbol `e` is, if it is one.
    pub fn sym_of(&self, e: ExprId) -> Option<Sym> {
        match self.node(e) {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// The symbol called `name`, if declared.
    pub fn sym(&self, name: &str) -> Option<Sym> {
        self.sym_index.get(name).copied()
    }

    pub fn sym_name(&self, s: Sym) -> &str {
        &self.syms[s.index()].name
    }

    pub fn sym_kind(&self, s: Sym) -> SymKind {
        self.syms[s.index()].kind
    }

    /// The expression node of symbol `s`.
    pub fn sym_expr(&self, s: Sym) -> ExprId {
        self.syms[s.index()].expr
    }

    /// All declared symbols, in declaration order.
    pub fn symbols(&self) -> impl Iterator<Item = Sym> {
        (0..self.syms.len() as u32).map(Sym)
    }

    /// Nodes reachable from `roots`, in ascending (topological) order. The
    /// search does not descend below nodes for which `stop` is true (they are
    /// still listed).
    pub(crate) fn reachable_until(
        &self,
        roots: &[ExprId],
        stop: impl Fn(ExprId) -> bool,
    ) -> Vec<ExprId> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<ExprId> = roots.to_vec();
        let mut out = Vec::new();
        while let Some(e) = stack.pop() {
            if std::mem::replace(&mut seen[e.index()], true) {
                continue;
            }
            out.push(e);
            if !stop(e) {
                stack.extend(self.node(e).children());
            }
        }
        out.sort_unstable();
        out
    }

    /// Nodes reachable from `roots`, in ascending (topological) order.
    pub fn reachable(&self, roots: &[ExprId]) -> Vec<ExprId> {
        self.reachable_until(roots, |_| false)
    }

    /// Size of the DAG below `roots`: distinct reachable nodes, leaves included.
    pub fn dag_size(&self, roots: &[ExprId]) -> usize {
        self.reachable(roots).len()
    }

    /// Size the expressions would have as trees, without any sharing (saturating).
    pub fn tree_size(&self, roots: &[ExprId]) -> u64 {
        let order = self.reachable(roots);
        let mut size: FastMap<ExprId, u64> =
            FastMap::with_capacity_and_hasher(order.len(), Default::default());
        for &e in &order {
            let s = self
                .node(e)
                .children()
                .fold(1u64, |acc, c| acc.saturating_add(size[&c]));
            size.insert(e, s);
        }
        roots
            .iter()
            .fold(0u64, |acc, r| acc.saturating_add(size[r]))
    }
}

fn normalize(c: f64) -> f64 {
    if c == 0.0 {
        0.0
    } else if c.is_nan() {
        f64::NAN
    } else {
        c
    }
}
