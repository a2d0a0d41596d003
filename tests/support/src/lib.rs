//! # symdyn-test-support
//!
//! Test scaffolding shared by every crate of the workspace, written once: a seeded PRNG
//! ([`Rng`]), a counting global allocator ([`CountingAlloc`], [`allocations`]) for the
//! zero-allocation tests, the paths of the workspace's fixtures and robot files, temporary
//! folders removed when a test ends ([`Scratch`]), and hand-written arms with closed-form
//! dynamics ([`arms`]).
//!
//! It depends on the runtime only (its traits and its seeded generator) and `tempfile`, so that any crate
//! above the runtime can use it as a dev-dependency.

mod alloc;
pub mod arms;
mod paths;
mod rng;
mod scratch;

pub use alloc::{CountingAlloc, allocations};
pub use paths::{fixture, robot_file, robots_dir, workspace_root};
pub use rng::Rng;
pub use scratch::Scratch;
