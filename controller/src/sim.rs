//! Closed-loop simulation: the sampled [`Controller`] at Ts driving a plant integrated by RK4 at
//! `Ts / plant_substeps` (≥ 1 kHz by default) through a zero-order hold and an input delay.

use symdyn_runtime::Robot;

use crate::actuator::{Actuator, ActuatorSetup, HoldLoop};
use crate::disturbance::TorqueOffset;
use crate::effects::Friction;
use crate::effects::PlantEffects;
use crate::linalg::max_abs;
use crate::network::applied_indices;
use crate::plant::{Adjusted, Firmware, GravityCompensated, Scaled};
use crate::rng::Rng;
use crate::sample::Sample;
use crate::servo::Command;
use crate::sim_config::{Noise, PlantSetup, SimConfig, check};
use crate::summary::{RunInfo, Summary};
use crate::{ControlError, Controller, InitialInput, Trajectory};

/// A simulation's time series and summary.
#[derive(Debug, Clone)]
pub struct SimResult<const N: usize> {
    /// One sample per control period.
    pub samples: Vec<Sample<N>>,
    /// Figures of merit.
    pub summary: Summary,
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
    let mut summary = summarize(config, robot.limits(), &setup, &samples, aborted);
    summary.incremental = ctrl.incremental_stats();
    Ok(SimResult { samples, summary })
}
