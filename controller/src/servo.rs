//! The robot's own joint servo (joint-impedance mode): an undelayed local loop in the firmware
//! that receives, with each delayed command, a set-point segment and a feedforward torque.
//!
//! Why: with parameter error the firmware's nominal gravity compensation leaves a
//! position-dependent residual whose toppling stiffness (eigenvalues of M⁻¹∂G/∂q of the residual,
//! several 1/s² on Baxter's wrist) is an open-loop unstable pole p ≈ 3 s⁻¹. No feedback that is
//! delayed by D = 1 s can hold it (‖T‖∞ ≥ e^{pD} ≈ 20); a loop on the robot, without the delay,
//! can. Real arms teleoperated through delay run exactly such a loop (joint impedance or
//! position modes at ~1 kHz).
//!
//! The command sent at t (applied at t + D) is a [`Command`]: the feedforward torque
//! `τ_ff = κ(P)` and the reference segment over its hold period `[t + D, t + D + Ts)`: the
//! predicted state `P` at its start and the model's own motion from `P` under `τ_ff` at its
//! end, joined by a cubic Hermite curve. The firmware applies, at its own rate,
//! `τ = sat(τ_ff + M̂(q)(ω²(q_ref(s) − q) + 2ζω(q̇_ref(s) − q̇)))` plus its gravity
//! compensation ([`Servo`] says why the gains are shaped by the nominal inertia M̂).
//! With an exact model the arm moves along the reference and the servo term is zero up to the
//! prediction's integration error and the Hermite curve's O(Ts⁴) error; with a mismatched plant
//! it pulls the arm back to the predicted motion without delay. The predictor models the same
//! law over the buffered commands ([`rk4_step_servo`]), so the prediction stays anchored.

use symdyn_runtime::{JointLimits, Robot};

use crate::ControlError;
use crate::plant::rk4_step_with;

/// Default servo bandwidth ω (rad/s), chosen by measurement (docs/src/guide/controller.md,
/// "Choosing ω"): far above the gravity residual's toppling rate (≈ 3 s⁻¹ for ±10 % parameter error on Baxter), well
/// damped at the plant's 1 kHz (ω h = 0.02).
pub const DEFAULT_OMEGA: f64 = 20.0;
/// Default damping ratio ζ of the servo (critical).
pub const DEFAULT_DAMPING: f64 = 1.0;
/// The largest `ω h` the firmware rate allows (h: the firmware's step): at 1 kHz ω ≤ 100 rad/s,
/// where the sample-and-hold's phase lag ω h / 2 is below 3° and the loop stays well damped.
pub const MAX_OMEGA_STEP: f64 = 0.1;

/// The servo's settings: the bandwidth and damping of its (inertia-shaped) loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ServoSettings {
    /// Bandwidth ω (rad/s).
    pub omega: f64,
    /// Damping ratio ζ.
    pub damping: f64,
}

impl Default for ServoSettings {
    fn default() -> Self {
        Self {
            omega: DEFAULT_OMEGA,
            damping: DEFAULT_DAMPING,
        }
    }
}

impl ServoSettings {
    /// Bandwidth `omega` with the default damping; errors unless it is positive and finite.
    pub fn new(omega: f64) -> Result<Self, ControlError> {
        let s = Self {
            omega,
            ..Self::default()
        };
        s.validate()?;
        Ok(s)
    }

    /// Errors unless ω and ζ are positive and finite.
    pub fn validate(&self) -> Result<(), ControlError> {
        for (name, v) in [("bandwidth", self.omega), ("damping ratio", self.damping)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::InvalidConfig(format!(
                    "servo {name} {v} must be positive and finite"
                )));
            }
        }
        Ok(())
    }

    /// Errors if the bandwidth is too high for a firmware running at step `h` (s):
    /// `ω h ≤` [`MAX_OMEGA_STEP`].
    pub fn check_rate(&self, h: f64) -> Result<(), ControlError> {
        self.validate()?;
        if self.omega * h > MAX_OMEGA_STEP * (1.0 + 1e-12) {
            return Err(ControlError::InvalidConfig(format!(
                "servo bandwidth {} rad/s is too high for the firmware's step of {h} s: at most \
                 {} rad/s (ω h ≤ {MAX_OMEGA_STEP})",
                self.omega,
                MAX_OMEGA_STEP / h
            )));
        }
        Ok(())
    }
}

/// One command of the torque stream: the feedforward torque and the set-point segment over its
/// hold period (only the torque matters without a servo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command<const N: usize> {
    /// Feedforward torque (N·m), saturated.
    pub tau: [f64; N],
    /// Reference `(q, q̇)` at the start of the hold period.
    pub start: ([f64; N], [f64; N]),
    /// Reference `(q, q̇)` at its end.
    pub end: ([f64; N], [f64; N]),
}

impl<const N: usize> Command<N> {
    /// A torque without a set-point (torque mode).
    pub fn torque(tau: [f64; N]) -> Self {
        Self {
            tau,
            start: ([0.0; N], [0.0; N]),
            end: ([0.0; N], [0.0; N]),
        }
    }

    /// Hold the pose `q0` at rest, no feedforward (the robot before the first command).
    pub fn hold(q0: &[f64; N]) -> Self {
        Self {
            tau: [0.0; N],
            start: (*q0, [0.0; N]),
            end: (*q0, [0.0; N]),
        }
    }

