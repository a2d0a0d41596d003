//! A whole robot module: constants, the dynamics functions, the `Robot` implementation.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::dynamics::Expansion;
use crate::expr::OpCount;
use crate::model::Model;

use super::function::emit_with;
use super::quantities::function_specs;
use super::spec::FnSpec;

/// Options of the emitter.
#[derive(Debug, Clone)]
pub struct EmitOptions {
    /// Path of the runtime crate providing `math`, `Robot`, `Dynamics`, `JointLimits`:
    /// `::symdyn_runtime` by default (the `symdyn-runtime` crate).
    pub runtime: String,
    /// Largest number of operations in one emitted function body.
    pub max_ops_per_function: usize,
    /// The robot file path recorded in the header and returned by `AnyRobot::source`.
    pub source: String,
    /// Input files embedded as `SOURCE_FILES` (`(path, text)`; the robot file first, under the
    /// same path as `source`), so that a binary can rebuild the model it was generated from
    /// without the files ([`crate::generate_file`] fills this in).
    pub embedded: Vec<(String, String)>,
    /// Generate the batched lanes and single-precision functions (`emit::batch`); robots
    /// without forward dynamics have none.
    pub batch: bool,
    /// Generate the `generic` module (every function generic over `Scalar`); always with
    /// `batch`.
    pub generic: bool,
    /// With `batch`, lane copies of the inverse- and forward-dynamics derivatives too. Without
    /// it their batched entry points exist all the same and run the scalar code state by
    /// state (bit-identical, no faster): five lane copies of these two functions double a
    /// 7-joint arm's batched code and add about half to its release build.
    pub batch_derivatives: bool,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            runtime: "::symdyn_runtime".into(),
            max_ops_per_function: super::MAX_OPS_PER_FUNCTION,
            source: String::new(),
            embedded: Vec::new(),
            batch: false,
            generic: true,
            batch_derivatives: false,
        }
    }
}

/// One generated function and its operation count.
#[derive(Debug, Clone)]
pub struct FunctionStats {
    /// Function name.
    pub name: String,
    /// Operations it executes.
    pub ops: OpCount,
}

