//! Closed-loop simulation: the sampled [`Controller`] at Ts driving a plant integrated by RK4 at
//! `Ts / plant_substeps` (≥ 1 kHz by default) through a zero-order hold and an input delay.

use symdyn_runtime::Robot;

use crate::delay::delay_samples;
use crate::linalg::max_abs;
use crate::plant::{GravityCompensated, Scaled, rk4_step};
use crate::rng::Rng;
use crate::summary::Summary;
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
    pub abort_threshold: f64,
}

impl<const N: usize> SimConfig<N> {
    /// 1 kHz plant, no mismatch, no noise, start on the trajectory at rest, divergence at 1 rad,
    /// abort at π rad.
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
        }
    }
}

/// One recorded control sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// True joint angles (rad).
    pub q: [f64; N],
    /// True joint velocities (rad/s).
    pub qd: [f64; N],
    /// Desired angles (rad).
    pub q_des: [f64; N],
    /// Desired velocities (rad/s).
    pub qd_des: [f64; N],
    /// Tracking error e₁ = q_des − q (rad).
    pub e1: [f64; N],
    /// Torque the controller sends at t (acts at t + D).
    pub tau_cmd: [f64; N],
    /// Torque acting on the joints at t (the delayed command; the initial input before D).
    pub tau: [f64; N],
    /// The controller's predicted joint angles for t + D.
    pub q_pred: [f64; N],
}

/// A simulation's time series and summary.
#[derive(Debug, Clone)]
pub struct SimResult<const N: usize> {
    /// One sample per control period.
    pub samples: Vec<Sample<N>>,
    /// Figures of merit.
    pub summary: Summary,
}

/// Simulates the delayed closed loop for `robot` (the controller's model; the plant is the same
/// robot with masses scaled by `mass_scale`) tracking `trajectory`.
pub fn simulate<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    config: &SimConfig<N>,
) -> Result<SimResult<N>, ControlError> {
    let cc = &config.controller;
    if !(config.duration.is_finite() && config.duration >= 0.0) {
        return Err(ControlError::InvalidConfig(format!(
            "duration {} s must be finite and non-negative",
            config.duration
        )));
    }
    if config.plant_substeps == 0 {
        return Err(ControlError::InvalidConfig(
            "plant_substeps must be at least 1".into(),
        ));
    }
    if !(config.mass_scale.is_finite() && config.mass_scale > 0.0) {
        return Err(ControlError::InvalidConfig(format!(
            "mass scale {} must be positive and finite",
            config.mass_scale
        )));
    }
    let h = cc.ts / config.plant_substeps as f64;
    if !(h.is_finite() && h > 0.0 && h <= 1e-3 * (1.0 + 1e-9)) {
        return Err(ControlError::InvalidConfig(format!(
            "plant step Ts / plant_substeps = {h} s: the plant must be integrated at 1 kHz or faster"
        )));
    }
    let plant_delay = config.plant_delay.unwrap_or(cc.delay);
    let dp = delay_samples(plant_delay, h).map_err(|e| match e {
        ControlError::DelayNotMultiple { below, above, .. } => ControlError::InvalidConfig(format!(
            "plant delay {plant_delay} s is not a whole number of plant steps of {h} s (nearest: {below} s, {above} s)"
        )),
        other => other,
    })?;
    let compensate = cc.initial_input == InitialInput::Zero;
    let scaled = Scaled::new(robot, config.mass_scale);
    let plant = GravityCompensated::new(&scaled, compensate);
    let model = GravityCompensated::new(robot, compensate);
    let q0 = config.q0.unwrap_or_else(|| trajectory.sample(0.0).q);
    let mut ctrl = Controller::new(&model, trajectory, *cc, &q0)?;
    let initial = ctrl.initial_torque();
    let mut rng = config.noise.map(|n| (n, Rng::new(n.seed)));

    let steps = (config.duration / cc.ts + 1e-9).floor() as usize;
    let mut commands: Vec<[f64; N]> = Vec::with_capacity(steps + 1);
    let mut samples = Vec::with_capacity(steps + 1);
    let (mut q, mut qd) = (q0, config.qd0);
    let sub = config.plant_substeps;
    let mut aborted = false;
    for k in 0..=steps {
        let t = k as f64 * cc.ts;
        let (mut qm, mut qdm) = (q, qd);
        if let Some((n, r)) = rng.as_mut() {
            for i in 0..N {
                qm[i] += n.q_std * r.normal();
                qdm[i] += n.qd_std * r.normal();
            }
        }
        let tau_cmd = ctrl.step(t, &qm, &qdm);
        commands.push(tau_cmd);
        let input = |j: usize| -> [f64; N] {
            if j >= dp {
                commands[(j - dp) / sub]
            } else {
                initial
            }
        };
        let des = trajectory.sample(t);
        let mut e1 = [0.0; N];
        for i in 0..N {
            e1[i] = des.q[i] - q[i];
        }
        samples.push(Sample {
            t,
            q,
            qd,
            q_des: des.q,
            qd_des: des.qd,
            e1,
            tau_cmd,
            tau: input(k * sub),
            q_pred: ctrl.prediction().0,
        });
        let err = max_abs(&e1);
        if !err.is_finite() || err > config.abort_threshold {
            aborted = true;
            break;
        }
        if k == steps {
            break;
        }
        for s in 0..sub {
            let u = input(k * sub + s);
            rk4_step(&plant, &mut q, &mut qd, &u, h);
        }
    }
    let summary = Summary::from_samples(
        &samples,
        cc,
        robot.limits(),
        plant_delay,
        config.mass_scale,
        config.divergence_threshold,
        aborted,
    );
    Ok(SimResult { samples, summary })
}
