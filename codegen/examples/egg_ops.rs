//! What equality saturation does to the operation counts of the emitted dynamics (issue #25,
//! item 3), measured with `egg` on the expression graph `generate` emits from.
//!
//! `cargo run --release -p symdyn-codegen --example egg_ops -- [--iters K] [--nodes N] ROBOT.toml…`
//! loads each robot, takes C and the four quantities M, C, G, M⁻¹ from its expansion, adds them
//! to an e-graph and saturates it with the rewrites of a commutative ring: commutativity and
//! associativity of + and ·, factoring `a·b ± a·c → a·(b ± c)`, and the negation and
//! subtraction identities. It stops after K iterations (default 8) or N e-nodes (default
//! 200 000), whichever comes first. Then it extracts, for every e-class, the node of smallest
//! tree size (egg's `AstSize`), and counts the operations of the extracted DAG with each e-class
//! counted once: what straight-line code of that extraction would execute.
//!
//! It prints the count before saturation (the e-graph's own hash-consing of the graph; it
//! equals `symdyn stats`' count) and after, with the largest relative difference between the
//! extraction and the graph at 20 random states (the rewrites are exact in real arithmetic;
//! reassociation changes the rounding only).

use std::collections::HashMap;
use std::path::PathBuf;

use egg::{AstSize, EGraph, Extractor, Id as EId, Language, Runner, Symbol, rewrite as rw};
use symdyn_codegen::dynamics::{GraphInputs, expand};
use symdyn_codegen::expr::{Graph, Id, Node};
use symdyn_runtime::rng::SplitMix64;

egg::define_language! {
    /// The expression graph's operations; leaves are `c<bits>` constants and `v<index>` variables.
    enum Math {
        "+" = Add([EId; 2]),
        "-" = Sub([EId; 2]),
        "*" = Mul([EId; 2]),
        "/" = Div([EId; 2]),
        "neg" = Neg(EId),
        "sin" = Sin(EId),
        "cos" = Cos(EId),
        "sign" = Sign(EId),
        "tanh" = Tanh(EId),
        Leaf(Symbol),
    }
}

/// The rewrites of a commutative ring that can lower the operation count.
fn rules() -> Vec<egg::Rewrite<Math, ()>> {
    vec![
        rw!("add-comm"; "(+ ?a ?b)" => "(+ ?b ?a)"),
        rw!("mul-comm"; "(* ?a ?b)" => "(* ?b ?a)"),
        rw!("add-assoc"; "(+ ?a (+ ?b ?c))" => "(+ (+ ?a ?b) ?c)"),
        rw!("mul-assoc"; "(* ?a (* ?b ?c))" => "(* (* ?a ?b) ?c)"),
        rw!("factor-add"; "(+ (* ?a ?b) (* ?a ?c))" => "(* ?a (+ ?b ?c))"),
        rw!("factor-sub"; "(- (* ?a ?b) (* ?a ?c))" => "(* ?a (- ?b ?c))"),
        rw!("add-neg"; "(+ ?a (neg ?b))" => "(- ?a ?b)"),
        rw!("sub-neg"; "(- ?a (neg ?b))" => "(+ ?a ?b)"),
        rw!("neg-neg"; "(neg (neg ?a))" => "?a"),
        rw!("mul-neg"; "(* ?a (neg ?b))" => "(neg (* ?a ?b))"),
        rw!("add-sub"; "(+ ?a (- ?b ?c))" => "(- (+ ?a ?b) ?c)"),
        rw!("sub-add"; "(- (+ ?a ?b) ?b)" => "?a"),
    ]
}

/// Adds the nodes reachable from `roots` to `egraph`; returns the e-class of every graph node.
fn add_graph(egraph: &mut EGraph<Math, ()>, g: &Graph, roots: &[Id]) -> HashMap<Id, EId> {
    let mut class: HashMap<Id, EId> = HashMap::new();
    let mut stack: Vec<(Id, bool)> = roots.iter().map(|&r| (r, false)).collect();
    while let Some((id, ready)) = stack.pop() {
        if class.contains_key(&id) {
            continue;
        }
        let node = g.node(id);
        if !ready {
            stack.push((id, true));
            stack.extend(
                node.operands()
                    .filter(|o| !class.contains_key(o))
                    .map(|o| (o, false)),
            );
            continue;
        }
        let c = |o: Id| class[&o];
        let e = match node {
            Node::Const(bits) => Math::Leaf(Symbol::from(format!("c{bits}"))),
            Node::Var(v) => Math::Leaf(Symbol::from(format!("v{}", v.0))),
            Node::Add(a, b) => Math::Add([c(a), c(b)]),
            Node::Sub(a, b) => Math::Sub([c(a), c(b)]),
            Node::Mul(a, b) => Math::Mul([c(a), c(b)]),
            Node::Div(a, b) => Math::Div([c(a), c(b)]),
            Node::Neg(a) => Math::Neg(c(a)),
            Node::Sin(a) => Math::Sin(c(a)),
            Node::Cos(a) => Math::Cos(c(a)),
            Node::Sign(a) => Math::Sign(c(a)),
            Node::Tanh(a) => Math::Tanh(c(a)),
        };
        class.insert(id, egraph.add(e));
    }
    class
}

