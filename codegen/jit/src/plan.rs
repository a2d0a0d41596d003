//! The operations of a function cut into parts of at most `max_ops` operations, as the
//! emitter cuts its `#[inline(never)]` parts, and the scratch slots of the values one part
//! leaves for a later one.

use std::collections::{HashMap, HashSet};

use symdyn_codegen::expr::{Graph, Id};

/// The operations of a function cut into parts, and the scratch slots of the values carried
/// from one part to a later one.
pub(crate) struct Plan {
    /// The operations of each part, in order.
    pub parts: Vec<Vec<Id>>,
    /// The scratch slot of each value a later part reads.
    pub slot: HashMap<Id, usize>,
}

impl Plan {
    /// Cuts `order` into parts of at most `max_ops` operations.
    pub fn new(g: &Graph, order: &[Id], max_ops: usize) -> Plan {
        let max_ops = max_ops.max(1);
        let parts: Vec<Vec<Id>> = if order.is_empty() {
            vec![Vec::new()]
        } else {
            order.chunks(max_ops).map(<[Id]>::to_vec).collect()
        };
        let mut part_of = HashMap::new();
        for (p, ids) in parts.iter().enumerate() {
            for &id in ids {
                part_of.insert(id, p);
            }
        }
        let mut slot = HashMap::new();
        if parts.len() > 1 {
            let mut carried = Vec::new();
            for (p, ids) in parts.iter().enumerate() {
                for &id in ids {
                    for o in g.node(id).operands() {
                        if part_of.get(&o).is_some_and(|&q| q < p) {
                            carried.push(o);
                        }
                    }
                }
            }
            let carried: HashSet<Id> = carried.into_iter().collect();
            // Slots in schedule order, as the emitter numbers them.
            for &id in order.iter().filter(|id| carried.contains(id)) {
                let k = slot.len();
                slot.insert(id, k);
            }
        }
        Plan { parts, slot }
    }
}
