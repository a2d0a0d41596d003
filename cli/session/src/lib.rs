//! # symdyn-session
//!
//! The library the `symdyn` command, the Python package and the fuzz targets stand on: what a
//! user asks for, resolved and run, with nothing of a command line (no argument parser, no
//! figures, no progress bars).
//!
//! - **Robots**: [`select`] resolves a compiled-in name or a robot file; [`Evaluator`] evaluates
//!   any function of the runtime's catalogue ([`Function`]) on the compiled code, the
//!   interpreted expansion or the numeric reference.
//! - **Files**: the states reader ([`states`]), the measured-samples reader ([`measured`]), and
//!   [`output`], which protects every input by identity and writes output files and folders
//!   whole, never deleting or overwriting a file of the user's.
//! - **Entry points**: [`eval_states`] (`symdyn eval`), [`simulate`] (`symdyn simulate`,
//!   `symdyn.simulate`), [`StepController`] (`symdyn.Controller`: the delay controller stepped
//!   by the caller's loop), [`bench`](mod@bench) (`symdyn bench`), [`stats()`] (`symdyn stats`:
//!   a [`StatsReport`] whose `Display` is the report), the base regressor of a robot for
//!   identification ([`select_regressor`]) and the identified robot file
//!   ([`stage_identified_robot_file`]).

mod arm;
pub mod bench;
mod controller;
mod erased;
mod error;
mod eval;
mod evaluate;
mod identified_file;
pub mod input;
pub mod measured;
pub mod output;
mod plant;
mod regressor;
mod simulate;
mod source;
pub mod states;
mod stats;

pub use arm::{MAX_CONTROLLED_JOINTS, controlled_arm, unsupported_joint_count};
pub use controller::{CommandOut, StepController, StepError};
pub use erased::Erased;
pub use error::Error;
pub use eval::{
    Field, MAX_PIPED_STATES_BYTES, NOT_FIELDS, StateResults, check_available, check_finite,
    eval_states, field_names, fields, parse_only,
};
pub use evaluate::{Args, Backend, BackendChoice, Evaluation, Evaluator, Failure};
pub use identified_file::stage_identified_robot_file;
pub use plant::PlantBox;
pub use regressor::{Interpreted as InterpretedRegressor, select_regressor};
pub use simulate::{
    IntegralGain, SchemeChoice, SimulateSettings, Simulation, check_duration, friction_from,
    gains_from, initial_input_from_name, parse_plant_sea, parse_robot_side_loop, push_from,
    simulate, simulate_run, task,
};
pub use source::{Selected, compiled_model, robots, select};
pub use stats::{JitFunctionRow, JitReport, StatsReport, stats};
/// The series elastic actuators of [`SimulateSettings::plant_sea`].
pub use symdyn_controller::sea::SeriesElastic;
pub use symdyn_generated::Function;
pub use symdyn_jit::JitRobot;

#[doc(hidden)]
pub use symdyn_generated as __generated;
