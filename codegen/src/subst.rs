//! Substitution of symbols by expressions, and dependency queries.

use crate::fast_hash::FastMap;

use crate::ir::{ExprId, Graph, Node, Sym};

impl Graph {
    /// Replaces every symbol `s` of `map` by its expression, all at once (a
    /// replacement is not itself substituted again), rebuilding the result
    /// through the simplifying constructors.
    pub fn substitute(&mut self, e: ExprId, map: &[(Sym, ExprId)]) -> ExprId {
        self.substitute_all(&[e], map)[0]
    }

    /// [`Graph::substitute`] for several roots sharing one rebuild.
    pub fn substitute_all(&mut self, roots: &[ExprId], map: &[(Sym, ExprId)]) -> Vec<ExprId> {
        let by_sym: FastMap<Sym, ExprId> = map.iter().copied().collect();
        let mut new: FastMap<ExprId, ExprId> = FastMap::default();
        for n in self.reachable(roots) {
            let node = self.node(n);
            // Rebuilding a node made by the constructors from unchanged operands
            // gives the node itself, so only what the map touches changes.
            let m = match node {
                Node::Sym(s) => by_sym.get(&s).copied().unwrap_or(n),
                _ => self.rebuild(node, |c| new[&c]),
            };
            new.insert(n, m);
        }
        roots.iter().map(|r| new[r]).collect()
    }

    /// Whether `e` contains the symbol `s`.
    pub fn depends_on(&self, e: ExprId, s: Sym) -> bool {
        let target = self.sym_expr(s);
        self.reachable(&[e]).binary_search(&target).is_ok()
    }

    /// The symbols `e` contains, in declaration order.
    pub fn free_symbols(&self, e: ExprId) -> Vec<Sym> {
        let mut syms: Vec<Sym> = self
            .reachable(&[e])
            .into_iter()
            .filter_map(|n| self.sym_of(n))
            .collect();
        syms.sort_unstable();
        syms
    }
}
