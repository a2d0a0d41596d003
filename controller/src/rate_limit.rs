//! The robot's command-rate limit: how fast the torque the motors are asked for may change.
//!
//! Real torque interfaces bound the torque's time derivative. Franka's FCI lists
//! `−τ̇_max < τ̇_J,d < τ̇_max` among the necessary conditions of torque control ("Control
//! Interface Specification and Robot Limits", <https://frankarobotics.github.io/docs/robot_specifications.html>),
//! and libfranka's `rate_limiting.h` sets `kMaxTorqueRate` to 1000 N·m/s per joint (less
//! `kLimitEps` = 1e-3) and clamps each 1 kHz command to it in `franka::limitRate`
//! (<https://github.com/frankaemika/libfranka/blob/master/include/franka/rate_limiting.h>).
//! The simulated robot clamps the same way at every plant step: the applied torque moves from
//! the one applied at the previous step by at most `limit · h`. The controller is not told.

use crate::ControlError;

/// Franka's torque-rate limit per joint (N·m/s), `kMaxTorqueRate` of libfranka without its
/// 1e-3 margin.
pub const FRANKA_TORQUE_RATE: f64 = 1000.0;

/// A torque-rate limit (N·m/s, every joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLimit {
    /// The largest change of the applied torque per plant step (N·m): limit · h.
    step: f64,
}

impl RateLimit {
    /// `limit` N·m/s at a plant step of `h` s; errors unless `limit` is positive and finite.
    pub fn new(limit: f64, h: f64) -> Result<Self, ControlError> {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(ControlError::InvalidConfig(format!(
                "command rate limit {limit} N·m/s must be positive and finite"
            )));
        }
        Ok(Self { step: limit * h })
    }

    /// The torque applied when `wanted` is asked for after `previous` was applied: each
    /// joint's `wanted` itself (bit for bit) when within `limit · h` of `previous`, else
    /// `previous ± limit · h`.
    pub fn apply<const N: usize>(&self, previous: &[f64; N], wanted: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| {
            let d = wanted[i] - previous[i];
            if d > self.step {
                previous[i] + self.step
            } else if d < -self.step {
                previous[i] - self.step
            } else {
                wanted[i]
            }
        })
    }
}
