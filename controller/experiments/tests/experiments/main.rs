//! symdyn-experiments' integration tests, in one binary (one link step instead of one per file):
//! the controller on the generated arms: every arm on its example task, Baxter runs, the paper's
//! qualitative claims, the default mode against plants that are not the model, the joint servo
//! and the paper's task.
//!
//! A new test file goes in this folder and is declared below (`mod <file>;`); a `.rs` file
//! directly in `tests/` would become a test binary of its own.

mod any_arm;
mod baxter;
mod honest;
#[cfg(feature = "numeric")]
mod incremental;
#[cfg(feature = "numeric")]
mod margin_curves;
mod paper;
mod robustness_default;
mod servo;
mod task;
