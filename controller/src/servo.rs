//! The robot-side loop ([`RobotSideLoop`], `--robot-side-loop`; formerly "the joint servo"): an
//! undelayed joint loop in the robot's firmware, on the robot's side of the delay, that
//! receives with each delayed command a set-point segment and a feedforward torque. Off by
//! default: the paper's setting is torque mode, every feedback path through the delay. With
//! the loop on, the robustness comes from this undelayed loop, not from the predictor's
//! feedback (measure it with `--open-loop`).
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
//! `τ = τ_ff + M̂(q)(ω²(q_ref(s) − q) + 2ζω(q̇_ref(s) − q̇))` (inertia-shaped) or a per-joint PD
//! `τ_ff + K_p e + K_d ė`, plus its gravity compensation, and clamps the total
//! ([`Servo`] says how the predictor models each).
//! With an exact model the arm moves along the reference and the servo term is zero up to the
//! prediction's integration error and the Hermite curve's O(Ts⁴) error; with a mismatched plant
//! it pulls the arm back to the predicted motion without delay. The predictor models the same
//! law over the buffered commands ([`rk4_step_servo`]), so the prediction stays anchored.

use symdyn_runtime::Robot;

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

impl ServoSettings {
    /// [`DEFAULT_OMEGA`] and [`DEFAULT_DAMPING`] (a constant, for constant tables of modes).
    pub const DEFAULT: ServoSettings = ServoSettings {
        omega: DEFAULT_OMEGA,
        damping: DEFAULT_DAMPING,
    };
}

impl Default for ServoSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ServoSettings {
    /// Bandwidth `omega` with the default damping; errors unless it is positive and finite.
    pub fn new(omega: f64) -> Result<Self, ControlError> {
        let s = Self::from_omega(omega);
        s.validate()?;
        Ok(s)
    }

    /// Bandwidth `omega` with the default damping, unchecked.
    pub fn from_omega(omega: f64) -> Self {
        Self {
            omega,
            ..Self::default()
        }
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

/// The rate at which the controller models the robot-side loop's firmware (s): 1 kHz, the
/// simulated plant's step at the paper's Ts (the per-joint loop is modelled at this rate,
/// its torque held over each step, as the firmware applies it).
pub const FIRMWARE_STEP: f64 = 1e-3;
/// The largest `λ h` of the per-joint loop's damping (λ: the largest eigenvalue of
/// `M̂⁻¹(q₀) K_d`, h: the firmware's step): a sampled damping term `K_d q̇` held over h is
/// stable only for `λ h < 2`; 1 keeps it well damped.
pub const MAX_DAMPING_STEP: f64 = 1.0;

/// A joint loop on the robot's side of the delay: how the robot executes each command
/// ([`Command`]: feedforward torque and set-point segment), at its own rate, undelayed.
/// `None` in [`ControllerConfig::robot_side_loop`](crate::ControllerConfig) is torque mode
/// (the paper's setting: the command is the torque).
///
/// * [`Mhat`](Self::Mhat): `τ = τ_ff + M̂(q)(ω²(q_ref − q) + 2ζω(q̇_ref − q̇))`, gains shaped by
///   the nominal inertia (every direction of the nominal arm has bandwidth ω). No real
///   firmware runs this (it needs the full M̂(q) at 1 kHz); kept because the predictor
///   integrates it exactly at Ts.
/// * [`DiagonalInertia`](Self::DiagonalInertia) and [`Diagonal`](Self::Diagonal): a per-joint
///   PD `τᵢ = τ_ff,ᵢ + K_p,ᵢ(q_ref,ᵢ − qᵢ) + K_d,ᵢ(q̇_ref,ᵢ − q̇ᵢ)` with constant gains, as a
///   joint-impedance mode has them (Panda's joint impedance, a position loop per joint). The
///   coupled arm's modes under diagonal gains are stiff (eigenvalues of `M̂⁻¹K_d` reach
///   several hundred 1/s on Baxter), beyond RK4 at Ts = 10 ms: the predictor models this loop
///   as the firmware runs it, at [`FIRMWARE_STEP`] with its torque held over each step
///   (Ts / 1 ms substeps of RK4), which is stable whenever the firmware's own loop is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum RobotSideLoop {
    /// The inertia-shaped loop at bandwidth ω and damping ζ.
    Mhat(ServoSettings),
    /// Per-joint gains tuned once from the nominal inertia's diagonal at the initial pose:
    /// `K_p,ᵢ = m̂ᵢᵢ(q₀) ω²`, `K_d,ᵢ = 2ζω m̂ᵢᵢ(q₀)`, constant afterwards.
    DiagonalInertia(ServoSettings),
    /// The same per-joint gains on every joint.
    Diagonal(JointPd),
}

/// Per-joint PD gains (the same on every joint).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JointPd {
    /// K_p (N·m/rad).
    pub kp: f64,
    /// K_d (N·m·s/rad).
    pub kd: f64,
}

