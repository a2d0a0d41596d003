//! The inertial parameters of a generated robot and their identifiable combinations.
//!
//! The rigid-body torques are linear in the standard parameters π, ten per body in Pinocchio's
//! order `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz` (first moment and inertia about the
//! body frame's origin, body-frame axes): `τ − armature ⊙ q̈ = Y(q, q̇, q̈) π`. Only the base
//! parameters `π_b = K π` are determined by the torques, `Y π = Y_b π_b`, with `Y_b` the
//! columns [`InertialParameters::base_columns`] of Y. Each generated robot module has the
//! figures of its robot file as `INERTIAL_PARAMETERS` and the functions `regressor` and
//! `base_regressor`; [`AnyRobot`](crate::AnyRobot) offers them on slices.

/// The standard and base inertial parameters of a robot, as generated from its robot file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertialParameters {
    /// π of the robot file (10n).
    pub standard: &'static [f64],
    /// π_b = K π of the robot file (b).
    pub base: &'static [f64],
    /// Each base parameter written out, e.g. `Izz1 + Iyy2 + 0.0324·m3`.
    pub base_names: &'static [&'static str],
    /// K, b × 10n row-major.
    pub base_map: &'static [f64],
    /// The columns of Y that form Y_b (indices into π), ascending.
    pub base_columns: &'static [usize],
}

impl InertialParameters {
    /// Number of base parameters b.
    pub fn base_count(&self) -> usize {
        self.base.len()
    }
}
