//! Dynamic identification of a serial arm's inertial parameters from measured torques.
//!
//! The rigid-body torques are linear in the standard inertial parameters π (ten per link:
//! `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`, first moment and inertia about the
//! origin of the model's body frame, see `symdyn_model::parameters`), `τ = Y(q, q̇, q̈) π`, and only the base parameters `π_b = K π` are identifiable:
//! `τ = Y_b(q, q̇, q̈) π_b`. This crate works on any [`BaseRegressor`] (a compiled-in robot's
//! generated `Y_b`, or the symbolic expansion interpreted) and never reads files: the command
//! line reads the data and writes the results.

mod compiled;
mod data;
mod excite;
mod physical;
mod report;
mod rng;
mod robot_file;
mod solve;
mod synthesize;

pub use compiled::Compiled;
pub use data::{DataError, Field, Sample};
pub use excite::{
    DEFAULT_HARMONICS, DEFAULT_RATE, Excitation, ExciteError, ExciteOptions, FourierSeries,
    JointRange, MAX_HARMONICS, MAX_SAMPLES, TrajectoryPoint, design_excitation,
};
pub use physical::{FitMethod, LinkFit, PhysicalError, PhysicalFit, physical_parameters};
pub use report::{Coefficient, Identification, JointFriction, Parameter, Residuals, Warning};
pub use robot_file::{
    IdentifiedFile, IdentifiedFileError, MASSLESS_FRACTION, Provenance, RobotFileError,
    identified_robot_file, identify_robot_file,
};
pub use solve::{DataSet, DriveTerms, Friction, IdentifyError, Options, identify, work};
pub use synthesize::{
    FnTorques, Measurement, ModelTorques, RobotTorques, SynthesizeError, TorqueModel, synthesize,
};

use symdyn_runtime::JointLimits;

/// What identification needs from a robot: its base regressor and the bookkeeping between the
/// standard parameters π and the base parameters π_b.
pub trait BaseRegressor: Sync {
    /// Degrees of freedom n.
    fn dof(&self) -> usize;
    /// Number of base parameters b.
    fn base_count(&self) -> usize;
    /// The name of base parameter `k` (`k < b`), e.g. `m3·cx3 + 0.35·m4`.
    fn base_name(&self, k: usize) -> String;
    /// `Y_b(q, q̇, q̈)`, n × b row-major, into `out` (length n·b). The slices have the lengths
    /// n, n, n and n·b (callers check).
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]);
    /// The robot file's standard parameters π (length 10n, link by link in the order above).
    fn parameters(&self) -> &[f64];
    /// The map K (b × 10n, row-major) with `π_b = K π`.
    fn base_map(&self) -> &[f64];
    /// Joint limits (±∞ where the robot file gives none).
    fn limits(&self) -> &[JointLimits];
}
