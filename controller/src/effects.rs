//! What real arms have and the controller's model does not: joint friction, a step external
//! torque (a push), encoder quantization, series elastic actuators ([`crate::sea`]: a spring
//! between gearbox and link with a torque loop closed on its deflection, as on Baxter), torque
//! sensors that quantize and add noise to the reported effort (and, in the simulator, a payload
//! picked up mid-task: [`crate::sim::simulate_plants`]). Each is a property of the simulated
//! plant only; the controller never sees it unless a robustification estimates it.
//!
//! The values below called *typical* are orders of magnitude for geared arm joints, not
//! measurements of a particular robot; where a published figure exists it is cited.
//!
//! The command-rate limit is the actuator's ([`crate::rate_limit`]).

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::ControlError;
use crate::plant::{Adjusted, Adjustment};
use crate::rng::Rng;
use crate::sea::SeriesElastic;

/// ε of the smooth Coulomb friction `coulomb · tanh(q̇ / ε)` (rad/s): the value of the robot
/// files' default (`symdyn_model::DEFAULT_FRICTION_SMOOTHING`), so that `--plant-friction` and a
/// robot file's `drives` table give the same plant.
pub const FRICTION_SMOOTHING: f64 = 0.01;
/// The largest friction coefficient accepted (N·m·s/rad or N·m): beyond any arm joint.
pub const MAX_FRICTION: f64 = 100.0;
/// The coarsest encoder resolution accepted (rad).
pub const MAX_ENCODER_RESOLUTION: f64 = 0.1;
/// The coarsest torque-sensor resolution accepted (N·m).
pub const MAX_TORQUE_SENSOR_RESOLUTION: f64 = 10.0;
/// The largest torque-sensor noise accepted (N·m, standard deviation).
pub const MAX_TORQUE_SENSOR_NOISE: f64 = 100.0;
/// XORed into the run's seed for the torque sensors' noise, so that their stream is not the
/// measurement noise's (which uses the seed itself) nor the network's.
pub const TORQUE_SENSOR_SEED_SALT: u64 = 0x0074_6F72_7175_6573;

/// Viscous and Coulomb friction on every joint of the plant:
/// `τ_f = viscous · q̇ + coulomb · tanh(q̇ / ε)` opposing the motion
/// (ε = [`FRICTION_SMOOTHING`]).
///
/// Typical values: viscous 0.1–1 N·m·s/rad and Coulomb 0.1–1 N·m at the joint for geared
/// arm joints of Baxter's size (an order of magnitude, not a measurement of Baxter; published
/// identifications of geared manipulators, e.g. Gaz et al., "Dynamic identification of the
/// Franka Emika Panda robot with retrieval of feasible parameters", IEEE RA-L 2019, fit
/// friction terms of this kind per joint). The
/// issue's case is 0.1 + 0.1. With a robot file as the plant (`--plant-model`), its `drives`
/// table gives per-joint terms instead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointFriction {
    /// Viscous coefficient (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb friction (N·m).
    pub coulomb: f64,
}

impl JointFriction {
    /// Errors unless both terms are finite, non-negative and at most [`MAX_FRICTION`].
    pub fn validate(&self) -> Result<(), ControlError> {
        for (what, v) in [("viscous", self.viscous), ("Coulomb", self.coulomb)] {
            if !(v.is_finite() && (0.0..=MAX_FRICTION).contains(&v)) {
                return Err(ControlError::InvalidConfig(format!(
                    "plant {what} friction {v} must be between 0 and {MAX_FRICTION}"
                )));
            }
        }
        Ok(())
    }

    /// The friction torque at joint velocities `qd`.
    pub fn torque<const N: usize>(&self, qd: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| {
            self.viscous * qd[i] + self.coulomb * (qd[i] / FRICTION_SMOOTHING).tanh()
        })
    }
}

/// The plant's friction as an [`Adjustment`] (none: no change). Only the forward dynamics
/// change: friction is not part of M, C or G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction(pub Option<JointFriction>);

impl<const N: usize> Adjustment<N> for Friction {
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        match &self.0 {
            None => r.forward_dynamics(q, qd, tau),
            Some(f) => {
                let tf = f.torque(qd);
                let t: [f64; N] = std::array::from_fn(|i| tau[i] - tf[i]);
                r.forward_dynamics(q, qd, &t)
            }
        }
    }
}

/// A plant with [`Friction`].
pub type WithFriction<'a, R> = Adjusted<'a, R, Friction>;

/// A step external torque on one joint: `torque` N·m on joint `joint` (0-based) over
/// `[t0, t1)` s, added after the firmware's clamp (it is the world pushing, not the motor).
/// A scenario open loop cannot handle: nothing in the model predicts it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Push {
    /// The joint pushed (0-based).
    pub joint: usize,
    /// The torque (N·m).
    pub torque: f64,
    /// Start (s).
    pub t0: f64,
    /// End (s).
    pub t1: f64,
}

impl Push {
    /// Errors unless the joint exists on an `n`-joint arm, the torque is finite (|τ| ≤ 1000
    /// N·m) and `0 ≤ t0 < t1` are finite.
    pub fn validate(&self, n: usize) -> Result<(), ControlError> {
        let bad = |m: String| Err(ControlError::InvalidConfig(m));
        if self.joint >= n {
            return bad(format!(
                "push on joint {} of a {n}-joint arm (joints are 0…{})",
                self.joint,
                n.saturating_sub(1)
            ));
        }
        if !(self.torque.is_finite() && self.torque.abs() <= 1000.0) {
            return bad(format!(
                "push torque {} N·m must be finite, at most 1000 in magnitude",
                self.torque
            ));
        }
        if !(self.t0.is_finite() && self.t1.is_finite() && 0.0 <= self.t0 && self.t0 < self.t1) {
            return bad(format!(
                "push interval [{}, {}) s must be finite with 0 ≤ t0 < t1",
                self.t0, self.t1
            ));
        }
        Ok(())
    }

