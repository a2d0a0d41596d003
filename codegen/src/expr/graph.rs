//! The node store and its simplifying constructors.

// Comparisons with 0.0 and 1.0 stay as guards: a `0.0` pattern reads like bit equality.
#![allow(clippy::redundant_guards)]

use super::{FastMap, Id, Node, Var};

/// The expression DAG. All constructors simplify locally and hash-cons, so structurally equal
/// expressions share one node.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    /// Bit set of the variables each node depends on (variables ≥ 64 share the top bit).
    deps: Vec<u64>,
    memo: FastMap<Node, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// Number of nodes created so far (reachable or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether no node was created yet.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind a handle.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// All nodes, in topological (creation) order.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Whether `id` depends on variable `v` (conservative for variables ≥ 63).
    pub fn depends_on(&self, id: Id, v: Var) -> bool {
        self.deps[id.index()] & var_bit(v) != 0
    }

    /// Whether `id` depends on no variable at all.
    pub fn is_constant(&self, id: Id) -> bool {
        self.deps[id.index()] == 0
    }

    /// The constant value of `id`, if it is a constant node.
    pub fn constant(&self, id: Id) -> Option<f64> {
        self.nodes[id.index()].constant()
    }

    /// The node of exactly this shape, if the graph holds one: hash-consing makes it unique,
    /// so this is how an emitter finds a sibling (the `cos` of a `sin`'s argument) in O(1).
    pub fn find(&self, node: Node) -> Option<Id> {
        self.memo.get(&node).copied()
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let deps = match node {
            Node::Const(_) => 0,
            Node::Var(v) => var_bit(v),
            _ => node.operands().fold(0, |acc, o| acc | self.deps[o.index()]),
        };
        let id = Id(u32::try_from(self.nodes.len()).expect("expression graph exceeds 2^32 nodes"));
        self.nodes.push(node);
        self.deps.push(deps);
        self.memo.insert(node, id);
        id
    }

    /// A constant.
    pub fn constant_node(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// Shorthand for [`Graph::constant_node`].
    pub fn c(&mut self, v: f64) -> Id {
        self.constant_node(v)
    }

    /// The constant 0.
    pub fn zero(&mut self) -> Id {
        self.c(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> Id {
        self.c(1.0)
    }

    /// An input variable.
    pub fn var(&mut self, v: Var) -> Id {
        self.intern(Node::Var(v))
    }

    /// Splits `x` into `(coefficient, term)` with `x = coefficient · term`, looking through a
    /// constant factor and negation; the basis of like-term collection.
    fn split_coef(&self, x: Id) -> (f64, Id) {
        match self.node(x) {
            Node::Mul(a, b) => match self.constant(a) {
                Some(c) => (c, b),
                None => (1.0, x),
            },
            Node::Neg(a) => {
                let (c, t) = self.split_coef(a);
                (-c, t)
            }
            _ => (1.0, x),
        }
    }

    /// If `t` is `sin(u)²` returns `(u, true)`, if `cos(u)²` returns `(u, false)`.
    fn trig_square(&self, t: Id) -> Option<(Id, bool)> {
        if let Node::Mul(a, b) = self.node(t)
            && a == b
        {
            return match self.node(a) {
                Node::Sin(u) => Some((u, true)),
                Node::Cos(u) => Some((u, false)),
                _ => None,
            };
        }
        None
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => return self.c(x + y),
            (Some(x), _) if x == 0.0 => return b,
            (_, Some(y)) if y == 0.0 => return a,
            _ => {}
        }
        if let Node::Neg(y) = self.node(b) {
            return self.sub(a, y);
        }
        if let Node::Neg(x) = self.node(a) {
            return self.sub(b, x);
        }
        // Fold constants across one level: c + (k + y) = (c + k) + y, c + (k − y) = (c + k) − y.
        let (c, other) = match (self.constant(a), self.constant(b)) {
            (Some(c), None) => (Some(c), b),
            (None, Some(c)) => (Some(c), a),
            _ => (None, a),
        };
        if let Some(c) = c {
            match self.node(other) {
                Node::Add(x, y) => {
                    if let Some(k) = self.constant(x).or(self.constant(y)) {
                        let rest = if self.constant(x).is_some() { y } else { x };
                        let ck = self.c(c + k);
                        return self.add(ck, rest);
                    }
                }
                Node::Sub(x, y) => {
                    if let Some(k) = self.constant(x) {
                        let ck = self.c(c + k);
                        return self.sub(ck, y);
                    }
                    if let Some(k) = self.constant(y) {
                        let ck = self.c(c - k);
                        return self.add(ck, x);
                    }
                }
                _ => {}
            }
        }
        let (ca, ta) = self.split_coef(a);
        let (cb, tb) = self.split_coef(b);
        if ta == tb {
            let c = self.c(ca + cb);
            return self.mul(c, ta);
        }
        if ca == cb
            && let (Some((u, sa)), Some((v, sb))) = (self.trig_square(ta), self.trig_square(tb))
            && u == v
            && sa != sb
        {
            return self.c(ca);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.zero();
        }
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => return self.c(x - y),
            (_, Some(y)) if y == 0.0 => return a,
            (Some(x), _) if x == 0.0 => return self.neg(b),
            _ => {}
        }
        if let Some(k) = self.constant(b) {
            let nk = self.c(-k);
            return self.add(a, nk);
        }
        if let Node::Neg(y) = self.node(b) {
            return self.add(a, y);
        }
        if let Node::Neg(x) = self.node(a) {
            let s = self.add(x, b);
            return self.neg(s);
        }
        let (ca, ta) = self.split_coef(a);
        let (cb, tb) = self.split_coef(b);
        if ta == tb {
            let c = self.c(ca - cb);
            return self.mul(c, ta);
        }
        self.intern(Node::Sub(a, b))
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => return self.c(x * y),
            (_, Some(_)) => (b, a),
            _ => (a, b),
        };
        if let Some(x) = self.constant(a) {
            if x == 0.0 {
                return self.zero();
            }
            if x == 1.0 {
                return b;
            }
            if x == -1.0 {
                return self.neg(b);
            }
            match self.node(b) {
                Node::Mul(p, r) => {
                    if let Some(y) = self.constant(p) {
                        let c = self.c(x * y);
                        return self.mul(c, r);
                    }
                }
                Node::Neg(r) => {
                    let c = self.c(-x);
                    return self.mul(c, r);
                }
                _ => {}
            }
            return self.intern(Node::Mul(a, b));
        }
        if let Node::Neg(x) = self.node(a) {
            let m = self.mul(x, b);
            return self.neg(m);
        }
        if let Node::Neg(y) = self.node(b) {
            let m = self.mul(a, y);
            return self.neg(m);
        }
        // Pull constant factors out so that like terms meet: (c·x)·y = c·(x·y).
        let (ca, ta) = self.split_coef(a);
        let (cb, tb) = self.split_coef(b);
        if ca != 1.0 || cb != 1.0 {
            let t = self.mul(ta, tb);
            let c = self.c(ca * cb);
            return self.mul(c, t);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => return self.c(x / y),
            (Some(x), _) if x == 0.0 => return self.zero(),
            (_, Some(y)) if y == 1.0 => return a,
            (_, Some(y)) if y == -1.0 => return self.neg(a),
            _ => {}
        }
        if a == b {
            return self.one();
        }
        self.intern(Node::Div(a, b))
    }

    /// `−a`.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(bits) => self.c(-f64::from_bits(bits)),
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            Node::Mul(c, x) if self.constant(c).is_some() => {
                let k = self.c(-self.constant(c).unwrap_or(0.0));
                self.mul(k, x)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `sin a`.
    pub fn sin(&mut self, a: Id) -> Id {
        match self.constant(a) {
            Some(x) => self.c(x.sin()),
            None => self.intern(Node::Sin(a)),
        }
    }

    /// `sign a` (sign(0) = 0).
    pub fn sign(&mut self, a: Id) -> Id {
        match self.constant(a) {
            Some(x) => self.c(sign(x)),
            None => self.intern(Node::Sign(a)),
        }
    }

    /// `tanh a`.
    pub fn tanh(&mut self, a: Id) -> Id {
        match self.constant(a) {
            Some(x) => self.c(x.tanh()),
            None => self.intern(Node::Tanh(a)),
        }
    }

    /// `cos a`.
    pub fn cos(&mut self, a: Id) -> Id {
        match self.constant(a) {
            Some(x) => self.c(x.cos()),
            None => self.intern(Node::Cos(a)),
        }
    }

    /// `a²`.
    pub fn square(&mut self, a: Id) -> Id {
        self.mul(a, a)
    }

    /// `Σ xᵢ`, summed as a balanced tree (shorter dependency chains than a left fold).
    pub fn sum(&mut self, xs: &[Id]) -> Id {
        match xs.len() {
            0 => self.zero(),
            1 => xs[0],
            n => {
                let (l, r) = xs.split_at(n / 2);
                let l = self.sum(l);
                let r = self.sum(r);
                self.add(l, r)
            }
        }
    }

    /// `Σ aᵢ bᵢ`.
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let terms: Vec<Id> = a.iter().zip(b).map(|(&x, &y)| self.mul(x, y)).collect();
        self.sum(&terms)
    }

    /// Every node reachable from `roots`, in increasing (topological) order.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            stack.extend(self.nodes[id.index()].operands());
        }
        seen.iter()
            .enumerate()
            .filter(|(_, s)| **s)
            .map(|(i, _)| Id(i as u32))
            .collect()
    }
}

fn var_bit(v: Var) -> u64 {
    1u64 << v.0.min(63)
}

/// sign(x) with sign(0) = 0, as the runtime's `math::sign`.
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0 // 0 for ±0, NaN for NaN
    }
}
