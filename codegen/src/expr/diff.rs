//! Memoized forward-mode symbolic differentiation.

use super::{FastMap, FastSet, Graph, Id, Node, Var};

/// A derivative operator `D = Σ_v seed(v) · ∂/∂v`, applied to nodes of a graph with memoization.
///
/// With a single seed `v ↦ 1` it is the partial derivative ∂/∂v; with seeds `qᵢ ↦ q̇ᵢ` it is
/// the time derivative along a trajectory. Nodes that depend on no seeded variable have
/// derivative 0 without being visited, which keeps derivatives of deep chains cheap.
#[derive(Debug, Clone)]
pub struct Derivatives {
    seeds: FastMap<Var, Id>,
    mask: u64,
    memo: FastMap<Id, Id>,
}

impl Derivatives {
    /// The partial derivative with respect to `v`.
    pub fn partial(g: &mut Graph, v: Var) -> Derivatives {
        let one = g.one();
        Derivatives::directional(&[(v, one)])
    }

    /// The directional derivative `Σ seedᵢ · ∂/∂vᵢ`.
    pub fn directional(seeds: &[(Var, Id)]) -> Derivatives {
        let mask = seeds
            .iter()
            .fold(0u64, |m, (v, _)| m | (1u64 << v.0.min(63)));
        Derivatives {
            seeds: seeds.iter().copied().collect(),
            mask,
            memo: FastMap::default(),
        }
    }

    fn depends(&self, g: &Graph, id: Id) -> bool {
        self.seeds.keys().any(|&v| g.depends_on(id, v)) && self.mask != 0
    }

    /// The derivative of `root`.
    pub fn of(&mut self, g: &mut Graph, root: Id) -> Id {
        if let Some(&d) = self.memo.get(&root) {
            return d;
        }
        // Visit the cone of `root` that depends on a seeded variable and is not yet known, in
        // topological order; no recursion, so deep graphs cannot overflow the stack.
        let mut todo = Vec::new();
        let mut stack = vec![root];
        let mut seen = FastSet::default();
        while let Some(id) = stack.pop() {
            if self.memo.contains_key(&id) || !seen.insert(id) {
                continue;
            }
            if !self.depends(g, id) {
                let z = g.zero();
                self.memo.insert(id, z);
                continue;
            }
            todo.push(id);
            stack.extend(g.node(id).operands());
        }
        todo.sort_unstable();
        for id in todo {
            let d = self.rule(g, id);
            self.memo.insert(id, d);
        }
        self.memo[&root]
    }

    fn rule(&mut self, g: &mut Graph, id: Id) -> Id {
        let d = |s: &Self, x: Id| s.memo[&x];
        match g.node(id) {
            Node::Const(_) => g.zero(),
            Node::Var(v) => match self.seeds.get(&v) {
                Some(&s) => s,
                None => g.zero(),
            },
            Node::Add(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                g.add(da, db)
            }
            Node::Sub(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                g.sub(da, db)
            }
            Node::Mul(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                let l = g.mul(da, b);
                let r = g.mul(a, db);
                g.add(l, r)
            }
            Node::Div(a, b) => {
                // d(a/b) = (da − (a/b)·db) / b reuses the quotient itself.
                let (da, db) = (d(self, a), d(self, b));
                let t = g.mul(id, db);
                let n = g.sub(da, t);
                g.div(n, b)
            }
            Node::Neg(a) => {
                let da = d(self, a);
                g.neg(da)
            }
            Node::Sin(a) => {
                let da = d(self, a);
                let c = g.cos(a);
                g.mul(c, da)
            }
            Node::Cos(a) => {
                let da = d(self, a);
                let s = g.sin(a);
                let m = g.mul(s, da);
                g.neg(m)
            }
            // Piecewise constant: zero almost everywhere.
            Node::Sign(_) => g.c(0.0),
            Node::Tanh(a) => {
                // d tanh a = (1 − tanh² a) da.
                let da = d(self, a);
                let t2 = g.mul(id, id);
                let one = g.c(1.0);
                let k = g.sub(one, t2);
                g.mul(k, da)
            }
        }
    }
}
