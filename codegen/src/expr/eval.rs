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
        self.eval_order(&order, inputs, &mut values);
        roots.iter().map(|r| values[r.index()]).collect()
    }

    /// [`Graph::eval`] at each of `states`, bit for bit, with the nodes to evaluate found
    /// once rather than once per state (the base parameters evaluate the regressor at a
    /// hundred states).
    ///
    /// # Panics
    /// If a variable index is out of range of a state.
    pub fn eval_many(&self, roots: &[Id], states: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let order = self.reachable(roots);
        let mut values = vec![0.0; self.len()];
        states
            .iter()
            .map(|inputs| {
                self.eval_order(&order, inputs, &mut values);
                roots.iter().map(|r| values[r.index()]).collect()
            })
            .collect()
    }

    /// Sets `values[id]` for every node of `order` (topological, closed under operands).
    fn eval_order(&self, order: &[Id], inputs: &[f64], values: &mut [f64]) {
        for &id in order {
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
    }
}

#[cfg(test)]
mod tests {
    use super::super::Var;
    use super::*;

    /// `eval_many` is `eval` at each state, bit for bit, though it reuses one value buffer.
    #[test]
    fn eval_many_equals_eval_at_each_state() {
        let mut g = Graph::new();
        let x: Vec<Id> = (0..3).map(|i| g.var(Var(i))).collect();
        let s = g.sin(x[0]);
        let c = g.cos(x[1]);
        let p = g.mul(s, c);
        let q = g.div(p, x[2]);
        let t = g.tanh(q);
        let sg = g.sign(x[1]);
        let k = g.c(0.37);
        let r = g.sub(k, t);
        let n = g.neg(r);
        let roots = [n, sg, q, x[2]];
        let mut rng = symdyn_runtime::rng::SplitMix64::new(7);
        let states: Vec<Vec<f64>> = (0..50)
            .map(|_| (0..3).map(|_| rng.uniform(-3.0, 3.0)).collect())
            .collect();
        let many = g.eval_many(&roots, &states);
        for (state, values) in states.iter().zip(&many) {
            let one = g.eval(&roots, state);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(values), bits(&one));
        }
    }
}
