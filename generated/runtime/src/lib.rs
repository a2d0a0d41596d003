//! # symdyn-runtime
//!
//! What symdyn's generated dynamics and a crate that compiles its own arm need at run time, and
//! nothing else: the [`InverseDynamics`] trait that every generated robot implements, the
//! [`Robot`] (= [`ForwardDynamics`]) trait of those whose mass matrix is regular, their
//! object-safe face [`AnyRobot`] for registries, [`JointLimits`], and the [`math`] shim (`sin_cos`) the generated
//! code calls.
//!
//! Conventions: `tau = M(q) q̈ + C(q, q̇) q̇ + G(q)`; matrices are row-major nested arrays
//! (`m[i][j]` is row i, column j); C is the Christoffel-symbol Coriolis matrix, so Ṁ − 2C is
//! skew-symmetric; SI units (rad, m, kg, s, N·m).
//!
//! The crate is `no_std` without its default `std` feature (math through the `libm` crate).
#![cfg_attr(not(feature = "std"), no_std)]

mod any;
mod inverse;
pub mod math;
mod robot;

pub use any::{AnyRobot, CallError};
#[doc(hidden)]
pub use any::{as_array as __as_array, check_len as __check_len};
pub use inverse::InverseDynamics;
#[doc(hidden)]
pub use inverse::run_inverse_states as __run_inverse_states;
/// The robots with forward dynamics: the same trait as [`Robot`] (see there).
pub use robot::Robot as ForwardDynamics;
#[doc(hidden)]
pub use robot::run_states as __run_states;
pub use robot::{DimensionError, Dynamics, Function, JointLimits, Robot};

#[cfg(feature = "nalgebra")]
pub use robot::RobotNalgebra;
