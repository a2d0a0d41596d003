//! Magnitude bounds on robot-description numbers (see `docs/src/reference/limits.md`).
//!
//! Finite but huge figures (a mass of 1e300 kg, a link of 1e200 m) are not robots: they overflow
//! to infinity in the products of the dynamics (m·l² for a mass matrix entry, sums over bodies),
//! and an infinite constant cannot be emitted as a Rust literal. Every figure is therefore bounded
//! far above any real arm and far below where double precision overflows: with every bound at its
//! maximum, the largest product the dynamics forms (mass · length² · [`crate::MAX_DOF`] bodies,
//! times gravity) stays below 1e17.

use crate::{InvalidReason, ModelError};

/// Largest length (m): DH `a` and `d`, centres of mass, joint origin offsets.
pub const MAX_LENGTH: f64 = 1e3;
/// Largest body mass (kg).
pub const MAX_MASS: f64 = 1e6;
/// Largest entry of an inertia tensor (kg·m²).
pub const MAX_INERTIA: f64 = 1e6;
/// Largest gravity component (m/s²).
pub const MAX_GRAVITY: f64 = 1e3;
/// Largest armature (kg·m² or kg).
pub const MAX_ARMATURE: f64 = 1e6;
/// Largest viscous friction coefficient (N·m·s/rad or N·s/m).
pub const MAX_VISCOUS: f64 = 1e6;
/// Largest Coulomb friction (N·m or N).
pub const MAX_COULOMB: f64 = 1e6;
/// Largest angle in a DH table (rad): beyond it the angle is almost certainly a unit mistake.
pub const MAX_ANGLE: f64 = 1e3;
/// Inertia entries smaller in magnitude than this (kg·m²) are read as 0, with a
/// [`crate::WarningKind::InertiaNoise`] warning: they are rounding noise of the tool that wrote
/// the file (a locked link with `ixz = 2.4e-35` and every other entry 0), and the tensor's own
/// relative tolerance cannot pass them. 1e-20 kg·m² is a milligram at 0.1 µm, far below any body
/// part, and far above the noise of double-precision transforms of real inertias.
pub const INERTIA_NOISE_FLOOR: f64 = 1e-20;
/// Smallest and largest `friction_smoothing` ε (rad/s or m/s).
pub const SMOOTHING_RANGE: (f64, f64) = (1e-9, 1e3);

/// `Err` naming `file`, `element` and `field` unless `value` is finite with `|value| ≤ max`.
pub(crate) fn check(
    file: &str,
    element: &str,
    field: &str,
    value: f64,
    max: f64,
) -> Result<(), ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            file,
            element,
            field,
            InvalidReason::NotFinite,
        ));
    }
    if value.abs() > max {
        let reason = InvalidReason::TooLarge { value, max };
        return Err(ModelError::invalid(file, element, field, reason));
    }
    Ok(())
}
