//! The checks of the settings that need more than a range: integral action (torque mode only,
//! its gain from the delay margin), the link (network delay and jitter within the input delay,
//! a loss probability) and a measurement delay of whole samples.

use symdyn_controller::Gains;
use symdyn_controller::Network;
use symdyn_controller::integral::IntegralAction;

use super::{IntegralGain, SimulateSettings};
use crate::Error;

impl SimulateSettings {
    /// The integral action `--integral` asks for at `gains` and the run's D, checked.
    pub(super) fn integral_action<const N: usize>(
        &self,
        gains: &Gains<N>,
    ) -> Result<Option<IntegralAction>, Error> {
        let Some(g) = self.integral else {
            return Ok(None);
        };
        if self.robot_side_loop.is_some() {
            return Err(Error::Usage(
                "--integral is for torque mode: it cannot be combined with --robot-side-loop"
                    .into(),
            ));
        }
        let k = match g {
            IntegralGain::Auto => symdyn_controller::integral::gain_for_delay(gains, self.delay),
            IntegralGain::Value(k) => k,
        };
        let action = IntegralAction::new(k);
        action
            .validate()
            .map_err(|e| Error::Usage(format!("--integral: {e}")))?;
        Ok(Some(action))
    }

    /// The network of `--network-delay`, `--delay-jitter` and `--packet-loss` (`None` when all
    /// are zero), checked against the input delay the robot releases commands at.
    pub(super) fn network(&self) -> Result<Option<Network>, Error> {
        for (flag, v) in [
            ("--network-delay", self.network_delay),
            ("--delay-jitter", self.delay_jitter),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::Usage(format!(
                    "{flag} {v} s must be a non-negative number"
                )));
            }
        }
        let p = self.packet_loss;
        if !(p.is_finite() && (0.0..1.0).contains(&p)) {
            return Err(Error::Usage(format!(
                "--packet-loss {p} must be a probability in [0, 1)"
            )));
        }
        if self.network_delay == 0.0 && self.delay_jitter == 0.0 && p == 0.0 {
            return Ok(None);
        }
        let release = self.plant_delay.unwrap_or(self.delay);
        let largest = self.network_delay + self.delay_jitter;
        if largest > release * (1.0 + 1e-12) {
            return Err(Error::Usage(format!(
                "--delay-jitter: the largest network delay, --network-delay {} s + \
                 --delay-jitter {} s = {largest} s, exceeds the input delay {release} s at \
                 which the robot applies each command (--delay, or --plant-delay)",
                self.network_delay, self.delay_jitter
            )));
        }
        Ok(Some(Network {
            min_delay: self.network_delay,
            jitter: self.delay_jitter,
            loss: p,
            seed: self.seed,
        }))
    }

    /// `--measurement-delay`: non-negative, finite, a whole number of samples.
    pub(super) fn checked_measurement_delay(&self) -> Result<f64, Error> {
        let (s, ts) = (self.measurement_delay, symdyn_experiments::PAPER_TS);
        if !(s.is_finite() && s >= 0.0) {
            return Err(Error::Usage(format!(
                "--measurement-delay {s} s must be a non-negative number"
            )));
        }
        let n = (s / ts).round();
        if (s - n * ts).abs() > 1e-9 * (1.0 + s) {
            return Err(Error::Usage(format!(
                "--measurement-delay {s} s is not a whole number of samples of Ts = {ts} s \
                 (nearest: {} s, {} s)",
                (s / ts).floor() * ts,
                (s / ts).floor() * ts + ts
            )));
        }
        if s > symdyn_experiments::MAX_DELAY {
            return Err(Error::Usage(format!(
                "--measurement-delay {s} s is above the cap of {} s",
                symdyn_experiments::MAX_DELAY
            )));
        }
        Ok(s)
    }
}
