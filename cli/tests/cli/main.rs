//! The `symdyn` binary's tests, in one binary (one link step instead of one per file): the
//! commands end to end, the control commands, eval's derived fields, excite and measure,
//! hostile input, identify, and the textbook arms. Every module runs the binary
//! (`CARGO_BIN_EXE_symdyn`) through the helpers of `common`.
//!
//! A new test file goes in this folder and is declared below (`mod <file>;`); a `.rs` file
//! directly in `tests/` would become a test binary of its own.

mod common;

mod bounds;
mod cli;
mod control;
mod eval_derived;
mod excite;
mod files_trust;
mod hardening;
mod identify;
mod network;
mod real_arms;