    /// The reference `(q, q̇)` at fraction `theta` ∈ [0, 1] of a hold period of `ts` seconds:
    /// the cubic Hermite curve through the segment's end states (its velocity is the curve's
    /// derivative, so position and velocity references agree).
    pub fn reference(&self, theta: f64, ts: f64) -> ([f64; N], [f64; N]) {
        let (t2, t3) = (theta * theta, theta * theta * theta);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + theta,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        let (d00, d10, d11) = (
            6.0 * t2 - 6.0 * theta,
            3.0 * t2 - 4.0 * theta + 1.0,
            3.0 * t2 - 2.0 * theta,
        );
        let ((p0, v0), (p1, v1)) = (&self.start, &self.end);
        let q = std::array::from_fn(|i| {
            h00 * p0[i] + h10 * ts * v0[i] + h01 * p1[i] + h11 * ts * v1[i]
        });
        let qd = std::array::from_fn(|i| (d00 * (p0[i] - p1[i])) / ts + d10 * v0[i] + d11 * v1[i]);
        (q, qd)
    }
}

/// The firmware's servo law, with gains shaped by the nominal inertia:
/// `τ = sat(τ_ff + M̂(q) (ω² (q_ref − q) + 2ζω (q̇_ref − q̇)))`, so that every joint direction of
/// the nominal arm has the same bandwidth ω and damping ζ.
///
/// Why not per-joint gains `K_p = m_ii ω²` (as a position loop is often tuned): on Baxter the
/// shoulder and elbow rolls are strongly coupled, the eigenvalues of `M⁻¹ diag(M)` reach tens, and
/// the damping term's fastest mode (`2ζω` times that) is far beyond what the predictor's RK4 at
/// Ts = 10 ms integrates stably: measured on the exact model at ω = 20 rad/s, the prediction
/// error grew by ×2.7 every sample from t ≈ 2.3 s and the run went unstable. Inertia-shaped
/// gains make the servo's modes exactly `s² + 2ζωs + ω² = 0` in the model (ωTs = 0.2 at the
/// default), and the model's servo costs no extra dynamics call: its acceleration is
/// `M̂⁻¹(τ_ff − b̂) + ω²(q_ref − q) + 2ζω(q̇_ref − q̇)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo<const N: usize> {
    /// ω² (1/s²).
    kp: f64,
    /// 2ζω (1/s).
    kd: f64,
    effort: [f64; N],
}

impl<const N: usize> Servo<N> {
    /// The servo of `settings` for `model`'s joints; the total torque is clamped to the effort
    /// limits if `saturate` (the model's servo does not clamp: its term is nominally zero).
    pub fn new<R: Robot<N> + ?Sized>(model: &R, settings: &ServoSettings, saturate: bool) -> Self {
        let (w, z) = (settings.omega, settings.damping);
        let limits: &[JointLimits; N] = model.limits();
        Self {
            kp: w * w,
            kd: 2.0 * z * w,
            effort: std::array::from_fn(|i| {
                if saturate {
                    limits[i].effort
                } else {
                    f64::INFINITY
                }
            }),
        }
    }

    /// The servo's commanded acceleration `ω²(q_ref − q) + 2ζω(q̇_ref − q̇)` at fraction `theta`
    /// of the command's hold period (of `ts` s) in the joint state `(q, q̇)`.
    pub fn acceleration(
        &self,
        cmd: &Command<N>,
        theta: f64,
        ts: f64,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        let (rq, rqd) = cmd.reference(theta, ts);
        std::array::from_fn(|i| self.kp * (rq[i] - q[i]) + self.kd * (rqd[i] - qd[i]))
    }

    /// The torque the firmware applies (beyond its gravity compensation), with `nominal` its
    /// model for M̂(q): `sat(τ_ff + M̂(q) · acceleration)`.
    pub fn torque<M: Robot<N> + ?Sized>(
        &self,
        nominal: &M,
        cmd: &Command<N>,
        theta: f64,
        ts: f64,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        let v = self.acceleration(cmd, theta, ts, q, qd);
        let mv = crate::linalg::mat_vec(&nominal.mass_matrix(q), &v);
        std::array::from_fn(|i| (cmd.tau[i] + mv[i]).clamp(-self.effort[i], self.effort[i]))
    }
}

/// One RK4 step of `model` under the servo law for `cmd`, from fraction `theta0` of the hold
/// period over `dtheta` of it (the step is `dtheta · ts` seconds): the servo is evaluated at every
/// stage, as for a firmware loop much faster than the step, without saturation.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step_servo<const N: usize, R: Robot<N> + ?Sized>(
    model: &R,
    servo: &Servo<N>,
    cmd: &Command<N>,
    q: &mut [f64; N],
    qd: &mut [f64; N],
    theta0: f64,
    dtheta: f64,
    ts: f64,
) {
    let at = [0.0, 0.5, 0.5, 1.0];
    rk4_step_with(q, qd, dtheta * ts, |stage, q, qd| {
        let a = model.forward_dynamics(q, qd, &cmd.tau);
        let v = servo.acceleration(cmd, theta0 + at[stage] * dtheta, ts, q, qd);
        std::array::from_fn(|i| a[i] + v[i])
    });
}
