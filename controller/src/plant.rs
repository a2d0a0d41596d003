//! The plant side: RK4 integration of `M q̈ + C q̇ + G = τ` and [`Robot`] wrappers for model
//! mismatch ([`Scaled`]) and ideal gravity compensation ([`GravityCompensated`]).

use symdyn_runtime::{Dynamics, JointLimits, Robot};

/// One classical RK4 step of the joint state under a torque held constant over `h`.
#[inline]
pub fn rk4_step<const N: usize, R: Robot<N> + ?Sized>(
    robot: &R,
    q: &mut [f64; N],
    qd: &mut [f64; N],
    tau: &[f64; N],
    h: f64,
) {
    let k1v = *qd;
    let k1a = robot.forward_dynamics(q, qd, tau);
    let mut q2 = *q;
    let mut v2 = *qd;
    for i in 0..N {
        q2[i] += 0.5 * h * k1v[i];
        v2[i] += 0.5 * h * k1a[i];
    }
    let k2a = robot.forward_dynamics(&q2, &v2, tau);
    let mut q3 = *q;
    let mut v3 = *qd;
    for i in 0..N {
        q3[i] += 0.5 * h * v2[i];
        v3[i] += 0.5 * h * k2a[i];
    }
    let k3a = robot.forward_dynamics(&q3, &v3, tau);
    let mut q4 = *q;
    let mut v4 = *qd;
    for i in 0..N {
        q4[i] += h * v3[i];
        v4[i] += h * k3a[i];
    }
    let k4a = robot.forward_dynamics(&q4, &v4, tau);
    for i in 0..N {
        q[i] += h / 6.0 * (k1v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        qd[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
    }
}

/// A robot whose masses and inertias are all scaled by `k`: M, C, G are linear in the inertial
/// parameters, so `k·M`, `k·C`, `k·G` and `M⁻¹/k` are exact for a uniform scaling.
#[derive(Debug, Clone, Copy)]
pub struct Scaled<'a, R: ?Sized> {
    robot: &'a R,
    k: f64,
}

impl<'a, R: ?Sized> Scaled<'a, R> {
    /// `robot` with every mass and inertia multiplied by `k` (k > 0).
    pub fn new(robot: &'a R, k: f64) -> Self {
        Self { robot, k }
    }

    /// The scale factor.
    pub fn factor(&self) -> f64 {
        self.k
    }
}

fn scale_mat<const N: usize>(mut m: [[f64; N]; N], k: f64) -> [[f64; N]; N] {
    m.iter_mut().flatten().for_each(|x| *x *= k);
    m
}

fn scale_vec<const N: usize>(mut v: [f64; N], k: f64) -> [f64; N] {
    v.iter_mut().for_each(|x| *x *= k);
    v
}

impl<const N: usize, R: Robot<N> + ?Sized> Robot<N> for Scaled<'_, R> {
    fn name(&self) -> &'static str {
        self.robot.name()
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.robot.joint_names()
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.robot.limits()
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        scale_mat(self.robot.mass_matrix(q), self.k)
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        scale_mat(self.robot.coriolis_matrix(q, qd), self.k)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        scale_vec(self.robot.gravity(q), self.k)
    }
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        scale_mat(self.robot.mass_matrix_inverse(q), 1.0 / self.k)
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        scale_vec(self.robot.bias(q, qd), self.k)
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        // q̈ = (kM)⁻¹(τ − k b) = M⁻¹(τ/k − b)
        self.robot
            .forward_dynamics(q, qd, &scale_vec(*tau, 1.0 / self.k))
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let d = self.robot.dynamics(q, qd);
        Dynamics {
            m: scale_mat(d.m, self.k),
            c: scale_mat(d.c, self.k),
            g: scale_vec(d.g, self.k),
            minv: scale_mat(d.minv, 1.0 / self.k),
        }
    }
}

/// A robot seen through an ideal gravity compensator (when `enabled`): the compensator adds
/// `G(q)` to every commanded torque, so the commanded torque sees `M q̈ + C q̇ = τ` and
/// [`Robot::gravity`] is zero. This is how Baxter runs in torque mode ("no control torque before
/// t = D" leaves it stationary). With `enabled = false` it is the robot itself.
#[derive(Debug, Clone, Copy)]
pub struct GravityCompensated<'a, R: ?Sized> {
    robot: &'a R,
    enabled: bool,
}

impl<'a, R: ?Sized> GravityCompensated<'a, R> {
    /// `robot` with (if `enabled`) its gravity torque compensated.
    pub fn new(robot: &'a R, enabled: bool) -> Self {
        Self { robot, enabled }
    }

    /// Whether gravity is compensated.
    pub fn enabled(&self) -> bool {
        self.enabled
    }
}

impl<const N: usize, R: Robot<N> + ?Sized> Robot<N> for GravityCompensated<'_, R> {
    fn name(&self) -> &'static str {
        self.robot.name()
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.robot.joint_names()
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.robot.limits()
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.robot.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        self.robot.coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        if self.enabled {
            [0.0; N]
        } else {
            self.robot.gravity(q)
        }
    }
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.robot.mass_matrix_inverse(q)
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut b = self.robot.bias(q, qd);
        if self.enabled {
            let g = self.robot.gravity(q);
            for i in 0..N {
                b[i] -= g[i];
            }
        }
        b
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        if self.enabled {
            let g = self.robot.gravity(q);
            let mut t = *tau;
            for i in 0..N {
                t[i] += g[i];
            }
            self.robot.forward_dynamics(q, qd, &t)
        } else {
            self.robot.forward_dynamics(q, qd, tau)
        }
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = self.robot.dynamics(q, qd);
        if self.enabled {
            d.g = [0.0; N];
        }
        d
    }
}
