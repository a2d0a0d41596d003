//! One generated function.

use std::collections::{HashMap, HashSet};

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Graph, Id, Node, Var};

use super::schedule::{Parts, schedule};
use super::signature::{Signature, shape_result, uses_input};
use super::spec::{FnSpec, Soa};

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
    emit_with(g, spec, rt, max_ops, None)
}

/// How a function generic over the scalar is emitted: `fn name<S: Scalar>(q: &[S; n]) -> [S; k]`,
/// its parts generic too, and all of them compiled for `target_feature` if given (so that a
/// batched caller gets code for the instruction set it dispatched to, parts included).
#[derive(Debug, Clone, Default)]
pub struct Generic {
    /// `#[target_feature(enable = …)]` of the function and its parts, e.g. `"avx2,fma"`.
    pub target_feature: Option<String>,
}

/// Emits `spec` generic over the runtime's `Scalar` (vector and matrix results only).
pub fn emit_generic(
    g: &Graph,
    spec: &FnSpec,
    rt: &TokenStream,
    max_ops: usize,
    generic: &Generic,
) -> TokenStream {
    emit_with(g, spec, rt, max_ops, Some(generic))
}

fn emit_with(
    g: &Graph,
    spec: &FnSpec,
    rt: &TokenStream,
    max_ops: usize,
    generic: Option<&Generic>,
) -> TokenStream {
    let mut e = Emitter::new(g, spec, rt);
    e.generic = generic.cloned();
    let parts = Parts::split(g, spec, &e.order, max_ops);
    let sig = Signature::of(spec, rt, generic.is_some());
    if parts.ids.len() == 1 {
        e.single(&sig)
    } else {
        e.split(&sig, &parts)
    }
}

/// One function's schedule and local names.
pub(super) struct Emitter<'a> {
    g: &'a Graph,
    spec: &'a FnSpec,
    rt: &'a TokenStream,
    /// Which argument element each input variable is.
    var_of: HashMap<Var, (Ident, usize)>,
    /// The operations in emission order.
    order: Vec<Id>,
    /// The local each operation binds.
    names: HashMap<Id, Ident>,
    /// Generic over the scalar (`None`: plain f64).
    generic: Option<Generic>,
    /// Lanes of a structure-of-arrays loop (`emit::soa`): inputs are read as `q[i][l]` and
    /// `sin_cos` is the branch-free lane version.
    pub(super) soa: Option<Soa>,
}

