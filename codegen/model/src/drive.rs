//! Drive terms of a joint: reflected rotor inertia (armature) and friction.
//!
//! Semantics as in Pinocchio and MuJoCo: the armature is added to the diagonal of the mass
//! matrix, so it enters M, M⁻¹ and forward dynamics but not C, G or the bias; friction is a
//! separate joint torque `F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇)` (sign(0) = 0), which forward
//! dynamics subtracts: `q̈ = M⁻¹(τ − C q̇ − G − F)`.

use crate::bounds::{self, MAX_ARMATURE, MAX_COULOMB, MAX_VISCOUS};
use crate::{InvalidReason, ModelError};

/// Per-joint drive terms, all non-negative (zero for a joint whose description gives none).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    /// Reflected rotor inertia on M's diagonal: rotor inertia × gear ratio² (kg·m² for a
    /// revolute joint, kg for a prismatic one).
    pub armature: f64,
    /// Viscous friction coefficient (N·m·s/rad or N·s/m): torque `viscous · q̇`.
    pub viscous: f64,
    /// Coulomb friction (N·m or N): torque `coulomb · sign(q̇)`.
    pub coulomb: f64,
}

impl Drive {
    /// No armature and no friction.
    pub const NONE: Drive = Drive {
        armature: 0.0,
        viscous: 0.0,
        coulomb: 0.0,
    };

    /// Whether every term is zero.
    pub fn is_none(&self) -> bool {
        *self == Drive::NONE
    }

    /// Checks every term: finite, non-negative and within [`crate::bounds`]. `prefix` is put
    /// before the key in the field an error names (`""` or `"drives.<joint>."`).
    pub(crate) fn validate(
        &self,
        file: &str,
        element: &str,
        prefix: &str,
    ) -> Result<(), ModelError> {
        for (key, v, max) in [
            ("armature", self.armature, MAX_ARMATURE),
            ("viscous", self.viscous, MAX_VISCOUS),
            ("coulomb", self.coulomb, MAX_COULOMB),
        ] {
            let field = format!("{prefix}{key}");
            bounds::check(file, element, &field, v, max)?;
            if v < 0.0 {
                return Err(ModelError::invalid(
                    file,
                    element,
                    &field,
                    InvalidReason::Negative,
                ));
            }
        }
        Ok(())
    }
}
