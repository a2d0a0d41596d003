//! The batched and single-precision items of a robot module (robots the build asks for, with
//! forward dynamics): `dynamics_flat` (M, C, G, M⁻¹) and `forward_dynamics` generic over the
//! runtime's `Scalar` in `generic` (f32, dual numbers, user lane types), one copy of them
//! compiled per instruction set (`avx2`, `avx512` modules, x86 only), and the entry points
//! `dynamics_batch`, `forward_dynamics_batch` and their `_f32` twins, which pick the copy at
//! run time (`symdyn_runtime::batch`).
//!
//! Only these two functions get lane copies: they are what samplers and the predictor call in
//! bulk, and each copy costs compile time.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::dynamics::Expansion;

use super::function::{FnSpec, Input, Output};
use super::soa::{Soa, emit_soa};

pub(super) fn specs(e: &Expansion) -> [FnSpec; 2] {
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
    [
        FnSpec {
            name: "dynamics_flat".into(),
            doc: vec!["M, C, G and M⁻¹, flat: n² + n² + n + n² values, matrices row-major.".into()],
            inputs: vec![input("q", 0), input("qd", 1)],
            output: Output::Vector(3 * n * n + n),
            roots: all,
        },
        FnSpec {
            name: "forward_dynamics".into(),
            doc: vec!["Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F).".into()],
            inputs: vec![input("q", 0), input("qd", 1), input("tau", 2)],
            output: Output::Vector(n),
            roots: e.qdd.clone(),
        },
    ]
}

