//! One generated function.

use std::fmt::Write as _;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{FastMap, FastSet, Graph, Id, Node, Var};

use super::body::Body;
use super::schedule::{Parts, schedule};
use super::signature::{Signature, shape_result, uses_input};
use super::spec::{FnSpec, Soa};

mod bind;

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
    emit_with(g, spec, rt, max_ops, None, false)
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
    emit_with(g, spec, rt, max_ops, Some(generic), false)
}

/// [`emit_function`] (`generic` `None`) or [`emit_generic`] with the bodies as placeholders
/// that [`super::body::splice`] fills in after formatting (what [`crate::generate`] formats).
pub(super) fn emit_with(
    g: &Graph,
    spec: &FnSpec,
    rt: &TokenStream,
    max_ops: usize,
    generic: Option<&Generic>,
    placeholder: bool,
) -> TokenStream {
    let mut e = Emitter::new(g, spec, rt);
    e.generic = generic.cloned();
    e.placeholder &= placeholder;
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
    /// The runtime's path as prettyplease prints it (`::symdyn_runtime`).
    rt_text: String,
    /// Bodies as placeholders ([`super::body`]); off for a runtime path that is not a plain
    /// path (its printed form is then prettyplease's to decide).
    pub(super) placeholder: bool,
    /// Which argument element each input variable is.
    var_of: FastMap<Var, (Ident, usize)>,
    /// The operations in emission order.
    order: Vec<Id>,
    /// The local each operation binds.
    names: FastMap<Id, String>,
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
        let rt_text: String = rt.to_string().split_whitespace().collect();
        let placeholder = rt_text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':');
        let mut e = Emitter {
            g,
            spec,
            rt,
            rt_text,
            placeholder,
            var_of,
            order,
            names: FastMap::default(),
            generic: None,
            soa: None,
        };
        e.names = e.local_names();
        e
    }

    /// Names: sin/cos of input element i are `s{i}`/`c{i}` (`s_qd{i}` for other arrays); the
    /// rest `x{k}` in order.
    fn local_names(&self) -> FastMap<Id, String> {
        let mut k = 0usize;
        let mut names = FastMap::default();
        names.reserve(self.order.len());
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
                        format!("{prefix}{i}")
                    } else {
                        format!("{prefix}_{arr}{i}")
                    }
                }
                _ => {
                    k += 1;
                    format!("x{k}")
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
            _ => Atom::Local(format_ident!("{}", self.names[&id])),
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
    pub(super) fn name(&self, id: Id) -> &str {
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
        let mut body = Body::default();
        let mut pairs = FastSet::default();
        for &id in &self.order {
            self.bind(id, &mut body, &mut pairs);
        }
        let body = body.tokens(self.placeholder);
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
                #body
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
        let mut body = Body::default();
        for o in needed {
            body.push_with(|b| {
                let _ = write!(b, "let {} = t[{}];", self.names[&o], parts.slot[&o]);
            });
        }
        let mut pairs = FastSet::default();
        for &id in ids {
            self.bind(id, &mut body, &mut pairs);
            if let Some(&k) = parts.slot.get(&id) {
                body.push_with(|b| {
                    let _ = write!(b, "t[{k}] = {};", self.names[&id]);
                });
            }
        }
        let body = body.tokens(self.placeholder);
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
                #body
            }
        }
    }
}