/// The operations of the DAG the extractor chooses for `roots`, each e-class once.
fn dag_ops(
    ex: &Extractor<'_, AstSize, Math, ()>,
    egraph: &EGraph<Math, ()>,
    roots: &[EId],
) -> usize {
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<EId> = roots.iter().map(|&r| egraph.find(r)).collect();
    let mut ops = 0;
    while let Some(c) = stack.pop() {
        if !seen.insert(c) {
            continue;
        }
        let node = ex.find_best_node(c);
        if !matches!(node, Math::Leaf(_)) {
            ops += 1;
        }
        stack.extend(node.children().iter().map(|&k| egraph.find(k)));
    }
    ops
}

/// A choice of one e-node per e-class.
type Choice = HashMap<EId, Math>;

/// The operations of the DAG `choice` makes of `roots`, each e-class once; `None` if the
/// choice has a cycle.
fn choice_ops(choice: &Choice, egraph: &EGraph<Math, ()>, roots: &[EId]) -> Option<usize> {
    // 0: unseen, 1: on the path, 2: done.
    let mut state: HashMap<EId, u8> = HashMap::new();
    let mut ops = 0;
    let mut stack: Vec<(EId, bool)> = roots.iter().map(|&r| (egraph.find(r), false)).collect();
    while let Some((c, leaving)) = stack.pop() {
        if leaving {
            state.insert(c, 2);
            continue;
        }
        match state.get(&c) {
            Some(2) => continue,
            Some(1) => return None,
            _ => {}
        }
        state.insert(c, 1);
        stack.push((c, true));
        let node = &choice[&c];
        if !matches!(node, Math::Leaf(_)) {
            ops += 1;
        }
        for &k in node.children() {
            let k = egraph.find(k);
            match state.get(&k) {
                Some(1) => return None,
                Some(2) => {}
                _ => stack.push((k, false)),
            }
        }
    }
    Some(ops)
}

/// DAG-aware extraction by local search: start from the graph's own nodes (the e-classes the
/// rewrites created start from the tree-size choice) and switch one e-class's node at a time
/// whenever that lowers the DAG's operation count, until no switch does (at most `passes`).
fn local_search(
    egraph: &EGraph<Math, ()>,
    original: &[(EId, Math)],
    roots: &[EId],
    passes: usize,
) -> (Choice, usize) {
    let ex = Extractor::new(egraph, AstSize);
    let mut choice: Choice = egraph
        .classes()
        .map(|c| (c.id, ex.find_best_node(c.id).clone()))
        .collect();
    // Where saturation merged classes of the graph, the earliest of their nodes: each node's
    // operands come earlier in the graph, so this choice is acyclic.
    let mut taken = std::collections::HashSet::new();
    for (c, node) in original {
        let c = egraph.find(*c);
        if !taken.insert(c) {
            continue;
        }
        let mut node = node.clone();
        node.update_children(|k| egraph.find(k));
        choice.insert(c, node);
    }
    let mut best = choice_ops(&choice, egraph, roots).expect("the graph's own DAG is acyclic");
    for _ in 0..passes {
        let mut improved = false;
        let classes: Vec<EId> = egraph.classes().map(|c| c.id).collect();
        for c in classes {
            let current = choice[&c].clone();
            for node in &egraph[c].nodes {
                if *node == current {
                    continue;
                }
                let before = choice.insert(c, node.clone());
                match choice_ops(&choice, egraph, roots) {
                    Some(ops) if ops < best => {
                        best = ops;
                        improved = true;
                        break;
                    }
                    _ => {
                        choice.insert(c, before.expect("every class has a choice"));
                    }
                }
            }
        }
        if !improved {
            break;
        }
    }
    (choice, best)
}

/// The value of e-class `c`'s chosen term at `vars` (memoized per e-class).
fn value(
    choice: &Choice,
    egraph: &EGraph<Math, ()>,
    c: EId,
    vars: &[f64],
    memo: &mut HashMap<EId, f64>,
) -> f64 {
    let c = egraph.find(c);
    if let Some(&v) = memo.get(&c) {
        return v;
    }
    let node = choice[&c].clone();
    let mut arg = |k: usize| value(choice, egraph, node.children()[k], vars, memo);
    let v = match &node {
        Math::Leaf(s) => {
            let s = s.as_str();
            match s.split_at(1) {
                ("c", bits) => f64::from_bits(bits.parse().expect("constant bits")),
                (_, index) => vars[index.parse::<usize>().expect("variable index")],
            }
        }
        Math::Add(_) => arg(0) + arg(1),
        Math::Sub(_) => arg(0) - arg(1),
        Math::Mul(_) => arg(0) * arg(1),
        Math::Div(_) => arg(0) / arg(1),
        Math::Neg(_) => -arg(0),
        Math::Sin(_) => arg(0).sin(),
        Math::Cos(_) => arg(0).cos(),
        Math::Sign(_) => {
            let x = arg(0);
            if x == 0.0 { 0.0 } else { x.signum() }
        }
        Math::Tanh(_) => arg(0).tanh(),
    };
    memo.insert(c, v);
    v
}