impl<'a> Emitter<'a> {
    pub(super) fn new(g: &'a Graph, spec: &'a FnSpec, rt: &'a TokenStream) -> Emitter<'a> {
        let var_of = spec
            .inputs
            .iter()
            .flat_map(|inp| {
                (0..inp.len).map(move |i| {
                    let var = Var(inp.first_var + i as u32);
                    (var, (format_ident!("{}", inp.name), i))
                })
            })
            .collect();
        let order = schedule(g, &spec.roots);
        let mut e = Emitter {
            g,
            spec,
            rt,
            var_of,
            order,
            names: HashMap::new(),
            generic: None,
            soa: None,
        };
        e.names = e.local_names();
        e
    }

    /// Names: sin/cos of input element i are `s{i}`/`c{i}` (`s_qd{i}` for other arrays); the
    /// rest `x{k}` in order.
    fn local_names(&self) -> HashMap<Id, Ident> {
        let mut k = 0usize;
        let mut names = HashMap::new();
        for &id in &self.order {
            let name = match self.g.node(id) {
                Node::Sin(a) | Node::Cos(a) if self.input_of(a).is_some() => {
                    let (arr, i) = self.input_of(a).expect("checked above");
                    let prefix = if matches!(self.g.node(id), Node::Sin(_)) {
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
        names
    }

    /// The argument element `id` is, if it is an input variable.
    fn input_of(&self, id: Id) -> Option<&(Ident, usize)> {
        match self.g.node(id) {
            Node::Var(v) => Some(&self.var_of[&v]),
            _ => None,
        }
    }

    /// How `id` is referred to: a literal, an argument element or a local.
    fn atom(&self, id: Id) -> Atom {
        match self.g.node(id) {
            Node::Const(bits) => Atom::Lit(f64::from_bits(bits)),
            Node::Var(v) => {
                let (arr, i) = &self.var_of[&v];
                Atom::Input(arr.clone(), *i)
            }
            _ => Atom::Local(self.names[&id].clone()),
        }
    }

    /// The graph the function is emitted from.
    pub(super) fn graph(&self) -> &'a Graph {
        self.g
    }

    /// The operations in emission order.
    pub(super) fn order(&self) -> &[Id] {
        &self.order
    }

    /// The local bound to operation `id`.
    pub(super) fn name(&self, id: Id) -> &Ident {
        &self.names[&id]
    }

    /// Whether the operations `ids` or the results `roots` read argument `arg`.
    pub(super) fn reads(&self, ids: &[Id], roots: &[Id], arg: &Ident) -> bool {
        uses_input(ids, roots, self.g, &self.var_of, arg)
    }

    /// A literal: itself in f64 code, `S::c(v)` in generic code.
    fn lit(&self, v: f64) -> TokenStream {
        let t = Atom::Lit(v).tokens();
        if self.generic.is_some() {
            quote!(S::c(#t))
        } else {
            t
        }
    }

    /// How `id` is written.
    pub(super) fn tok(&self, id: Id) -> TokenStream {
        match self.atom(id) {
            Atom::Lit(v) => self.lit(v),
            Atom::Input(arr, i) if self.soa.is_some() => {
                let i = Literal::usize_unsuffixed(i);
                quote!(#arr[#i][l])
            }
            a => a.tokens(),
        }
    }

    /// The attributes every emitted function of this mode carries (target features).
    fn features(&self) -> TokenStream {
        match self
            .generic
            .as_ref()
            .and_then(|g| g.target_feature.as_deref())
        {
            Some(f) => quote!(#[target_feature(enable = #f)]),
            None => TokenStream::new(),
        }
    }

    /// `<S: Scalar>` in generic code.
    fn type_params(&self) -> TokenStream {
        let rt = self.rt;
        if self.generic.is_some() {
            quote!(<S: #rt::Scalar>)
        } else {
            TokenStream::new()
        }
    }

    /// Appends the `let` binding of `id` to `out`; a sin/cos pair of one argument becomes a
    /// single `sin_cos` call (`pairs` records the arguments already done).
    pub(super) fn bind(&self, id: Id, out: &mut Vec<TokenStream>, pairs: &mut HashSet<Id>) {
        let t = |x: Id| self.tok(x);
        let rt = self.rt;
        let generic = self.generic.is_some();
        let expr = match self.g.node(id) {
            Node::Add(a, b) => self.add(a, b),
            Node::Sub(a, b) => {
                let (a, b) = (t(a), t(b));
                quote!(#a - #b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (t(a), t(b));
                quote!(#a * #b)
            }
            Node::Div(a, b) => {
                let (a, b) = (t(a), t(b));
                quote!(#a / #b)
            }
            Node::Neg(a) => {
                let a = t(a);
                quote!(-#a)
            }
            Node::Sin(a) | Node::Cos(a) => {
                let arg = t(a);
                let sin = self.name_of(Node::Sin(a));
                let cos = self.name_of(Node::Cos(a));
                match (sin, cos) {
                    (Some(sn), Some(cn)) => {
                        if pairs.insert(a) {
                            out.push(if let Some(soa) = &self.soa {
                                let f = soa.sin_cos(rt);
                                quote!(let (#sn, #cn) = #f(#arg);)
                            } else if generic {
                                quote!(let (#sn, #cn) = #rt::Scalar::sin_cos(#arg);)
                            } else {
                                quote!(let (#sn, #cn) = #rt::math::sin_cos(#arg);)
                            });
                        }
                        return;
                    }
                    // A lone sin or cos (its sibling unused): the pair's half.
                    _ if self.soa.is_some() => {
                        let f = self.soa.as_ref().map(|s| s.sin_cos(rt));
                        if matches!(self.g.node(id), Node::Sin(_)) {
                            quote!(#f(#arg).0)
                        } else {
                            quote!(#f(#arg).1)
                        }
                    }
                    _ if generic && matches!(self.g.node(id), Node::Sin(_)) => {
                        quote!(#rt::Scalar::sin_cos(#arg).0)
                    }
                    _ if generic => quote!(#rt::Scalar::sin_cos(#arg).1),
                    _ if matches!(self.g.node(id), Node::Sin(_)) => quote!(#rt::math::sin(#arg)),
                    _ => quote!(#rt::math::cos(#arg)),
                }
            }
            Node::Sign(a) if self.soa.as_ref().is_some_and(|s| s.single) => {
                let a = t(a);
                quote!(#rt::__sign_f32(#a))
            }
            Node::Sign(a) if generic => {
                let a = t(a);
                quote!(#rt::Scalar::sign(#a))
            }
            Node::Tanh(a) if generic => {
                let a = t(a);
                quote!(#rt::Scalar::tanh(#a))
            }
            Node::Sign(a) => {
                let a = t(a);
                quote!(#rt::math::sign(#a))
            }
            Node::Tanh(a) => {
                let a = t(a);
                quote!(#rt::math::tanh(#a))
            }
            Node::Const(_) | Node::Var(_) => return,
        };
        let name = &self.names[&id];
        out.push(quote!(let #name = #expr;));
    }

    /// `a + b`, written `x - 0.5` rather than `x + -0.5`.
    fn add(&self, a: Id, b: Id) -> TokenStream {
        let neg_lit = |x: Id| self.g.constant(x).filter(|v| *v < 0.0);
        let (x, k) = match (neg_lit(a), neg_lit(b)) {
            (None, Some(k)) => (a, k),
            (Some(k), None) => (b, k),
            _ => {
                let (a, b) = (self.tok(a), self.tok(b));
                return quote!(#a + #b);
            }
        };
        let (x, k) = (self.tok(x), self.lit(-k));
        quote!(#x - #k)
    }

    /// The local bound to the node of this shape, if the function computes it. The graph is
    /// hash-consed, so the sibling exists iff some scheduled node has this shape.
    fn name_of(&self, node: Node) -> Option<Ident> {
        self.names
            .iter()
            .find(|(id, _)| self.g.node(**id) == node)
            .map(|(_, n)| n.clone())
    }

    /// `let _ = arg;` for every argument the operations `ids` (and results `roots`) never read.
    fn unused_args(&self, sig: &Signature, ids: &[Id], roots: &[Id]) -> Vec<TokenStream> {
        sig.arg_names
            .iter()
            .filter(|a| !uses_input(ids, roots, self.g, &self.var_of, a))
            .map(|a| quote!(let _ = #a;))
            .collect()
    }

    /// The whole function in one body.
    fn single(&self, sig: &Signature) -> TokenStream {
        let mut body = Vec::new();
        let mut pairs = HashSet::new();
        for &id in &self.order {
            self.bind(id, &mut body, &mut pairs);
        }
        let unused = self.unused_args(sig, &self.order, &self.spec.roots);
        let result = shape_result(self.spec, &|id| self.tok(id), self.rt);
        let Signature {
            name,
            docs,
            args,
            ret_ty,
            ..
        } = sig;
        let (features, tp) = (self.features(), self.type_params());
        quote! {
            #(#docs)*
            #[inline]
            #features
            pub fn #name #tp (#(#args),*) -> #ret_ty {
                #(#unused)*
                #(#body)*
                #result
            }
        }
    }

    /// The public function calling its parts in turn, and the parts.
    fn split(&self, sig: &Signature, parts: &Parts) -> TokenStream {
        let nslots = Literal::usize_unsuffixed(parts.slot.len());
        let arg_names = &sig.arg_names;
        let mut part_fns = Vec::new();
        let mut calls = Vec::new();
        for p in 0..parts.ids.len() {
            let part_name = format_ident!("{}_part{}", self.spec.name, p);
            part_fns.push(self.part(sig, parts, p, &part_name, &nslots));
            calls.push(quote!(#part_name(#(#arg_names,)* &mut t);));
        }
        let result_atom = |id: Id| match parts.slot.get(&id) {
            Some(&k) => {
                let k = Literal::usize_unsuffixed(k);
                quote!(t[#k])
            }
            None => self.tok(id),
        };
        let result = shape_result(self.spec, &result_atom, self.rt);
        let Signature {
            name,
            docs,
            args,
            ret_ty,
            ..
        } = sig;
        let (features, tp) = (self.features(), self.type_params());
        let zero = if self.generic.is_some() {
            quote!(S::c(0.0))
        } else {
            quote!(0.0f64)
        };
        quote! {
            #(#docs)*
            #features
            pub fn #name #tp (#(#args),*) -> #ret_ty {
                let mut t = [#zero; #nslots];
                #(#calls)*
                #result
            }
            #(#part_fns)*
        }
    }

    /// Part `p`: loads the carried values it reads, computes its operations, stores the values
    /// later parts need.
    fn part(
        &self,
        sig: &Signature,
        parts: &Parts,
        p: usize,
        part_name: &Ident,
        nslots: &Literal,
    ) -> TokenStream {
        let ids = &parts.ids[p];
        let mut needed: Vec<Id> = ids
            .iter()
            .flat_map(|&id| self.g.node(id).operands())
            .filter(|o| parts.part_of.get(o).is_some_and(|&q| q < p))
            .collect();
        needed.sort_unstable();
        needed.dedup();
        let mut body: Vec<TokenStream> = needed
            .into_iter()
            .map(|o| {
                let (n, k) = (&self.names[&o], Literal::usize_unsuffixed(parts.slot[&o]));
                quote!(let #n = t[#k];)
            })
            .collect();
        let mut pairs = HashSet::new();
        for &id in ids {
            self.bind(id, &mut body, &mut pairs);
            if let Some(&k) = parts.slot.get(&id) {
                let (n, k) = (&self.names[&id], Literal::usize_unsuffixed(k));
                body.push(quote!(t[#k] = #n;));
            }
        }
        let doc = format!(
            " Part {} of {} of [`{}`].",
            p + 1,
            parts.ids.len(),
            self.spec.name
        );
        let unused = self.unused_args(sig, ids, &[]);
        let args = &sig.args;
        let (features, tp) = (self.features(), self.type_params());
        let slot_ty = if self.generic.is_some() {
            quote!(S)
        } else {
            quote!(f64)
        };
        quote! {
            #[doc = #doc]
            #[inline(never)]
            #features
            fn #part_name #tp (#(#args,)* t: &mut [#slot_ty; #nslots]) {
                #(#unused)*
                #(#body)*
            }
        }
    }
}
