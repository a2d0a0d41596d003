//! The checks of the settings that need more than a range: integral action (torque mode only,
//! its gain from the delay margin), the link (network delay and jitter within the input delay,
//! a loss probability), a measurement delay of whole samples, the series elastic actuators and
//! the torque sensors.

use symdyn_controller::integral::IntegralAction;
use symdyn_controller::sea::{SeaJoint, SeriesElastic};
use symdyn_controller::{
    Gains, MAX_TORQUE_SENSOR_NOISE, MAX_TORQUE_SENSOR_RESOLUTION, Network, TorqueSensor,
};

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

/// Parses `--plant-sea`: `baxter` (Baxter's actuators, [`symdyn_controller::sea::BAXTER_SEA`],
/// a 7-joint arm only) or `K,B,KTAU` (stiffness N·m/rad, reflected motor inertia kg·m², torque-loop
/// gain) for every joint, checked.
pub fn parse_plant_sea(s: &str) -> Result<SeriesElastic, String> {
    if s.trim() == "baxter" {
        return Ok(SeriesElastic::Baxter);
    }
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("`{s}`: `baxter` or K,B,KTAU (three numbers)"))?;
    let [stiffness, motor_inertia, torque_gain] = v[..] else {
        return Err(format!(
            "`{s}`: `baxter` or K,B,KTAU (three numbers), got {} value(s)",
            v.len()
        ));
    };
    let joint = SeaJoint {
        stiffness,
        motor_inertia,
        torque_gain,
    };
    joint.validate().map_err(|e| e.to_string())?;
    Ok(SeriesElastic::Uniform(joint))
}

impl SimulateSettings {
    /// The series elastic actuators of `--plant-sea` on an `n`-joint arm, checked.
    pub(super) fn checked_sea(&self, n: usize) -> Result<Option<SeriesElastic>, Error> {
        if let Some(s) = &self.plant_sea {
            s.validate(n)
                .map_err(|e| Error::Usage(format!("--plant-sea: {e}")))?;
        }
        Ok(self.plant_sea)
    }

    /// The torque sensors of `--torque-sensor-resolution` and `--torque-sensor-noise` (seeded by
    /// `--seed`); `None` when both are ideal.
    pub(super) fn torque_sensor(&self) -> Result<Option<TorqueSensor>, Error> {
        let (r, n) = (self.torque_sensor_resolution, self.torque_sensor_noise);
        if let Some(r) = r
            && !(r.is_finite() && r > 0.0 && r <= MAX_TORQUE_SENSOR_RESOLUTION)
        {
            return Err(Error::Usage(format!(
                "--torque-sensor-resolution {r} N·m must be positive, at most \
                 {MAX_TORQUE_SENSOR_RESOLUTION}"
            )));
        }
        if !(n.is_finite() && (0.0..=MAX_TORQUE_SENSOR_NOISE).contains(&n)) {
            return Err(Error::Usage(format!(
                "--torque-sensor-noise {n} N·m must be between 0 and {MAX_TORQUE_SENSOR_NOISE}"
            )));
        }
        Ok((r.is_some() || n > 0.0).then_some(TorqueSensor {
            resolution: r,
            noise: n,
            seed: self.seed,
        }))
    }
}
