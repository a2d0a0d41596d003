//! One generated function.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Graph, Id, Node, Var};

/// A function argument: a `&[f64; N]` array whose element i is variable `first_var + i`.
#[derive(Debug, Clone)]
pub struct Input {
    /// Argument name.
    pub name: &'static str,
    /// Variable of element 0.
    pub first_var: u32,
    /// Array length.
    pub len: usize,
}

/// The shape of a function's result.
#[derive(Debug, Clone, Copy)]
pub enum Output {
    /// `[f64; n]`.
    Vector(usize),
    /// `[[f64; n]; n]`, row-major.
    Matrix(usize),
    /// `Dynamics<n>` from four blocks: M (n²), C (n²), G (n), M⁻¹ (n²).
    Dynamics(usize),
}

/// What to emit.
#[derive(Debug, Clone)]
pub struct FnSpec {
    /// Function name.
    pub name: String,
    /// Doc comment lines.
    pub doc: Vec<String>,
    /// Arguments.
    pub inputs: Vec<Input>,
    /// Result shape.
    pub output: Output,
    /// Result values, flattened in the order of `output`.
    pub roots: Vec<Id>,
}

/// How a value is referred to in emitted code.
#[derive(Clone)]
enum Atom {
    Lit(f64),
    Input(Ident, usize),
    Local(Ident),
}

