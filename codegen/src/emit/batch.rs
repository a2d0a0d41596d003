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

use super::function::{FnSpec, Generic, Input, Output, emit_generic};

fn specs(e: &Expansion) -> [FnSpec; 2] {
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

/// The generic functions, compiled for `feature` if given.
fn module(e: &Expansion, rt: &TokenStream, max_ops: usize, feature: Option<&str>) -> TokenStream {
    let generic = Generic {
        target_feature: feature.map(str::to_string),
    };
    let fns = specs(e).map(|s| emit_generic(&e.graph, &s, rt, max_ops, &generic));
    quote!(#(#fns)*)
}

/// One batched entry point: its dispatch and the per-instruction-set runners.
fn entry(
    name: &str,
    scalar: &TokenStream,
    lanes: [usize; 3],
    inputs: &[&str],
    k: &Literal,
    n: &Literal,
    rt: &TokenStream,
) -> TokenStream {
    let f = format_ident!("{name}");
    let target = format_ident!(
        "{}",
        if name.starts_with("dynamics") {
            "dynamics_flat"
        } else {
            "forward_dynamics"
        }
    );
    let args: Vec<Ident> = inputs.iter().map(|i| format_ident!("{i}")).collect();
    let third = if args.len() == 3 {
        let t = &args[2];
        quote!(#t)
    } else {
        quote!(&[])
    };
    let call = |module: TokenStream| {
        if args.len() == 3 {
            quote!(#module::#target(a, b, c))
        } else {
            quote!(#module::#target(a, b))
        }
    };
    let (a0, a1) = (&args[0], &args[1]);
    let [sse, avx2, avx512] = lanes.map(Literal::usize_unsuffixed);
    let generic_call = call(quote!(generic));
    let avx2_call = call(quote!(avx2));
    let avx512_call = call(quote!(avx512));
    let run_avx2 = format_ident!("{name}_avx2");
    let run_avx512 = format_ident!("{name}_avx512");
    let checks = args.iter().map(|a| {
        let s = a.to_string();
        quote!((#s, #a.len()))
    });
    let params = args.iter().map(|a| quote!(#a: &[[#scalar; #n]]));
    let params2: Vec<TokenStream> = args.iter().map(|a| quote!(#a: &[[#scalar; #n]])).collect();
    let doc = format!(
        " `{}` of every state, into `out` (one entry per state), on the widest lanes the CPU has \
         (see `{}::batch`). Every argument must hold the same number of states.",
        target, "symdyn_runtime"
    );
    quote! {
        #[doc = #doc]
        pub fn #f(#(#params,)* out: &mut [[#scalar; #k]]) -> Result<(), #rt::batch::BatchLengthError> {
            #rt::batch::check_batch(&[#(#checks,)* ("out", out.len())])?;
            match #rt::batch::instruction_set() {
                #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
                // SAFETY: `instruction_set` only returns sets this CPU supports.
                #rt::batch::InstructionSet::Avx512 => unsafe { #run_avx512(#(#args,)* out) },
                #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
                // SAFETY: as above.
                #rt::batch::InstructionSet::Avx2 => unsafe { #run_avx2(#(#args,)* out) },
                _ => #rt::batch::run_lanes::<#scalar, #sse, #n, #k>(#a0, #a1, #third, out, |a, b, c| {
                    let _ = c;
                    #generic_call
                }),
            }
            Ok(())
        }

        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
        #[target_feature(enable = "avx2,fma")]
        fn #run_avx2(#(#params2,)* out: &mut [[#scalar; #k]]) {
            #rt::batch::run_lanes::<#scalar, #avx2, #n, #k>(#a0, #a1, #third, out, |a, b, c| {
                let _ = c;
                // The closure inherits the runner's target features: a safe call.
                #avx2_call
            })
        }

        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
        #[target_feature(enable = "avx512f")]
        fn #run_avx512(#(#params2,)* out: &mut [[#scalar; #k]]) {
            #rt::batch::run_lanes::<#scalar, #avx512, #n, #k>(#a0, #a1, #third, out, |a, b, c| {
                let _ = c;
                #avx512_call
            })
        }
    }
}

/// The batched items of a robot module.
pub fn items(e: &Expansion, rt: &TokenStream, max_ops: usize) -> TokenStream {
    let n = e.n;
    let (nl, kl) = (
        Literal::usize_unsuffixed(n),
        Literal::usize_unsuffixed(3 * n * n + n),
    );
    let generic = module(e, rt, max_ops, None);
    let avx2 = module(e, rt, max_ops, Some("avx2,fma"));
    let avx512 = module(e, rt, max_ops, Some("avx512f"));
    let f64_ = quote!(f64);
    let f32_ = quote!(f32);
    let entries = [
        entry(
            "dynamics_batch",
            &f64_,
            [2, 4, 8],
            &["q", "qd"],
            &kl,
            &nl,
            rt,
        ),
        entry(
            "forward_dynamics_batch",
            &f64_,
            [2, 4, 8],
            &["q", "qd", "tau"],
            &nl,
            &nl,
            rt,
        ),
        entry(
            "dynamics_batch_f32",
            &f32_,
            [4, 8, 16],
            &["q", "qd"],
            &kl,
            &nl,
            rt,
        ),
        entry(
            "forward_dynamics_batch_f32",
            &f32_,
            [4, 8, 16],
            &["q", "qd", "tau"],
            &nl,
            &nl,
            rt,
        ),
    ];
    quote! {
        /// Values per state of `dynamics_batch`: M (n²), C (n²), G (n), M⁻¹ (n²), row-major.
        pub const DYNAMICS_LEN: usize = #kl;

        /// M, C, G, M⁻¹ and forward dynamics generic over the scalar (`f32`, lane types, dual
        /// numbers: anything implementing `Scalar`).
        pub mod generic {
            #generic
        }

        /// The generic functions compiled for AVX2 and FMA.
        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
        mod avx2 {
            #avx2
        }

        /// The generic functions compiled for AVX-512F.
        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
        mod avx512 {
            #avx512
        }

        #(#entries)*
    }
}
