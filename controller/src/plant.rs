//! The plant side: RK4 integration of `M q̈ + C q̇ + G = τ` and one generic [`Robot`] adapter,
//! [`Adjusted`], with the two changes the simulator needs: model mismatch ([`Scaled`]) and ideal
//! gravity compensation ([`GravityCompensated`]).

use symdyn_runtime::{Dynamics, InverseDynamics, JointLimits, Robot};

/// One classical RK4 step of the joint state under a torque held constant over `h`.
#[inline]
pub fn rk4_step<const N: usize, R: Robot<N> + ?Sized>(
    robot: &R,
    q: &mut [f64; N],
    qd: &mut [f64; N],
    tau: &[f64; N],
    h: f64,
) {
    rk4_step_with(q, qd, h, |_, q, qd| robot.forward_dynamics(q, qd, tau));
}

/// One classical RK4 step of the joint state with the acceleration given by `qdd` at each
/// stage (0…3, at times 0, h/2, h/2, h) and the stage's state: the plant's forward dynamics plus
/// a servo acting faster than the step. [`rk4_step`] is this with the forward dynamics under a
/// constant torque (the same arithmetic).
#[inline]
pub fn rk4_step_with<const N: usize>(
    q: &mut [f64; N],
    qd: &mut [f64; N],
    h: f64,
    qdd: impl Fn(usize, &[f64; N], &[f64; N]) -> [f64; N],
) {
    let k1v = *qd;
    let k1a = qdd(0, q, qd);
    let mut q2 = *q;
    let mut v2 = *qd;
    for i in 0..N {
        q2[i] += 0.5 * h * k1v[i];
        v2[i] += 0.5 * h * k1a[i];
    }
    let k2a = qdd(1, &q2, &v2);
    let mut q3 = *q;
    let mut v3 = *qd;
    for i in 0..N {
        q3[i] += 0.5 * h * v2[i];
        v3[i] += 0.5 * h * k2a[i];
    }
    let k3a = qdd(2, &q3, &v3);
    let mut q4 = *q;
    let mut v4 = *qd;
    for i in 0..N {
        q4[i] += h * v3[i];
        v4[i] += h * k3a[i];
    }
    let k4a = qdd(3, &q4, &v4);
    for i in 0..N {
        q[i] += h / 6.0 * (k1v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        qd[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
    }
}

/// A change to a robot's dynamics, applied by [`Adjusted`]. Every method gets the wrapped robot
/// and by default forwards to it, so an adjustment states only what it changes — but it must
/// override every method whose result the change affects (e.g. a change of G also changes the
/// bias, the forward dynamics and [`Robot::dynamics`]).
pub trait Adjustment<const N: usize>: Sync {
    /// M(q).
    fn mass_matrix<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [[f64; N]; N] {
        r.mass_matrix(q)
    }
    /// C(q, q̇).
    fn coriolis_matrix<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [[f64; N]; N] {
        r.coriolis_matrix(q, qd)
    }
    /// G(q).
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        r.gravity(q)
    }
    /// M⁻¹(q).
    fn mass_matrix_inverse<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [[f64; N]; N] {
        r.mass_matrix_inverse(q)
    }
    /// C q̇ + G.
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        r.bias(q, qd)
    }
    /// q̈ = M⁻¹(τ − C q̇ − G).
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        r.forward_dynamics(q, qd, tau)
    }
    /// M, C, G, M⁻¹ together.
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        r.dynamics(q, qd)
    }
}

/// A robot with an [`Adjustment`]: the one generic adapter behind [`Scaled`] and
/// [`GravityCompensated`] (names and limits are the wrapped robot's).
#[derive(Debug, Clone, Copy)]
pub struct Adjusted<'a, R: ?Sized, A> {
    robot: &'a R,
    adjustment: A,
}

impl<'a, R: ?Sized, A> Adjusted<'a, R, A> {
    /// `robot` changed by `adjustment`.
    pub fn with(robot: &'a R, adjustment: A) -> Self {
        Self { robot, adjustment }
    }

    /// The adjustment.
    pub fn adjustment(&self) -> &A {
        &self.adjustment
    }
}

