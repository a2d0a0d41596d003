//! The batched items of a robot module (robots the build asks for): for each function in
//! [`BATCHED`], one lane copy per instruction set and precision (`sse2`, `avx2`, `avx512`
//! modules; the wide ones x86 only) and the entry points `<name>_batch` and `<name>_batch_f32`
//! (one result array per state) and `<name>_batch_soa` and `<name>_batch_soa_f32` (structure
//! of arrays: one run of values per result, so no transposition out of the lanes), which pick
//! the copy at run time (`symdyn_runtime::batch`) and fall back to the scalar code (the plain
//! f64 functions, the `generic` module's f32 ones) for states the lanes cannot take.
//!
//! Only the functions in [`BATCHED`] get lane copies: they are what samplers, identification,
//! the predictor and MPC or DDP rollouts call in bulk, and each copy costs compile time (five
//! copies per function). The full regressor is left out. The derivatives get lane copies only
//! when the build asks for them (`EmitOptions::batch_derivatives`); without, their entry points
//! exist all the same and run the scalar code state by state. The forward-dynamics derivatives'
//! lanes compute what their scalar function does (the LDLᵀ factors, q̈ and ∂τ/∂x); each state
//! is then solved in place by the runtime (`forward_dynamics_derivatives_in_place`), so their
//! batches have the per-state layout only.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::dynamics::Expansion;

use super::derived::FLAT;
use super::soa::emit_soa;
use super::spec::Soa;
use super::spec::{FnSpec, Input, Output};

mod entry;

use entry::entries;

/// The functions with batched entry points, by their name in the `generic` module.
pub const BATCHED: [&str; 10] = [
    "dynamics_flat",
    "forward_dynamics",
    "inverse_dynamics",
    "bias",
    "gravity",
    "mass_matrix",
    "tool_pose_jacobian_flat",
    "base_regressor_flat",
    "inverse_dynamics_derivatives_flat",
    "forward_dynamics_derivatives_flat",
];

/// Whether a batched function's lanes leave a solve to do per state: the forward-dynamics
/// derivatives, whose entry points return q̈ and ∂q̈/∂x rather than the factors.
fn solves_per_state(spec: &FnSpec) -> bool {
    spec.name == "forward_dynamics_derivatives_flat"
}

/// Whether a batched function gets lane copies: all but the derivatives always, the
/// derivatives when the build asks for them (`EmitOptions::batch_derivatives`); without lanes
/// their entry points run the scalar code state by state.
fn has_lanes(spec: &FnSpec, derivative_lanes: bool) -> bool {
    derivative_lanes || !spec.name.ends_with("_derivatives_flat")
}

/// `dynamics_flat`: M, C, G and M⁻¹ in one array (the generic and batched form of `dynamics`).
pub(super) fn dynamics_flat(e: &Expansion) -> FnSpec {
    let n = e.n;
    let input = |name, block: usize| Input {
        name,
        first_var: (block * n) as u32,
        len: n,
    };
    let mut all = e.m.clone();
    all.extend(&e.c);
    all.extend(&e.g);
    all.extend(&e.minv);
    FnSpec {
        name: "dynamics_flat".into(),
        doc: vec!["M, C, G and M⁻¹, flat: n² + n² + n + n² values, matrices row-major.".into()],
        inputs: vec![input("q", 0), input("qd", 1)],
        output: Output::Vector(3 * n * n + n),
        roots: all,
    }
}

/// The specifications of the batched functions this robot has (in [`BATCHED`] order).
fn batched_specs(e: &Expansion) -> Vec<FnSpec> {
    let mut all = super::quantities::function_specs(e);
    if !e.minv.is_empty() {
        all.push(dynamics_flat(e));
    }
    BATCHED
        .iter()
        .filter_map(|name| all.iter().find(|s| s.name == *name).cloned())
        .collect()
}

/// A function's name without `_flat`: the stem of its lane copies and entry points.
fn stem(spec: &FnSpec) -> &str {
    spec.name.trim_end_matches(FLAT)
}

/// Whether a set and precision run the scalar code state by state: LLVM does not widen the f64
/// lane loops to SSE2's two lanes (it judges them unprofitable), so they would only add the
/// transposition.
fn scalar_path(feature: Option<&str>, single: bool) -> bool {
    feature.is_none() && !single
}

