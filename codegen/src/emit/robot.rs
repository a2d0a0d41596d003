//! A whole robot module: constants, the dynamics functions, the `Robot` implementation.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::dynamics::Expansion;
use crate::expr::OpCount;
use crate::model::Model;

use super::function::{FnSpec, Input, Output, emit_function};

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
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            runtime: "::symdyn_runtime".into(),
            max_ops_per_function: 1500,
            source: String::new(),
            embedded: Vec::new(),
            batch: false,
            generic: true,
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

/// The function specifications of a robot, with their op counts.
pub fn function_specs(e: &Expansion) -> Vec<FnSpec> {
    let n = e.n;
    let q = Input {
        name: "q",
        first_var: 0,
        len: n,
    };
    let qd = Input {
        name: "qd",
        first_var: n as u32,
        len: n,
    };
    let tau = Input {
        name: "tau",
        first_var: 2 * n as u32,
        len: n,
    };
    let conv = "Matrices are row-major: `m[i][j]` is row i, column j.";
    // A structurally singular M has no inverse: M⁻¹, forward dynamics and `dynamics` (which
    // includes M⁻¹) are not generated for it.
    let regular = !e.minv.is_empty();
    let mut specs = vec![
        FnSpec {
            name: "mass_matrix".into(),
            doc: vec!["Mass matrix M(q) (kg·m², symmetric positive semi-definite; the drives' armature is on its diagonal).".into(), conv.into()],
            inputs: vec![q.clone()],
            output: Output::Matrix(n),
            roots: e.m.clone(),
        },
        FnSpec {
            name: "coriolis_matrix".into(),
            doc: vec![
                "Coriolis matrix C(q, q̇) from Christoffel symbols of the first kind, so that Ṁ − 2C is skew-symmetric.".into(),
                conv.into(),
            ],
            inputs: vec![q.clone(), qd.clone()],
            output: Output::Matrix(n),
            roots: e.c.clone(),
        },
        FnSpec {
            name: "gravity".into(),
            doc: vec!["Gravity vector G(q) = ∂V/∂q (N·m or N).".into()],
            inputs: vec![q.clone()],
            output: Output::Vector(n),
            roots: e.g.clone(),
        },
    ];
    specs.push(FnSpec {
        name: "bias".into(),
        doc: vec![
            "Bias vector C(q, q̇) q̇ + G(q): the torque that holds the arm at zero acceleration."
                .into(),
        ],
        inputs: vec![q.clone(), qd.clone()],
        output: Output::Vector(n),
        roots: e.bias.clone(),
    });
    if regular {
        let [minv, fd, aba, together] = forward_specs(e, &q, &qd, tau);
        specs.insert(3, minv);
        specs.extend([fd, aba, together]);
    }
    specs.extend(friction_specs(e, &qd));
    specs.extend(super::regressor::specs(e));
    // Kinematics and derivatives (`Kinematics`, `Derivatives`) are generated for robots with
    // forward dynamics: the forward-dynamics derivatives need the LDLᵀ of a regular M.
    if regular {
        specs.extend(super::derived::kinematics_specs(e));
        specs.extend(super::derived::derivative_specs(e));
    }
    specs
}

/// M⁻¹, forward dynamics and `dynamics` (M, C, G and M⁻¹ together): the functions that only a
/// robot with a regular mass matrix has.
fn forward_specs(e: &Expansion, q: &Input, qd: &Input, tau: Input) -> [FnSpec; 4] {
    let n = e.n;
    let conv = "Matrices are row-major: `m[i][j]` is row i, column j.";
    let mut all = e.m.clone();
    all.extend(&e.c);
    all.extend(&e.g);
    all.extend(&e.minv);
    [
        FnSpec {
            name: "mass_matrix_inverse".into(),
            doc: vec![
                "Inverse mass matrix M⁻¹(q), through an unrolled LDLᵀ factorization of M.".into(),
                conv.into(),
            ],
            inputs: vec![q.clone()],
            output: Output::Matrix(n),
            roots: e.minv.clone(),
        },
        FnSpec {
            name: "forward_dynamics".into(),
            doc: vec!["Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F) with joint friction F, solved through the LDLᵀ factors of M.".into()],
            inputs: vec![q.clone(), qd.clone(), tau.clone()],
            output: Output::Vector(n),
            roots: e.qdd.clone(),
        },
        FnSpec {
            name: "forward_dynamics_aba".into(),
            doc: vec!["The same forward dynamics by the articulated-body algorithm (M never formed): the alternative `symdyn bench` times against `forward_dynamics`, which is cheaper on the robots here.".into()],
            inputs: vec![q.clone(), qd.clone(), tau],
            output: Output::Vector(n),
            roots: e.qdd_aba.clone(),
        },
        FnSpec {
            name: "dynamics".into(),
            doc: vec!["M, C, G and M⁻¹ together, sharing their common subexpressions.".into()],
            inputs: vec![q.clone(), qd.clone()],
            output: Output::Dynamics(n),
            roots: all,
        },
    ]
}

