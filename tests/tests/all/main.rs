//! symdyn-tests' integration tests, in one binary (one link step instead of one per file):
//! the generated code of every compiled-in robot against the numeric reference, fixtures and
//! physics identities; the builder and build.rs; the crate graph; no_std; the Python package.
//!
//! A new test file goes in this folder and is declared below (`mod <file>;`); a `.rs` file
//! directly in `tests/tests/` would become a test binary of its own.
//!
//! The whole binary runs on the counting allocator of symdyn-test-support (it counts per
//! thread, so `alloc`'s measurements are not disturbed by tests running beside them).

#[global_allocator]
static GLOBAL: symdyn_test_support::CountingAlloc = symdyn_test_support::CountingAlloc;

mod alloc;
mod architecture;
mod articulated_body;
mod batch;
mod batch_functions;
mod batch_soa;
mod build_errors;
mod builder_directives;
mod catalogue;
mod derivatives;
mod docs;
mod drive_terms;
mod generated_vs_numeric;
mod generic;
mod identities;
mod jit;
mod jit_batch;
mod kinematics;
mod lagrangian;
mod mimic;
mod no_std;
mod planar_kinematics;
mod planar_two_link;
mod python;
mod reference_examples;
mod regressor;
mod robot_file_errors;
mod step_controller;