impl<const N: usize, R: Robot<N> + ?Sized, A: Adjustment<N>> InverseDynamics<N>
    for Adjusted<'_, R, A>
{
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
        self.adjustment.mass_matrix(self.robot, q)
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        self.adjustment.coriolis_matrix(self.robot, q, qd)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        self.adjustment.gravity(self.robot, q)
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.adjustment.bias(self.robot, q, qd)
    }
}

impl<const N: usize, R: Robot<N> + ?Sized, A: Adjustment<N>> Robot<N> for Adjusted<'_, R, A> {
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.adjustment.mass_matrix_inverse(self.robot, q)
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        self.adjustment.forward_dynamics(self.robot, q, qd, tau)
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        self.adjustment.dynamics(self.robot, q, qd)
    }
}

/// Every mass and inertia scaled by a factor k: M, C, G are linear in the inertial parameters,
/// so `k·M`, `k·C`, `k·G` and `M⁻¹/k` are exact for a uniform scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassScale(pub f64);

/// A robot whose masses and inertias are all scaled by `k` (model mismatch).
pub type Scaled<'a, R> = Adjusted<'a, R, MassScale>;

impl<'a, R: ?Sized> Adjusted<'a, R, MassScale> {
    /// `robot` with every mass and inertia multiplied by `k` (k > 0).
    pub fn new(robot: &'a R, k: f64) -> Self {
        Self::with(robot, MassScale(k))
    }

    /// The scale factor.
    pub fn factor(&self) -> f64 {
        self.adjustment.0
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

impl<const N: usize> Adjustment<N> for MassScale {
    fn mass_matrix<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [[f64; N]; N] {
        scale_mat(r.mass_matrix(q), self.0)
    }
    fn coriolis_matrix<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [[f64; N]; N] {
        scale_mat(r.coriolis_matrix(q, qd), self.0)
    }
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        scale_vec(r.gravity(q), self.0)
    }
    fn mass_matrix_inverse<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [[f64; N]; N] {
        scale_mat(r.mass_matrix_inverse(q), 1.0 / self.0)
    }
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        scale_vec(r.bias(q, qd), self.0)
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        // q̈ = (kM)⁻¹(τ − k b) = M⁻¹(τ/k − b)
        r.forward_dynamics(q, qd, &scale_vec(*tau, 1.0 / self.0))
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let d = r.dynamics(q, qd);
        Dynamics {
            m: scale_mat(d.m, self.0),
            c: scale_mat(d.c, self.0),
            g: scale_vec(d.g, self.0),
            minv: scale_mat(d.minv, 1.0 / self.0),
        }
    }
}

/// An ideal gravity compensator (when enabled): it adds `G(q)` to every commanded torque, so the
/// commanded torque sees `M q̈ + C q̇ = τ` and [`InverseDynamics::gravity`] is zero. This is how Baxter runs
/// in torque mode ("no control torque before t = D" leaves it stationary). Disabled, it changes
/// nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GravityCompensation(pub bool);

/// A robot seen through an ideal gravity compensator ([`GravityCompensation`]).
pub type GravityCompensated<'a, R> = Adjusted<'a, R, GravityCompensation>;

impl<'a, R: ?Sized> Adjusted<'a, R, GravityCompensation> {
    /// `robot` with (if `enabled`) its gravity torque compensated.
    pub fn new(robot: &'a R, enabled: bool) -> Self {
        Self::with(robot, GravityCompensation(enabled))
    }

    /// Whether gravity is compensated.
    pub fn enabled(&self) -> bool {
        self.adjustment.0
    }
}

impl<const N: usize> Adjustment<N> for GravityCompensation {
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        if self.0 { [0.0; N] } else { r.gravity(q) }
    }
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut b = r.bias(q, qd);
        if self.0 {
            let g = r.gravity(q);
            for i in 0..N {
                b[i] -= g[i];
            }
        }
        b
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        if !self.0 {
            return r.forward_dynamics(q, qd, tau);
        }
        let g = r.gravity(q);
        let t: [f64; N] = std::array::from_fn(|i| tau[i] + g[i]);
        r.forward_dynamics(q, qd, &t)
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = r.dynamics(q, qd);
        if self.0 {
            d.g = [0.0; N];
        }
        d
    }
}

