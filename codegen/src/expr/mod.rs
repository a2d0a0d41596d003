//! A hash-consed expression DAG over `f64` with simplifying constructors, memoized symbolic
//! differentiation, evaluation and operation counting.
//!
//! Nodes live in one flat vector and are addressed by [`Id`] handles; a node is only ever added
//! after its operands, so increasing `Id` order is a topological order (emission and evaluation
//! rely on this). Building the same expression twice returns the same `Id`, which is how common
//! subexpressions are shared.

mod count;
mod diff;
mod eval;
mod graph;
mod hash;
mod node;
mod subst;

pub use count::OpCount;
pub use diff::Derivatives;
pub use graph::Graph;
pub use hash::{FastHasher, FastMap, FastSet};
pub use node::{Id, Node, Var};
