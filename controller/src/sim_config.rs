//! The settings of a closed-loop simulation ([`crate::simulate`]) and their checks: the
//! plant step, delays, error window, rate limit and the bounds on a run's cost.

use crate::delay::SampledDelay;
use crate::effects::PlantEffects;
use crate::network::Network;
use crate::rate_limit::RateLimit;
use crate::{ControlError, ControllerConfig};

/// Gaussian measurement noise added to the joint state the controller sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Standard deviation on q (rad).
    pub q_std: f64,
    /// Standard deviation on q̇ (rad/s).
    pub qd_std: f64,
    /// PRNG seed.
    pub seed: u64,
}

/// Settings of one closed-loop simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig<const N: usize> {
    /// The controller (its `delay` is the D it compensates). With
    /// [`InitialInput::Zero`](crate::InitialInput::Zero) both plant and model get ideal gravity compensation (Baxter's
    /// torque mode), so zero torque holds the arm still.
    pub controller: ControllerConfig<N>,
    /// The plant's actual input delay, if different from the controller's (delay mismatch);
    /// must be a whole number of plant steps.
    pub plant_delay: Option<f64>,
    /// Plant RK4 steps per control period (10 → 1 kHz at Ts = 0.01 s); the plant step
    /// `Ts / plant_substeps` must be at most 1 ms.
    pub plant_substeps: usize,
    /// Simulated time (s).
    pub duration: f64,
    /// The plant's masses and inertias are the model's times this factor (model mismatch).
    pub mass_scale: f64,
    /// Measurement noise, if any.
    pub noise: Option<Noise>,
    /// Initial joint angles (default: the desired pose at t = 0).
    pub q0: Option<[f64; N]>,
    /// Initial joint velocities.
    pub qd0: [f64; N],
    /// `max |e₁|` above which the run counts as diverged (rad).
    pub divergence_threshold: f64,
    /// `max |e₁|` at which the simulation stops early (rad; the real robot would be e-stopped).
    /// A non-finite state or torque always stops it.
    pub abort_threshold: f64,
    /// Time window `[t0, t1]` of [`Summary::max_err_window`](crate::Summary::max_err_window) (s); `None`: the last second of the
    /// run, `[duration − 1, duration]` (from 0 for shorter runs).
    pub window: Option<[f64; 2]>,
    /// Time constant of a first-order lag between the delayed torque and the joints (s), the
    /// robot's torque loop; `None` for an ideal torque source.
    pub torque_lag: Option<f64>,
    /// The open-loop ablation: the controller is fed, instead of the measured state, the state
    /// of a nominal simulation run alongside (its model under the same commands, with the same
    /// firmware: gravity compensation, robot-side loop, hold; no noise, no lag, no plant
    /// effects), so the commands are computed from the model alone from t = 0. With a
    /// disturbance estimate the estimate still reads the measurement (and the nominal
    /// simulation carries it). On an exact plant it is the closed-loop run, sample for sample.
    pub open_loop: bool,
    /// What the plant has that the model does not: friction, a push, encoder quantization,
    /// series elastic actuators, torque-sensor quantization and noise.
    pub effects: PlantEffects,
    /// The network between controller and robot (jitter and losses, [`Network`](crate::Network));
    /// `None`: every command arrives. Its largest delay must not exceed the plant's delay.
    pub network: Option<Network>,
    /// The measurement delay S (s, a whole number of samples): the controller reads at t the
    /// state of `t − S` (and the effort reported with it), and is stepped at that time stamp,
    /// so its `delay` must be the total D + S it compensates; the plant's input delay is then
    /// `plant_delay`, by default `delay − S`. No command is computed before the first
    /// measurement arrives (t = S): the robot keeps its initial input until `D + S`.
    pub measurement_delay: f64,
    /// The robot's command-rate limit (N·m/s, [`RateLimit`](crate::RateLimit)), unknown to the
    /// controller; `None`: none.
    pub command_rate_limit: Option<f64>,
}

impl<const N: usize> SimConfig<N> {
    /// 1 kHz plant (at Ts = 0.01 s), no mismatch, no noise, start on the trajectory at rest,
    /// divergence at 1 rad, abort at π rad, error window the last second.
    pub fn new(controller: ControllerConfig<N>, duration: f64) -> Self {
        Self {
            controller,
            plant_delay: None,
            plant_substeps: 10,
            duration,
            mass_scale: 1.0,
            noise: None,
            q0: None,
            qd0: [0.0; N],
            divergence_threshold: 1.0,
            abort_threshold: std::f64::consts::PI,
            window: None,
            torque_lag: None,
            open_loop: false,
            effects: PlantEffects::default(),
            network: None,
            measurement_delay: 0.0,
            command_rate_limit: None,
        }
    }
}

/// The shortest sampling period a controller may have (s): 100 kHz, beyond any delayed loop
/// (tests use short periods to approach the continuous-time loop).
pub const MIN_SAMPLING_PERIOD: f64 = 1e-5;
/// The longest sampling period (s).
pub const MAX_SAMPLING_PERIOD: f64 = 1.0;
/// The most plant steps, and the most predictor steps (samples × delay in samples), of one
/// run: about two minutes of RK4 on a 7-joint arm, and a bound on its memory.
pub const MAX_STEPS: f64 = 1e8;