/// The instruction set every x86 CPU has (and the only one elsewhere): the one without
/// target features, whose module holds the runners of the functions without lanes.
fn baseline() -> &'static Set {
    SETS.iter()
        .find(|s| s.feature.is_none())
        .expect("SETS has a baseline set")
}

/// An instruction set: its module, `InstructionSet` variant, target features and (f64, f32)
/// lanes.
struct Set {
    module: &'static str,
    variant: &'static str,
    feature: Option<&'static str>,
    lanes: (usize, usize),
}

/// The instruction sets.
const SETS: [Set; 3] = [
    Set {
        module: "sse2",
        variant: "Sse2",
        feature: None,
        lanes: (2, 4),
    },
    Set {
        module: "avx2",
        variant: "Avx2",
        feature: Some("avx2,fma"),
        lanes: (4, 8),
    },
    Set {
        module: "avx512",
        variant: "Avx512",
        feature: Some("avx512f"),
        lanes: (8, 16),
    },
];

/// The lane loops of one instruction set: `<stem>_f64` and `<stem>_f32` of every batched
/// function (their runners, `<stem>_batch_f64` and `<stem>_batch_f32`, sit beside them).
fn lanes_module(
    specs: &[FnSpec],
    e: &Expansion,
    rt: &TokenStream,
    max_ops: usize,
    set: &Set,
) -> TokenStream {
    let mut fns = Vec::new();
    for (single, l) in [(false, set.lanes.0), (true, set.lanes.1)] {
        if scalar_path(set.feature, single) {
            continue;
        }
        for spec in specs {
            let mut spec = spec.clone();
            spec.name = format!("{}_{}", stem(&spec), if single { "f32" } else { "f64" });
            let soa = Soa { lanes: l, single };
            fns.push(emit_soa(&e.graph, &spec, rt, max_ops, soa, set.feature));
        }
    }
    quote!(#(#fns)*)
}

/// The batched items of a robot module.
pub fn items(
    e: &Expansion,
    rt: &TokenStream,
    max_ops: usize,
    derivative_lanes: bool,
) -> TokenStream {
    let specs = batched_specs(e);
    let with_lanes: Vec<FnSpec> = specs
        .iter()
        .filter(|s| has_lanes(s, derivative_lanes))
        .cloned()
        .collect();
    let modules = SETS.iter().map(|set| {
        let m = format_ident!("{}", set.module);
        let body = lanes_module(&with_lanes, e, rt, max_ops, set);
        // A function without lanes has its scalar runner in the baseline set only.
        let runners = specs
            .iter()
            .flat_map(|spec| entries(spec, rt, has_lanes(spec, derivative_lanes)))
            .filter(|entry| entry.lanes || std::ptr::eq(set, baseline()))
            .map(|entry| entry.runner(set))
            .collect::<Vec<_>>();
        let doc = format!(
            " Lane loops compiled for {}.",
            set.feature.unwrap_or("the baseline target")
        );
        let cfg = if set.feature.is_some() {
            quote!(#[cfg(any(target_arch = "x86_64", target_arch = "x86"))])
        } else {
            TokenStream::new()
        };
        quote! {
            #[doc = #doc]
            #cfg
            mod #m {
                #body
                #(#runners)*
            }
        }
    });
    let lens = specs.iter().map(|spec| {
        let c = format_ident!("{}_LEN", stem(spec).to_uppercase());
        let k = Literal::usize_unsuffixed(spec.roots.len());
        let doc = if solves_per_state(spec) {
            format!(" Values per state of `{}_batch`.", stem(spec))
        } else {
            format!(
                " Values per state of `{0}_batch` (and per state of `{0}_batch_soa`'s `out`).",
                stem(spec)
            )
        };
        quote!(#[doc = #doc] pub const #c: usize = #k;)
    });
    let entries = specs.iter().flat_map(|spec| {
        entries(spec, rt, has_lanes(spec, derivative_lanes)).map(|entry| entry.items())
    });
    quote! {
        #(#lens)*

        #(#modules)*

        #(#entries)*
    }
}
