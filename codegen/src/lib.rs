//! # symdyn-codegen
//!
//! Turns a serial arm's description (a Denavit–Hartenberg robot file in the standard or modified
//! convention, or a URDF chain) into exact, flattened, allocation-free Rust for its dynamics:
//! the mass matrix M(q), the Christoffel-consistent Coriolis matrix C(q, q̇), the gravity vector
//! G(q), the inverse mass matrix M⁻¹(q) through an unrolled LDLᵀ factorization, the bias vector
//! C q̇ + G and forward dynamics.
//!
//! The pipeline is a validated [`model::Model`] (crate `symdyn-model`, re-exported as
//! [`model`]) → symbolic expansion ([`expr`], [`dynamics`]) → Rust emission ([`emit`]).
//! [`generate`] is the pure entry point that build scripts and the `symdyn generate` command
//! share; [`Builder`] wraps it for a downstream crate's `build.rs`.
//!
//! The numeric reference that the generated code is held to lives in `symdyn-model`
//! (`symdyn_model::numeric`) and shares nothing with this crate but the model.

pub mod dynamics;
pub mod emit;
pub mod expr;
/// The robot model this generator expands (the `symdyn-model` crate).
pub use symdyn_model as model;

mod builder;
mod generate;

pub use builder::{BuildError, Builder};
pub use generate::{
    FunctionStats, GenerateError, Generated, Stats, generate, generate_file, generate_loaded,
};
