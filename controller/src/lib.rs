//! # symdyn-controller
//!
//! Predictor-based feedback-linearizing tracking control of an N-joint serial arm whose input
//! torque reaches the joints only after a constant delay `D`, after
//! *Time delay control of a high-DOF robot manipulator through feedback linearization based
//! predictor* (sections 3 and 4).
//!
//! * [`trajectory`]: desired joint trajectories (quintic segments through waypoints).
//! * [`gains`], [`law`]: the error coordinates `e₁ = q_des − q`, `e₂ = ė₁ + αe₁` and the law
//!   `κ(E) = M(h + (β + α)e₂)` that makes `ė₂ = −βe₂`.
//! * [`history`], [`predictor`], [`controller`]: the ring buffer of applied torques, the two
//!   prediction schemes (anchored re-simulation, the paper's Eq. (9)) and the allocation-free
//!   control step.
//! * [`servo`]: the robot-side loop ([`RobotSideLoop`]; off by default), an undelayed joint
//!   loop in the robot's firmware that executes set-point commands (inertia-shaped or per
//!   joint), and its model in the predictor.
//! * [`effects`]: what the plant has and the model does not (friction, a push, encoder
//!   quantization).
//! * [`network`], [`rate_limit`]: the robot's side of the link: network jitter and packet
//!   loss behind a time-stamped buffer, and the command-rate limit.
//! * [`disturbance`]: the optional estimate d̂ of a constant unmodelled torque.
//! * [`observer`]: the prediction-error disturbance observer, stable through the delay.
//! * [`robust`]: joint friction in the controller's model and an identified model under the
//!   firmware's nominal gravity compensation.
//! * [`linear`]: the Smith-predictor-style linearized prediction (a baseline).
//! * [`delay`]: [`SampledDelay`], a delay as a whole number of sampling periods.
//! * [`plant`], [`sim`], [`summary`]: the delayed plant (RK4, zero-order hold, model and delay mismatch,
//!   measurement noise), the closed-loop simulator and
//!   the figures of merit of a run (NaN-aware: a non-finite sample ends the run as diverged).
//! * `perturb` (feature `numeric`): a plant with inertial-parameter errors or a payload.
//! * [`margin`]: the delay margin of the linearized loop without a predictor.
//! * [`stiffness`]: the gravity stiffness of an arm (eigenvalues of M⁻¹∂G/∂q) and the delay
//!   margin it leaves.
//! * [`test_arms`]: hand-written arms with closed-form dynamics for tests and benchmarks.
//!
//! Everything is generic over [`symdyn_runtime::Robot`], so the same code drives the generated
//! Baxter dynamics, a numeric reference or a test arm.
#![warn(missing_docs)]
// Fixed-size numerical kernels index several arrays with one joint index.
#![allow(clippy::needless_range_loop)]

mod actuator;
pub mod controller;
pub mod delay;
pub mod disturbance;
pub mod effects;
pub mod error;
pub mod gains;
pub mod history;
pub mod law;
pub mod linalg;
pub mod linear;
pub mod margin;
pub mod network;
#[cfg(feature = "numeric")]
pub mod numeric;
pub mod observer;
#[cfg(feature = "numeric")]
pub mod perturb;
pub mod plant;
mod poly;
pub mod predictor;
pub mod rate_limit;
pub mod rng;
pub mod robust;
pub mod sample;
pub mod servo;
pub mod sim;
pub mod stiffness;
pub mod summary;
pub mod test_arms;
pub mod trajectory;

pub use controller::{Controller, ControllerConfig, InitialInput};
pub use delay::SampledDelay;
pub use effects::{JointFriction, PlantEffects, Push};
pub use error::ControlError;
pub use gains::Gains;
pub use law::{ErrorState, TrackingLaw};
pub use network::Network;
pub use predictor::{Predictor, Scheme};
pub use sample::Sample;
pub use servo::{Command, JointPd, RobotSideLoop, ServoSettings};
pub use sim::{SimConfig, SimResult, simulate, simulate_plant, simulate_plants};
pub use summary::{RunInfo, Summary};
pub use trajectory::{DesiredState, QuinticTrajectory, Trajectory};
