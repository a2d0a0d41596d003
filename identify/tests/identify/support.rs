//! Test scaffolding shared by the identification tests (`crate::support` in each module):
//! robots with closed-form base regressors, derived by hand from the Lagrangian (not from any
//! code under test), and synthetic data from them.
//!
//! Both robots swing in the vertical x–y plane (gravity −y of the base, [`G0`]) about z joints;
//! the link frame of joint i rotates with qᵢ, and link 2's frame sits at distance l1 along
//! link 1's x axis. Standard parameters per link in the crate's order `m, m·cx, m·cy, m·cz,
//! Ixx, Ixy, Iyy, Ixz, Iyz, Izz` (inertia about the link frame's origin).
//!
//! Conventions, where the two former copies of this module differed:
//! - [`Planar2R`]'s base parameters are ordered `ZZ1R, ZZ2, MX2, MY2, MX1R, MY1` ([`NAMES_2R`]),
//!   the two inertias first (the solver tests index the base vector in this order).
//! - [`Pendulum`]'s base parameters are named like the compiled robots' (`Izz1, m1·cx1,
//!   m1·cy1`).
//! - Gravity is [`G0`].
//! - Both robots have unbounded joints unless built with limits ([`Planar2R::bounded`], or
//!   by setting `limits`).
#![allow(dead_code)]

use symdyn_identify::{BaseRegressor, Sample};
use symdyn_runtime::JointLimits;
use symdyn_test_support::Rng;

/// Standard gravity used by both robots (m/s²).
pub const G0: f64 = 9.81;

/// A joint without limits.
pub const FREE: JointLimits = JointLimits {
    lower: f64::NEG_INFINITY,
    upper: f64::INFINITY,
    velocity: f64::INFINITY,
    effort: f64::INFINITY,
};

/// A standard parameter vector of one link: `m, m·c, I_o` from mass, centre of mass and the
/// principal moments about the centre of mass (axes of the body frame).
pub fn link_pi(m: f64, c: [f64; 3], ic: [f64; 3]) -> [f64; 10] {
    let [x, y, z] = c;
    // I_o = I_c + m (|c|² 1 − c cᵀ) (parallel axes).
    [
        m,
        m * x,
        m * y,
        m * z,
        ic[0] + m * (y * y + z * z),
        -m * x * y,
        ic[1] + m * (x * x + z * z),
        -m * x * z,
        -m * y * z,
        ic[2] + m * (x * x + y * y),
    ]
}

/// A pendulum: τ = Izz q̈ + g₀ (cos q · m cx − sin q · m cy); base parameters
/// `[Izz1, m1·cx1, m1·cy1]`.
pub struct Pendulum {
    /// π (10).
    pub pi: Vec<f64>,
    /// K (3 × 10).
    pub k: Vec<f64>,
    /// Joint limits (one), unbounded unless changed.
    pub limits: Vec<JointLimits>,
}

impl Pendulum {
    /// A pendulum with the given standard parameters and an unbounded joint.
    pub fn new(pi: [f64; 10]) -> Pendulum {
        let mut k = vec![0.0; 3 * 10];
        k[9] = 1.0; // Izz
        k[10 + 1] = 1.0; // m·cx
        k[20 + 2] = 1.0; // m·cy
        Pendulum {
            pi: pi.to_vec(),
            k,
            limits: vec![FREE],
        }
    }

    /// A plausible pendulum: m = 1.5 kg, centre of mass at (0.3, 0.05, 0) m, unbounded.
    pub fn example() -> Pendulum {
        Pendulum::new(link_pi(1.5, [0.3, 0.05, 0.0], [0.01, 0.02, 0.03]))
    }
}

impl BaseRegressor for Pendulum {
    fn dof(&self) -> usize {
        1
    }
    fn base_count(&self) -> usize {
        3
    }
    fn base_name(&self, k: usize) -> String {
        ["Izz1", "m1·cx1", "m1·cy1"][k].to_string()
    }
    fn base_regressor(&self, q: &[f64], _qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[qdd[0], G0 * q[0].cos(), -G0 * q[0].sin()]);
    }
    fn parameters(&self) -> &[f64] {
        &self.pi
    }
    fn base_map(&self) -> &[f64] {
        &self.k
    }
    fn limits(&self) -> &[JointLimits] {
        &self.limits
    }
}

