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
    check_change_time(after.map(|(t, _)| t))?;
    let (h, m) = (setup.h, setup.measurement_steps);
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
    let firmware = firmware(robot, compensate, cc.saturate);
    let model = GravityCompensated::new(robot, compensate);
    let q0 = config.q0.unwrap_or_else(|| trajectory.sample(0.0).q);
    if let Some(l) = cc.robot_side_loop {
        // The firmware runs the loop at the plant's step.
        l.check_rate(h, robot, &q0)?;
    }
    let mut ctrl = Controller::new(&model, trajectory, *cc, &q0)?;
    let ts = cc.ts();
    let steps = (config.duration / ts + 1e-9).floor() as usize;
    let loops = Loops::new(robot, config, &setup, &ctrl, q0);
    let mut act = loops.actuator(config.torque_lag, &ctrl);
    act.rate = setup.rate;
    act.add_effects(&config.effects, &plant, &firmware, (&q0, &config.qd0))?;
    act.network = config
        .network
        .map(|n| applied_indices(&n.deliveries(steps + 1, setup.delay_steps as f64 * h)));
    // The open-loop ablation's nominal simulation: the model, its firmware, the same commands.
    let twin = config
        .open_loop
        .then(|| (q0, config.qd0, loops.actuator(None, &ctrl)));
    let world = World {
        robot,
        plant: &plant,
        plant_after: plant_after.as_ref().map(|(t, p)| (*t, p)),
        model: &model,
        firmware: &firmware,
        trajectory,
        config,
    };
    let (samples, aborted) = world.run(&mut ctrl, act, twin, (steps, m), q0);
    let mut summary = summarize(config, robot.limits(), &setup, &samples, aborted);
    summary.incremental = ctrl.incremental_stats();
    Ok(SimResult { samples, summary })
}

/// A plant change time must be a time of the run.
fn check_change_time(at: Option<f64>) -> Result<(), ControlError> {
    match at {
        Some(t) if !(t.is_finite() && t >= 0.0) => Err(ControlError::InvalidConfig(format!(
            "the plant change time {t} s must be finite and non-negative"
        ))),
        _ => Ok(()),
    }
}

/// The robot's firmware: gravity compensation with the nominal `robot` (if `compensate`) and,
/// when the controller saturates, the joints' effort limits on the total torque.
fn firmware<const N: usize, R: Robot<N> + ?Sized>(
    robot: &R,
    compensate: bool,
    saturate: bool,
) -> Firmware<'_, R, N> {
    let limits = robot.limits();
    Firmware {
        nominal: robot,
        compensate,
        effort: std::array::from_fn(|i| {
            if saturate {
                limits[i].effort
            } else {
                f64::INFINITY
            }
        }),
        external: [0.0; N],
    }
}

/// What every actuator of a run shares: the plant's timing, the robot's own loops (its
/// position hold before the first command, its joint servo) and the initial pose.
struct Loops<const N: usize> {
    setup: ActuatorSetup,
    hold: Option<HoldLoop<N>>,
    servo: Option<crate::servo::Servo<N>>,
    q0: [f64; N],
}

impl<const N: usize> Loops<N> {
    fn new<R, M, T>(
        robot: &R,
        config: &SimConfig<N>,
        setup: &PlantSetup,
        ctrl: &Controller<'_, N, M, T>,
        q0: [f64; N],
    ) -> Self
    where
        R: Robot<N> + ?Sized,
        M: Robot<N> + ?Sized,
        T: Trajectory<N> + ?Sized,
    {
        let cc = &config.controller;
        let (dp, m) = (setup.delay_steps, setup.measurement_steps);
        let hold = (cc.initial_input == InitialInput::Hold && cc.robot_side_loop.is_none())
            .then(|| HoldLoop::new(robot, &q0));
        Loops {
            setup: ActuatorSetup {
                sub: config.plant_substeps,
                delay_steps: dp,
                ts: cc.ts(),
                h: setup.h,
                lag: 1.0,
                hold_steps: dp + m * config.plant_substeps,
            },
            hold,
            // The firmware's loop gains are a setting of the robot that the controller knows.
            servo: ctrl.joint_servo().copied(),
            q0,
        }
    }

