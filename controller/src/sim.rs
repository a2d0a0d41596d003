//! Closed-loop simulation: the sampled [`Controller`] at Ts driving a plant integrated by RK4 at
//! `Ts / plant_substeps` (≥ 1 kHz by default) through a zero-order hold and an input delay.

use symdyn_runtime::Robot;

use crate::actuator::{Actuator, ActuatorSetup, HoldLoop};
use crate::delay::SampledDelay;
use crate::disturbance::TorqueOffset;
use crate::effects::Friction;
use crate::effects::PlantEffects;
use crate::linalg::max_abs;
use crate::network::{Network, applied_indices};
use crate::plant::{Adjusted, Firmware, GravityCompensated, Scaled};
use crate::rate_limit::RateLimit;
use crate::rng::Rng;
use crate::sample::Sample;
use crate::servo::Command;
use crate::summary::{RunInfo, Summary};
use crate::{ControlError, Controller, ControllerConfig, InitialInput, Trajectory};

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
    /// [`InitialInput::Zero`] both plant and model get ideal gravity compensation (Baxter's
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
    /// Time window `[t0, t1]` of [`Summary::max_err_window`] (s); `None`: the last second of the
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

/// A simulation's time series and summary.
#[derive(Debug, Clone)]
pub struct SimResult<const N: usize> {
    /// One sample per control period.
    pub samples: Vec<Sample<N>>,
    /// Figures of merit.
    pub summary: Summary,
}

/// The checked plant settings of a run: plant step, plant delay, error window, measurement
/// delay (samples), rate limit.
struct PlantSetup {
    h: f64,
    plant_delay: f64,
    delay_steps: usize,
    window: [f64; 2],
    measurement_steps: usize,
    rate: Option<RateLimit>,
}