/// Names of [`Planar2R`]'s base parameters, in their order.
pub const NAMES_2R: [&str; 6] = ["ZZ1R", "ZZ2", "MX2", "MY2", "MX1R", "MY1"];

/// The planar two-link arm. Base parameters (the classic six with gravity in the plane, see
/// [`NAMES_2R`]): `ZZ1R = Izz1 + l1² m2`, `ZZ2 = Izz2`, `MX2 = m2·cx2`, `MY2 = m2·cy2`,
/// `MX1R = m1·cx1 + l1 m2`, `MY1 = m1·cy1` (inertias about the frame origins).
pub struct Planar2R {
    /// Length of link 1.
    pub l1: f64,
    /// π (20).
    pub pi: Vec<f64>,
    /// K (6 × 20).
    pub k: Vec<f64>,
    /// Joint limits (two).
    pub limits: Vec<JointLimits>,
}

impl Planar2R {
    /// The arm with link-1 length `l1`, standard parameters `pi` and unbounded joints.
    pub fn new(l1: f64, pi: [f64; 20]) -> Planar2R {
        let mut k = vec![0.0; 6 * 20];
        let mut set = |row: usize, col: usize, v: f64| k[row * 20 + col] = v;
        set(0, 9, 1.0);
        set(0, 10, l1 * l1);
        set(1, 19, 1.0);
        set(2, 11, 1.0);
        set(3, 12, 1.0);
        set(4, 1, 1.0);
        set(4, 10, l1);
        set(5, 2, 1.0);
        Planar2R {
            l1,
            pi: pi.to_vec(),
            k,
            limits: vec![FREE; 2],
        }
    }

    /// A plausible arm with unbounded joints: l1 = 0.8 m, m = 3 kg and 2 kg, off-axis centres
    /// of mass.
    pub fn example() -> Planar2R {
        let mut pi = [0.0; 20];
        pi[..10].copy_from_slice(&[3.0, 1.2, 0.15, 0.0, 0.02, 0.0, 0.6, 0.0, 0.0, 0.65]);
        pi[10..].copy_from_slice(&[2.0, 0.7, -0.1, 0.0, 0.01, 0.0, 0.35, 0.0, 0.0, 0.36]);
        Planar2R::new(0.8, pi)
    }

    /// A smaller arm with joint limits, for excitation design: l1 = 0.5 m, m = 2 kg and
    /// 1.2 kg; q₁ ∈ [−2, 1.5], |q̇₁| ≤ 1.5, |τ₁| ≤ 50; q₂ ∈ [−2.5, 2.5], |q̇₂| ≤ 2, |τ₂| ≤ 20.
    pub fn bounded() -> Planar2R {
        let mut pi = [0.0; 20];
        pi[..10].copy_from_slice(&link_pi(2.0, [0.25, 0.02, 0.01], [0.01, 0.04, 0.045]));
        pi[10..].copy_from_slice(&link_pi(1.2, [0.2, -0.01, 0.0], [0.004, 0.02, 0.022]));
        let mut r = Planar2R::new(0.5, pi);
        r.limits = vec![
            JointLimits {
                lower: -2.0,
                upper: 1.5,
                velocity: 1.5,
                effort: 50.0,
            },
            JointLimits {
                lower: -2.5,
                upper: 2.5,
                velocity: 2.0,
                effort: 20.0,
            },
        ];
        r
    }

    /// π_b = K π.
    pub fn base_values(&self) -> Vec<f64> {
        base_of(self, &self.pi)
    }

    /// Kinetic plus potential energy in terms of the base parameters (the Lagrangian the
    /// regressor is derived from), for the energy-balance check of the regressor.
    pub fn energy(&self, pb: &[f64], q: [f64; 2], qd: [f64; 2]) -> f64 {
        let th = q[0] + q[1];
        let thd = qd[0] + qd[1];
        let h = self.l1 * (q[1].cos() * pb[2] - q[1].sin() * pb[3]);
        let kinetic = 0.5 * pb[0] * qd[0].powi(2) + 0.5 * pb[1] * thd.powi(2) + qd[0] * thd * h;
        let potential =
            G0 * (q[0].sin() * pb[4] + q[0].cos() * pb[5] + th.sin() * pb[2] + th.cos() * pb[3]);
        kinetic + potential
    }
}

