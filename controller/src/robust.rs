//! Pieces that make predictor feedback survive a plant that is not the nominal model, in torque
//! mode at D = 1 s (issue 22, item 3):
//!
//! * [`JointFriction`]: joint friction the controller's model carries (identified on the plant,
//!   see `symdyn_identify`), in the law's bias and in the predictor's forward dynamics.
//! * [`FirmwareGravity`]: an identified model as the controller sees it when the robot's
//!   firmware compensates gravity with *another* (the nominal) model: the simulator's torque
//!   mode compensates [`InverseDynamics::gravity`](symdyn_runtime::InverseDynamics::gravity), so that reports the firmware's gravity, while the bias
//!   and the forward dynamics keep the identified gravity. The difference, the gravity residual
//!   the firmware leaves, is then known to the predictor and the law.
//! * the prediction-error disturbance observer ([`crate::observer`]) for what changes during the
//!   task (a payload picked up).
//!
//! Why a friction must be identified rather than observed is in [`crate::observer`]: a viscous
//! term estimated as a constant torque and compensated one delay later acts as an inertia error
//! of `b (T_f + D)`.

use symdyn_runtime::{Dynamics, Robot};

use crate::plant::{Adjusted, Adjustment};

/// Smoothing velocity of the model's Coulomb friction, `tanh(q̇ / ε)` (rad/s); the plant may
/// use `sign(q̇)`. Near rest the smooth sign is a viscous term `c/ε`, and the predictor integrates
/// it by RK4 at Ts: on a joint of inertia m that is stable only for `c Ts / (ε m) ≲ 2.8`. With
/// c = 0.1 N·m, Ts = 10 ms and Baxter's lightest wrist (≈ 0.01 kg·m²) that needs ε ≳ 0.04 rad/s
/// (ε = 1 mrad/s made the prediction oscillate near every velocity reversal).
pub const COULOMB_SMOOTHING: f64 = 0.05;

/// Joint friction `F(q̇) = viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε)` added to a model that has none:
/// the bias becomes `C q̇ + G + F` and the forward dynamics `M⁻¹(τ − C q̇ − G − F)`
/// (the semantics of `symdyn_model`'s drive terms, as in Pinocchio and MuJoCo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFriction<const N: usize> {
    /// Viscous coefficients (N·m·s/rad).
    pub viscous: [f64; N],
    /// Coulomb torques (N·m).
    pub coulomb: [f64; N],
    /// ε of the smooth sign (rad/s).
    pub smoothing: f64,
}

impl<const N: usize> JointFriction<N> {
    /// The friction torque at velocity `qd`.
    pub fn torque(&self, qd: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| {
            self.viscous[i] * qd[i] + self.coulomb[i] * (qd[i] / self.smoothing).tanh()
        })
    }
}

impl<const N: usize> Adjustment<N> for JointFriction<N> {
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let (b, f) = (r.bias(q, qd), self.torque(qd));
        std::array::from_fn(|i| b[i] + f[i])
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        let f = self.torque(qd);
        let t: [f64; N] = std::array::from_fn(|i| tau[i] - f[i]);
        r.forward_dynamics(q, qd, &t)
    }
}

/// A model with known joint friction ([`JointFriction`]).
pub type WithFriction<'a, R, const N: usize> = Adjusted<'a, R, JointFriction<N>>;

/// Reports the firmware's gravity model as [`InverseDynamics::gravity`](symdyn_runtime::InverseDynamics::gravity) while the bias, the forward
/// dynamics and M stay the wrapped (identified) robot's: in the simulator's torque mode
/// ([`InitialInput::Zero`](crate::InitialInput::Zero)) the firmware adds `gravity()` to every
/// command and the controller's model loses `gravity()`, so the controller then models the
/// residual `G_identified − G_firmware` that the real firmware leaves. Meaningful only in the
/// gravity-compensated modes.
#[derive(Debug, Clone, Copy)]
pub struct FirmwareGravity<'f, F: ?Sized> {
    /// The model the firmware compensates gravity with (the nominal one).
    pub firmware: &'f F,
}

impl<const N: usize, F: Robot<N> + ?Sized> Adjustment<N> for FirmwareGravity<'_, F> {
    fn gravity<R: Robot<N> + ?Sized>(&self, _r: &R, q: &[f64; N]) -> [f64; N] {
        self.firmware.gravity(q)
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = r.dynamics(q, qd);
        d.g = self.firmware.gravity(q);
        d
    }
}

/// A model seen through another model's gravity compensation ([`FirmwareGravity`]).
pub type UnderFirmware<'a, R, F> = Adjusted<'a, R, FirmwareGravity<'a, F>>;
