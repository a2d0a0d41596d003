//! Structure-of-arrays lane loops: a function's straight-line body inside `for l in 0..L`,
//! reading `q[i][l]` and writing `out[k][l]`, for the batched entry points.
//!
//! Portable lane types (`[f64; L]` values with element-wise operators) were measured first:
//! LLVM scalarizes those arrays and must re-vectorize thousands of operations with its SLP
//! vectorizer, which on functions of this size gave up (Baxter's M, C, G, M⁻¹ on eight lanes
//! was slower than the scalar code) and took minutes to compile. A loop over lanes is what the
//! loop vectorizer handles well: it widens each operation of the body to the vector width of
//! the function's target features, in time linear in the body. The body is branch-free (the
//! lane `sin_cos` has no fallback; callers check the arguments first and send groups with a
//! huge or NaN angle to the scalar code), so nothing stops it.

use std::collections::HashSet;

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Graph, Id};

use super::function::{Emitter, FnSpec};
use super::schedule::Parts;

/// The lanes and precision of a lane loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Soa {
    /// States per call.
    pub lanes: usize,
    /// f32 instead of f64.
    pub single: bool,
}

impl Soa {
    /// The branch-free `sin_cos` of the lane's precision.
    pub(super) fn sin_cos(&self, rt: &TokenStream) -> TokenStream {
        if self.single {
            quote!(#rt::__sin_cos_f32_lane)
        } else {
            quote!(#rt::__sin_cos_f64_lane)
        }
    }

    fn scalar(&self) -> TokenStream {
        if self.single {
            quote!(f32)
        } else {
            quote!(f64)
        }
    }
}

/// Emits `spec` as `fn name(inputs: &[[T; L]; n]…, out: &mut [[T; L]; k])` with a lane loop
/// (split into parts like the scalar functions), compiled for `feature` if given.
pub fn emit_soa(
    g: &Graph,
    spec: &FnSpec,
    rt: &TokenStream,
    max_ops: usize,
    soa: Soa,
    feature: Option<&str>,
) -> TokenStream {
    let mut e = Emitter::new(g, spec, rt);
    e.soa = Some(soa);
    let parts = Parts::split(g, spec, e.order(), max_ops);
    let t = soa.scalar();
    let lanes = Literal::usize_unsuffixed(soa.lanes);
    let k = Literal::usize_unsuffixed(spec.roots.len());
    let features = match feature {
        Some(f) => quote!(#[target_feature(enable = #f)]),
        None => TokenStream::new(),
    };
    let name = format_ident!("{}", spec.name);
    let arg_names: Vec<_> = spec
        .inputs
        .iter()
        .map(|i| format_ident!("{}", i.name))
        .collect();
    let args: Vec<TokenStream> = spec
        .inputs
        .iter()
        .map(|i| {
            let (a, n) = (
                format_ident!("{}", i.name),
                Literal::usize_unsuffixed(i.len),
            );
            quote!(#a: &[[#t; #lanes]; #n])
        })
        .collect();
    let uses = |ids: &[Id], roots: &[Id]| -> Vec<TokenStream> {
        arg_names
            .iter()
            .filter(|a| !e.reads(ids, roots, a))
            .map(|a| quote!(let _ = #a;))
            .collect()
    };
    let doc = format!(
        " `{}` on {} lanes (structure of arrays).",
        spec.name, soa.lanes
    );
    if parts.ids.len() == 1 {
        let mut body = Vec::new();
        let mut pairs = HashSet::new();
        for &id in e.order() {
            e.bind(id, &mut body, &mut pairs);
        }
        let stores = spec.roots.iter().enumerate().map(|(k, &r)| {
            let (k, v) = (Literal::usize_unsuffixed(k), e.tok(r));
            quote!(out[#k][l] = #v;)
        });
        let unused = uses(e.order(), &spec.roots);
        return quote! {
            #[doc = #doc]
            #[inline]
            #features
            pub(super) fn #name(#(#args,)* out: &mut [[#t; #lanes]; #k]) {
                #(#unused)*
                for l in 0..#lanes {
                    #(#body)*
                    #(#stores)*
                }
            }
        };
    }
    let nslots = Literal::usize_unsuffixed(parts.slot.len());
    let mut part_fns = Vec::new();
    let mut calls = Vec::new();
    for (p, ids) in parts.ids.iter().enumerate() {
        let part_name = format_ident!("{}_part{}", spec.name, p);
        let mut needed: Vec<Id> = ids
            .iter()
            .flat_map(|&id| g.node(id).operands())
            .filter(|o| parts.part_of.get(o).is_some_and(|&q| q < p))
            .collect();
        needed.sort_unstable();
        needed.dedup();
        let mut body: Vec<TokenStream> = needed
            .into_iter()
            .map(|o| {
                let (n, s) = (e.name(o), Literal::usize_unsuffixed(parts.slot[&o]));
                quote!(let #n = t[#s][l];)
            })
            .collect();
        let mut pairs = HashSet::new();
        for &id in ids {
            e.bind(id, &mut body, &mut pairs);
            if let Some(&s) = parts.slot.get(&id) {
                let (n, s) = (e.name(id), Literal::usize_unsuffixed(s));
                body.push(quote!(t[#s][l] = #n;));
            }
        }
        let unused = uses(ids, &[]);
        part_fns.push(quote! {
            #[inline(never)]
            #features
            fn #part_name(#(#args,)* t: &mut [[#t; #lanes]; #nslots]) {
                #(#unused)*
                for l in 0..#lanes {
                    #(#body)*
                }
            }
        });
        calls.push(quote!(#part_name(#(#arg_names,)* &mut t);));
    }
    let stores = spec.roots.iter().enumerate().map(|(k, &r)| {
        let k = Literal::usize_unsuffixed(k);
        match parts.slot.get(&r) {
            Some(&s) => {
                let s = Literal::usize_unsuffixed(s);
                quote!(out[#k][l] = t[#s][l];)
            }
            None => {
                let v = e.tok(r);
                quote!(out[#k][l] = #v;)
            }
        }
    });
    quote! {
        #[doc = #doc]
        #features
        pub(super) fn #name(#(#args,)* out: &mut [[#t; #lanes]; #k]) {
            let mut t = [[0.0 as #t; #lanes]; #nslots];
            #(#calls)*
            for l in 0..#lanes {
                #(#stores)*
            }
        }
        #(#part_fns)*
    }
}