impl BaseRegressor for Planar2R {
    fn dof(&self) -> usize {
        2
    }
    fn base_count(&self) -> usize {
        6
    }
    fn base_name(&self, k: usize) -> String {
        NAMES_2R[k].into()
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        let (l1, th) = (self.l1, q[0] + q[1]);
        let (thd, thdd) = (qd[0] + qd[1], qdd[0] + qdd[1]);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let (ct, st) = (th.cos(), th.sin());
        let coupling = qd[1] * (thd + qd[0]);
        let row1 = [
            qdd[0],
            thdd,
            l1 * c2 * (thdd + qdd[0]) - l1 * s2 * coupling + G0 * ct,
            -l1 * s2 * (thdd + qdd[0]) - l1 * c2 * coupling - G0 * st,
            G0 * q[0].cos(),
            -G0 * q[0].sin(),
        ];
        let q1d2 = qd[0] * qd[0];
        let row2 = [
            0.0,
            thdd,
            l1 * c2 * qdd[0] + l1 * s2 * q1d2 + G0 * ct,
            -l1 * s2 * qdd[0] + l1 * c2 * q1d2 - G0 * st,
            0.0,
            0.0,
        ];
        out[..6].copy_from_slice(&row1);
        out[6..].copy_from_slice(&row2);
    }
    fn parameters(&self) -> &[f64] {
        &self.pi
    }
    fn base_map(&self) -> &[f64] {
        &self.k
    }
    fn limits(&self) -> &[JointLimits] {
        &self.limits
    }
}

/// `K π` of a robot.
pub fn base_of(robot: &dyn BaseRegressor, pi: &[f64]) -> Vec<f64> {
    let p = pi.len();
    (0..robot.base_count())
        .map(|r| (0..p).map(|c| robot.base_map()[r * p + c] * pi[c]).sum())
        .collect()
}

/// `rows × (len / rows)` matrix times vector.
pub fn matvec(a: &[f64], x: &[f64], rows: usize) -> Vec<f64> {
    let cols = x.len();
    (0..rows)
        .map(|i| {
            a[i * cols..(i + 1) * cols]
                .iter()
                .zip(x)
                .map(|(a, b)| a * b)
                .sum()
        })
        .collect()
}

/// A standard normal deviate (Box–Muller).
pub fn gaussian(rng: &mut Rng) -> f64 {
    let u = 1.0 - rng.unit();
    let v = rng.unit();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// Ground truth for synthetic torques: base parameters and per-joint friction.
pub struct Truth {
    /// π_b.
    pub base: Vec<f64>,
    /// Viscous coefficients (one per joint).
    pub viscous: Vec<f64>,
    /// Coulomb coefficients.
    pub coulomb: Vec<f64>,
}

/// τ = Y_b π_b + f_v q̇ + f_c sign(q̇) + σ·N(0, 1) at the given states.
pub fn torques(
    robot: &dyn BaseRegressor,
    truth: &Truth,
    states: Vec<[Vec<f64>; 3]>,
    sigma: f64,
    rng: &mut Rng,
) -> Vec<Sample> {
    let (n, b) = (robot.dof(), robot.base_count());
    let mut yb = vec![0.0; n * b];
    states
        .into_iter()
        .map(|[q, qd, qdd]| {
            robot.base_regressor(&q, &qd, &qdd, &mut yb);
            let mut tau = matvec(&yb, &truth.base, n);
            for j in 0..n {
                let sign = if qd[j] == 0.0 { 0.0 } else { qd[j].signum() };
                tau[j] += truth.viscous[j] * qd[j] + truth.coulomb[j] * sign;
                tau[j] += sigma * gaussian(rng);
            }
            Sample { q, qd, qdd, tau }
        })
        .collect()
}

/// `count` random states: q ∈ [−π, π), q̇ ∈ [−2, 2), q̈ ∈ [−5, 5).
pub fn random_states(n: usize, count: usize, rng: &mut Rng) -> Vec<[Vec<f64>; 3]> {
    (0..count)
        .map(|_| {
            [
                rng.vec(n, -std::f64::consts::PI, std::f64::consts::PI),
                rng.vec(n, -2.0, 2.0),
                rng.vec(n, -5.0, 5.0),
            ]
        })
        .collect()
}