/// The lane loops of one instruction set: `dynamics_f64`, `forward_dynamics_f64` and their
/// f32 twins on `lanes` = (f64, f32) lanes.
fn lanes_module(
    e: &Expansion,
    rt: &TokenStream,
    max_ops: usize,
    lanes: (usize, usize),
    feature: Option<&str>,
) -> TokenStream {
    let mut fns = Vec::new();
    for (single, l) in [(false, lanes.0), (true, lanes.1)] {
        if scalar_path(feature, single) {
            continue;
        }
        for mut spec in specs(e) {
            let base = if spec.name == "dynamics_flat" {
                "dynamics"
            } else {
                "forward_dynamics"
            };
            spec.name = format!("{base}_{}", if single { "f32" } else { "f64" });
            let soa = Soa { lanes: l, single };
            fns.push(emit_soa(&e.graph, &spec, rt, max_ops, soa, feature));
        }
    }
    quote!(#(#fns)*)
}

/// Whether a set and precision run the scalar code state by state: LLVM does not widen the f64
/// lane loops to SSE2's two lanes (it judges them unprofitable), so they would only add the
/// transposition.
fn scalar_path(feature: Option<&str>, single: bool) -> bool {
    feature.is_none() && !single
}

/// An instruction set's module, `InstructionSet` variant, target features and (f64, f32) lanes.
type Set = (
    &'static str,
    &'static str,
    Option<&'static str>,
    (usize, usize),
);

/// The instruction sets.
const SETS: [Set; 3] = [
    ("sse2", "Sse2", None, (2, 4)),
    ("avx2", "Avx2", Some("avx2,fma"), (4, 8)),
    ("avx512", "Avx512", Some("avx512f"), (8, 16)),
];

/// One batched entry point: its dispatch and the per-instruction-set runners.
fn entry(
    name: &str,
    single: bool,
    inputs: &[&str],
    k: &Literal,
    n: &Literal,
    rt: &TokenStream,
) -> TokenStream {
    let f = format_ident!("{name}");
    let dynamics = name.starts_with("dynamics");
    let scalar = if single { quote!(f32) } else { quote!(f64) };
    let suffix = if single { "f32" } else { "f64" };
    let lane_fn = format_ident!(
        "{}_{suffix}",
        if dynamics {
            "dynamics"
        } else {
            "forward_dynamics"
        }
    );
    let generic_fn = format_ident!(
        "{}",
        if dynamics {
            "dynamics_flat"
        } else {
            "forward_dynamics"
        }
    );
    let args: Vec<Ident> = inputs.iter().map(|i| format_ident!("{i}")).collect();
    let (a0, a1) = (&args[0], &args[1]);
    let third = if args.len() == 3 {
        let t = &args[2];
        quote!(#t)
    } else {
        quote!(&[])
    };
    let (lane_call, scalar_call) = if args.len() == 3 {
        (
            quote!(a, b, c, o),
            quote!(generic::#generic_fn::<#scalar>(a, b, c)),
        )
    } else {
        (
            quote!(a, b, o),
            quote!(generic::#generic_fn::<#scalar>(a, b)),
        )
    };
    // The lane sin_cos is exact below these (the scalar one's reduction limits).
    let limit = if single {
        quote!(1.0e4f32)
    } else {
        quote!(1.0e5f64)
    };
    let params: Vec<TokenStream> = args.iter().map(|a| quote!(#a: &[[#scalar; #n]])).collect();
    let checks = args.iter().map(|a| {
        let s = a.to_string();
        quote!((#s, #a.len()))
    });
    let mut arms = Vec::new();
    let mut runners = Vec::new();
    for (module, variant, feature, lanes) in SETS {
        let m = format_ident!("{module}");
        let v = format_ident!("{variant}");
        let l = Literal::usize_unsuffixed(if single { lanes.1 } else { lanes.0 });
        let runner = format_ident!("{name}_{module}");
        let (attr, cfg, call) = match feature {
            Some(feat) => (
                quote!(#[target_feature(enable = #feat)]),
                quote!(#[cfg(any(target_arch = "x86_64", target_arch = "x86"))]),
                // SAFETY: `instruction_set` only returns sets this CPU supports.
                quote!(unsafe { #runner(#(#args,)* out) }),
            ),
            None => (
                TokenStream::new(),
                TokenStream::new(),
                quote!(#runner(#(#args,)* out)),
            ),
        };
        let call_any = call.clone();
        if feature.is_some() {
            arms.push(quote!(#cfg #rt::batch::InstructionSet::#v => #call,));
        }
        if scalar_path(feature, single) {
            let c = if args.len() == 3 {
                quote!(&#third[i])
            } else {
                TokenStream::new()
            };
            let call = if args.len() == 3 {
                quote!(generic::#generic_fn::<#scalar>(&#a0[i], &#a1[i], #c))
            } else {
                quote!(generic::#generic_fn::<#scalar>(&#a0[i], &#a1[i]))
            };
            runners.push(quote! {
                fn #runner(#(#params,)* out: &mut [[#scalar; #k]]) {
                    for (i, o) in out.iter_mut().enumerate() {
                        *o = #call;
                    }
                }
            });
            if feature.is_none() {
                arms.push(quote!(_ => #call_any,));
            }
            continue;
        }
        let scratch = super::soa::scratch_const(&lane_fn.to_string());
        runners.push(quote! {
            #cfg
            #attr
            fn #runner(#(#params,)* out: &mut [[#scalar; #k]]) {
                // Cleared once per batch; every slot is written before it is read.
                let mut t = [[0.0 as #scalar; #l]; #m::#scratch];
                #rt::batch::run_soa::<#scalar, #l, #n, #k>(
                    #a0, #a1, #third, out, #limit,
                    |a, b, c, o| {
                        let _ = c;
                        #m::#lane_fn(#lane_call, &mut t)
                    },
                    |a, b, c| {
                        let _ = c;
                        #scalar_call
                    },
                )
            }
        });
        if feature.is_none() {
            arms.push(quote!(_ => #call,));
        }
    }
    // The portable arm last: a match arm per x86 set first.
    let fallback = arms.remove(0);
    arms.push(fallback);
    let doc = format!(
        " `{generic_fn}` of every state ({}), into `out` (one entry per state), on the lanes \
         the CPU has (see `symdyn_runtime::batch`). Every argument must hold the same number of \
         states; a state with a NaN or huge angle is computed by the scalar code.",
        if single {
            "single precision"
        } else {
            "double precision, bit-identical to the scalar functions"
        }
    );
    quote! {
        #[doc = #doc]
        pub fn #f(#(#params,)* out: &mut [[#scalar; #k]]) -> Result<(), #rt::batch::BatchLengthError> {
            #rt::batch::check_batch(&[#(#checks,)* ("out", out.len())])?;
            match #rt::batch::instruction_set() {
                #(#arms)*
            }
            Ok(())
        }
        #(#runners)*
    }
}

/// The batched items of a robot module.
pub fn items(e: &Expansion, rt: &TokenStream, max_ops: usize) -> TokenStream {
    let n = e.n;
    let (nl, kl) = (
        Literal::usize_unsuffixed(n),
        Literal::usize_unsuffixed(3 * n * n + n),
    );
    let modules = SETS.map(|(module, _, feature, lanes)| {
        let m = format_ident!("{module}");
        let body = lanes_module(e, rt, max_ops, lanes, feature);
        let doc = format!(
            " Lane loops compiled for {}.",
            feature.unwrap_or("the baseline target")
        );
        let cfg = if feature.is_some() {
            quote!(#[cfg(any(target_arch = "x86_64", target_arch = "x86"))])
        } else {
            TokenStream::new()
        };
        quote! {
            #[doc = #doc]
            #cfg
            mod #m {
                #body
            }
        }
    });
    let entries = [
        entry("dynamics_batch", false, &["q", "qd"], &kl, &nl, rt),
        entry(
            "forward_dynamics_batch",
            false,
            &["q", "qd", "tau"],
            &nl,
            &nl,
            rt,
        ),
        entry("dynamics_batch_f32", true, &["q", "qd"], &kl, &nl, rt),
        entry(
            "forward_dynamics_batch_f32",
            true,
            &["q", "qd", "tau"],
            &nl,
            &nl,
            rt,
        ),
    ];
    quote! {
        /// Values per state of `dynamics_batch`: M (n²), C (n²), G (n), M⁻¹ (n²), row-major.
        pub const DYNAMICS_LEN: usize = #kl;

        #(#modules)*

        #(#entries)*
    }
}
