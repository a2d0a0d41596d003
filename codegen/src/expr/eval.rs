//! Numeric evaluation of a graph (an interpreter, used by tests and by `symdyn eval` on robot
//! files that are not compiled in).

use super::{Graph, Id, Node};

impl Graph {
    /// Evaluates `roots` with variable `v` set to `inputs[v]`.
    ///
    /// # Panics
    /// If a variable index is out of range of `inputs`.
    pub fn eval(&self, roots: &[Id], inputs: &[f64]) -> Vec<f64> {
        let order = self.reachable(roots);
        let mut values = vec![0.0; self.len()];
        for id in order {
            let v = |x: Id| values[x.index()];
            values[id.index()] = match self.node(id) {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Var(var) => inputs[var.0 as usize],
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
                Node::Sign(a) => super::graph::sign(v(a)),
                Node::Tanh(a) => v(a).tanh(),
            };
        }
        roots.iter().map(|r| values[r.index()]).collect()
    }
}