/// Emits the module body for `model` (to be placed in `pub mod <name> { … }`), and the op
/// count of every public function.
///
/// The straight-line bodies of the functions are placeholder statements carrying their text
/// (see [`splice_bodies`](super::splice_bodies)): format the tokens with prettyplease and pass
/// the result to `splice_bodies`, or turn the placeholders back into statements with
/// [`expand_bodies`](super::expand_bodies) first, as [`crate::generate`] does.
pub fn emit_robot(
    model: &Model,
    e: &Expansion,
    opts: &EmitOptions,
) -> (TokenStream, Vec<FunctionStats>) {
    let rt: TokenStream = opts
        .runtime
        .parse()
        .unwrap_or_else(|_| quote!(::symdyn_runtime));
    let n = e.n;
    let nl = Literal::usize_unsuffixed(n);
    let (fns, stats) = functions(e, &rt, opts.max_ops_per_function);
    let constants = constants(model, opts, &rt, &nl);
    let ty = format_ident!("{}", type_name(model.name()));
    let robot_name = model.name();
    let source = &opts.source;
    let ty_doc = format!(" The `{robot_name}` robot ({n} joints), generated from `{source}`.");
    let trait_impl = robot_impl(model, &rt, &ty, &nl, source);
    let (wrappers, derived_impls) = if model.has_forward_dynamics() {
        (
            super::derived::wrappers(n, &rt),
            super::derived::impls(&ty, n, &rt),
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let identification = super::regressor::items(model, e, &rt);
    let (generic, batch) = generic_and_batch(e, opts, &rt);
    let tokens = quote! {
        #constants

        #(#fns)*
        #wrappers
        #identification
        #generic
        #batch

        #[doc = #ty_doc]
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        pub struct #ty;

        #trait_impl

        #derived_impls
    };
    (tokens, stats)
}

/// Every function of [`function_specs`], its doc ending in its operation count, and the counts.
fn functions(
    e: &Expansion,
    rt: &TokenStream,
    max_ops: usize,
) -> (Vec<TokenStream>, Vec<FunctionStats>) {
    let mut stats = Vec::new();
    let mut fns = Vec::new();
    for mut spec in function_specs(e) {
        let ops = e.graph.count(&spec.roots);
        spec.doc.push(String::new());
        spec.doc.push(format!("Operations: {ops}."));
        stats.push(FunctionStats {
            // A flat function's cost is its public wrapper's (the reshape is a copy).
            name: spec.name.trim_end_matches(super::derived::FLAT).to_string(),
            ops,
        });
        fns.push(emit_with(&e.graph, &spec, rt, max_ops, None, true));
    }
    (fns, stats)
}

/// `DOF`, `JOINT_NAMES`, `LIMITS`, `GRAVITY` and the embedded `SOURCE_FILES`.
fn constants(model: &Model, opts: &EmitOptions, rt: &TokenStream, nl: &Literal) -> TokenStream {
    let names = model.joints().iter().map(|j| j.name.as_str());
    let limits = model.joints().iter().map(|j| {
        let (lo, hi, v, ef) = (
            limit(j.limits.lower),
            limit(j.limits.upper),
            limit(j.limits.velocity),
            limit(j.limits.effort),
        );
        quote!(#rt::JointLimits { lower: #lo, upper: #hi, velocity: #v, effort: #ef })
    });
    let gravity = model
        .gravity()
        .iter()
        .map(|&v| Literal::f64_unsuffixed(v))
        .collect::<Vec<_>>();
    let files = opts
        .embedded
        .iter()
        .map(|(path, text)| quote!(#rt::SourceFile { path: #path, text: #text }));
    let n_files = Literal::usize_unsuffixed(opts.embedded.len());
    quote! {
        /// Degrees of freedom.
        pub const DOF: usize = #nl;
        /// Joint names, base to tip.
        pub static JOINT_NAMES: [&str; #nl] = [#(#names),*];
        /// Joint limits, base to tip.
        pub static LIMITS: [#rt::JointLimits; #nl] = [#(#limits),*];
        /// Gravity acceleration in the base frame (m/s²).
        pub const GRAVITY: [f64; 3] = [#(#gravity),*];
        /// The robot file and the files it points at, as they were when this code was
        /// generated (what `symdyn` rebuilds the model from at run time).
        pub static SOURCE_FILES: [#rt::SourceFile; #n_files] = [#(#files),*];
    }
}

/// One joint limit as a literal, `f64::INFINITY` or `f64::NEG_INFINITY`.
fn limit(v: f64) -> TokenStream {
    if v == f64::INFINITY {
        quote!(f64::INFINITY)
    } else if v == f64::NEG_INFINITY {
        quote!(f64::NEG_INFINITY)
    } else {
        let l = Literal::f64_unsuffixed(v);
        quote!(#l)
    }
}

/// The `generic` module and the batches, as `opts` asks for them.
fn generic_and_batch(
    e: &Expansion,
    opts: &EmitOptions,
    rt: &TokenStream,
) -> (TokenStream, TokenStream) {
    let max_ops = opts.max_ops_per_function;
    // A batched robot without the `generic` option still needs the f32 fallbacks of its
    // batches: only those are emitted (each costs the front end time).
    let generic = if opts.generic {
        generic_module(e, rt, max_ops, None)
    } else if opts.batch {
        generic_module(e, rt, max_ops, Some(&super::batch::BATCHED))
    } else {
        TokenStream::new()
    };
    let batch = if opts.batch {
        super::batch::items(e, rt, max_ops, opts.batch_derivatives)
    } else {
        TokenStream::new()
    };
    (generic, batch)
}

/// Every function of the robot generic over the runtime's `Scalar` (f32, dual numbers, lane
/// types), in `pub mod generic`: the same names, arrays of `S` in and out (`dynamics` is
/// `dynamics_flat` there: M, C, G, M⁻¹ in one array). Generic code is compiled only where it
/// is instantiated, so the module costs the generated crate front-end time only; `only` keeps
/// just the functions named.
fn generic_module(
    e: &Expansion,
    rt: &TokenStream,
    max_ops: usize,
    only: Option<&[&str]>,
) -> TokenStream {
    let mut specs: Vec<FnSpec> = function_specs(e)
        .into_iter()
        .filter(|s| !matches!(s.output, super::spec::Output::Dynamics(_)))
        .collect();
    if !e.minv.is_empty() {
        specs.push(super::batch::dynamics_flat(e));
    }
    if let Some(only) = only {
        specs.retain(|s| only.contains(&s.name.as_str()));
    }
    let fns = specs.iter().map(|s| {
        emit_with(
            &e.graph,
            s,
            rt,
            max_ops,
            Some(&super::function::Generic::default()),
            true,
        )
    });
    quote! {
        /// Every function of this robot generic over the scalar (`f32`, `Dual64` with the
        /// runtime's `dual` feature, lane types: anything implementing `Scalar`), under the
        /// same names; `dynamics_flat` is M, C, G, M⁻¹ in one array. With `S = f64` each is
        /// bit-identical to the plain function.
        pub mod generic {
            #(#fns)*
        }
    }
}

/// The `InverseDynamics` implementation of a robot (every robot has one), its `Robot`
/// implementation if its mass matrix is regular, and `AnyRobot` through `impl_any_robot!`
/// (`impl_any_robot!(inverse: …)` for a singular robot).
fn robot_impl(
    model: &Model,
    rt: &TokenStream,
    ty: &proc_macro2::Ident,
    nl: &Literal,
    source: &str,
) -> TokenStream {
    let robot_name = model.name();
    let forward = model.has_forward_dynamics();
    // A singular robot has no generated `inverse_dynamics` function: the trait's default
    // (M q̈ + bias) is its inverse dynamics.
    let inverse_dynamics = forward.then(|| {
        quote! {
            fn inverse_dynamics(&self, q: &[f64; #nl], qd: &[f64; #nl], qdd: &[f64; #nl]) -> [f64; #nl] {
                inverse_dynamics(q, qd, qdd)
            }
        }
    });
    let inverse = quote! {
        impl #rt::InverseDynamics<#nl> for #ty {
            fn name(&self) -> &'static str { #robot_name }
            fn joint_names(&self) -> &'static [&'static str; #nl] { &JOINT_NAMES }
            fn limits(&self) -> &'static [#rt::JointLimits; #nl] { &LIMITS }
            fn mass_matrix(&self, q: &[f64; #nl]) -> [[f64; #nl]; #nl] { mass_matrix(q) }
            fn coriolis_matrix(&self, q: &[f64; #nl], qd: &[f64; #nl]) -> [[f64; #nl]; #nl] { coriolis_matrix(q, qd) }
            fn gravity(&self, q: &[f64; #nl]) -> [f64; #nl] { gravity(q) }
            fn bias(&self, q: &[f64; #nl], qd: &[f64; #nl]) -> [f64; #nl] { bias(q, qd) }
            fn friction(&self, qd: &[f64; #nl]) -> [f64; #nl] { friction(qd) }
            fn friction_smooth(&self, qd: &[f64; #nl]) -> [f64; #nl] { friction_smooth(qd) }
            #inverse_dynamics
        }
    };
    let any = quote!(#ty, #nl, #source, &SOURCE_FILES, &INERTIAL_PARAMETERS, regressor_flat, base_regressor_flat);
    if !forward {
        return quote! {
            #inverse

            #rt::impl_any_robot!(inverse: #any);
        };
    }
    quote! {
        #inverse

        impl #rt::Robot<#nl> for #ty {
            fn mass_matrix_inverse(&self, q: &[f64; #nl]) -> [[f64; #nl]; #nl] { mass_matrix_inverse(q) }
            fn forward_dynamics(&self, q: &[f64; #nl], qd: &[f64; #nl], tau: &[f64; #nl]) -> [f64; #nl] {
                forward_dynamics(q, qd, tau)
            }
            fn dynamics(&self, q: &[f64; #nl], qd: &[f64; #nl]) -> #rt::Dynamics<#nl> { dynamics(q, qd) }
        }

        #rt::impl_any_robot!(#any);
    }
}

/// `baxter_left` → `BaxterLeft` (defined in `symdyn-model`, which also rejects robot names
/// whose type would clash with a generated item).
pub use crate::model::type_name;

#[cfg(test)]
mod tests {
    use super::*;

    /// Every item the emitter generates in a robot module is one `symdyn-model` reserves, so
    /// that robot-name validation knows every name a robot's type could clash with.
    /// A two-joint arm.
    fn two_joint_arm() -> crate::model::Model {
        let toml = "name = \"arm\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
            [[link]]\njoint = \"j1\"\ntype = \"revolute\"\na = 0.5\nd = 0.0\nalpha = 0.3\n\
            theta_offset = 0.0\nmass = 1.0\ncom = [0.1, 0.0, 0.0]\n\
            inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]\n\
            limits = { position = [-1.0, 1.0], velocity = 1.0, effort = 1.0 }\n";
        let toml = format!(
            "{toml}{}",
            &toml[toml.find("[[link]]").unwrap()..].replace("j1", "j2")
        );
        crate::model::parse_robot_str("arm.toml", std::path::Path::new("."), &toml).unwrap()
    }

    /// The names of the functions in module `module` of the emitted items (`None`: top level).
    fn functions_in(file: &syn::File, module: Option<&str>) -> Vec<String> {
        let items = match module {
            None => &file.items,
            Some(m) => file
                .items
                .iter()
                .find_map(|i| match i {
                    syn::Item::Mod(x) if x.ident == m => x.content.as_ref().map(|c| &c.1),
                    _ => None,
                })
                .unwrap_or_else(|| panic!("no module {m}")),
        };
        items
            .iter()
            .filter_map(|i| match i {
                syn::Item::Fn(f) => Some(f.sig.ident.to_string()),
                _ => None,
            })
            .collect()
    }

    /// The derivative batches exist with and without their lane copies; only
    /// `batch_derivatives` adds the lane functions and the wide sets' runners.
    #[test]
    fn derivative_lanes_follow_the_option() {
        let model = two_joint_arm();
        let e = crate::dynamics::expand(&model);
        for lanes in [false, true] {
            let opts = EmitOptions {
                batch: true,
                batch_derivatives: lanes,
                ..EmitOptions::default()
            };
            let file: syn::File = syn::parse2(emit_robot(&model, &e, &opts).0).unwrap();
            let top = functions_in(&file, None);
            for f in [
                "inverse_dynamics_derivatives_batch",
                "inverse_dynamics_derivatives_batch_soa_f32",
                "forward_dynamics_derivatives_batch",
                "forward_dynamics_derivatives_batch_f32",
            ] {
                assert!(top.iter().any(|t| t == f), "{f} missing (lanes {lanes})");
            }
            let wide = functions_in(&file, Some("avx512"));
            for f in [
                "inverse_dynamics_derivatives_f64",
                "forward_dynamics_derivatives_batch_f64",
            ] {
                assert_eq!(wide.iter().any(|t| t == f), lanes, "{f} (lanes {lanes})");
            }
            // The other batches keep their lanes either way.
            assert!(wide.iter().any(|t| t == "dynamics_f64"), "lanes {lanes}");
            let baseline = functions_in(&file, Some("sse2"));
            assert!(
                baseline
                    .iter()
                    .any(|t| t == "forward_dynamics_derivatives_batch_f64")
            );
        }
    }

    #[test]
    fn every_generated_item_is_reserved_in_the_model() {
        let model = two_joint_arm();
        let e = crate::dynamics::expand(&model);
        let opts = EmitOptions {
            max_ops_per_function: 16, // forces split functions and their parts
            batch: true,
            ..EmitOptions::default()
        };
        let (tokens, _) = emit_robot(&model, &e, &opts);
        let file: syn::File = syn::parse2(tokens).unwrap();
        let mut parts = 0;
        for item in &file.items {
            let name = match item {
                syn::Item::Const(c) => c.ident.to_string(),
                syn::Item::Static(s) => s.ident.to_string(),
                syn::Item::Fn(f) => f.sig.ident.to_string(),
                syn::Item::Struct(s) => s.ident.to_string(),
                syn::Item::Mod(m) => m.ident.to_string(),
                syn::Item::Impl(_) | syn::Item::Macro(_) => continue,
                other => panic!("unexpected item {}", quote!(#other)),
            };
            if name == "Arm" {
                continue;
            }
            let base = match name.split_once("_part") {
                Some((f, n)) if n.parse::<usize>().is_ok() => {
                    parts += 1;
                    f.to_string()
                }
                _ => name.clone(),
            };
            assert!(
                crate::model::IN_MODULE.contains(&base.as_str()),
                "`{name}` is not in symdyn_model::IN_MODULE"
            );
        }
        assert!(
            parts > 0,
            "no split functions: the part names went unchecked"
        );
    }
}
