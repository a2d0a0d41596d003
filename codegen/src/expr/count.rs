//! Operation counts of the code that evaluating a set of outputs takes.

use super::{Graph, Id, Node};

/// Arithmetic operations needed to evaluate some outputs once, counting each shared
/// subexpression once (what the emitted straight-line code executes).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Sines and cosines (and the sign and tanh of friction).
    pub trig: usize,
}

impl OpCount {
    /// All operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.trig
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} mul, {} add, {} div, {} neg, {} trig",
            self.mul, self.add, self.div, self.neg, self.trig
        )
    }
}

impl Graph {
    /// Counts the operations reachable from `roots`.
    pub fn count(&self, roots: &[Id]) -> OpCount {
        let mut c = OpCount::default();
        for id in self.reachable(roots) {
            match self.node(id) {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) => c.neg += 1,
                Node::Sin(_) | Node::Cos(_) | Node::Sign(_) | Node::Tanh(_) => c.trig += 1,
                Node::Const(_) | Node::Var(_) => {}
            }
        }
        c
    }
}