    /// An actuator starting on the controller's initial command, with a first-order torque
    /// lag of time constant `lag` (s) if any.
    fn actuator<M, T>(&self, lag: Option<f64>, ctrl: &Controller<'_, N, M, T>) -> Actuator<N>
    where
        M: Robot<N> + ?Sized,
        T: Trajectory<N> + ?Sized,
    {
        let setup = ActuatorSetup {
            lag: lag.map_or(1.0, |tau| -(-self.setup.h / tau).exp_m1()),
            ..self.setup
        };
        let (hold, servo) = (self.hold, self.servo);
        Actuator::new(setup, ctrl.initial_command(), hold, servo, self.q0)
    }
}

/// The measurements on their way to the controller, `delay` control periods late: (q, q̇,
/// reported effort) per sample.
struct MeasurementLink<const N: usize> {
    delay: usize,
    in_flight: Vec<([f64; N], [f64; N], [f64; N])>,
}

impl<const N: usize> MeasurementLink<N> {
    fn new(delay: usize, steps: usize) -> Self {
        MeasurementLink {
            delay,
            in_flight: Vec::with_capacity(if delay > 0 { steps + 1 } else { 0 }),
        }
    }

    /// The controller's command of period `k` (of `ts` s) for the `measured` state and the
    /// reported `effort`: from the measurement taken `delay` periods ago, at its time stamp, or
    /// anchored on the open-loop twin's nominal state when there is one.
    fn command<M, T>(
        &mut self,
        ctrl: &mut Controller<'_, N, M, T>,
        (k, ts): (usize, f64),
        (qm, qdm): ([f64; N], [f64; N]),
        effort: &[f64; N],
        anchor: Option<(&[f64; N], &[f64; N])>,
    ) -> Command<N>
    where
        M: Robot<N> + ?Sized,
        T: Trajectory<N> + ?Sized,
    {
        let t = k as f64 * ts;
        match anchor {
            None if self.delay > 0 => {
                self.in_flight.push((qm, qdm, *effort));
                match k.checked_sub(self.delay) {
                    Some(i) => {
                        let (q_s, qd_s, effort) = &self.in_flight[i];
                        ctrl.command_with_effort(i as f64 * ts, q_s, qd_s, Some(effort))
                    }
                    None => ctrl.initial_command(),
                }
            }
            None => ctrl.command_with_effort(t, &qm, &qdm, Some(effort)),
            Some(anchor) => ctrl.command_anchored(t, anchor, (&qm, &qdm), Some(effort)),
        }
    }
}

/// What a run's loop drives and reads: the controller's `robot`, the `plant` (and the one it
/// changes to at a time), the controller's `model` (the robot with the firmware's gravity
/// compensation), the `firmware`, the reference and the settings.
struct World<'w, const N: usize, R: ?Sized, M: ?Sized, P, Q, T: ?Sized> {
    robot: &'w R,
    plant: &'w P,
    plant_after: Option<(f64, &'w Q)>,
    model: &'w M,
    firmware: &'w Firmware<'w, R, N>,
    trajectory: &'w T,
    config: &'w SimConfig<N>,
}

/// The open-loop ablation's twin: the nominal state and its actuator.
type Twin<const N: usize> = ([f64; N], [f64; N], Actuator<N>);

impl<const N: usize, R, M, P, Q, T> World<'_, N, R, M, P, Q, T>
where
    R: Robot<N> + ?Sized,
    M: Robot<N> + ?Sized,
    P: Robot<N>,
    Q: Robot<N>,
    T: Trajectory<N> + ?Sized,
{
    /// Runs control periods `0..=steps` from `q0` (and the configured `q̇₀`), the measurements
    /// `delay` periods late: the samples, and whether the run stopped early (a large error or
    /// a non-finite state or torque).
    fn run<C: Trajectory<N> + ?Sized>(
        &self,
        ctrl: &mut Controller<'_, N, M, C>,
        mut act: Actuator<N>,
        mut twin: Option<Twin<N>>,
        (steps, delay): (usize, usize),
        q0: [f64; N],
    ) -> (Vec<Sample<N>>, bool) {
        let config = self.config;
        let ts = config.controller.ts();
        let mut rng = config.noise.map(|n| (n, Rng::new(n.seed)));
        let mut commands: Vec<Command<N>> = Vec::with_capacity(steps + 1);
        let mut samples = Vec::with_capacity(steps + 1);
        let (mut q, mut qd) = (q0, config.qd0);
        let mut link = MeasurementLink::new(delay, steps);
        for k in 0..=steps {
            let t = k as f64 * ts;
            let measured = measure(&mut rng, &config.effects, &q, &qd);
            let anchor = twin.as_ref().map(|(tq, tqd, _)| (tq, tqd));
            let cmd = link.command(ctrl, (k, ts), measured, &act.effort, anchor);
            let tau_cmd = cmd.tau;
            commands.push(cmd);
            let sample = self.sample(
                &act,
                &commands,
                (k, t),
                (q, qd),
                tau_cmd,
                ctrl.prediction().0,
            );
            samples.push(sample);
            // NaN-aware: a non-finite state or torque stops the run here, like a large error.
            if !sample.is_finite() || max_abs(&sample.e1) > config.abort_threshold {
                return (samples, true);
            }
            if k == steps {
                break;
            }
            self.period(&mut act, &commands, (k, t), (&mut q, &mut qd));
            if let Some((tq, tqd, ta)) = twin.as_mut() {
                // The model with the controller's disturbance estimate, no plant effects.
                let offset = Adjusted::with(self.robot, TorqueOffset(ctrl.disturbance_estimate()));
                let none = PlantEffects::default();
                ta.period(
                    &offset,
                    self.model,
                    self.firmware,
                    &none,
                    &commands,
                    k,
                    tq,
                    tqd,
                );
            }
        }
        (samples, false)
    }

    /// The sample of period `k` at time `t`: the state, the reference, the commanded torque
    /// and the torque acting on the links (the springs' with SEA), the prediction and the
    /// reported effort.
    fn sample(
        &self,
        act: &Actuator<N>,
        commands: &[Command<N>],
        (k, t): (usize, f64),
        (q, qd): ([f64; N], [f64; N]),
        tau_cmd: [f64; N],
        prediction: [f64; N],
    ) -> Sample<N> {
        let tau = if self.config.torque_lag.is_some() {
            act.acting
        } else {
            act.reported_limited(self.model, commands, k * act.substeps(), &q, &qd)
        };
        let acting = act
            .spring_torque(&q)
            .unwrap_or_else(|| self.firmware.total(&q, &tau));
        let reference = self.trajectory.sample(t);
        Sample::at(
            t,
            (q, qd),
            &reference,
            (tau_cmd, acting),
            prediction,
            act.effort,
        )
    }

    /// Integrates period `k` (starting at `t`) on the plant in force then: the changed one from
    /// its time on.
    fn period(
        &self,
        act: &mut Actuator<N>,
        commands: &[Command<N>],
        (k, t): (usize, f64),
        (q, qd): (&mut [f64; N], &mut [f64; N]),
    ) {
        let (model, firmware, effects) = (self.model, self.firmware, &self.config.effects);
        match self.plant_after {
            Some((at, p)) if t >= at - 1e-9 => {
                act.period(p, model, firmware, effects, commands, k, q, qd)
            }
            _ => act.period(self.plant, model, firmware, effects, commands, k, q, qd),
        }
    }
}