/// A robot's firmware gravity compensation computed with the controller's *nominal* model: when
/// enabled, `G_nominal(q)` is added to every commanded torque, so the commanded torque sees
/// `M q̈ + C q̇ + (G − G_nominal) = τ`. A plant that differs from the nominal model keeps a real
/// gravity residual, as on a robot whose firmware compensates with its own (imperfect) model.
#[derive(Debug, Clone, Copy)]
pub struct NominalGravity<'m, M: ?Sized> {
    /// The model whose gravity torque the firmware adds.
    pub nominal: &'m M,
    /// Whether the compensation is on.
    pub enabled: bool,
}

impl<'m, M: ?Sized> NominalGravity<'m, M> {
    fn offset<const N: usize>(&self, q: &[f64; N]) -> [f64; N]
    where
        M: Robot<N>,
    {
        if self.enabled {
            self.nominal.gravity(q)
        } else {
            [0.0; N]
        }
    }
}

impl<const N: usize, M: Robot<N> + ?Sized> Adjustment<N> for NominalGravity<'_, M> {
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        let (g, c) = (r.gravity(q), self.offset(q));
        std::array::from_fn(|i| g[i] - c[i])
    }
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let (b, c) = (r.bias(q, qd), self.offset(q));
        std::array::from_fn(|i| b[i] - c[i])
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        if !self.enabled {
            return r.forward_dynamics(q, qd, tau);
        }
        let c = self.offset(q);
        let t: [f64; N] = std::array::from_fn(|i| tau[i] + c[i]);
        r.forward_dynamics(q, qd, &t)
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = r.dynamics(q, qd);
        let c = self.offset(q);
        for i in 0..N {
            d.g[i] -= c[i];
        }
        d
    }
}

/// A plant seen through firmware gravity compensation with a nominal model ([`NominalGravity`]).
pub type FirmwareCompensated<'a, R, M> = Adjusted<'a, R, NominalGravity<'a, M>>;

/// The robot's firmware between the (delayed) command and the joints, as an [`Adjustment`] of
/// the plant: it adds its gravity compensation `G_nominal(q)` (computed with the controller's
/// *nominal* model, when `compensate`), clamps the **total** joint torque to `±effort`
/// (gravity compensation included: the motors' limit), and the world adds `external` (a push,
/// after the clamp): the joints obey `M q̈ + C q̇ + G = sat(τ + G_nominal(q)) + τ_ext`.
///
/// Only [`forward_dynamics`](Adjustment::forward_dynamics) is exact under saturation and an
/// external torque (the plant is only integrated); M, C, G, the bias and
/// [`dynamics`](Adjustment::dynamics) are those of [`NominalGravity`] (unsaturated, no push).
#[derive(Debug, Clone, Copy)]
pub struct Firmware<'m, M: ?Sized, const N: usize> {
    /// The model whose gravity torque the firmware adds.
    pub nominal: &'m M,
    /// Whether the firmware compensates gravity.
    pub compensate: bool,
    /// The clamp of the total torque per joint (N·m; ∞: none).
    pub effort: [f64; N],
    /// An external torque added after the clamp (N·m).
    pub external: [f64; N],
}

impl<'m, M: Robot<N> + ?Sized, const N: usize> Firmware<'m, M, N> {
    /// The firmware's gravity compensation at `q` (zero when off).
    pub fn compensation(&self, q: &[f64; N]) -> [f64; N] {
        if self.compensate {
            self.nominal.gravity(q)
        } else {
            [0.0; N]
        }
    }

    /// The total joint torque the motors apply at `q` for the command torque `tau` (beyond
    /// gravity compensation): `sat(τ + G_nominal(q))`.
    pub fn total(&self, q: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let c = self.compensation(q);
        std::array::from_fn(|i| (tau[i] + c[i]).clamp(-self.effort[i], self.effort[i]))
    }

    fn as_nominal(&self) -> NominalGravity<'m, M> {
        NominalGravity {
            nominal: self.nominal,
            enabled: self.compensate,
        }
    }
}

impl<M: Robot<N> + ?Sized, const N: usize> Adjustment<N> for Firmware<'_, M, N> {
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        self.as_nominal().gravity(r, q)
    }
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.as_nominal().bias(r, q, qd)
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        let total = self.total(q, tau);
        let t: [f64; N] = std::array::from_fn(|i| total[i] + self.external[i]);
        r.forward_dynamics(q, qd, &t)
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        self.as_nominal().dynamics(r, q, qd)
    }
}
