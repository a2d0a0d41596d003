//! # symdyn-controller
//!
//! Predictor-based feedback-linearizing tracking control of an N-joint serial arm whose input
//! torque reaches the joints only after a constant delay `D`, after
//! *Time delay control of a high-DOF robot manipulator through feedback linearization based
//! predictor* (sections 3 and 4).
//!
//! The face is flat: the controller, its settings and the simulator are at the root, one path
//! per item; what has a concept of its own is a module.
//!
//! * The task: [`QuinticTrajectory`] (quintic segments through waypoints), any [`Trajectory`].
//! * The law: [`Gains`], [`ErrorState`] and [`TrackingLaw`], the error coordinates
//!   `e₁ = q_des − q`, `e₂ = ė₁ + αe₁` and `κ(E) = M(h + (β + α)e₂)` that makes `ė₂ = −βe₂`.
//! * The control step: [`Controller`] (allocation-free) with its [`ControllerConfig`], the
//!   [`Predictor`] and its [`Scheme`]s (anchored re-simulation, its [`incremental`] update,
//!   the paper's Eq. (9), a linearized baseline),
//!   [`SampledDelay`] (a delay as a whole number of sampling periods), [`InitialInput`].
//! * The robot-side loop ([`RobotSideLoop`]; off by default): an undelayed joint loop in the
//!   robot's firmware that executes set-point [`Command`]s (inertia-shaped [`ServoSettings`] or
//!   per joint [`JointPd`]), and its model in the predictor ([`Servo`]).
//! * The disturbance estimate d̂ of a constant unmodelled torque ([`DisturbanceObserver`]).
//! * The plant and the run: [`PlantEffects`] (what the plant has and the model does not:
//!   [`JointFriction`], a [`Push`], encoder quantization, series elastic actuators ([`sea`]),
//!   the [`TorqueSensor`] of the reported effort), [`simulate`], [`simulate_plant`] and
//!   [`simulate_plants`] with [`SimConfig`] and measurement [`Noise`], and the figures of merit
//!   of a run, [`Summary`] (NaN-aware: a non-finite sample ends the run as diverged).
//! * The robot's side of the link: the [`Network`] (jitter behind a time-stamped buffer, packet
//!   loss, [`applied_indices`]) and the command-rate limit [`RateLimit`]
//!   ([`FRANKA_TORQUE_RATE`]).
//! * [`plant`]: the delayed plant's models (RK4, zero-order hold, model and delay mismatch, the
//!   firmware's gravity compensation).
//! * [`integral`]: integral action on the measured error, with its gain margin through the
//!   delay (an extension beyond the paper).
//! * [`robust`] and [`observer`]: what makes feedback through the delay survive a plant that is
//!   not the model (joint friction in the model, an identified model under the firmware's
//!   nominal gravity compensation, the prediction-error observer).
//! * [`analysis`]: the delay margin of the linearized loop without a predictor, the gravity
//!   stiffness of an arm (eigenvalues of M⁻¹∂G/∂q) and the delay margin it leaves, and the
//!   Smith-predictor-style linearized prediction (a baseline).
//! * `numeric` and `perturb` (feature `numeric`): the numeric reference as a robot, and a plant
//!   with inertial-parameter errors or a payload.
//!
//! Everything is generic over [`symdyn_runtime::Robot`], so the same code drives the generated
//! Baxter dynamics, a numeric reference or a test arm (`symdyn_test_support::arms`).
#![warn(missing_docs)]
// Fixed-size numerical kernels index several arrays with one joint index.
#![allow(clippy::needless_range_loop)]

mod actuator;
mod controller;
mod delay;
mod disturbance;
mod effects;
mod error;
mod gains;
mod history;
pub mod incremental;
pub mod integral;
mod law;
mod linalg;
mod linear;
mod margin;
mod network;
#[cfg(feature = "numeric")]
pub mod numeric;
pub mod observer;
#[cfg(feature = "numeric")]
pub mod perturb;
pub mod plant;
mod poly;
mod predictor;
mod rate_limit;
mod rng;
pub mod robust;
mod sample;
pub mod sea;
mod servo;
mod sim;
mod sim_config;
mod stiffness;
mod summary;
mod trajectory;

pub use actuator::HOLD_BANDWIDTH;
pub use controller::{Controller, ControllerConfig, InitialInput};
pub use delay::{SampledDelay, delay_samples};
pub use disturbance::{DEFAULT_FILTER, DisturbanceObserver, HOLD_FILTER, Offset, TorqueOffset};
pub use effects::{
    FRICTION_SMOOTHING, Friction, JointFriction, MAX_ENCODER_RESOLUTION, MAX_FRICTION,
    MAX_TORQUE_SENSOR_NOISE, MAX_TORQUE_SENSOR_RESOLUTION, PlantEffects, Push,
    TORQUE_SENSOR_SEED_SALT, TorqueSensor, WithFriction,
};
pub use error::ControlError;
pub use gains::Gains;
pub use law::{ErrorState, TrackingLaw, saturate};
pub use network::{NETWORK_SEED_SALT, Network, applied_indices};
pub use predictor::{Predictor, Scheme};
pub use rate_limit::{FRANKA_TORQUE_RATE, RateLimit};
pub use sample::Sample;
pub use servo::{
    Command, DEFAULT_DAMPING, DEFAULT_OMEGA, FIRMWARE_STEP, JointPd, MAX_DAMPING_STEP,
    MAX_OMEGA_STEP, RobotSideLoop, Servo, ServoSettings, rk4_step_servo,
};
pub use sim::{SimResult, simulate, simulate_plant, simulate_plants};
pub use sim_config::{MAX_SAMPLING_PERIOD, MAX_STEPS, MIN_SAMPLING_PERIOD, Noise, SimConfig};
pub use summary::{
    GainsSummary, LIMIT_CYCLE_SATURATION, RECOVERY_TIME, RunInfo, SETTLE_BAND, Summary,
    feedback_through_delay,
};
pub use trajectory::{DesiredState, QuinticTrajectory, Trajectory};

/// Analysis of the delayed loop: the delay margin of the linearized loop without a predictor,
/// the gravity stiffness of an arm (eigenvalues of M⁻¹∂G/∂q) and the delay margin it leaves,
/// and the Smith-predictor-style linearized prediction (a baseline the tests compare with).
pub mod analysis {
    pub use crate::linear::Linearized;
    pub use crate::margin::{DelayMargin, delay_margin, joint_delay_margins, min_delay_margin};
    pub use crate::stiffness::{delay_margin_with_gravity, gravity_stiffness, jacobi_eigenvalues};
}
