//! Common-subexpression elimination: a straight-line program for several outputs.
//!
//! The graph is already a DAG with every subexpression stored once (hash-consing
//! *is* the elimination); a [`Program`] schedules the nodes reachable from the
//! outputs in topological order and decides how each is spelled: a node used
//! more than once becomes a temporary (`let tK = ...;`, computed once), a node
//! used once is written inline where it is used (unless that would nest more
//! than 16 operations deep), and constants and symbols are always inline. The program owns a copy of the nodes it needs, so the graph
//! may keep growing after it is built.

use crate::eval::eval_node;
use crate::ir::{ExprId, Graph, Node, Sym, SymKind};

/// Deepest nesting of operations written inline in one expression.
const MAX_INLINE_DEPTH: usize = 16;

/// A CSE'd straight-line schedule computing `outputs` (see the module docs).
#[derive(Debug, Clone)]
pub struct Program {
    /// Reachable nodes in topological order; operands are local indices.
    pub(crate) nodes: Vec<Node>,
    /// `temp[i]`: the temporary number of local node `i`, if it is shared.
    pub(crate) temp: Vec<Option<usize>>,
    /// Local node of each output.
    pub(crate) outputs: Vec<ExprId>,
    /// Names and kinds of every symbol of the graph, by `Sym` index.
    pub(crate) syms: Vec<(String, SymKind)>,
    /// The graph node of each local node.
    pub(crate) origin: Vec<ExprId>,
    n_temps: usize,
}

impl Program {
    /// Schedules the nodes reachable from `outputs`.
    pub fn new(g: &Graph, outputs: &[ExprId]) -> Program {
        let order = g.reachable(outputs);
        let local = |e: ExprId| ExprId(order.binary_search(&e).expect("reachable") as u32);
        let nodes: Vec<Node> = order
            .iter()
            .map(|&e| match g.node(e) {
                Node::Neg(a) => Node::Neg(local(a)),
                Node::Powi(a, n) => Node::Powi(local(a), n),
                Node::Call(f, a) => Node::Call(f, local(a)),
                Node::Bin(op, a, b) => Node::Bin(op, local(a), local(b)),
                leaf => leaf,
            })
            .collect();
        let outputs: Vec<ExprId> = outputs.iter().map(|&e| local(e)).collect();
        let mut uses = vec![0usize; nodes.len()];
        for c in nodes
            .iter()
            .flat_map(|n| n.children())
            .chain(outputs.iter().copied())
        {
            uses[c.index()] += 1;
        }
        // A temporary for every shared operation, and for any operation whose
        // inlined expression would nest deeper than MAX_INLINE_DEPTH (which keeps
        // printed equations readable and the printers' recursion shallow).
        let mut n_temps = 0;
        let mut temp = vec![None; nodes.len()];
        let mut depth = vec![0usize; nodes.len()];
        for (i, n) in nodes.iter().enumerate() {
            if n.is_leaf() {
                continue;
            }
            let d = 1 + n.children().map(|c| depth[c.index()]).max().unwrap_or(0);
            if uses[i] > 1 || d > MAX_INLINE_DEPTH {
                temp[i] = Some(n_temps);
                n_temps += 1;
            } else {
                depth[i] = d;
            }
        }
        let syms = g.syms.iter().map(|s| (s.name.clone(), s.kind)).collect();
        Program {
            nodes,
            temp,
            outputs,
            syms,
            n_temps,
            origin: order,
        }
    }

    /// Number of temporaries (shared subexpressions computed once).
    pub fn len_temps(&self) -> usize {
        self.n_temps
    }

    /// Number of outputs.
    pub fn len_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of operations the program performs (non-leaf nodes, each once).
    pub fn len_ops(&self) -> usize {
        self.nodes.iter().filter(|n| !n.is_leaf()).count()
    }

    /// Number of distinct nodes (operations, symbols and constants).
    pub fn len_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Symbols the program reads, in declaration order.
    pub fn symbols(&self) -> Vec<Sym> {
        let mut s: Vec<Sym> = self
            .nodes
            .iter()
            .filter_map(|n| match n {
                Node::Sym(s) => Some(*s),
                _ => None,
            })
            .collect();
        s.sort_unstable();
        s
    }

    /// Runs the schedule (the reference for what the emitted code computes).
    pub fn eval(&self, env: &dyn Fn(Sym) -> f64) -> Vec<f64> {
        let mut val = Vec::with_capacity(self.nodes.len());
        for &n in &self.nodes {
            let v = eval_node(n, env, |c| val[c.index()]);
            val.push(v);
        }
        self.outputs.iter().map(|o| val[o.index()]).collect()
    }

    /// Name of symbol `s` (as declared in the graph).
    pub fn sym_name(&self, s: Sym) -> &str {
        &self.syms[s.index()].0
    }

    /// Local nodes that start a statement: the temporaries in order.
    pub(crate) fn temps(&self) -> impl Iterator<Item = (usize, ExprId)> + '_ {
        self.temp
            .iter()
            .enumerate()
            .filter_map(|(i, t)| t.map(|k| (k, ExprId(i as u32))))
    }
}
