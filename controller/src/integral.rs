//! Integral action on the measured tracking error, added to the feedback-linearizing law at the
//! predicted state (an extension beyond the paper, issue 22).
//!
//! **The law.** The integrator state is `ζ(t) = ∫₀ᵗ e₁(s) ds` of the *measured* (anchor) error
//! `e₁ = q_des − q`, and the command becomes
//! `τ(t) = κ(P(t)) + M̂(q̂(t + D)) k_I ζ(t)`: the predictor's law at the predicted state plus an
//! acceleration `k_I ζ` shaped by the model's inertia there. The torques sent (integral term
//! included) are what the predictor buffers, so an exact model still predicts exactly.
//!
//! **Why it removes a constant torque.** In steady state ζ is constant, so the *measured* error
//! is zero, whatever the model error. (An integral of the *predicted* error `P(t)` would not do:
//! the model's prediction misses the disturbance's drift over the horizon, `d D²/(2m)` on a
//! double integrator, and the measured error would settle there.) This is the integral action
//! of a Smith predictor's primary controller on the measured output (Normey-Rico & Camacho,
//! *Control of Dead-time Processes*, Springer 2007, ch. 5–7), here with the integrator left
//! outside the prediction: the augmented-state predictor of Krstic (*Delay Compensation for
//! Nonlinear, Adaptive, and PDE Systems*, Birkhäuser 2009, ch. 2) would predict ζ too and make
//! the nominal loop delay-free, but its steady state is set by the same model error it
//! predicts with.
//!
//! **The margin for the gain.** Linearized about a rest point with the exact model, each joint
//! obeys `ë₁(t) = −(α + β) ė₁(t) − αβ e₁(t) − k_I ζ(t − D)` (the PD part is delay-compensated by
//! the prediction, ζ is not): characteristic quasi-polynomial
//! `s³ + (α + β)s² + αβ s + k_I e^{−sD}`. A root on the imaginary axis `s = jω` needs
//! `k_I e^{−jωD} = (α + β)ω² + j(ω³ − αβ ω)`: the phase `φ(ω) = atan2(ω² − αβ, (α + β)ω)`
//! rises from −π/2 to π/2, so `φ(ω) + ωD = 2πm` has one root ω_m per m ≥ 0 and
//! `k_I* = min_m |(α + β)ω_m² + j(ω_m³ − αβ ω_m)|` (D-subdivision, Neimark). At D = 0 it is
//! Routh's `αβ(α + β)`. [`integral_margin`] computes it; [`gain_for_delay`] takes a third of it
//! (a gain margin of 3, as [`crate::observer::filter_for_delay`] takes three times its
//! critical filter).
//!
//! **Anti-windup** (Åström & Hägglund, *Advanced PID Control*, ISA 2006, §3.5, conditional
//! integration and clamping): a joint's integrator does not grow while its last command was
//! saturated in the direction the error pushes, and `|k_I ζ|` is clamped at
//! [`IntegralAction::limit`] (rad/s²).

use crate::ControlError;

/// The settings of the integral action.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IntegralAction {
    /// The integral gain k_I (1/s³), the same on every joint.
    pub gain: f64,
    /// The clamp on the integral acceleration `|k_I ζ|` of each joint (rad/s²).
    pub limit: f64,
}

/// The default clamp of the integral acceleration (rad/s²): several times what a 10 % gravity
/// residual asks of Baxter's joints at rest, far below what saturation allows.
pub const DEFAULT_LIMIT: f64 = 20.0;

impl IntegralAction {
    /// Gain `gain` with the [`DEFAULT_LIMIT`].
    pub fn new(gain: f64) -> Self {
        Self {
            gain,
            limit: DEFAULT_LIMIT,
        }
    }

    /// Errors unless the gain is finite and ≥ 0 and the limit finite and > 0.
    pub fn validate(&self) -> Result<(), ControlError> {
        if self.gain.is_finite() && self.gain >= 0.0 && self.limit.is_finite() && self.limit > 0.0 {
            Ok(())
        } else {
            Err(ControlError::InvalidConfig(format!(
                "integral action: the gain must be finite and ≥ 0 and the limit finite and > 0 \
                 (got k_I = {}, limit = {})",
                self.gain, self.limit
            )))
        }
    }
}

