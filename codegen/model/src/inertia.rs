//! Inertial parameters of a rigid body and their physical validity.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::{Frame, ModelError};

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
        if !self.mass.is_finite() {
            return Err(ModelError::invalid(file, element, "mass", "must be finite"));
        }
        if self.mass < 0.0 {
            return Err(ModelError::invalid(
                file,
                element,
                "mass",
                "must not be negative",
            ));
        }
        if let Some(i) = (0..3).find(|&i| !self.com[i].is_finite()) {
            return Err(ModelError::invalid(
                file,
                element,
                &format!("com[{i}]"),
                "must be finite",
            ));
        }
        for r in 0..3 {
            for c in 0..3 {
                if !self.inertia[(r, c)].is_finite() {
                    return Err(ModelError::invalid(
                        file,
                        element,
                        &format!("inertia[{r}][{c}]"),
                        "must be finite",
                    ));
                }
            }
        }
        let scale = self.inertia.abs().max().max(1e-300);
        for (r, c) in [(0, 1), (0, 2), (1, 2)] {
            if (self.inertia[(r, c)] - self.inertia[(c, r)]).abs() > 1e-9 * scale {
                return Err(ModelError::invalid(
                    file,
                    element,
                    "inertia",
                    &format!(
                        "not symmetric: [{r}][{c}] = {} but [{c}][{r}] = {}",
                        self.inertia[(r, c)],
                        self.inertia[(c, r)]
                    ),
                ));
            }
        }
        let eig = SymmetricEigen::new(self.inertia).eigenvalues;
        let tol = 1e-9 * scale;
        if eig.iter().any(|&e| e < -tol) {
            return Err(ModelError::invalid(
                file,
                element,
                "inertia",
                &format!(
                    "not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                    eig[0], eig[1], eig[2]
                ),
            ));
        }
        for k in 0..3 {
            let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
            if a > b + c + tol {
                return Err(ModelError::invalid(
                    file,
                    element,
                    "inertia",
                    &format!(
                        "principal moments {a:.6e} > {b:.6e} + {c:.6e} violate the triangle inequality"
                    ),
                ));
            }
        }
        if self.mass == 0.0 && scale > 1e-300 && eig.iter().any(|&e| e > tol) {
            return Err(ModelError::invalid(
                file,
                element,
                "inertia",
                "a massless body cannot have rotational inertia",
            ));
        }
        Ok(())
    }
}
