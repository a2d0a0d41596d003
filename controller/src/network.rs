//! The network between the controller and the robot: each command travels a random delay and
//! may be lost; the robot holds time-stamped commands in a buffer and applies the command
//! stamped k at exactly `k·Ts + D`, so the delay the controller compensates stays constant.
//!
//! Command k (sent at `k·Ts`) draws two uniforms in (0, 1) from its own stream, in this order:
//! `u_d`, its network delay `d_k = min_delay + jitter · u_d` (uniform on
//! `[min_delay, min_delay + jitter]`), then `u_l`, lost when `u_l < loss`. The stream is
//! SplitMix64 ([`crate::rng::Rng`]) seeded with `seed ^` [`NETWORK_SEED_SALT`], so the run's
//! measurement noise (seeded with `seed` itself) and its network draw different numbers. A
//! command is applied when it arrived by its release time, `d_k ≤ D`; otherwise (lost, or
//! late) the robot holds the last command it applied. The simulator refuses a network whose
//! largest delay exceeds D ([`Network::validate`]), so with the buffer jitter alone changes
//! nothing: only losses do. The controller is not told about losses.

use serde::Serialize;

use crate::ControlError;
use crate::rng::Rng;

/// XOR-ed into the run's seed to seed the network's stream (the bytes of `"network"`).
pub const NETWORK_SEED_SALT: u64 = 0x006E_6574_776F_726B;

/// The network's settings: its delay distribution and loss probability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Network {
    /// The smallest network delay D_net_min (s).
    pub min_delay: f64,
    /// The width of the uniform delay distribution (s): delays lie in
    /// `[min_delay, min_delay + jitter]`.
    pub jitter: f64,
    /// The probability that a command is lost, in `[0, 1)`.
    pub loss: f64,
    /// The run's seed (the stream is seeded with `seed ^` [`NETWORK_SEED_SALT`]).
    pub seed: u64,
}

impl Network {
    /// Errors unless the delays are finite and non-negative, `0 ≤ loss < 1`, and the largest
    /// network delay `min_delay + jitter` is at most the robot's release delay
    /// `input_delay` (s): the buffer cannot apply a command before it arrives.
    pub fn validate(&self, input_delay: f64) -> Result<(), ControlError> {
        let bad = |m: String| Err(ControlError::InvalidConfig(m));
        for (what, v) in [
            ("network delay", self.min_delay),
            ("delay jitter", self.jitter),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{what} {v} s must be finite and non-negative"));
            }
        }
        if !(self.loss.is_finite() && (0.0..1.0).contains(&self.loss)) {
            return bad(format!(
                "packet loss {} must be a probability in [0, 1)",
                self.loss
            ));
        }
        let largest = self.min_delay + self.jitter;
        if largest > input_delay * (1.0 + 1e-12) {
            return bad(format!(
                "the largest network delay {largest} s (network delay {} s + jitter {} s) \
                 exceeds the input delay D = {input_delay} s at which the robot applies each \
                 command: D must cover the network",
                self.min_delay, self.jitter
            ));
        }
        Ok(())
    }

    /// Which of the first `count` commands the robot applies (arrived by their release,
    /// `input_delay` s after sending): `true` applied, `false` lost or late.
    pub fn deliveries(&self, count: usize, input_delay: f64) -> Vec<bool> {
        let mut rng = Rng::new(self.seed ^ NETWORK_SEED_SALT);
        (0..count)
            .map(|_| {
                let delay = self.min_delay + self.jitter * rng.uniform();
                let lost = rng.uniform() < self.loss;
                !lost && delay <= input_delay * (1.0 + 1e-12)
            })
            .collect()
    }
}

/// For each command index, the index of the command the robot applies in its slot: itself if
/// delivered, else the last delivered one before it (`None`: none yet, the initial input).
pub fn applied_indices(delivered: &[bool]) -> Vec<Option<usize>> {
    let mut last = None;
    delivered
        .iter()
        .enumerate()
        .map(|(k, &d)| {
            if d {
                last = Some(k);
            }
            last
        })
        .collect()
}