impl Atom {
    fn tokens(&self) -> TokenStream {
        match self {
            Atom::Lit(v) => {
                let lit = Literal::f64_unsuffixed(*v);
                quote!(#lit)
            }
            Atom::Input(arr, i) => {
                let i = Literal::usize_unsuffixed(*i);
                quote!(#arr[#i])
            }
            Atom::Local(id) => quote!(#id),
        }
    }
}

/// Emits `spec` as a public function (and its private parts, if split). `rt` is the path of
/// the runtime crate (`::symdyn_runtime` unless the user re-exports it elsewhere);
/// `max_ops` bounds the operations per emitted function body.
pub fn emit_function(g: &Graph, spec: &FnSpec, rt: &TokenStream, max_ops: usize) -> TokenStream {
    let var_of: HashMap<Var, (Ident, usize)> = spec
        .inputs
        .iter()
        .flat_map(|inp| {
            (0..inp.len).map(move |i| {
                (
                    Var(inp.first_var + i as u32),
                    (format_ident!("{}", inp.name), i),
                )
            })
        })
        .collect();
    // Depth-first post-order from the outputs: each value is computed close to where it is
    // used, which keeps live ranges short (fewer register spills, smaller code) compared with
    // the graph's creation order.
    let mut order: Vec<Id> = postorder(g, &spec.roots)
        .into_iter()
        .filter(|&id| !matches!(g.node(id), Node::Const(_) | Node::Var(_)))
        .collect();
    // sin/cos of inputs first, so that each pair lands in the same part and is one call.
    let trig_of_input = |id: &Id| matches!(g.node(*id), Node::Sin(a) | Node::Cos(a) if matches!(g.node(a), Node::Var(_)));
    order.sort_by_key(|id| !trig_of_input(id));

    // Names: sin/cos of input element i are s{i}/c{i} (emitted together); the rest x{k}.
    let mut names: HashMap<Id, Ident> = HashMap::new();
    let mut k = 0usize;
    for &id in &order {
        let name = match g.node(id) {
            Node::Sin(a) | Node::Cos(a) if matches!(g.node(a), Node::Var(_)) => {
                let Node::Var(v) = g.node(a) else {
                    unreachable!()
                };
                let (arr, i) = &var_of[&v];
                let prefix = if matches!(g.node(id), Node::Sin(_)) {
                    "s"
                } else {
                    "c"
                };
                if arr == "q" {
                    format_ident!("{}{}", prefix, i)
                } else {
                    format_ident!("{}_{}{}", prefix, arr, i)
                }
            }
            _ => {
                k += 1;
                format_ident!("x{}", k)
            }
        };
        names.insert(id, name);
    }
    let atom = |id: Id| -> Atom {
        match g.node(id) {
            Node::Const(bits) => Atom::Lit(f64::from_bits(bits)),
            Node::Var(v) => {
                let (arr, i) = &var_of[&v];
                Atom::Input(arr.clone(), *i)
            }
            _ => Atom::Local(names[&id].clone()),
        }
    };

    // Split the sequence into parts of at most `max_ops` operations.
    let mut part_of: HashMap<Id, usize> = HashMap::new();
    let mut parts: Vec<Vec<Id>> = vec![Vec::new()];
    for &id in &order {
        if parts.last().is_some_and(|p| p.len() >= max_ops) {
            parts.push(Vec::new());
        }
        part_of.insert(id, parts.len() - 1);
        parts.last_mut().expect("at least one part").push(id);
    }
    let nparts = parts.len();
    // Values defined in one part and used in a later one (or by the result of a split
    // function) travel through the scratch array `t`.
    let mut carried: Vec<Id> = Vec::new();
    let mut slot: HashMap<Id, usize> = HashMap::new();
    if nparts > 1 {
        let mut last_use: HashMap<Id, usize> = HashMap::new();
        for &id in &order {
            for o in g.node(id).operands() {
                if part_of.contains_key(&o) {
                    let e = last_use.entry(o).or_insert(0);
                    *e = (*e).max(part_of[&id]);
                }
            }
        }
        for &r in &spec.roots {
            if part_of.contains_key(&r) {
                last_use.insert(r, nparts);
            }
        }
        for &id in &order {
            if last_use.get(&id).is_some_and(|&u| u > part_of[&id]) {
                slot.insert(id, carried.len());
                carried.push(id);
            }
        }
    }

    let binding =
        |id: Id, s: &mut Vec<TokenStream>, done_pairs: &mut std::collections::HashSet<Id>| {
            let name = &names[&id];
            let expr = match g.node(id) {
                Node::Add(a, b) => {
                    // `x + -0.5` reads better as `x - 0.5`.
                    let neg_lit = |x: Id| g.constant(x).filter(|v| *v < 0.0);
                    match (neg_lit(a), neg_lit(b)) {
                        (None, Some(k)) => {
                            let (a, k) = (atom(a).tokens(), Atom::Lit(-k).tokens());
                            quote!(#a - #k)
                        }
                        (Some(k), None) => {
                            let (b, k) = (atom(b).tokens(), Atom::Lit(-k).tokens());
                            quote!(#b - #k)
                        }
                        _ => {
                            let (a, b) = (atom(a).tokens(), atom(b).tokens());
                            quote!(#a + #b)
                        }
                    }
                }
                Node::Sub(a, b) => {
                    let (a, b) = (atom(a).tokens(), atom(b).tokens());
                    quote!(#a - #b)
                }
                Node::Mul(a, b) => {
                    let (a, b) = (atom(a).tokens(), atom(b).tokens());
                    quote!(#a * #b)
                }
                Node::Div(a, b) => {
                    let (a, b) = (atom(a).tokens(), atom(b).tokens());
                    quote!(#a / #b)
                }
                Node::Neg(a) => {
                    let a = atom(a).tokens();
                    quote!(-#a)
                }
                Node::Sin(a) | Node::Cos(a) => {
                    let arg = atom(a).tokens();
                    let (sin, cos) = (
                        g_find(g, &names, Node::Sin(a)),
                        g_find(g, &names, Node::Cos(a)),
                    );
                    match (sin, cos) {
                        (Some(sn), Some(cn)) => {
                            if !done_pairs.insert(a) {
                                return;
                            }
                            s.push(quote!(let (#sn, #cn) = #rt::math::sin_cos(#arg);));
                            return;
                        }
                        _ if matches!(g.node(id), Node::Sin(_)) => quote!(#rt::math::sin(#arg)),
                        _ => quote!(#rt::math::cos(#arg)),
                    }
                }
                Node::Const(_) | Node::Var(_) => return,
            };
            s.push(quote!(let #name = #expr;));
        };

    let args: Vec<TokenStream> = spec
        .inputs
        .iter()
        .map(|inp| {
            let name = format_ident!("{}", inp.name);
            let len = Literal::usize_unsuffixed(inp.len);
            quote!(#name: &[f64; #len])
        })
        .collect();
    let arg_names: Vec<Ident> = spec
        .inputs
        .iter()
        .map(|inp| format_ident!("{}", inp.name))
        .collect();
    let ret_ty = match spec.output {
        Output::Vector(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!([f64; #n])
        }
        Output::Matrix(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!([[f64; #n]; #n])
        }
        Output::Dynamics(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!(#rt::Dynamics<#n>)
        }
    };
    let name = format_ident!("{}", spec.name);
    // A leading space, so that prettyplease prints `/// text`.
    let docs: Vec<String> = spec.doc.iter().map(|d| format!(" {d}")).collect();
    let docs = docs.iter().map(|d| quote!(#[doc = #d]));

    // Result expression over atoms (locals in a single-part function, `t[..]` otherwise).
    let result_atom = |id: Id| -> TokenStream {
        match slot.get(&id) {
            Some(&k) => {
                let k = Literal::usize_unsuffixed(k);
                quote!(t[#k])
            }
            None => atom(id).tokens(),
        }
    };
    let result = shape_result(spec, &result_atom, rt);

    if nparts == 1 {
        let mut body = Vec::new();
        let mut pairs = std::collections::HashSet::new();
        for &id in &order {
            binding(id, &mut body, &mut pairs);
        }
        let unused: Vec<TokenStream> = arg_names
            .iter()
            .filter(|a| !uses_input(&order, &spec.roots, g, &var_of, a))
            .map(|a| quote!(let _ = #a;))
            .collect();
        return quote! {
            #(#docs)*
            #[inline]
            pub fn #name(#(#args),*) -> #ret_ty {
                #(#unused)*
                #(#body)*
                #result
            }
        };
    }

    let nslots = Literal::usize_unsuffixed(carried.len());
    let mut part_fns = Vec::new();
    let mut calls = Vec::new();
    for (p, ids) in parts.iter().enumerate() {
        let part_name = format_ident!("{}_part{}", spec.name, p);
        let mut body = Vec::new();
        // Bring in the carried values this part reads.
        let mut needed: Vec<Id> = ids
            .iter()
            .flat_map(|&id| g.node(id).operands())
            .filter(|o| part_of.get(o).is_some_and(|&q| q < p))
            .collect();
        needed.sort_unstable();
        needed.dedup();
        for o in needed {
            let n = &names[&o];
            let k = Literal::usize_unsuffixed(slot[&o]);
            body.push(quote!(let #n = t[#k];));
        }
        let mut pairs = std::collections::HashSet::new();
        for &id in ids {
            binding(id, &mut body, &mut pairs);
            if let Some(&k) = slot.get(&id) {
                let n = &names[&id];
                let k = Literal::usize_unsuffixed(k);
                body.push(quote!(t[#k] = #n;));
            }
        }
        let doc = format!(" Part {} of {} of [`{}`].", p + 1, nparts, spec.name);
        let unused: Vec<TokenStream> = arg_names
            .iter()
            .filter(|a| !uses_input(ids, &[], g, &var_of, a))
            .map(|a| quote!(let _ = #a;))
            .collect();
        part_fns.push(quote! {
            #[doc = #doc]
            #[inline(never)]
            fn #part_name(#(#args,)* t: &mut [f64; #nslots]) {
                #(#unused)*
                #(#body)*
            }
        });
        calls.push(quote!(#part_name(#(#arg_names,)* &mut t);));
    }
    quote! {
        #(#docs)*
        pub fn #name(#(#args),*) -> #ret_ty {
            let mut t = [0.0f64; #nslots];
            #(#calls)*
            #result
        }
        #(#part_fns)*
    }
}

/// Operands before users, outputs in order, each node once.
fn postorder(g: &Graph, roots: &[Id]) -> Vec<Id> {
    let mut done = std::collections::HashSet::new();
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

fn g_find(g: &Graph, names: &HashMap<Id, Ident>, node: Node) -> Option<Ident> {
    // The graph is hash-consed, so the sibling exists iff some reachable node has this shape.
    names
        .iter()
        .find(|(id, _)| g.node(**id) == node)
        .map(|(_, n)| n.clone())
}

fn uses_input(
    ids: &[Id],
    roots: &[Id],
    g: &Graph,
    var_of: &HashMap<Var, (Ident, usize)>,
    arg: &Ident,
) -> bool {
    let is_arg = |x: Id| matches!(g.node(x), Node::Var(v) if &var_of[&v].0 == arg);
    ids.iter().any(|&id| g.node(id).operands().any(is_arg)) || roots.iter().any(|&r| is_arg(r))
}

fn shape_result(spec: &FnSpec, atom: &dyn Fn(Id) -> TokenStream, rt: &TokenStream) -> TokenStream {
    let vector = |ids: &[Id]| {
        let xs = ids.iter().map(|&i| atom(i));
        quote!([#(#xs),*])
    };
    let matrix = |ids: &[Id], n: usize| {
        let rows = ids.chunks(n).map(vector);
        quote!([#(#rows),*])
    };
    match spec.output {
        Output::Vector(_) => vector(&spec.roots),
        Output::Matrix(n) => matrix(&spec.roots, n),
        Output::Dynamics(n) => {
            let r = &spec.roots;
            let m = matrix(&r[..n * n], n);
            let c = matrix(&r[n * n..2 * n * n], n);
            let gv = vector(&r[2 * n * n..2 * n * n + n]);
            let minv = matrix(&r[2 * n * n + n..], n);
            quote!(#rt::Dynamics { m: #m, c: #c, g: #gv, minv: #minv })
        }
    }
}