    /// The external torque at time `t`.
    pub fn at<const N: usize>(&self, t: f64) -> [f64; N] {
        let mut d = [0.0; N];
        if t >= self.t0 - 1e-12 && t < self.t1 - 1e-12 {
            d[self.joint] = self.torque;
        }
        d
    }
}

/// The joint torque sensors behind the effort the robot reports (the effort the disturbance
/// estimate and the observers read): each reading is the torque plus Gaussian noise of standard
/// deviation `noise`, rounded to a multiple of `resolution` (an ADC reads the noisy signal), then
/// the firmware subtracts its gravity compensation (exact) to report the torque beyond it. The
/// torque the joints get is untouched.
///
/// Typical values: Baxter's torque sensing is its SEA deflection read by the joint encoders
/// ([`crate::sea`]), so its resolution is the stiffness times the deflection's resolution, ≈ 843
/// N·m/rad × 3.8e-4 rad ≈ 0.3 N·m on the shoulder (an estimate from the assumed figures, not a
/// datasheet value); strain-gauge joint torque sensors of lightweight arms resolve hundredths of
/// a N·m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TorqueSensor {
    /// The reading's resolution (N·m), if it is quantized.
    pub resolution: Option<f64>,
    /// The standard deviation of the reading's noise (N·m; 0: none).
    pub noise: f64,
    /// The run's seed (the noise is seeded with `seed ^` [`TORQUE_SENSOR_SEED_SALT`]).
    pub seed: u64,
}

impl TorqueSensor {
    /// Errors unless the resolution is in `(0,` [`MAX_TORQUE_SENSOR_RESOLUTION`]`]` and the noise
    /// in `[0,` [`MAX_TORQUE_SENSOR_NOISE`]`]`.
    pub fn validate(&self) -> Result<(), ControlError> {
        if let Some(r) = self.resolution
            && !(r.is_finite() && r > 0.0 && r <= MAX_TORQUE_SENSOR_RESOLUTION)
        {
            return Err(ControlError::InvalidConfig(format!(
                "torque-sensor resolution {r} N·m must be positive, at most \
                 {MAX_TORQUE_SENSOR_RESOLUTION}"
            )));
        }
        let n = self.noise;
        if !(n.is_finite() && (0.0..=MAX_TORQUE_SENSOR_NOISE).contains(&n)) {
            return Err(ControlError::InvalidConfig(format!(
                "torque-sensor noise {n} N·m must be between 0 and {MAX_TORQUE_SENSOR_NOISE}"
            )));
        }
        Ok(())
    }

    /// `tau` rounded to the resolution (unchanged without one).
    pub fn quantize(&self, tau: f64) -> f64 {
        self.resolution.map_or(tau, |r| (tau / r).round() * r)
    }

    /// The sensor's generator.
    pub(crate) fn rng(&self) -> Rng {
        Rng::new(self.seed ^ TORQUE_SENSOR_SEED_SALT)
    }

    /// One reading of the joint torques `tau` (in place).
    pub(crate) fn read<const N: usize>(&self, rng: &mut Rng, tau: &mut [f64; N]) {
        for t in tau.iter_mut() {
            let noisy = if self.noise > 0.0 {
                *t + self.noise * rng.normal()
            } else {
                *t
            };
            *t = self.quantize(noisy);
        }
    }
}

/// The plant effects of a run ([`crate::SimConfig::effects`]); the default is none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PlantEffects {
    /// Joint friction on every joint, if any.
    pub friction: Option<JointFriction>,
    /// A step external torque, if any.
    pub push: Option<Push>,
    /// Encoder resolution (rad): the measured angles are rounded to multiples of it (the
    /// velocities are the robot's own estimate, unquantized). Typical value: a 14-bit absolute
    /// joint encoder (the resolution usually quoted for Baxter's joint sensors; typical value,
    /// not checked against a datasheet here) gives 2π / 2¹⁴ ≈ 3.8e-4 rad.
    pub encoder_resolution: Option<f64>,
    /// Series elastic actuators, if any ([`crate::sea`]); with them the joint friction above is
    /// the gearboxes', inside the torque loop.
    pub sea: Option<SeriesElastic>,
    /// The torque sensors of the reported effort, if they are not ideal.
    pub torque_sensor: Option<TorqueSensor>,
}

impl PlantEffects {
    /// Errors on an invalid effect for an `n`-joint arm.
    pub fn validate(&self, n: usize) -> Result<(), ControlError> {
        if let Some(f) = &self.friction {
            f.validate()?;
        }
        if let Some(p) = &self.push {
            p.validate(n)?;
        }
        if let Some(r) = self.encoder_resolution
            && !(r.is_finite() && r > 0.0 && r <= MAX_ENCODER_RESOLUTION)
        {
            return Err(ControlError::InvalidConfig(format!(
                "encoder resolution {r} rad must be positive, at most {MAX_ENCODER_RESOLUTION}"
            )));
        }
        if let Some(s) = &self.sea {
            s.validate(n)?;
        }
        if let Some(t) = &self.torque_sensor {
            t.validate()?;
        }
        Ok(())
    }

    /// The measured angles `q` through the encoders.
    pub fn encode<const N: usize>(&self, q: &mut [f64; N]) {
        if let Some(r) = self.encoder_resolution {
            for x in q.iter_mut() {
                *x = (*x / r).round() * r;
            }
        }
    }

    /// The external torque at time `t`.
    pub fn external<const N: usize>(&self, t: f64) -> [f64; N] {
        self.push.map_or([0.0; N], |p| p.at(t))
    }
}
