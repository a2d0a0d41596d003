//! # symdyn-experiments
//!
//! The studies built on the delay controller, each a function returning a serde-serializable
//! result (the time series are kept in the results but not serialized; the command line writes
//! them as CSV and figures):
//!
//! * [`task`]: the paper's task on Baxter, its sampling period and error window.
//! * [`task_file`]: task files (TOML `[[waypoint]]` tables) for any arm.
//! * [`run`]: [`simulate`], one run of the task with every setting exposed ([`Run`]).
//! * [`paper`]: the paper's cases, gains and delays.
//! * [`reproduce`](mod@reproduce): [`reproduce()`], the seven cases and the delay margin against
//!   the simulated onset ([`Reproduction`]).
//! * [`sweep`](mod@sweep): [`sweep()`], error against delay, robustness and schemes
//!   ([`SweepStudy`]).
//! * [`robustness`](mod@robustness), [`schemes`]: the robustness runs and the scheme comparison.
//! * `model_error` (feature `numeric`): the robustness table of docs/src/guide/controller.md, every plant
//!   perturbation against every way of running the robot (the paper's torque mode, its
//!   open-loop ablation, torque-mode variants, the robot-side loop closed and open loop).
//! * `robust_study` (feature `numeric`): what makes feedback through the
//!   delay survive friction, parameter errors and payloads in torque mode (identified model,
//!   prediction-error observer), every case against every method.
//! * `margin_curves` (feature `numeric`): the largest tolerated parameter error, friction and
//!   payload against the delay in the paper's torque mode, with and without integral action,
//!   and the free-fall bound of a payload picked up mid-task (`symdyn sweep`'s margin figure).
//! * [`bench`](mod@bench): the timing of one control step for `symdyn bench`.

pub mod bench;
#[cfg(feature = "numeric")]
pub mod margin_curves;
#[cfg(feature = "numeric")]
pub mod model_error;
pub mod paper;
pub mod reproduce;
#[cfg(feature = "numeric")]
pub mod robust_study;
pub mod robustness;
pub mod run;
pub mod schemes;
pub mod sweep;
pub mod task;
pub mod task_file;

pub use paper::{Case, CaseResult, NO_PREDICTOR_GAIN, PREDICTOR_GAIN};
pub use reproduce::{MarginReport, Reproduction, reproduce};
pub use robustness::{RobustnessPoint, robustness};
pub use run::{
    MAX_DELAY, MAX_DURATION, PlantReport, PlantSpec, Run, RunSettings, simulate, simulate_task,
    simulate_task_switched,
};
pub use schemes::{SchemeComparison, compare_schemes};
pub use sweep::{Progress, SweepPoint, SweepSettings, SweepStudy, sweep};
pub use task::{PAPER_TS, PAPER_WINDOW, TASK_DURATION, baxter_pick_and_place, default_task};
pub use task_file::{MAX_TASK_FILE_BYTES, load_task, parse_task, require_limits};
