//! Hand-written arms with closed-form dynamics, for tests and benchmarks: a 1-DOF pendulum and a
//! 2-link planar arm in a vertical plane (`Robot<N>` implementations the controller's tests and
//! benches drive, independent of the generated code).

use symdyn_runtime::{Dynamics, InverseDynamics, JointLimits, Robot};

const WIDE: JointLimits = JointLimits {
    lower: -10.0,
    upper: 10.0,
    velocity: 100.0,
    effort: 1.0e4,
};
static PENDULUM_NAMES: [&str; 1] = ["pivot"];
static PENDULUM_LIMITS: [JointLimits; 1] = [WIDE];
static TWO_LINK_NAMES: [&str; 2] = ["shoulder", "elbow"];
static TWO_LINK_LIMITS: [JointLimits; 2] = [WIDE, WIDE];

/// A point mass `m` on a massless rod of length `l`; `q = 0` hangs straight down:
/// `m l² q̈ + m g l sin q = τ`. With `g = 0` it is a pure inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Mass (kg).
    pub m: f64,
    /// Rod length (m).
    pub l: f64,
    /// Gravitational acceleration (m/s²).
    pub g: f64,
}

impl Pendulum {
    /// 1 kg, 0.5 m, 9.81 m/s².
    pub const STANDARD: Pendulum = Pendulum {
        m: 1.0,
        l: 0.5,
        g: 9.81,
    };
}

impl InverseDynamics<1> for Pendulum {
    fn name(&self) -> &'static str {
        "pendulum"
    }
    fn joint_names(&self) -> &'static [&'static str; 1] {
        &PENDULUM_NAMES
    }
    fn limits(&self) -> &'static [JointLimits; 1] {
        &PENDULUM_LIMITS
    }
    fn mass_matrix(&self, _q: &[f64; 1]) -> [[f64; 1]; 1] {
        [[self.m * self.l * self.l]]
    }
    fn coriolis_matrix(&self, _q: &[f64; 1], _qd: &[f64; 1]) -> [[f64; 1]; 1] {
        [[0.0]]
    }
    fn gravity(&self, q: &[f64; 1]) -> [f64; 1] {
        [self.m * self.g * self.l * q[0].sin()]
    }
    fn bias(&self, q: &[f64; 1], _qd: &[f64; 1]) -> [f64; 1] {
        self.gravity(q)
    }
}

impl Robot<1> for Pendulum {
    fn mass_matrix_inverse(&self, _q: &[f64; 1]) -> [[f64; 1]; 1] {
        [[1.0 / (self.m * self.l * self.l)]]
    }
    fn forward_dynamics(&self, q: &[f64; 1], _qd: &[f64; 1], tau: &[f64; 1]) -> [f64; 1] {
        [(tau[0] - self.gravity(q)[0]) / (self.m * self.l * self.l)]
    }
    fn dynamics(&self, q: &[f64; 1], qd: &[f64; 1]) -> Dynamics<1> {
        Dynamics {
            m: self.mass_matrix(q),
            c: self.coriolis_matrix(q, qd),
            g: self.gravity(q),
            minv: self.mass_matrix_inverse(q),
        }
    }
}

/// Two-link planar arm in a vertical plane, angles from the horizontal (q₂ relative to link 1),
/// gravity along −y. Link i: mass `m[i]`, length `l[i]`, centre of mass `lc[i]` from its joint,
/// inertia `inertia[i]` about the centre of mass. Closed-form M, Christoffel C, G (Spong's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkArm {
    /// Link masses (kg).
    pub m: [f64; 2],
    /// Link lengths (m).
    pub l: [f64; 2],
    /// Centre-of-mass distances from each link's joint (m).
    pub lc: [f64; 2],
    /// Inertias about the centres of mass (kg m²).
    pub inertia: [f64; 2],
    /// Gravitational acceleration (m/s²), 0 to switch gravity off.
    pub g: f64,
}

impl TwoLinkArm {
    /// A human-arm-sized example: 2 kg and 1 kg, 0.5 m and 0.4 m links.
    pub const STANDARD: TwoLinkArm = TwoLinkArm {
        m: [2.0, 1.0],
        l: [0.5, 0.4],
        lc: [0.25, 0.2],
        inertia: [2.0 * 0.25 / 12.0, 0.16 / 12.0],
        g: 9.81,
    };

    /// The same arm without gravity.
    pub const fn without_gravity(mut self) -> Self {
        self.g = 0.0;
        self
    }
}

impl InverseDynamics<2> for TwoLinkArm {
    fn name(&self) -> &'static str {
        "two_link"
    }
    fn joint_names(&self) -> &'static [&'static str; 2] {
        &TWO_LINK_NAMES
    }
    fn limits(&self) -> &'static [JointLimits; 2] {
        &TWO_LINK_LIMITS
    }
    fn mass_matrix(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        let [m1, m2] = self.m;
        let [l1, _] = self.l;
        let [c1, c2] = self.lc;
        let [i1, i2] = self.inertia;
        let cos2 = q[1].cos();
        let m11 = m1 * c1 * c1 + i1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cos2) + i2;
        let m12 = m2 * (c2 * c2 + l1 * c2 * cos2) + i2;
        let m22 = m2 * c2 * c2 + i2;
        [[m11, m12], [m12, m22]]
    }
    fn coriolis_matrix(&self, q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        let h = -self.m[1] * self.l[0] * self.lc[1] * q[1].sin();
        [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]]
    }
    fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        let c12 = (q[0] + q[1]).cos();
        let g1 = (self.m[0] * self.lc[0] + self.m[1] * self.l[0]) * self.g * q[0].cos()
            + self.m[1] * self.lc[1] * self.g * c12;
        [g1, self.m[1] * self.lc[1] * self.g * c12]
    }
    fn bias(&self, q: &[f64; 2], qd: &[f64; 2]) -> [f64; 2] {
        let c = self.coriolis_matrix(q, qd);
        let g = self.gravity(q);
        [
            c[0][0] * qd[0] + c[0][1] * qd[1] + g[0],
            c[1][0] * qd[0] + c[1][1] * qd[1] + g[1],
        ]
    }
}

impl Robot<2> for TwoLinkArm {
    fn mass_matrix_inverse(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        let [[a, b], [_, d]] = self.mass_matrix(q);
        let det = a * d - b * b;
        [[d / det, -b / det], [-b / det, a / det]]
    }
    fn forward_dynamics(&self, q: &[f64; 2], qd: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        let mi = self.mass_matrix_inverse(q);
        let b = self.bias(q, qd);
        let r = [tau[0] - b[0], tau[1] - b[1]];
        [
            mi[0][0] * r[0] + mi[0][1] * r[1],
            mi[1][0] * r[0] + mi[1][1] * r[1],
        ]
    }
    fn dynamics(&self, q: &[f64; 2], qd: &[f64; 2]) -> Dynamics<2> {
        Dynamics {
            m: self.mass_matrix(q),
            c: self.coriolis_matrix(q, qd),
            g: self.gravity(q),
            minv: self.mass_matrix_inverse(q),
        }
    }
}