fn check<const N: usize>(config: &SimConfig<N>) -> Result<PlantSetup, ControlError> {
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
fn measurement_samples<const N: usize>(config: &SimConfig<N>) -> Result<usize, ControlError> {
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

fn summarize<const N: usize>(
    config: &SimConfig<N>,
    limits: &[symdyn_runtime::JointLimits; N],
    setup: &PlantSetup,
    samples: &[Sample<N>],
    aborted: bool,
) -> Summary {
    let info = RunInfo {
        controller: &config.controller,
        limits,
        plant_delay: setup.plant_delay,
        mass_scale: config.mass_scale,
        divergence_threshold: config.divergence_threshold,
        aborted,
        window: setup.window,
        open_loop: config.open_loop,
    };
    Summary::from_samples(samples, &info)
}

/// The joint state the controller sees: the true one plus measurement noise, if any, through
/// the encoders.
fn measure<const N: usize>(
    rng: &mut Option<(Noise, Rng)>,
    effects: &PlantEffects,
    q: &[f64; N],
    qd: &[f64; N],
) -> ([f64; N], [f64; N]) {
    let (mut qm, mut qdm) = (*q, *qd);
    if let Some((n, r)) = rng.as_mut() {
        for i in 0..N {
            qm[i] += n.q_std * r.normal();
            qdm[i] += n.qd_std * r.normal();
        }
    }
    effects.encode(&mut qm);
    (qm, qdm)
}

/// The shortest sampling period a controller may have (s): 100 kHz, beyond any delayed loop
/// (tests use short periods to approach the continuous-time loop).
pub const MIN_SAMPLING_PERIOD: f64 = 1e-5;
/// The longest sampling period (s).
pub const MAX_SAMPLING_PERIOD: f64 = 1.0;
/// The most plant steps, and the most predictor steps (samples × delay in samples), of one
/// run: about two minutes of RK4 on a 7-joint arm, and a bound on its memory.
pub const MAX_STEPS: f64 = 1e8;

/// Simulates the delayed closed loop for `robot` (the controller's model; the plant is the same
/// robot with masses scaled by `mass_scale`) tracking `trajectory`. Stops early when max |e₁|
/// reaches the abort threshold or the state or a torque becomes non-finite.
pub fn simulate<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    config: &SimConfig<N>,
) -> Result<SimResult<N>, ControlError> {
    simulate_plant(robot, robot, trajectory, config)
}

/// [`simulate`] against a plant that is not the controller's model: `model` is what the
/// controller knows, `plant` what the joints obey (masses scaled by `mass_scale`, with the
/// config's plant effects). With [`InitialInput::Zero`] or [`InitialInput::Hold`] the plant's
/// firmware compensates gravity with the *nominal* model ([`Firmware`]), so a plant/model
/// difference leaves a real gravity residual; the firmware clamps the total joint torque
/// (gravity compensation included) when the controller saturates.
pub fn simulate_plant<const N: usize, R, P, T>(
    model: &R,
    plant: &P,
    trajectory: &T,
    config: &SimConfig<N>,
) -> Result<SimResult<N>, ControlError>
where
    R: Robot<N> + ?Sized,
    P: Robot<N> + ?Sized,
    T: Trajectory<N> + ?Sized,
{
    simulate_plants(model, plant, None::<(f64, &P)>, trajectory, config)
}

/// [`simulate_plant`] with the plant changing at a time: from `after = Some((t, plant2))` on,
/// the joints obey `plant2` (a payload picked up at t: the state is continuous, the dynamics
/// change). The controller is not told.
pub fn simulate_plants<const N: usize, R, P, Q, T>(
    model: &R,
    plant: &P,
    after: Option<(f64, &Q)>,
    trajectory: &T,
    config: &SimConfig<N>,
) -> Result<SimResult<N>, ControlError>
where
    R: Robot<N> + ?Sized,
    P: Robot<N> + ?Sized,
    Q: Robot<N> + ?Sized,
    T: Trajectory<N> + ?Sized,
{
    let robot = model;
    let cc = &config.controller;
    let setup = check(config)?;
    if let Some((t, _)) = after
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(ControlError::InvalidConfig(format!(
            "the plant change time {t} s must be finite and non-negative"
        )));
    }
    let (h, dp, m) = (setup.h, setup.delay_steps, setup.measurement_steps);
    let compensate = cc.initial_input.plant_compensates_gravity();
    // With series elastic actuators the joint friction is the gearboxes', on the motor side.
    let sea = config.effects.sea.is_some();
    let friction = Friction(config.effects.friction.filter(|_| !sea));
    let scaled = Scaled::new(plant, config.mass_scale);
    let plant = Adjusted::with(&scaled, friction);
    let scaled_after = after.map(|(t, p)| (t, Scaled::new(p, config.mass_scale)));
    let plant_after = scaled_after
        .as_ref()
        .map(|(t, p)| (*t, Adjusted::with(p, friction)));
    let limits = robot.limits();
    let firmware = Firmware {
        nominal: robot,
        compensate,
        effort: std::array::from_fn(|i| {
            if cc.saturate {
                limits[i].effort
            } else {
                f64::INFINITY
            }
        }),
        external: [0.0; N],
    };
    let model = GravityCompensated::new(robot, compensate);
    let q0 = config.q0.unwrap_or_else(|| trajectory.sample(0.0).q);
    if let Some(l) = cc.robot_side_loop {
        // The firmware runs the loop at the plant's step.
        l.check_rate(h, robot, &q0)?;
    }
    let hold = || {
        (cc.initial_input == InitialInput::Hold && cc.robot_side_loop.is_none())
            .then(|| HoldLoop::new(robot, &q0))
    };
    let mut ctrl = Controller::new(&model, trajectory, *cc, &q0)?;
    // The firmware's loop gains are a setting of the robot that the controller knows.
    let servo = ctrl.joint_servo().copied();
    let mut rng = config.noise.map(|n| (n, Rng::new(n.seed)));

    let ts = cc.ts();
    let steps = (config.duration / ts + 1e-9).floor() as usize;
    let mut commands: Vec<Command<N>> = Vec::with_capacity(steps + 1);
    let mut samples = Vec::with_capacity(steps + 1);
    let (mut q, mut qd) = (q0, config.qd0);
    let act_setup = |lag: Option<f64>| ActuatorSetup {
        sub: config.plant_substeps,
        delay_steps: dp,
        ts,
        h,
        lag: lag.map_or(1.0, |tau| -(-h / tau).exp_m1()),
        hold_steps: dp + m * config.plant_substeps,
    };
    let mut act = Actuator::new(
        act_setup(config.torque_lag),
        ctrl.initial_command(),
        hold(),
        servo,
        q0,
    );
    act.rate = setup.rate;
    act.add_effects(&config.effects, &plant, &firmware, (&q0, &config.qd0))?;
    act.network = config
        .network
        .map(|n| applied_indices(&n.deliveries(steps + 1, dp as f64 * h)));
    // The measurements on their way to the controller: (q, q̇, reported effort) per sample.
    let mut in_flight: Vec<([f64; N], [f64; N], [f64; N])> =
        Vec::with_capacity(if m > 0 { steps + 1 } else { 0 });
    // The open-loop ablation's nominal simulation: the model, its firmware, the same commands.
    let mut twin = config.open_loop.then(|| {
        let a = Actuator::new(act_setup(None), ctrl.initial_command(), hold(), servo, q0);
        (q0, config.qd0, a)
    });
    let no_effects = PlantEffects::default();
    let mut aborted = false;
    for k in 0..=steps {
        let t = k as f64 * ts;
        let (qm, qdm) = measure(&mut rng, &config.effects, &q, &qd);
        let cmd = match &twin {
            None if m > 0 => {
                // The controller reads the measurement taken S ago, at its time stamp.
                in_flight.push((qm, qdm, act.effort));
                match k.checked_sub(m) {
                    Some(i) => {
                        let (q_s, qd_s, effort) = &in_flight[i];
                        ctrl.command_with_effort(i as f64 * ts, q_s, qd_s, Some(effort))
                    }
                    None => ctrl.initial_command(),
                }
            }
            None => ctrl.command_with_effort(t, &qm, &qdm, Some(&act.effort)),
            Some((tq, tqd, _)) => {
                ctrl.command_anchored(t, (tq, tqd), (&qm, &qdm), Some(&act.effort))
            }
        };
        let tau_cmd = cmd.tau;
        commands.push(cmd);
        let tau = if config.torque_lag.is_some() {
            act.acting
        } else {
            act.reported_limited(&model, &commands, k * act.substeps(), &q, &qd)
        };
        // With SEA the springs' torque acts on the links.
        let acting = act
            .spring_torque(&q)
            .unwrap_or_else(|| firmware.total(&q, &tau));
        let sample = Sample::at(
            t,
            (q, qd),
            &trajectory.sample(t),
            (tau_cmd, acting),
            ctrl.prediction().0,
            act.effort,
        );
        let e1 = sample.e1;
        samples.push(sample);
        // NaN-aware: a non-finite state or torque stops the run here, like a large error.
        if !sample.is_finite() || max_abs(&e1) > config.abort_threshold {
            aborted = true;
            break;
        }
        if k == steps {
            break;
        }
        let effects = &config.effects;
        match &plant_after {
            Some((at, p)) if t >= *at - 1e-9 => {
                act.period(p, &model, &firmware, effects, &commands, k, &mut q, &mut qd)
            }
            _ => act.period(
                &plant, &model, &firmware, effects, &commands, k, &mut q, &mut qd,
            ),
        }
        if let Some((tq, tqd, ta)) = twin.as_mut() {
            let offset = Adjusted::with(robot, TorqueOffset(ctrl.disturbance_estimate()));
            ta.period(
                &offset,
                &model,
                &firmware,
                &no_effects,
                &commands,
                k,
                tq,
                tqd,
            );
        }
    }
    let summary = summarize(config, robot.limits(), &setup, &samples, aborted);
    Ok(SimResult { samples, summary })
}
