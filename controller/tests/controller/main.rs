//! symdyn-controller's integration tests, in one binary (one link step instead of one per file):
//! the controller against closed forms and the plant on test arms: convergence, disturbances,
//! energy, Eq. 9, linearization, delay margins, limits, NaN handling, the predictor, the servo,
//! stiffness, validation, and no allocation in the control step.
//!
//! A new test file goes in this folder and is declared below (`mod <file>;`); a `.rs` file
//! directly in `tests/` would become a test binary of its own.
//!
//! The whole binary runs on the counting allocator of symdyn-test-support (it counts per
//! thread, so the allocation tests are not disturbed by tests running beside them).

#[global_allocator]
static GLOBAL: symdyn_test_support::CountingAlloc = symdyn_test_support::CountingAlloc;

mod alloc;
mod bounds;
mod convergence;
mod disturbance;
mod energy;
mod eq9;
mod incremental;
mod integral;
mod linear;
mod margin;
mod missing_limits;
mod nan;
mod network;
mod observer;
mod plant;
mod predictor;
mod sea;
mod servo;
mod stiffness;
mod validation;
