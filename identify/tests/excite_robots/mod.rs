//! Test robots with closed-form base regressors, derived by hand from the Lagrangian (not from
//! any code under test): a pendulum and a planar 2R arm, both with gravity along −y of the base
//! and revolute joints about z.
#![allow(dead_code)]

use symdyn_identify::BaseRegressor;
use symdyn_runtime::JointLimits;

/// Standard gravity used by both robots (m/s²).
pub const G0: f64 = 9.81;

fn unbounded() -> JointLimits {
    JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    }
}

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

/// A pendulum: τ = Izz q̈ + g₀ (cos q · m cx − sin q · m cy), base parameters
/// `[Izz, m·cx, m·cy]`.
pub struct Pendulum {
    pub pi: Vec<f64>,
    pub k: Vec<f64>,
    pub limits: Vec<JointLimits>,
}

impl Pendulum {
    pub fn new(limits: JointLimits) -> Pendulum {
        let pi = link_pi(1.5, [0.3, 0.05, 0.0], [0.01, 0.02, 0.03]).to_vec();
        let mut k = vec![0.0; 3 * 10];
        k[9] = 1.0;
        k[10 + 1] = 1.0;
        k[20 + 2] = 1.0;
        Pendulum {
            pi,
            k,
            limits: vec![limits],
        }
    }
    pub fn unbounded() -> Pendulum {
        Pendulum::new(unbounded())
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

/// A planar 2R arm, link 1 of length `l1` along x of body frame 1; base parameters
/// `[ZZ1 + l1² m2, MX1 + l1 m2, MY1, ZZ2, MX2, MY2]` (inertias about the frame origins).
pub struct Planar2R {
    pub l1: f64,
    pub pi: Vec<f64>,
    pub k: Vec<f64>,
    pub limits: Vec<JointLimits>,
}

impl Planar2R {
    pub fn new() -> Planar2R {
        let l1 = 0.5;
        let mut pi = link_pi(2.0, [0.25, 0.02, 0.01], [0.01, 0.04, 0.045]).to_vec();
        pi.extend(link_pi(1.2, [0.2, -0.01, 0.0], [0.004, 0.02, 0.022]));
        let mut k = vec![0.0; 6 * 20];
        let mut set = |row: usize, col: usize, v: f64| k[row * 20 + col] = v;
        set(0, 9, 1.0);
        set(0, 10, l1 * l1);
        set(1, 1, 1.0);
        set(1, 10, l1);
        set(2, 2, 1.0);
        set(3, 19, 1.0);
        set(4, 11, 1.0);
        set(5, 12, 1.0);
        let limits = vec![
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
        Planar2R { l1, pi, k, limits }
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
        ["ZZ1R", "MX1R", "MY1", "ZZ2", "MX2", "MY2"][k].to_string()
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        let l1 = self.l1;
        let (s2, c2) = q[1].sin_cos();
        let (s1, c1) = q[0].sin_cos();
        let (sp, cp) = (q[0] + q[1]).sin_cos();
        let (a1, a2) = (qdd[0], qdd[1]);
        let (v1, v2) = (qd[0], qd[1]);
        let row1 = [
            a1,
            G0 * c1,
            -G0 * s1,
            a1 + a2,
            l1 * c2 * (2.0 * a1 + a2) - l1 * s2 * v2 * (2.0 * v1 + v2) + G0 * cp,
            -l1 * s2 * (2.0 * a1 + a2) - l1 * c2 * v2 * (2.0 * v1 + v2) - G0 * sp,
        ];
        let row2 = [
            0.0,
            0.0,
            0.0,
            a1 + a2,
            l1 * c2 * a1 + l1 * s2 * v1 * v1 + G0 * cp,
            -l1 * s2 * a1 + l1 * c2 * v1 * v1 - G0 * sp,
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
