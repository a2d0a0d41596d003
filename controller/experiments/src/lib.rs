//! # symdyn-experiments
//!
//! The studies built on the delay controller, each a function returning a serde-serializable
//! result (the time series are kept in the results but not serialized; the command line writes
//! them as CSV and figures):
//!
//! * The paper's task on Baxter, its sampling period and error window
//!   ([`baxter_pick_and_place`], [`PAPER_TS`], [`PAPER_WINDOW`]), and task files (TOML
//!   `[[waypoint]]` tables) for any arm ([`load_task`]).
//! * [`simulate`]: one run of the task with every setting exposed ([`RunSettings`] → [`Run`]).
//! * The paper's cases, gains and delays ([`paper_cases`], [`Case`]).
//! * [`reproduce()`]: the seven cases and the delay margin against the simulated onset
//!   ([`Reproduction`]).
//! * [`sweep()`]: error against delay, robustness and schemes ([`SweepStudy`]).
//! * [`robustness()`] and [`compare_schemes`]: the robustness runs and the scheme comparison.
//! * `model_error` (feature `numeric`): the robustness table of docs/src/guide/controller.md, every plant
//!   perturbation against every way of running the robot (the paper's torque mode, its
//!   open-loop ablation, torque-mode variants, the robot-side loop closed and open loop).
//! * `robust_study` (feature `numeric`): what makes feedback through the
//!   delay survive friction, parameter errors and payloads in torque mode (identified model,
//!   prediction-error observer), every case against every method.
//! * `margin_curves` (feature `numeric`): the largest tolerated parameter error, friction and
//!   payload against the delay in the paper's torque mode, with and without integral action,
//!   and the free-fall bound of a payload picked up mid-task (`symdyn sweep`'s margin figure).
//! * [`control_step_latency`]: the timing of one control step for `symdyn bench`.
//!
//! The face is flat (one path per item); the three studies behind the `numeric` feature are
//! modules of their own, since each has its own cases and rows.

mod bench;
#[cfg(feature = "numeric")]
pub mod margin_curves;
#[cfg(feature = "numeric")]
pub mod model_error;
mod paper;
mod reproduce;
#[cfg(feature = "numeric")]
pub mod robust_study;
mod robustness;
mod run;
mod schemes;
mod sweep;
mod task;
mod task_file;

pub use bench::{
    Latency, StepMode, bench_baxter_control_step_ns, bench_control_step_ns, closed_loop_states,
    control_step_latency, control_step_latency_with,
};
pub use paper::{
    Case, CaseResult, NO_PREDICTOR_DELAYS, NO_PREDICTOR_GAIN, PREDICTOR_DELAYS, PREDICTOR_GAIN,
    paper_cases, run_case,
};
pub use reproduce::{MarginReport, Reproduction, margin_report, reproduce};
pub use robustness::{RobustnessPoint, initial_input_label, robustness};
pub use run::{
    MAX_DELAY, MAX_DURATION, PlantReport, PlantSpec, Run, RunSettings, simulate, simulate_task,
    simulate_task_switched,
};
pub use schemes::{SCHEME_DELAYS, SchemeComparison, compare_schemes, prediction_rms};
pub use sweep::{
    Progress, SweepPoint, SweepSettings, SweepStudy, default_sweep_delays, delay_sweep, sweep,
};
pub use task::{
    BAXTER_TASK_TIMES, BAXTER_TASK_WAYPOINTS, PAPER_TS, PAPER_WINDOW, TASK_DURATION,
    baxter_pick_and_place, default_task,
};
pub use task_file::{MAX_TASK_FILE_BYTES, load_task, parse_task, require_limits};
