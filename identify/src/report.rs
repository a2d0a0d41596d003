//! The result of an identification: what `symdyn identify` writes as JSON.
//!
//! Every figure is finite; a figure that the data do not define (a standard deviation without
//! residual degrees of freedom, the condition number of rank-deficient data) is `None`
//! (`null` in JSON), never NaN.

use serde::{Deserialize, Serialize};

/// An identified base parameter next to the robot file's value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// The base parameter's name, e.g. `Izz1 + m2·l1²`-style combinations from the robot.
    pub name: String,
    /// The identified value. Where `identified` is false, the least-squares value closest to
    /// the robot file's (in the column-scaled coordinates): a parameter the data do not see
    /// at all keeps its nominal value; parameters the data see only in combination share the
    /// correction of the combination.
    pub value: f64,
    /// Standard deviation from the residual covariance σ̂² (AᵀA)⁻¹; `None` when not identified
    /// or when there are no residual degrees of freedom.
    pub std_dev: Option<f64>,
    /// The robot file's value (`K π`).
    pub nominal: f64,
    /// Whether the data determine this parameter (it has no component along a direction the
    /// data leave undetermined).
    pub identified: bool,
}

/// An identified friction coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    /// The identified value; where `identified` is false, as for [`Parameter::value`] with
    /// a nominal value of 0 (a joint that never moves keeps 0).
    pub value: f64,
    /// Standard deviation; `None` when not identified or without residual degrees of freedom.
    pub std_dev: Option<f64>,
    /// Whether the data determine it (the joint moved).
    pub identified: bool,
}

/// The drive terms (friction, armature) identified at one joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointFriction {
    /// The joint, numbered from 1 like the CSV columns `q1…qn`.
    pub joint: usize,
    /// Viscous coefficient (τ per unit of q̇), when asked for.
    pub viscous: Option<Coefficient>,
    /// Coulomb coefficient (τ times sign(q̇)), when asked for.
    pub coulomb: Option<Coefficient>,
    /// Armature (reflected rotor inertia, τ per unit of q̈), when asked for.
    pub armature: Option<Coefficient>,
}

/// Torque residuals of the identified model on one data set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Residuals {
    /// Root mean square over all joints and samples (N·m).
    pub rms: f64,
    /// Root mean square per joint (N·m), joint 1 first.
    pub per_joint: Vec<f64>,
}

/// Why the result deserves a second look.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// The scaled regressor's condition number exceeds the threshold: the data excite some
    /// combination of parameters much less than others.
    #[error(
        "poor excitation: condition number {condition_number:.3e} of the scaled regressor exceeds {threshold:.0e}; worst determined: {}",
        worst.join(", ")
    )]
    PoorExcitation {
        /// Condition number of the identified columns.
        condition_number: f64,
        /// The threshold ([`crate::solve::Options::condition_warning`]).
        threshold: f64,
        /// The parameters with the largest components along the least excited direction.
        worst: Vec<String>,
    },
    /// The data determine fewer combinations than there are unknowns; the undetermined
    /// directions are left at the robot file's values.
    #[error(
        "rank-deficient data: {rank} of {unknowns} combinations determined; left at the robot file's values (not identified): {}",
        not_identified.join(", ")
    )]
    RankDeficient {
        /// Number of determined combinations.
        rank: usize,
        /// Number of unknowns (base parameters and friction coefficients).
        unknowns: usize,
        /// The parameters that are not identified.
        not_identified: Vec<String>,
    },
    /// As many equations as determined unknowns: the fit is exact and no standard deviation
    /// can be estimated.
    #[error(
        "{equations} equations for {rank} determined unknowns: no residual degrees of freedom, standard deviations undefined"
    )]
    NoResidualDegreesOfFreedom {
        /// Rows of the stacked system (samples × joints).
        equations: usize,
        /// Determined unknowns.
        rank: usize,
    },
}

/// The result of [`crate::solve::identify`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// Training samples used.
    pub samples_train: usize,
    /// Validation samples used.
    pub samples_validate: usize,
    /// Unknowns identified: the base parameters plus the friction coefficients asked for.
    pub n_base_parameters: usize,
    /// Number of combinations the data determine (equals `n_base_parameters` for exciting
    /// data).
    pub rank: usize,
    /// Condition number of the column-scaled regressor (largest over smallest singular
    /// value); `None` when the data are rank-deficient.
    pub condition_number: Option<f64>,
    /// Condition number over the determined directions only (equals `condition_number` for
    /// full-rank data); `None` when nothing is determined.
    pub condition_number_determined: Option<f64>,
    /// Estimated torque noise σ̂ = |r| / √(m − rank) (N·m); `None` without residual degrees
    /// of freedom.
    pub sigma: Option<f64>,
    /// The base parameters, in the robot's order.
    pub base_parameters: Vec<Parameter>,
    /// Per-joint friction and armature, empty unless asked for.
    pub friction: Vec<JointFriction>,
    /// RMS torque residual on the training data (N·m).
    pub rms_train: f64,
    /// RMS torque residual on the validation data (N·m); `None` without validation samples.
    pub rms_validate: Option<f64>,
    /// Training residuals per joint.
    pub train: Residuals,
    /// Validation residuals per joint; `None` without validation samples.
    pub validate: Option<Residuals>,
    /// Warnings about the data (poor excitation, rank deficiency).
    pub warnings: Vec<Warning>,
}
