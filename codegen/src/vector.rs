//! 3-vectors as triples of scalar nodes: the papers write their equations with
//! dot, cross, norm and unit vectors, and a triple keeps each component an
//! ordinary node (so derivatives and CSE need no vector cases).

use crate::ir::{ExprId, Graph, SymKind};

/// A 3-vector of scalar expressions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Vec3(pub [ExprId; 3]);

impl Vec3 {
    /// Component `i` (0, 1 or 2).
    pub fn at(self, i: usize) -> ExprId {
        self.0[i]
    }
}

impl std::ops::Index<usize> for Vec3 {
    type Output = ExprId;
    fn index(&self, i: usize) -> &ExprId {
        &self.0[i]
    }
}

impl Graph {
    /// Three scalar symbols named `name[0]`, `name[1]`, `name[2]`.
    pub fn vector_symbol(&mut self, name: &str, kind: SymKind) -> Vec3 {
        Vec3([0, 1, 2].map(|i| self.symbol(&format!("{name}[{i}]"), kind)))
    }
    pub fn vconst(&mut self, c: [f64; 3]) -> Vec3 {
        Vec3(c.map(|c| self.constant(c)))
    }
    pub fn vadd(&mut self, u: Vec3, v: Vec3) -> Vec3 {
        Vec3([0, 1, 2].map(|i| self.add(u[i], v[i])))
    }
    pub fn vsub(&mut self, u: Vec3, v: Vec3) -> Vec3 {
        Vec3([0, 1, 2].map(|i| self.sub(u[i], v[i])))
    }
    pub fn vneg(&mut self, u: Vec3) -> Vec3 {
        Vec3(u.0.map(|x| self.neg(x)))
    }
    /// Scalar times vector.
    pub fn scale(&mut self, s: ExprId, u: Vec3) -> Vec3 {
        Vec3(u.0.map(|x| self.mul(s, x)))
    }
    pub fn dot(&mut self, u: Vec3, v: Vec3) -> ExprId {
        let p = [0, 1, 2].map(|i| self.mul(u[i], v[i]));
        let s = self.add(p[0], p[1]);
        self.add(s, p[2])
    }
    pub fn cross(&mut self, u: Vec3, v: Vec3) -> Vec3 {
        Vec3([0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let a = self.mul(u[j], v[k]);
            let b = self.mul(u[k], v[j]);
            self.sub(a, b)
        }))
    }
    /// Euclidean norm `sqrt(u . u)`.
    pub fn norm(&mut self, u: Vec3) -> ExprId {
        let d = self.dot(u, u);
        self.sqrt(d)
    }
    /// `u / |u|` (each component divided by the one shared norm node).
    pub fn unit(&mut self, u: Vec3) -> Vec3 {
        let n = self.norm(u);
        Vec3(u.0.map(|x| self.div(x, n)))
    }
}
