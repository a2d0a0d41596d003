//! # symdyn-experiments
//!
//! The studies built on the delay controller: the paper's task on Baxter ([`task`]), the
//! paper's cases, delay sweeps, robustness and scheme comparisons ([`paper`]), and the timing
//! of one control step for `symdyn bench` ([`bench`](mod@bench)). Every study is a function returning data;
//! the command line writes it out.

pub mod bench;
pub mod paper;
pub mod task;
