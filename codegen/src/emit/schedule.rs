//! The order operations are emitted in, and how a long function is split into parts.

use crate::expr::{FastMap, FastSet, Graph, Id, Node};

use super::spec::FnSpec;

/// The operations split into function parts, and the values carried between them.
pub(super) struct Parts {
    /// The operations of each part, in order.
    pub ids: Vec<Vec<Id>>,
    /// The part each operation is in.
    pub part_of: FastMap<Id, usize>,
    /// The scratch-array slot of each value used after its own part (or in the result).
    pub slot: FastMap<Id, usize>,
}

impl Parts {
    /// Splits `order` into parts of at most `max_ops` operations and assigns a scratch slot to
    /// every value used after its own part (values the result reads count as used last).
    pub fn split(g: &Graph, spec: &FnSpec, order: &[Id], max_ops: usize) -> Parts {
        let mut ids: Vec<Vec<Id>> = vec![Vec::new()];
        for &id in order {
            if ids.last().is_some_and(|p| p.len() >= max_ops) {
                ids.push(Vec::new());
            }
            ids.last_mut().expect("at least one part").push(id);
        }
        Parts::with_parts(g, spec, ids, true)
    }

    /// [`Parts::split`] for lane loops, whose parts store the results they compute straight
    /// into the output (a result gets a slot only if a later part reads it), then halves every
    /// part whose lane loop would touch more than `max_accesses` distinct memory locations,
    /// until none does.
    ///
    /// Why: LLVM's alias-set tracker stops telling pointers apart once a loop holds more than
    /// 250 of them (`-alias-set-saturation-threshold`); the loop vectorizer then needs more
    /// run-time overlap checks than it allows and leaves the whole lane loop scalar. Baxter's
    /// M, C, G, M⁻¹ had one such part (183 loads and 76 stores of the scratch array), which ran
    /// scalar on every instruction set.
    pub fn split_for_lanes(
        g: &Graph,
        spec: &FnSpec,
        order: &[Id],
        max_ops: usize,
        max_accesses: usize,
    ) -> Parts {
        let mut parts = Parts::split(g, spec, order, max_ops);
        parts = Parts::with_parts(g, spec, parts.ids, false);
        while let Some(p) = (0..parts.ids.len())
            .find(|&p| parts.ids[p].len() > 1 && parts.accesses(g, spec, p) > max_accesses)
        {
            let mut ids = std::mem::take(&mut parts.ids);
            let half = ids[p].len() / 2;
            let second = ids[p].split_off(half);
            ids.insert(p + 1, second);
            parts = Parts::with_parts(g, spec, ids, false);
        }
        parts
    }

    /// The distinct memory locations part `p`'s lane loop reads or writes: the inputs it reads,
    /// the earlier parts' values it loads, the values it stores for later parts and the
    /// results it computes.
    pub fn accesses(&self, g: &Graph, spec: &FnSpec, p: usize) -> usize {
        let mut read = FastSet::default();
        for &id in &self.ids[p] {
            for o in g.node(id).operands() {
                let earlier = self.part_of.get(&o).is_some_and(|&q| q < p);
                if earlier || matches!(g.node(o), Node::Var(_)) {
                    read.insert(o);
                }
            }
        }
        let slots = self.ids[p]
            .iter()
            .filter(|id| self.slot.contains_key(id))
            .count();
        let results = spec
            .roots
            .iter()
            .filter(|&r| self.part_of.get(r) == Some(&p))
            .count();
        read.len() + slots + results
    }

    /// The part of every operation and the scratch slots, for a given division into parts;
    /// `roots_in_slots` gives every result a slot (the scalar functions assemble their result
    /// from the slots at the end).
    fn with_parts(g: &Graph, spec: &FnSpec, ids: Vec<Vec<Id>>, roots_in_slots: bool) -> Parts {
        let mut part_of: FastMap<Id, usize> = FastMap::default();
        for (p, part) in ids.iter().enumerate() {
            for &id in part {
                part_of.insert(id, p);
            }
        }
        let order: Vec<Id> = ids.iter().flatten().copied().collect();
        let mut slot = FastMap::default();
        if ids.len() > 1 {
            let mut last_use: FastMap<Id, usize> = FastMap::default();
            for &id in &order {
                for o in g.node(id).operands().filter(|o| part_of.contains_key(o)) {
                    let e = last_use.entry(o).or_insert(0);
                    *e = (*e).max(part_of[&id]);
                }
            }
            if roots_in_slots {
                for &r in spec.roots.iter().filter(|r| part_of.contains_key(r)) {
                    last_use.insert(r, ids.len());
                }
            }
            for &id in &order {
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
    let mut done = FastSet::default();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::spec::{Input, Output};
    use crate::expr::Var;

    /// A function of 40 inputs whose 40 results each read every input: one part of it touches
    /// 40 inputs and 40 results, more than the bound of 30 below.
    fn wide() -> (Graph, FnSpec) {
        let mut g = Graph::new();
        let x: Vec<Id> = (0..40).map(|i| g.var(Var(i))).collect();
        let roots = (0..40)
            .map(|k| {
                let terms: Vec<Id> = x
                    .iter()
                    .map(|&xi| {
                        let c = g.c(1.0 + f64::from(k));
                        g.mul(c, xi)
                    })
                    .collect();
                g.sum(&terms)
            })
            .collect();
        let spec = FnSpec {
            name: "wide".into(),
            doc: Vec::new(),
            inputs: vec![Input {
                name: "x",
                first_var: 0,
                len: 40,
            }],
            output: Output::Vector(40),
            roots,
        };
        (g, spec)
    }

    #[test]
    fn lane_parts_respect_the_access_bound_and_keep_the_order() {
        let (g, spec) = wide();
        let order = schedule(&g, &spec.roots);
        let whole = Parts::split(&g, &spec, &order, usize::MAX);
        assert_eq!(whole.ids.len(), 1);
        assert!(whole.accesses(&g, &spec, 0) > 30);
        let parts = Parts::split_for_lanes(&g, &spec, &order, usize::MAX, 30);
        assert!(parts.ids.len() > 1);
        for p in 0..parts.ids.len() {
            assert!(parts.accesses(&g, &spec, p) <= 30, "part {p}");
        }
        let flat: Vec<Id> = parts.ids.concat();
        assert_eq!(flat, order);
        // Results are not carried in slots: a slot holds only values a later part reads.
        for &id in parts.slot.keys() {
            let p = parts.part_of[&id];
            let read_later = parts.ids[p + 1..]
                .iter()
                .flatten()
                .any(|&u| g.node(u).operands().any(|o| o == id));
            assert!(read_later);
        }
    }
}