/// The phase `φ(ω) + ωD` of the crossing condition (see the module documentation).
fn crossing_phase(kd: f64, kp: f64, delay: f64, omega: f64) -> f64 {
    (omega * omega - kp).atan2(kd * omega) + omega * delay
}

/// The largest integral gain for which `s³ + (α + β)s² + αβ s + k_I e^{−sD}` is stable
/// (α, β > 0, D ≥ 0): the smallest k_I > 0 at which a root reaches the imaginary axis.
pub fn integral_margin(alpha: f64, beta: f64, delay: f64) -> f64 {
    let (kd, kp) = (alpha + beta, alpha * beta);
    let modulus = |w: f64| ((kd * w * w).powi(2) + (w.powi(3) - kp * w).powi(2)).sqrt();
    // φ + ωD is increasing from −π/2: bisect each level 2πm on a bracket found by doubling.
    let mut best = f64::INFINITY;
    for m in 0..8 {
        let target = 2.0 * std::f64::consts::PI * m as f64;
        let g = |w: f64| crossing_phase(kd, kp, delay, w) - target;
        let (mut lo, mut hi) = (1e-9, 1.0);
        while g(hi) < 0.0 {
            lo = hi;
            hi *= 2.0;
            if hi > 1e9 {
                break;
            }
        }
        if g(hi) < 0.0 {
            break;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        best = best.min(modulus(0.5 * (lo + hi)));
        if delay == 0.0 {
            break;
        }
    }
    best
}

/// The smallest [`integral_margin`] over the joints of diagonal gains.
pub fn min_integral_margin<const N: usize>(gains: &crate::Gains<N>, delay: f64) -> f64 {
    (0..N)
        .map(|i| integral_margin(gains.alpha()[i], gains.beta()[i], delay))
        .fold(f64::INFINITY, f64::min)
}

/// The integral gain used by default at `delay`: a third of [`min_integral_margin`].
pub fn gain_for_delay<const N: usize>(gains: &crate::Gains<N>, delay: f64) -> f64 {
    min_integral_margin(gains, delay) / 3.0
}

/// The integrator's state ζ per joint; allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator<const N: usize> {
    settings: IntegralAction,
    state: [f64; N],
    ts: f64,
    /// Samples before the first command acts (D / Ts): no integration over them.
    dead: usize,
    /// Samples seen since the start.
    seen: usize,
}

impl<const N: usize> Integrator<N> {
    /// A zero integrator sampled every `ts` s for a delay of `dead` samples: over the first
    /// `dead` samples no command has acted yet (the arm stands while the task moves on), and
    /// integrating that error would only wind up ζ (conditional integration: the actuator is
    /// as good as saturated at zero).
    pub fn new(settings: IntegralAction, ts: f64, dead: usize) -> Result<Self, ControlError> {
        settings.validate()?;
        Ok(Self {
            settings,
            state: [0.0; N],
            ts,
            dead,
            seen: 0,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &IntegralAction {
        &self.settings
    }

    /// ζ (rad·s).
    pub fn state(&self) -> [f64; N] {
        self.state
    }

    /// Restarts from ζ = 0.
    pub fn reset(&mut self) {
        self.state = [0.0; N];
        self.seen = 0;
    }

    /// Integrates the measured error `e1` over one sample, except on joints whose last command
    /// was saturated (`saturated[i]`) with the error pushing further into the limit
    /// (`push[i]`: the sign of the last command); then clamps `|k_I ζ|`.
    pub fn update(&mut self, e1: &[f64; N], saturated: &[bool; N], push: &[f64; N]) {
        let (k, limit) = (self.settings.gain, self.settings.limit);
        self.seen += 1;
        if k == 0.0 || self.seen <= self.dead {
            return;
        }
        for i in 0..N {
            if !e1[i].is_finite() || (saturated[i] && e1[i] * push[i] > 0.0) {
                continue;
            }
            let z = self.state[i] + self.ts * e1[i];
            self.state[i] = z.clamp(-limit / k, limit / k);
        }
    }

    /// The integral acceleration `k_I ζ` (rad/s²).
    pub fn acceleration(&self) -> [f64; N] {
        self.state.map(|z| self.settings.gain * z)
    }
}
