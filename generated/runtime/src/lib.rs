//! # symdyn-runtime
//!
//! What symdyn's generated dynamics and a crate that compiles its own arm need at run time, and
//! nothing else: the [`InverseDynamics`] trait that every generated robot implements, the
//! [`Robot`] (= [`ForwardDynamics`]) trait of those whose mass matrix is regular, their
//! object-safe face [`AnyRobot`] for registries, [`JointLimits`], and the [`math`] shim
//! (`sin_cos`) the generated code calls; [`Kinematics`] (poses, tool Jacobian) and
//! [`Derivatives`] (of inverse and forward dynamics) beside `Robot`, with the allocation-free
//! LDLᵀ solve ([`ldl_solve`]) that turns generated ∂τ/∂x into ∂q̈/∂x.
//!
//! Conventions: `tau = M(q) q̈ + C(q, q̇) q̇ + G(q)`; matrices are row-major nested arrays
//! (`m[i][j]` is row i, column j); C is the Christoffel-symbol Coriolis matrix, so Ṁ − 2C is
//! skew-symmetric; SI units (rad, m, kg, s, N·m).
//!
//! The crate is `no_std` without its default `std` feature (math through the `libm` crate).
#![cfg_attr(not(feature = "std"), no_std)]

mod any;
mod any_derived;
pub mod batch;
mod catalogue;
mod derivatives;
#[cfg(feature = "dual")]
mod dual;
/// The dual-number crate whose `Dual64` is a [`Scalar`] (feature `dual`).
#[cfg(feature = "dual")]
pub use num_dual;
mod inverse;
mod kinematics;
pub mod lanes;
pub mod math;
mod math32;
mod parameters;
pub mod rng;
mod robot;
mod scalar;
mod transpose;

pub use any::{AnyRobot, CallError};
#[doc(hidden)]
pub use any::{as_array as __as_array, check_len as __check_len};
#[doc(hidden)]
pub use any_derived::copy_rows as __copy_rows;
pub use catalogue::{Argument, Availability, Counts, Dims, Function, Output, Shape};
pub use derivatives::{
    Derivatives, ForwardDynamicsDerivatives, InverseDynamicsDerivatives,
    forward_dynamics_derivatives_from_ldl, forward_dynamics_derivatives_in_place, ldl_solve,
    ldl_solve_flat,
};
pub use inverse::InverseDynamics;
#[doc(hidden)]
pub use inverse::run_inverse_states as __run_inverse_states;
pub use kinematics::{Kinematics, Pose};
#[doc(hidden)]
pub use kinematics::{reshape as __reshape, reshape_poses as __reshape_poses};
pub use math32::sin_cos_f32;
#[doc(hidden)]
pub use math32::{
    sign_f32 as __sign_f32, sin_cos_f32_core as __sin_cos_f32_lane,
    sin_cos_f64_core as __sin_cos_f64_lane,
};
pub use parameters::InertialParameters;
/// The robots with forward dynamics: the same trait as [`Robot`] (see there).
pub use robot::Robot as ForwardDynamics;
#[doc(hidden)]
pub use robot::run_states as __run_states;
pub use robot::{DimensionError, Dynamics, JointLimits, Robot, SourceFile};
pub use scalar::Scalar;

#[cfg(feature = "nalgebra")]
pub use robot::RobotNalgebra;
