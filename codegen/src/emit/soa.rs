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

use std::fmt::Write as _;

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{FastMap, FastSet, Graph, Id};

use super::body::Body;
use super::function::Emitter;
use super::schedule::Parts;
use super::spec::{FnSpec, Soa};

/// The most distinct memory locations one lane loop may touch: below LLVM's alias-set
/// saturation threshold of 250 pointers (see [`Parts::split_for_lanes`]), with room for the
/// loop's own bookkeeping.
const MAX_ACCESSES: usize = 200;

/// The name of the constant that holds the scratch slots a lane function needs.
pub(super) fn scratch_const(name: &str) -> proc_macro2::Ident {
    format_ident!("{}_SCRATCH", name.to_uppercase())
}

/// Emits `spec` as `fn name(inputs: &[[T; L]; n]…, out: &mut [[T; L]; k], t: &mut [[T; L]; S])`
/// with a lane loop (split into parts like the scalar functions), compiled for `feature` if
/// given, and `const NAME_SCRATCH: usize = S`. The caller owns the scratch `t` (the values
/// carried from one part to the next), so a batch clears it once, not once per group; each part
/// stores the results it computes straight into `out`.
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
    // Lane functions are emitted only inside a robot module, which `generate` formats and
    // splices ([`super::body`]).
    let parts = Parts::split_for_lanes(g, spec, e.order(), max_ops, MAX_ACCESSES);
    let sig = LaneSignature::of(spec, soa, feature);
    let results = result_indices(spec);
    let mut part_fns = Vec::new();
    let mut calls = Vec::new();
    for p in 0..parts.ids.len() {
        let part_name = format_ident!("{}_part{}", spec.name, p);
        part_fns.push(lane_part(&e, &sig, &parts, p, &part_name, &results));
        let arg_names = &sig.arg_names;
        calls.push(quote!(#part_name(#(#arg_names,)* out, t);));
    }
    let direct = direct_results(&e, spec, &parts, &sig.lanes);
    let doc = format!(
        " `{}` on {} lanes (structure of arrays); `t` is scratch of `{}` slots.",
        spec.name, soa.lanes, sig.scratch
    );
    let LaneSignature {
        args,
        t,
        lanes,
        k,
        features,
        scratch,
        ..
    } = &sig;
    let name = format_ident!("{}", spec.name);
    let nslots = Literal::usize_unsuffixed(parts.slot.len());
    quote! {
        /// Scratch slots of the lane function below.
        pub(super) const #scratch: usize = #nslots;
        #[doc = #doc]
        #features
        pub(super) fn #name(#(#args,)* out: &mut [[#t; #lanes]; #k], t: &mut [[#t; #lanes]; #scratch]) {
            #(#calls)*
            #direct
        }
        #(#part_fns)*
    }
}

/// What the lane function and its parts share: the lane type `[T; L]` of each argument, the
/// result count, the target features and the scratch constant.
struct LaneSignature {
    /// Argument names (`q`, `qd`, …).
    arg_names: Vec<proc_macro2::Ident>,
    /// `q: &[[T; L]; n]`, ….
    args: Vec<TokenStream>,
    /// The scalar `T`.
    t: TokenStream,
    /// `L`.
    lanes: Literal,
    /// The number of results k.
    k: Literal,
    /// `#[target_feature(enable = …)]`, or nothing.
    features: TokenStream,
    /// The name of the scratch-size constant.
    scratch: proc_macro2::Ident,
}

impl LaneSignature {
    fn of(spec: &FnSpec, soa: Soa, feature: Option<&str>) -> LaneSignature {
        let t = soa.scalar();
        let lanes = Literal::usize_unsuffixed(soa.lanes);
        let args = spec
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
        LaneSignature {
            arg_names: spec
                .inputs
                .iter()
                .map(|i| format_ident!("{}", i.name))
                .collect(),
            args,
            t,
            lanes,
            k: Literal::usize_unsuffixed(spec.roots.len()),
            features: match feature {
                Some(f) => quote!(#[target_feature(enable = #f)]),
                None => TokenStream::new(),
            },
            scratch: scratch_const(&spec.name),
        }
    }
}

/// Where each result goes: the indices into `out` of every root (a value can be several
/// results, e.g. both halves of M).
fn result_indices(spec: &FnSpec) -> FastMap<Id, Vec<usize>> {
    let mut result_of: FastMap<Id, Vec<usize>> = FastMap::default();
    for (k, &r) in spec.roots.iter().enumerate() {
        result_of.entry(r).or_default().push(k);
    }
    result_of
}

/// Part `p` of the lane function: loads the carried values it reads from the scratch, computes
/// its operations in the lane loop, stores the values later parts need and the results it
/// computes.
fn lane_part(
    e: &Emitter<'_>,
    sig: &LaneSignature,
    parts: &Parts,
    p: usize,
    part_name: &proc_macro2::Ident,
    results: &FastMap<Id, Vec<usize>>,
) -> TokenStream {
    let ids = &parts.ids[p];
    let g = e.graph();
    let mut needed: Vec<Id> = ids
        .iter()
        .flat_map(|&id| g.node(id).operands())
        .filter(|o| parts.part_of.get(o).is_some_and(|&q| q < p))
        .collect();
    needed.sort_unstable();
    needed.dedup();
    let mut body = Body::default();
    for o in needed {
        body.push_with(|b| {
            let _ = write!(b, "let {} = t[{}][l];", e.name(o), parts.slot[&o]);
        });
    }
    let mut pairs = FastSet::default();
    for &id in ids {
        e.bind(id, &mut body, &mut pairs);
        let n = e.name(id);
        if let Some(&s) = parts.slot.get(&id) {
            body.push_with(|b| {
                let _ = write!(b, "t[{s}][l] = {n};");
            });
        }
        for &k in results.get(&id).into_iter().flatten() {
            body.push_with(|b| {
                let _ = write!(b, "out[{k}][l] = {n};");
            });
        }
    }
    let body = body.tokens(e.placeholder);
    let unused: Vec<TokenStream> = sig
        .arg_names
        .iter()
        .filter(|a| !e.reads(ids, &[], a))
        .map(|a| quote!(let _ = #a;))
        .collect();
    let LaneSignature {
        args,
        t,
        lanes,
        k,
        features,
        scratch,
        ..
    } = sig;
    quote! {
        #[inline(never)]
        #features
        fn #part_name(#(#args,)* out: &mut [[#t; #lanes]; #k], t: &mut [[#t; #lanes]; #scratch]) {
            #(#unused)*
            let _ = (&out, &t);
            for l in 0..#lanes {
                #body
            }
        }
    }
}

/// The results that no part computes (constants and inputs), written in a lane loop of their
/// own; nothing if there are none.
fn direct_results(e: &Emitter<'_>, spec: &FnSpec, parts: &Parts, lanes: &Literal) -> TokenStream {
    let direct: Vec<TokenStream> = spec
        .roots
        .iter()
        .enumerate()
        .filter(|(_, r)| !parts.part_of.contains_key(r))
        .map(|(k, &r)| {
            let (k, v) = (Literal::usize_unsuffixed(k), e.tok(r));
            quote!(out[#k][l] = #v;)
        })
        .collect();
    if direct.is_empty() {
        TokenStream::new()
    } else {
        quote!(for l in 0..#lanes { #(#direct)* })
    }
}
