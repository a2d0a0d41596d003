//! The standard inertial parameters π of a body and of a model: the coordinates in which the
//! rigid-body torques are linear, `τ = Y(q, q̇, q̈) π`.
//!
//! Ten per body, in Pinocchio's order: `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`,
//! the first moment `m·c` and the inertia about the **body frame's origin** (not the centre of
//! mass), both in the body frame of the model's chain ([`Joint::body`](crate::Joint::body)): the
//! frame of the joint that moves the body, turned with it. For modified-DH files that is DH
//! frame i; for standard-DH files it is DH frame i−1 turned by θᵢ (on joint axis i, before the
//! d, a, α of link i), where the file's figures (given in DH frame i) are re-expressed; for URDF
//! chains it is the joint frame. About the origin, the
//! inertia enters linearly; about the centre of mass it would not.

use nalgebra::{Matrix3, Vector3};

use crate::{Inertial, Model};

/// Parameters per body.
pub const PER_BODY: usize = 10;

/// The names of a body's parameters, with `{i}` standing for the 1-based joint index.
const NAMES: [&str; PER_BODY] = [
    "m{i}",
    "m{i}·cx{i}",
    "m{i}·cy{i}",
    "m{i}·cz{i}",
    "Ixx{i}",
    "Ixy{i}",
    "Iyy{i}",
    "Ixz{i}",
    "Iyz{i}",
    "Izz{i}",
];

/// The name of parameter `k` of the whole model (`k = 10·body + index`), e.g. `m3·cx3` or
/// `Izz1`; bodies are numbered from 1 like the joints that move them.
pub fn parameter_name(k: usize) -> String {
    NAMES[k % PER_BODY].replace("{i}", &(k / PER_BODY + 1).to_string())
}

/// `(|c|² 1 − c cᵀ)`: the parallel-axis term per unit mass.
fn parallel_axis(c: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::identity() * c.norm_squared() - c * c.transpose()
}

impl Inertial {
    /// π of this body: mass, first moment, inertia about the frame origin (see the
    /// [module](self) for the order).
    pub fn standard_parameters(&self) -> [f64; PER_BODY] {
        let h = self.com * self.mass;
        let io = self.inertia + parallel_axis(&self.com) * self.mass;
        [
            self.mass,
            h[0],
            h[1],
            h[2],
            io[(0, 0)],
            io[(0, 1)],
            io[(1, 1)],
            io[(0, 2)],
            io[(1, 2)],
            io[(2, 2)],
        ]
    }

    /// The body with parameters `p` (the inverse of
    /// [`standard_parameters`](Self::standard_parameters)). A body without mass has its centre
    /// of mass at the origin and keeps the inertia about the origin (a first moment without
    /// mass has no body to belong to and is dropped). The result is not validated: parameters
    /// from identification may be physically inconsistent.
    pub fn from_standard_parameters(p: &[f64; PER_BODY]) -> Inertial {
        let mass = p[0];
        let io = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
        if mass == 0.0 {
            return Inertial {
                mass,
                com: Vector3::zeros(),
                inertia: io,
            };
        }
        let com = Vector3::new(p[1], p[2], p[3]) / mass;
        Inertial {
            mass,
            com,
            inertia: io - parallel_axis(&com) * mass,
        }
    }
}

impl Model {
    /// π of the whole model (10 per body, base to tip), the robot file's figures; with mimic
    /// joints, of every body of the chain ([`Model::chain`]).
    pub fn standard_parameters(&self) -> Vec<f64> {
        self.chain()
            .joints()
            .iter()
            .flat_map(|j| j.body.standard_parameters())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_parallel_axis() {
        // A rod of mass 2 along x, centre at x = 0.5: about the origin Iyy = Izz = I_c + m·0.25.
        let body = Inertial {
            mass: 2.0,
            com: Vector3::new(0.5, 0.0, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.01, 0.1, 0.1)),
        };
        let p = body.standard_parameters();
        assert_eq!(p[..4], [2.0, 1.0, 0.0, 0.0]);
        assert!((p[6] - 0.6).abs() < 1e-15 && (p[9] - 0.6).abs() < 1e-15);
        assert!((p[4] - 0.01).abs() < 1e-15);
        let back = Inertial::from_standard_parameters(&p);
        assert!((back.inertia - body.inertia).abs().max() < 1e-15);
        assert!((back.com - body.com).norm() < 1e-15);
        assert_eq!(parameter_name(22), "m3·cy3");
        assert_eq!(parameter_name(9), "Izz1");
    }
}
