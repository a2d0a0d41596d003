//! The order operations are emitted in, and how a long function is split into parts.

use std::collections::{HashMap, HashSet};

use crate::expr::{Graph, Id, Node};

use super::function::FnSpec;

/// The operations split into function parts, and the values carried between them.
pub(super) struct Parts {
    /// The operations of each part, in order.
    pub ids: Vec<Vec<Id>>,
    /// The part each operation is in.
    pub part_of: HashMap<Id, usize>,
    /// The scratch-array slot of each value used after its own part (or in the result).
    pub slot: HashMap<Id, usize>,
}

impl Parts {
    /// Splits `order` into parts of at most `max_ops` operations and assigns a scratch slot to
    /// every value used after its own part (values the result reads count as used last).
    pub fn split(g: &Graph, spec: &FnSpec, order: &[Id], max_ops: usize) -> Parts {
        let mut part_of: HashMap<Id, usize> = HashMap::new();
        let mut ids: Vec<Vec<Id>> = vec![Vec::new()];
        for &id in order {
            if ids.last().is_some_and(|p| p.len() >= max_ops) {
                ids.push(Vec::new());
            }
            part_of.insert(id, ids.len() - 1);
            ids.last_mut().expect("at least one part").push(id);
        }
        let mut slot = HashMap::new();
        if ids.len() > 1 {
            let mut last_use: HashMap<Id, usize> = HashMap::new();
            for &id in order {
                for o in g.node(id).operands().filter(|o| part_of.contains_key(o)) {
                    let e = last_use.entry(o).or_insert(0);
                    *e = (*e).max(part_of[&id]);
                }
            }
            for &r in spec.roots.iter().filter(|r| part_of.contains_key(r)) {
                last_use.insert(r, ids.len());
            }
            for &id in order {
                if last_use.get(&id).is_some_and(|&u| u > part_of[&id]) {
                    slot.insert(id, slot.len());
                }
            }
        }
        Parts { ids, part_of, slot }
    }
}

/// The operations to emit, in order: depth-first post-order from the outputs, so that each
/// value is computed close to where it is used, which keeps live ranges short (fewer register
/// spills, smaller code) compared with the graph's creation order; then sin/cos of inputs moved
/// first, so that each pair lands in the same part and is one call.
pub(super) fn schedule(g: &Graph, roots: &[Id]) -> Vec<Id> {
    let mut order: Vec<Id> = postorder(g, roots)
        .into_iter()
        .filter(|&id| !matches!(g.node(id), Node::Const(_) | Node::Var(_)))
        .collect();
    let trig_of_input = |id: &Id| matches!(g.node(*id), Node::Sin(a) | Node::Cos(a) if matches!(g.node(a), Node::Var(_)));
    order.sort_by_key(|id| !trig_of_input(id));
    order
}

/// Operands before users, outputs in order, each node once.
fn postorder(g: &Graph, roots: &[Id]) -> Vec<Id> {
    let mut done = HashSet::new();
    let mut out = Vec::new();
    let mut stack: Vec<(Id, bool)> = Vec::new();
    for &r in roots {
        stack.push((r, false));
        while let Some((id, expanded)) = stack.pop() {
            if done.contains(&id) {
                continue;
            }
            if expanded {
                done.insert(id);
                out.push(id);
            } else {
                stack.push((id, true));
                // Reverse, so that the first operand is emitted first.
                let ops: Vec<Id> = g.node(id).operands().collect();
                for &o in ops.iter().rev() {
                    if !done.contains(&o) {
                        stack.push((o, false));
                    }
                }
            }
        }
    }
    out
}
