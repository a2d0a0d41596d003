//! Inertial parameters of a rigid body and their physical validity.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::{Frame, InvalidReason, ModelError};

/// Mass, centre of mass and rotational inertia of a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg), non-negative.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes (kg·m²); symmetric positive
    /// semi-definite with principal moments obeying the triangle inequality.
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// A body with no mass.
    pub fn massless() -> Inertial {
        Inertial {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body described in another frame: `frame` maps this body's current frame into
    /// the new one.
    pub fn transformed(&self, frame: &Frame) -> Inertial {
        let r = frame.rotation;
        Inertial {
            mass: self.mass,
            com: frame.apply(&self.com),
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// The rigid union of two bodies expressed in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &Inertial) -> Inertial {
        let m = self.mass + other.mass;
        if m == 0.0 {
            return Inertial {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |b: &Inertial| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Inertial {
            mass: m,
            com,
            inertia: shift(self) + shift(other),
        }
    }

    pub(crate) fn validate(&self, file: &str, element: &str) -> Result<(), ModelError> {
        let bad = |field: &str, reason| Err(ModelError::invalid(file, element, field, reason));
        if !self.mass.is_finite() {
            return bad("mass", InvalidReason::NotFinite);
        }
        if self.mass < 0.0 {
            return bad("mass", InvalidReason::NegativeMass);
        }
        if let Some(i) = (0..3).find(|&i| !self.com[i].is_finite()) {
            return bad(&format!("com[{i}]"), InvalidReason::NotFinite);
        }
        for r in 0..3 {
            for c in 0..3 {
                if !self.inertia[(r, c)].is_finite() {
                    return bad(&format!("inertia[{r}][{c}]"), InvalidReason::NotFinite);
                }
            }
        }
        let scale = self.inertia.abs().max().max(1e-300);
        for (r, c) in [(0, 1), (0, 2), (1, 2)] {
            if (self.inertia[(r, c)] - self.inertia[(c, r)]).abs() > 1e-9 * scale {
                let reason = InvalidReason::NotSymmetric {
                    row: r,
                    col: c,
                    upper: self.inertia[(r, c)],
                    lower: self.inertia[(c, r)],
                };
                return bad("inertia", reason);
            }
        }
        let eig = SymmetricEigen::new(self.inertia).eigenvalues;
        let tol = 1e-9 * scale;
        if eig.iter().any(|&e| e < -tol) {
            let moments = [eig[0], eig[1], eig[2]];
            return bad(
                "inertia",
                InvalidReason::NotPositiveSemiDefinite { moments },
            );
        }
        for k in 0..3 {
            let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
            if a > b + c + tol {
                return bad("inertia", InvalidReason::TriangleInequality { a, b, c });
            }
        }
        if self.mass == 0.0 && scale > 1e-300 && eig.iter().any(|&e| e > tol) {
            return bad("inertia", InvalidReason::MasslessWithInertia);
        }
        Ok(())
    }
}