/// What one saturation gave.
struct Measured {
    /// The e-graph's DAG before saturation (the graph's own, hash-consed again).
    before: usize,
    /// After saturation, egg's tree-size extraction counted as a DAG.
    tree: usize,
    /// After saturation, the DAG-aware local search from the graph's own nodes.
    dag: usize,
    size: usize,
    iterations: usize,
    reason: String,
    /// The largest relative difference of the local search's extraction from the graph.
    difference: f64,
}

/// Saturates the e-graph of `roots` and extracts it both ways.
fn measure(
    e: &symdyn_codegen::dynamics::Expansion,
    roots: &[Id],
    iters: usize,
    nodes: usize,
) -> Measured {
    let mut egraph = EGraph::<Math, ()>::default();
    let class = add_graph(&mut egraph, &e.graph, roots);
    egraph.rebuild();
    let eroots: Vec<EId> = roots.iter().map(|r| class[r]).collect();
    let before = dag_ops(&Extractor::new(&egraph, AstSize), &egraph, &eroots);
    // The graph's own node of each e-class, to start the local search from, in the graph's
    // (topological) order.
    let mut original: Vec<(Id, EId)> = class.iter().map(|(&id, &c)| (id, c)).collect();
    original.sort();
    let original: Vec<(EId, Math)> = original
        .into_iter()
        .map(|(_, c)| (c, egraph[c].nodes[0].clone()))
        .collect();
    let runner = Runner::default()
        .with_egraph(egraph)
        .with_iter_limit(iters)
        .with_node_limit(nodes)
        .with_time_limit(std::time::Duration::from_secs(120))
        .run(&rules());
    let reason = format!("{:?}", runner.stop_reason.as_ref().expect("stopped"));
    let egraph = &runner.egraph;
    let tree = dag_ops(&Extractor::new(egraph, AstSize), egraph, &eroots);
    let (choice, dag) = local_search(egraph, &original, &eroots, 3);
    let mut rng = SplitMix64::new(11);
    let mut worst = 0.0f64;
    let n = e.n;
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let inputs = GraphInputs {
            q: &q,
            qd: &qd,
            ..GraphInputs::default()
        };
        let reference = e.evaluate(roots, &inputs).expect("one value per joint");
        let mut vars = vec![0.0; 4 * n];
        vars[..n].copy_from_slice(&q);
        vars[n..2 * n].copy_from_slice(&qd);
        let mut memo = HashMap::new();
        let scale = reference.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        for (r, want) in eroots.iter().zip(&reference) {
            let got = value(&choice, egraph, *r, &vars, &mut memo);
            worst = worst.max((got - want).abs() / scale);
        }
    }
    Measured {
        before,
        tree,
        dag,
        size: egraph.total_size(),
        iterations: runner.iterations.len(),
        reason,
        difference: worst,
    }
}

fn main() {
    let (mut iters, mut nodes) = (8, 200_000);
    let mut robots = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--iters" => iters = args.next().and_then(|v| v.parse().ok()).expect("--iters K"),
            "--nodes" => nodes = args.next().and_then(|v| v.parse().ok()).expect("--nodes N"),
            _ => robots.push(PathBuf::from(a)),
        }
    }
    println!(
        "| robot | quantity | graph ops | e-graph, before | tree-size extraction | DAG-aware local search | e-nodes | iterations | max rel. difference |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for path in &robots {
        let model = symdyn_codegen::model::load_robot_file(path).expect("robot file loads");
        let e = expand(&model);
        let four: Vec<Id> = [&e.m[..], &e.c[..], &e.g[..], &e.minv[..]].concat();
        for (name, roots) in [("C", e.c.clone()), ("M + C + G + M⁻¹", four)] {
            let ops = e.graph.count(&roots).total();
            let t0 = std::time::Instant::now();
            let m = measure(&e, &roots, iters, nodes);
            let pct = |x: usize| 100.0 * (x as f64 / m.before as f64 - 1.0);
            println!(
                "| {} | {name} | {ops} | {} | {} ({:+.1} %) | {} ({:+.1} %) | {} | {} | {:.1e} |",
                path.file_stem().unwrap_or_default().to_string_lossy(),
                m.before,
                m.tree,
                pct(m.tree),
                m.dag,
                pct(m.dag),
                m.size,
                m.iterations,
                m.difference,
            );
            eprintln!("  {:.1} s, {}", t0.elapsed().as_secs_f64(), m.reason);
        }
    }
}