/// The checked plant settings of a run: plant step, plant delay, error window, measurement
/// delay (samples), rate limit.
pub(crate) struct PlantSetup {
    pub(crate) h: f64,
    pub(crate) plant_delay: f64,
    pub(crate) delay_steps: usize,
    pub(crate) window: [f64; 2],
    pub(crate) measurement_steps: usize,
    pub(crate) rate: Option<RateLimit>,
}

/// Checks `config` before any step, and derives the plant's settings from it.
pub(crate) fn check<const N: usize>(config: &SimConfig<N>) -> Result<PlantSetup, ControlError> {
    let cc = &config.controller;
    let bad = |m: String| Err(ControlError::InvalidConfig(m));
    if !(config.duration.is_finite() && config.duration >= 0.0) {
        return bad(format!(
            "duration {} s must be finite and non-negative",
            config.duration
        ));
    }
    if config.plant_substeps == 0 {
        return bad("plant_substeps must be at least 1".into());
    }
    // The run's cost is known before it starts: refuse runs that would take minutes or fill
    // memory (a sampling period of nanoseconds, or a long run with a long delay).
    let ts = cc.ts();
    if !(MIN_SAMPLING_PERIOD..=MAX_SAMPLING_PERIOD).contains(&ts) {
        return bad(format!(
            "sampling period {ts} s must lie in [{MIN_SAMPLING_PERIOD}, {MAX_SAMPLING_PERIOD}] s"
        ));
    }
    let samples = config.duration / ts;
    let plant_steps = samples * config.plant_substeps as f64;
    let prediction_steps = samples * cc.delay.samples().max(1) as f64;
    if plant_steps > MAX_STEPS || prediction_steps > MAX_STEPS {
        return bad(format!(
            "the run would take {plant_steps:.3e} plant steps and {prediction_steps:.3e} \
             prediction steps (duration / Ts × substeps, duration / Ts × D / Ts); at most \
             {MAX_STEPS:e} each: shorten the run or the delay, or sample less often"
        ));
    }
    if !(config.mass_scale.is_finite() && config.mass_scale > 0.0) {
        return bad(format!(
            "mass scale {} must be positive and finite",
            config.mass_scale
        ));
    }
    let h = cc.ts() / config.plant_substeps as f64;
    if !(h.is_finite() && h > 0.0 && h <= 1e-3 * (1.0 + 1e-9)) {
        return bad(format!(
            "plant step Ts / plant_substeps = {h} s: the plant must be integrated at 1 kHz or faster"
        ));
    }
    config.effects.validate(N)?;
    if let Some(tau) = config.torque_lag
        && !(tau.is_finite() && tau >= 0.0)
    {
        return bad(format!(
            "torque lag {tau} s must be finite and non-negative"
        ));
    }
    let measurement_steps = measurement_samples(config)?;
    let plant_delay = config
        .plant_delay
        .unwrap_or(cc.delay.seconds() - config.measurement_delay);
    let dp = SampledDelay::new(plant_delay, h).map_err(|e| match e {
        ControlError::DelayNotMultiple { below, above, .. } => ControlError::InvalidConfig(format!(
            "plant delay {plant_delay} s is not a whole number of plant steps of {h} s (nearest: {below} s, {above} s)"
        )),
        other => other,
    })?;
    let window = config
        .window
        .unwrap_or([(config.duration - 1.0).max(0.0), config.duration]);
    if !(window[0].is_finite() && window[1].is_finite() && window[0] <= window[1]) {
        return bad(format!(
            "error window [{}, {}] s must be finite and ordered",
            window[0], window[1]
        ));
    }
    if let Some(n) = &config.network {
        n.validate(dp.sampled_seconds())?;
    }
    let rate = config
        .command_rate_limit
        .map(|l| RateLimit::new(l, h))
        .transpose()?;
    Ok(PlantSetup {
        h,
        plant_delay,
        delay_steps: dp.samples(),
        window,
        measurement_steps,
        rate,
    })
}

/// The measurement delay in samples: a whole number of them, at most the delay the controller
/// compensates (which includes it), and not with the open-loop ablation (whose nominal
/// simulation is not delayed).
pub(crate) fn measurement_samples<const N: usize>(
    config: &SimConfig<N>,
) -> Result<usize, ControlError> {
    let (s, cc) = (config.measurement_delay, &config.controller);
    let m = SampledDelay::new(s, cc.ts()).map_err(|e| match e {
        ControlError::DelayNotMultiple { below, above, .. } => ControlError::InvalidConfig(format!(
            "measurement delay {s} s is not a whole number of samples of {} s (nearest: {below} s, {above} s)",
            cc.ts()
        )),
        ControlError::InvalidDelay(_) => ControlError::InvalidConfig(format!(
            "measurement delay {s} s must be finite and non-negative"
        )),
        other => other,
    })?;
    if m.samples() > cc.delay.samples() {
        return Err(ControlError::InvalidConfig(format!(
            "measurement delay {s} s exceeds the delay the controller compensates, {} s \
             (the input delay plus the measurement delay)",
            cc.delay.seconds()
        )));
    }
    if m.samples() > 0 && config.open_loop {
        return Err(ControlError::InvalidConfig(
            "the open-loop ablation does not take a measurement delay".into(),
        ));
    }
    Ok(m.samples())
}
