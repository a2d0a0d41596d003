//! # symdyn-generated
//!
//! Exact dynamics of every robot described in this crate's `robots/` folder, generated at build
//! time by [`symdyn-codegen`](https://docs.rs/symdyn-codegen) from the Euler–Lagrange equations.
//! Each robot is a module named after its robot file (`robots/baxter_left.toml` →
//! [`baxter_left`]) with free functions on plain arrays and a unit type implementing [`Robot`].
//!
//! The runtime items (the [`Robot`] trait, [`JointLimits`], [`math`], ...) are those of
//! `symdyn-runtime`, re-exported so that `symdyn_generated::Robot` names the same trait.
//!
//! Conventions: `tau = M(q) q̈ + C(q, q̇) q̇ + G(q)`; matrices are row-major nested arrays
//! (`m[i][j]` is row i, column j); C is the Christoffel-symbol Coriolis matrix, so Ṁ − 2C is
//! skew-symmetric; SI units (rad, m, kg, s, N·m).
//!
//! The crate is `no_std` without its default `std` feature (math through the `libm` crate).
#![no_std]
#![allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::too_many_lines
)]

pub use symdyn_runtime::*;

/// Whether the batched robots' derivative batches (`inverse_dynamics_derivatives_batch`,
/// `forward_dynamics_derivatives_batch` and their twins) run on lanes: the `batch-derivatives`
/// feature. Without it they run the scalar code state by state.
pub const BATCH_DERIVATIVE_LANES: bool = cfg!(feature = "batch-derivatives");

include!(concat!(env!("OUT_DIR"), "/robots.rs"));
