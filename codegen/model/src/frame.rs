//! Rigid transforms between frames.

use nalgebra::{Matrix3, Vector3};

use super::{InvalidReason, ModelError};

/// A rigid transform: `p_parent = rotation · p_child + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Rotation matrix (orthonormal, det +1) from child to parent coordinates.
    pub rotation: Matrix3<f64>,
    /// Position of the child origin in parent coordinates.
    pub translation: Vector3<f64>,
}

impl Frame {
    /// The identity transform.
    pub fn identity() -> Frame {
        Frame {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A pure translation.
    pub fn translation(x: f64, y: f64, z: f64) -> Frame {
        Frame {
            rotation: Matrix3::identity(),
            translation: Vector3::new(x, y, z),
        }
    }

    /// Rotation about x by `angle` radians.
    pub fn rot_x(angle: f64) -> Frame {
        let (s, c) = snapped_sin_cos(angle);
        Frame {
            rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            translation: Vector3::zeros(),
        }
    }

    /// Rotation about z by `angle` radians.
    pub fn rot_z(angle: f64) -> Frame {
        let (s, c) = snapped_sin_cos(angle);
        Frame {
            rotation: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            translation: Vector3::zeros(),
        }
    }

    /// Rotation from URDF roll-pitch-yaw angles: `Rz(yaw) · Ry(pitch) · Rx(roll)`.
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Frame {
        let (sr, cr) = snapped_sin_cos(rpy[0]);
        let (sp, cp) = snapped_sin_cos(rpy[1]);
        let (sy, cy) = snapped_sin_cos(rpy[2]);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
        let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
        let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
        Frame {
            rotation: rz * ry * rx,
            translation: Vector3::from(xyz),
        }
    }

    /// Composition `self · other` (apply `other` first).
    pub fn then(&self, other: &Frame) -> Frame {
        Frame {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Frame {
        let rt = self.rotation.transpose();
        Frame {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from child to parent coordinates.
    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Rounds entries within 1e-14 of 0 or ±1 to exactly that value, so that constant rotations
    /// by multiples of π/2 fold away in the symbolic expansion instead of leaving 6e-17 terms.
    pub fn snapped(mut self) -> Frame {
        for v in self.rotation.iter_mut().chain(self.translation.iter_mut()) {
            *v = snap(*v);
        }
        self
    }

    pub(crate) fn validate(&self, file: &str, element: &str) -> Result<(), ModelError> {
        if self
            .rotation
            .iter()
            .chain(self.translation.iter())
            .any(|v| !v.is_finite())
        {
            return Err(ModelError::invalid(
                file,
                element,
                "origin",
                InvalidReason::NotFinite,
            ));
        }
        let err = (self.rotation.transpose() * self.rotation - Matrix3::identity())
            .abs()
            .max();
        if err > 1e-9 || self.rotation.determinant() < 0.0 {
            return Err(ModelError::invalid(
                file,
                element,
                "origin",
                InvalidReason::NotOrthonormal,
            ));
        }
        Ok(())
    }
}

/// Snaps values within 1e-14 of 0, ±1 or ±0.5 to them.
pub(crate) fn snap(v: f64) -> f64 {
    for t in [0.0, 1.0, -1.0, 0.5, -0.5] {
        if (v - t).abs() < 1e-14 {
            return t;
        }
    }
    v
}

/// sin and cos with exact values for multiples of π/2 (and π/6, π/3 halves).
pub(crate) fn snapped_sin_cos(angle: f64) -> (f64, f64) {
    let (s, c) = angle.sin_cos();
    (snap(s), snap(c))
}
