//! The identification items of a robot module: the regressor functions, their shaped wrappers
//! and the robot file's inertial parameters (`INERTIAL_PARAMETERS`). Every robot has them,
//! singular mass matrix or not: identification needs only inverse dynamics.

use super::catalogue::flat;
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use symdyn_runtime::Function;

use crate::dynamics::Expansion;
use crate::model::Model;

use super::spec::{FnSpec, Input, Output};

fn state_inputs(n: usize) -> Vec<Input> {
    let input = |name, block: usize| Input {
        name,
        first_var: (block * n) as u32,
        len: n,
    };
    vec![input("q", 0), input("qd", 1), input("qdd", 3)]
}

/// The flat regressor functions (reshaped by [`wrappers`]).
pub fn specs(e: &Expansion) -> Vec<FnSpec> {
    let n = e.n;
    let cols = 10 * n;
    let base: Vec<_> = (0..n)
        .flat_map(|j| {
            e.base
                .columns
                .iter()
                .map(move |&c| e.regressor[j * cols + c])
        })
        .collect();
    vec![
        FnSpec {
            name: flat(Function::Regressor),
            doc: vec!["Regressor Y(q, q̇, q̈), row-major n × 10n (see `regressor`).".into()],
            inputs: state_inputs(n),
            output: Output::Vector(n * cols),
            roots: e.regressor.clone(),
        },
        FnSpec {
            name: flat(Function::BaseRegressor),
            doc: vec![
                "Base regressor Y_b(q, q̇, q̈), row-major n × b (see `base_regressor`).".into(),
            ],
            inputs: state_inputs(n),
            output: Output::Vector(n * e.base.count()),
            roots: base,
        },
    ]
}

fn floats(values: &[f64]) -> Vec<Literal> {
    values.iter().map(|&v| Literal::f64_unsuffixed(v)).collect()
}

/// The wrappers, `BASE_PARAMETER_COUNT` and `INERTIAL_PARAMETERS`.
pub fn items(model: &Model, e: &Expansion, rt: &TokenStream) -> TokenStream {
    let n = e.n;
    let b = e.base.count();
    let (nl, cl, bl) = (
        Literal::usize_unsuffixed(n),
        Literal::usize_unsuffixed(10 * n),
        Literal::usize_unsuffixed(b),
    );
    let standard = model.standard_parameters();
    let base = floats(&e.base.reduce(&standard));
    let standard = floats(&standard);
    let map = floats(&e.base.map);
    let names = &e.base.names;
    let columns = e.base.columns.iter().map(|&c| Literal::usize_unsuffixed(c));
    quote! {
        /// Number of base parameters b: the combinations of the inertial parameters that the
        /// joint torques determine.
        pub const BASE_PARAMETER_COUNT: usize = #bl;

        /// The robot file's inertial parameters π (ten per body: `m, m·cx, m·cy, m·cz, Ixx, Ixy,
        /// Iyy, Ixz, Iyz, Izz`, about the body frame's origin), its base parameters
        /// `π_b = K π`, their names and K.
        pub static INERTIAL_PARAMETERS: #rt::InertialParameters = #rt::InertialParameters {
            standard: &[#(#standard),*],
            base: &[#(#base),*],
            base_names: &[#(#names),*],
            base_map: &[#(#map),*],
            base_columns: &[#(#columns),*],
        };

        /// Regressor Y(q, q̇, q̈) of the rigid-body torques: `τ − armature ⊙ q̈ = Y π` with π
        /// `INERTIAL_PARAMETERS.standard`; `[j][10i + k]` is ∂τⱼ/∂πᵢₖ.
        #[inline]
        pub fn regressor(q: &[f64; #nl], qd: &[f64; #nl], qdd: &[f64; #nl]) -> [[f64; #cl]; #nl] {
            #rt::__reshape::<#nl, #cl>(&regressor_flat(q, qd, qdd))
        }

        /// Base regressor Y_b(q, q̇, q̈): the columns `INERTIAL_PARAMETERS.base_columns` of Y,
        /// with `Y π = Y_b π_b`.
        #[inline]
        pub fn base_regressor(q: &[f64; #nl], qd: &[f64; #nl], qdd: &[f64; #nl]) -> [[f64; #bl]; #nl] {
            #rt::__reshape::<#nl, #bl>(&base_regressor_flat(q, qd, qdd))
        }
    }
}
