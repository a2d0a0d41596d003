//! # symdyn-test-support
//!
//! Test scaffolding shared by every crate of the workspace, written once: a seeded PRNG
//! ([`Rng`]), a counting global allocator ([`CountingAlloc`], [`allocations`]) for the
//! zero-allocation tests, and the paths of the workspace's fixtures and robot files.
//!
//! It depends on no symdyn crate, so that any crate can use it as a dev-dependency.

mod alloc;
mod paths;
mod rng;

pub use alloc::{CountingAlloc, allocations};
pub use paths::{fixture, robot_file, robots_dir, workspace_root};
pub use rng::Rng;
