//! Inertial parameters of a rigid body and their physical validity.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::bounds::{self, INERTIA_NOISE_FLOOR, MAX_INERTIA, MAX_LENGTH, MAX_MASS};
use super::{Frame, InvalidReason, ModelError, Warning, WarningKind};

/// Mass, centre of mass and rotational inertia of a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg), non-negative.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes (kg·m²); symmetric positive
    /// semi-definite (principal moments violating the triangle inequality are accepted with a
    /// [`Warning`]).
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

    /// The same body with every inertia entry below [`INERTIA_NOISE_FLOOR`] in magnitude (and
    /// not 0) set to 0, and a warning for each such entry above the diagonal or on it, named by
    /// `field(row, col)` (symmetric entries are read as one).
    pub(crate) fn without_noise(
        mut self,
        file: &str,
        element: &str,
        field: &dyn Fn(usize, usize) -> String,
    ) -> (Inertial, Vec<Warning>) {
        let mut warnings = Vec::new();
        for r in 0..3 {
            for c in r..3 {
                let (upper, lower) = (self.inertia[(r, c)], self.inertia[(c, r)]);
                let small = |v: f64| v.abs() < INERTIA_NOISE_FLOOR;
                if !(small(upper) && small(lower)) || (upper == 0.0 && lower == 0.0) {
                    continue;
                }
                self.inertia[(r, c)] = 0.0;
                self.inertia[(c, r)] = 0.0;
                let value = if upper != 0.0 { upper } else { lower };
                warnings.push(Warning {
                    file: file.to_string(),
                    element: element.to_string(),
                    field: field(r, c),
                    kind: WarningKind::InertiaNoise {
                        value,
                        floor: INERTIA_NOISE_FLOOR,
                    },
                });
            }
        }
        (self, warnings)
    }

    /// Checks the body: errors for impossible figures (non-finite, out of [`crate::bounds`],
    /// negative mass, non-symmetric inertia, a negative principal moment), warnings for unusual
    /// ones (triangle inequality, massless with inertia, point mass).
    pub(crate) fn validate(&self, file: &str, element: &str) -> Result<Vec<Warning>, ModelError> {
        let bad = |field: &str, reason| Err(ModelError::invalid(file, element, field, reason));
        bounds::check(file, element, "mass", self.mass, MAX_MASS)?;
        if self.mass < 0.0 {
            return bad("mass", InvalidReason::NegativeMass);
        }
        for i in 0..3 {
            bounds::check(file, element, &format!("com[{i}]"), self.com[i], MAX_LENGTH)?;
        }
        for r in 0..3 {
            for c in 0..3 {
                let field = format!("inertia[{r}][{c}]");
                bounds::check(file, element, &field, self.inertia[(r, c)], MAX_INERTIA)?;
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
        let warn = |field: &str, kind| Warning {
            file: file.to_string(),
            element: element.to_string(),
            field: field.to_string(),
            kind,
        };
        let mut warnings = Vec::new();
        if let Some(k) = (0..3).find(|&k| eig[k] > eig[(k + 1) % 3] + eig[(k + 2) % 3] + tol) {
            let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
            warnings.push(warn("inertia", WarningKind::TriangleInequality { a, b, c }));
        }
        let no_inertia = self.inertia.abs().max() == 0.0;
        if self.mass == 0.0 && !no_inertia {
            warnings.push(warn("inertia", WarningKind::MasslessWithInertia));
        }
        if self.mass > 0.0 && no_inertia {
            let mass = self.mass;
            warnings.push(warn("inertia", WarningKind::PointMass { mass }));
        }
        Ok(warnings)
    }
}
