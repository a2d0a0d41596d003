//! Substituting expressions for variables.

use std::collections::HashMap;

use super::{FastMap, Graph, Id, Node, Var};

impl Graph {
    /// `roots` with every variable `v` of `map` replaced by `map[v]`, rebuilt through the
    /// simplifying constructors. Nodes that depend on no replaced variable are kept as they are,
    /// so only the cone above the replaced variables is rebuilt.
    pub fn substitute(&mut self, roots: &[Id], map: &HashMap<Var, Id>) -> Vec<Id> {
        let mut new: FastMap<Id, Id> = FastMap::default();
        for id in self.reachable(roots) {
            if !map.keys().any(|&v| self.depends_on(id, v)) {
                continue;
            }
            let r = |x: Id| new.get(&x).copied().unwrap_or(x);
            let out = match self.node(id) {
                Node::Const(_) => id,
                Node::Var(v) => map.get(&v).copied().unwrap_or(id),
                Node::Add(a, b) => self.add(r(a), r(b)),
                Node::Sub(a, b) => self.sub(r(a), r(b)),
                Node::Mul(a, b) => self.mul(r(a), r(b)),
                Node::Div(a, b) => self.div(r(a), r(b)),
                Node::Neg(a) => self.neg(r(a)),
                Node::Sin(a) => self.sin(r(a)),
                Node::Cos(a) => self.cos(r(a)),
                Node::Sign(a) => self.sign(r(a)),
                Node::Tanh(a) => self.tanh(r(a)),
            };
            new.insert(id, out);
        }
        roots
            .iter()
            .map(|x| new.get(x).copied().unwrap_or(*x))
            .collect()
    }
}