/// The friction functions (every robot has them, zero for joints without friction).
fn friction_specs(e: &Expansion, qd: &Input) -> [FnSpec; 2] {
    let n = e.n;
    [
        FnSpec {
            name: "friction".into(),
            doc: vec!["Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇), with sign(0) = 0 (N·m or N).".into()],
            inputs: vec![qd.clone()],
            output: Output::Vector(n),
            roots: e.friction.clone(),
        },
        FnSpec {
            name: "friction_smooth".into(),
            doc: vec!["Smooth joint friction viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε), for integrators (N·m or N).".into()],
            inputs: vec![qd.clone()],
            output: Output::Vector(n),
            roots: e.friction_smooth.clone(),
        },
    ]
}

/// Emits the module body for `model` (to be placed in `pub mod <name> { … }`), and the op
/// count of every public function.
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
    let specs = function_specs(e);
    let mut stats = Vec::new();
    let mut fns = Vec::new();
    for mut spec in specs {
        let ops = e.graph.count(&spec.roots);
        spec.doc.push(String::new());
        spec.doc.push(format!("Operations: {ops}."));
        stats.push(FunctionStats {
            // A flat function's cost is its public wrapper's (the reshape is a copy).
            name: spec.name.trim_end_matches(super::derived::FLAT).to_string(),
            ops,
        });
        fns.push(emit_function(
            &e.graph,
            &spec,
            &rt,
            opts.max_ops_per_function,
        ));
    }
    let names = model.joints().iter().map(|j| j.name.as_str());
    let limits = model.joints().iter().map(|j| {
        let f = |v: f64| -> TokenStream {
            if v == f64::INFINITY {
                quote!(f64::INFINITY)
            } else if v == f64::NEG_INFINITY {
                quote!(f64::NEG_INFINITY)
            } else {
                let l = Literal::f64_unsuffixed(v);
                quote!(#l)
            }
        };
        let (lo, hi, v, ef) = (
            f(j.limits.lower),
            f(j.limits.upper),
            f(j.limits.velocity),
            f(j.limits.effort),
        );
        quote!(#rt::JointLimits { lower: #lo, upper: #hi, velocity: #v, effort: #ef })
    });
    let gravity = model
        .gravity()
        .iter()
        .map(|&v| Literal::f64_unsuffixed(v))
        .collect::<Vec<_>>();
    let ty = format_ident!("{}", type_name(model.name()));
    let robot_name = model.name();
    let source = &opts.source;
    let ty_doc = format!(" The `{robot_name}` robot ({n} joints), generated from `{source}`.");
    let trait_impl = robot_impl(model, &rt, &ty, &nl, source);
    let files = opts
        .embedded
        .iter()
        .map(|(path, text)| quote!(#rt::SourceFile { path: #path, text: #text }));
    let n_files = Literal::usize_unsuffixed(opts.embedded.len());
    let (wrappers, derived_impls) = if model.has_forward_dynamics() {
        (
            super::derived::wrappers(n, &rt),
            super::derived::impls(&ty, n, &rt),
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let identification = super::regressor::items(model, e, &rt);
    // A batched robot without the `generic` option still needs the f32 fallbacks of its
    // batches: only those are emitted (each costs the front end time).
    let generic = if opts.generic {
        generic_module(e, &rt, opts.max_ops_per_function, None)
    } else if opts.batch {
        generic_module(
            e,
            &rt,
            opts.max_ops_per_function,
            Some(&super::batch::BATCHED),
        )
    } else {
        TokenStream::new()
    };
    let batch = if opts.batch {
        super::batch::items(e, &rt, opts.max_ops_per_function)
    } else {
        TokenStream::new()
    };
    let tokens = quote! {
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
        .filter(|s| !matches!(s.output, super::function::Output::Dynamics(_)))
        .collect();
    if !e.minv.is_empty() {
        specs.push(super::batch::dynamics_flat(e));
    }
    if let Some(only) = only {
        specs.retain(|s| only.contains(&s.name.as_str()));
    }
    let fns = specs.iter().map(|s| {
        super::function::emit_generic(
            &e.graph,
            s,
            rt,
            max_ops,
            &super::function::Generic::default(),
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
    #[test]
    fn every_generated_item_is_reserved_in_the_model() {
        let toml = "name = \"arm\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
            [[link]]\njoint = \"j1\"\ntype = \"revolute\"\na = 0.5\nd = 0.0\nalpha = 0.3\n\
            theta_offset = 0.0\nmass = 1.0\ncom = [0.1, 0.0, 0.0]\n\
            inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]\n\
            limits = { position = [-1.0, 1.0], velocity = 1.0, effort = 1.0 }\n";
        let toml = format!(
            "{toml}{}",
            &toml[toml.find("[[link]]").unwrap()..].replace("j1", "j2")
        );
        let model =
            crate::model::parse_robot_str("arm.toml", std::path::Path::new("."), &toml).unwrap();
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
