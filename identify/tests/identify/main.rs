//! symdyn-identify's integration tests, in one binary (one link step instead of one per file):
//! excitation design and synthesis, the identification workflow on Baxter, physical
//! parameters and the identified robot file, the least-squares solver, its errors, and the
//! compiled-in robots.
//!
//! A new test file goes in this folder and is declared below (`mod <file>;`); a `.rs` file
//! directly in `tests/` would become a test binary of its own.

/// Robots with closed-form base regressors and synthetic data, shared by the modules; not
/// every module uses every item.
mod support;

mod excite;
mod excite_synthesize;
mod excite_workflow;
mod physical;
mod physical_robot_file;
mod solve;
mod solve_errors;
mod solve_robot;