impl RobotSideLoop {
    /// The default inertia-shaped loop ([`ServoSettings::default`]).
    pub fn mhat() -> Self {
        RobotSideLoop::Mhat(ServoSettings::default())
    }

    /// Errors unless the gains are positive (K_d ≥ 0) and finite.
    pub fn validate(&self) -> Result<(), ControlError> {
        match self {
            RobotSideLoop::Mhat(s) | RobotSideLoop::DiagonalInertia(s) => s.validate(),
            RobotSideLoop::Diagonal(JointPd { kp, kd }) => {
                if kp.is_finite() && *kp > 0.0 && kd.is_finite() && *kd >= 0.0 {
                    Ok(())
                } else {
                    Err(ControlError::InvalidConfig(format!(
                        "robot-side loop gains K_p = {kp}, K_d = {kd} must be finite, K_p > 0, K_d ≥ 0"
                    )))
                }
            }
        }
    }

    /// Parses `off` (`None`), `mhat:OMEGA`, `diagonal:OMEGA` (inertia-tuned per-joint gains),
    /// `diagonal:KP,KD` (the same gains on every joint), or a bare bandwidth `OMEGA` (the old
    /// `--servo OMEGA`: `mhat:OMEGA`).
    pub fn parse(s: &str) -> Result<Option<RobotSideLoop>, String> {
        let num = |x: &str| -> Result<f64, String> {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{x}` is not a number"))
        };
        let l = match s.split_once(':') {
            None if s == "off" => return Ok(None),
            None => RobotSideLoop::Mhat(ServoSettings::from_omega(num(s).map_err(|_| {
                format!("`{s}`: expected off, mhat:OMEGA, diagonal:OMEGA or diagonal:KP,KD")
            })?)),
            Some(("mhat", w)) => RobotSideLoop::Mhat(ServoSettings::from_omega(num(w)?)),
            Some(("diagonal", g)) => match g.split_once(',') {
                None => RobotSideLoop::DiagonalInertia(ServoSettings::from_omega(num(g)?)),
                Some((kp, kd)) => RobotSideLoop::Diagonal(JointPd {
                    kp: num(kp)?,
                    kd: num(kd)?,
                }),
            },
            Some((kind, _)) => {
                return Err(format!(
                    "`{kind}`: the robot-side loop is off, mhat:OMEGA, diagonal:OMEGA or diagonal:KP,KD"
                ));
            }
        };
        l.validate().map_err(|e| e.to_string())?;
        Ok(Some(l))
    }

    /// Errors if the loop is too fast for a firmware running at step `h` (s) on `model` at
    /// `q0`: `ω h ≤` [`MAX_OMEGA_STEP`] for the inertia-shaped loop; for the per-joint loops,
    /// with λ the largest eigenvalues of `M̂⁻¹(q₀)K_p` and `M̂⁻¹(q₀)K_d`,
    /// `√λ_p h ≤` [`MAX_OMEGA_STEP`] and `λ_d h ≤` [`MAX_DAMPING_STEP`].
    pub fn check_rate<const N: usize, R: Robot<N> + ?Sized>(
        &self,
        h: f64,
        model: &R,
        q0: &[f64; N],
    ) -> Result<(), ControlError> {
        self.validate()?;
        if let RobotSideLoop::Mhat(s) = self {
            return s.check_rate(h);
        }
        if let RobotSideLoop::DiagonalInertia(s) = self {
            s.check_rate(h)?;
        }
        let servo = Servo::new(model, self, q0, h);
        let (kp, kd) = servo.diagonal_gains().expect("a per-joint loop");
        let minv = model.mass_matrix_inverse(q0);
        let largest = |k: &[f64; N]| {
            let mut a: [[f64; N]; N] = std::array::from_fn(|i| {
                std::array::from_fn(|j| k[i].sqrt() * minv[i][j] * k[j].sqrt())
            });
            crate::stiffness::jacobi_eigenvalues(&mut a)[N - 1]
        };
        let (lp, ld) = (largest(&kp), largest(&kd));
        if !(lp.sqrt() * h <= MAX_OMEGA_STEP * (1.0 + 1e-12) && ld * h <= MAX_DAMPING_STEP) {
            return Err(ControlError::InvalidConfig(format!(
                "the per-joint robot-side loop is too stiff for the firmware's step of {h} s on \
                 `{}` at the initial pose: √λ(M̂⁻¹K_p) h = {:.3} (at most {MAX_OMEGA_STEP}), \
                 λ(M̂⁻¹K_d) h = {:.3} (at most {MAX_DAMPING_STEP}); lower the gains",
                model.name(),
                lp.sqrt() * h,
                ld * h
            )));
        }
        Ok(())
    }
}

/// The firmware's loop law ([`RobotSideLoop`]) with its gains resolved for one arm.
///
/// The inertia-shaped law makes every joint direction of the nominal arm have the same
/// bandwidth ω and damping ζ: its modes in the model are exactly `s² + 2ζωs + ω² = 0`
/// (ωTs = 0.2 at the default) and its acceleration `M̂⁻¹(τ_ff − b̂) + ω²(q_ref − q) +
/// 2ζω(q̇_ref − q̇)` costs no extra dynamics call, so the predictor integrates it at Ts
/// ([`rk4_step_servo`]). Per-joint gains make the coupled arm's damping modes stiff (on Baxter
/// the shoulder and elbow rolls are strongly coupled, the eigenvalues of `M⁻¹ diag(M)` reach
/// tens): measured on the exact model at ω = 20 rad/s, RK4 at Ts = 10 ms over it grew the
/// prediction error by ×2.7 every sample. The predictor therefore models a per-joint loop at
/// the firmware's rate ([`firmware_steps`](Self::firmware_steps) held-torque RK4 steps per Ts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo<const N: usize> {
    law: Law<N>,
    firmware_steps: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Law<const N: usize> {
    /// ω², 2ζω.
    Mhat { kp: f64, kd: f64 },
    /// K_p, K_d per joint.
    Diagonal { kp: [f64; N], kd: [f64; N] },
}

impl<const N: usize> Servo<N> {
    /// The loop `settings` for `model`'s joints (the diagonal-inertia gains from `M̂(q0)`);
    /// the predictor models a per-joint loop with `ts / FIRMWARE_STEP` firmware steps per
    /// sampling period `ts`. Does not clamp: the firmware clamps the total joint torque.
    pub fn new<R: Robot<N> + ?Sized>(
        model: &R,
        settings: &RobotSideLoop,
        q0: &[f64; N],
        ts: f64,
    ) -> Self {
        let law = match *settings {
            RobotSideLoop::Mhat(s) => Law::Mhat {
                kp: s.omega * s.omega,
                kd: 2.0 * s.damping * s.omega,
            },
            RobotSideLoop::DiagonalInertia(s) => {
                let m = model.mass_matrix(q0);
                Law::Diagonal {
                    kp: std::array::from_fn(|i| m[i][i] * s.omega * s.omega),
                    kd: std::array::from_fn(|i| 2.0 * s.damping * s.omega * m[i][i]),
                }
            }
            RobotSideLoop::Diagonal(JointPd { kp, kd }) => Law::Diagonal {
                kp: [kp; N],
                kd: [kd; N],
            },
        };
        Self {
            law,
            firmware_steps: ((ts / FIRMWARE_STEP).round() as usize).max(1),
        }
    }

    /// The inertia-shaped servo of `settings` (what [`ServoSettings`] alone describes).
    pub fn mhat(settings: &ServoSettings) -> Self {
        Self {
            law: Law::Mhat {
                kp: settings.omega * settings.omega,
                kd: 2.0 * settings.damping * settings.omega,
            },
            firmware_steps: 1,
        }
    }

    /// The per-joint gains `(K_p, K_d)`, or `None` for the inertia-shaped loop.
    pub fn diagonal_gains(&self) -> Option<([f64; N], [f64; N])> {
        match self.law {
            Law::Diagonal { kp, kd } => Some((kp, kd)),
            Law::Mhat { .. } => None,
        }
    }

    /// Held-torque RK4 steps per sampling period with which the predictor models a per-joint
    /// loop (the firmware's rate); `None` for the inertia-shaped loop (integrated at the
    /// predictor's own substeps, the servo evaluated at every RK4 stage).
    pub fn firmware_steps(&self) -> Option<usize> {
        matches!(self.law, Law::Diagonal { .. }).then_some(self.firmware_steps)
    }

    /// The inertia-shaped servo's commanded acceleration `ω²(q_ref − q) + 2ζω(q̇_ref − q̇)` at
    /// fraction `theta` of the command's hold period (of `ts` s) in the joint state `(q, q̇)`
    /// (for a per-joint loop: its PD torque, not an acceleration).
    pub fn acceleration(
        &self,
        cmd: &Command<N>,
        theta: f64,
        ts: f64,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        let (rq, rqd) = cmd.reference(theta, ts);
        match &self.law {
            Law::Mhat { kp, kd } => {
                std::array::from_fn(|i| kp * (rq[i] - q[i]) + kd * (rqd[i] - qd[i]))
            }
            Law::Diagonal { kp, kd } => {
                std::array::from_fn(|i| kp[i] * (rq[i] - q[i]) + kd[i] * (rqd[i] - qd[i]))
            }
        }
    }

    /// The torque the firmware applies (beyond its gravity compensation, before its clamp of
    /// the total torque), with `nominal` its model for M̂(q): `τ_ff + M̂(q) · acceleration`
    /// (inertia-shaped) or `τ_ff + K_p e + K_d ė` (per joint).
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
        let mv = match self.law {
            Law::Mhat { .. } => crate::linalg::mat_vec(&nominal.mass_matrix(q), &v),
            Law::Diagonal { .. } => v,
        };
        std::array::from_fn(|i| cmd.tau[i] + mv[i])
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
