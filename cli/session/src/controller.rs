//! The delay controller as a component (`symdyn.Controller`): built from the same settings as
//! [`crate::simulate`] on any arm (a compiled-in robot, or a robot file through the JIT), then
//! stepped by the caller's own loop against a plant symdyn does not provide, one call per
//! sample. The joint count is erased here; the controller itself is the typed
//! [`symdyn_controller::Controller`], allocation-free per step.

mod owned;

use symdyn_generated::Robot;

use crate::{Error, SimulateSettings};
use owned::Owned;

/// Why a step was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A joint vector of the wrong length.
    #[error("`{argument}` has {found} values; the arm has {expected} joints")]
    Shape {
        /// Which argument.
        argument: &'static str,
        /// The arm's joint count.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A NaN or infinite measurement.
    #[error("`{argument}`: joint {joint} is {value} (a measurement must be finite)")]
    NonFinite {
        /// Which argument.
        argument: &'static str,
        /// The joint, counted from 1.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A step at a time other than the next sample's.
    #[error(
        "step {step} at t = {found} s: the controller samples every {ts} s from t = 0, so this \
         step is due at t = {expected} s (tolerance ±{tolerance} s; `reset()` starts over)"
    )]
    Timing {
        /// The step, counted from 1.
        step: usize,
        /// When it was due (s).
        expected: f64,
        /// When it was called (s).
        found: f64,
        /// The sampling period (s).
        ts: f64,
        /// The accepted deviation (s).
        tolerance: f64,
    },
}

/// One command: the torque to send now (it acts at t + D), and in a robot-side-loop mode the
/// set-point segment the robot's loop tracks over the period it acts.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandOut {
    /// Torque (N·m per joint).
    pub tau: Vec<f64>,
    /// The set-point at the start of the period: (q, q̇) predicted for t + D.
    pub start: (Vec<f64>, Vec<f64>),
    /// The set-point at the end of the period.
    pub end: (Vec<f64>, Vec<f64>),
}

impl CommandOut {
    /// A command of `n` joints (zeros).
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        CommandOut {
            tau: z(),
            start: (z(), z()),
            end: (z(), z()),
        }
    }
}

/// The typed controller behind a [`StepController`], at its joint count.
trait Stepper: Send + Sync {
    fn command(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        effort: Option<&[f64]>,
        out: &mut CommandOut,
    );
    fn prediction(&self, q: &mut [f64], qd: &mut [f64]);
    fn reset(&mut self);
}

/// The settings of [`crate::simulate`] that describe the plant (or the run), not the
/// controller: a controller stepped by its caller refuses them. The measurement delay is not
/// among them: it is what the controller compensates on top of D (its `delay` is D + S, and
/// its caller steps it with each measurement's own time stamp).
const PLANT_SETTINGS: [&str; 20] = [
    "duration",
    "plant_model",
    "param_error",
    "payload",
    "payload_at",
    "plant_friction",
    "push",
    "encoder_resolution",
    "plant_sea",
    "torque_sensor_resolution",
    "torque_sensor_noise",
    "open_loop",
    "torque_lag",
    "mass_scale",
    "plant_delay",
    "noise",
    "network_delay",
    "delay_jitter",
    "packet_loss",
    "command_rate_limit",
];

/// The fields of `s` that differ from the defaults and belong to the plant.
fn plant_settings_given(s: &SimulateSettings) -> Vec<&'static str> {
    let d = SimulateSettings::new(s.delay);
    let differs = [
        s.duration != d.duration,
        s.plant_model.is_some(),
        s.param_error != d.param_error,
        s.payload != d.payload,
        s.payload_at.is_some(),
        s.plant_friction.is_some(),
        s.push.is_some(),
        s.encoder_resolution.is_some(),
        s.plant_sea.is_some(),
        s.torque_sensor_resolution.is_some(),
        s.torque_sensor_noise != d.torque_sensor_noise,
        s.open_loop,
        s.torque_lag.is_some(),
        s.mass_scale != d.mass_scale,
        s.plant_delay.is_some(),
        s.noise != d.noise,
        s.network_delay != d.network_delay,
        s.delay_jitter != d.delay_jitter,
        s.packet_loss != d.packet_loss,
        s.command_rate_limit.is_some(),
    ];
    PLANT_SETTINGS
        .iter()
        .zip(differs)
        .filter_map(|(name, d)| d.then_some(*name))
        .collect()
}

/// `v`, the measurement `argument`, has `n` finite values.
fn check_vector(argument: &'static str, v: &[f64], n: usize) -> Result<(), StepError> {
    if v.len() != n {
        return Err(StepError::Shape {
            argument,
            expected: n,
            found: v.len(),
        });
    }
    match v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        Some((j, &value)) => Err(StepError::NonFinite {
            argument,
            joint: j + 1,
            value,
        }),
        None => Ok(()),
    }
}

/// The error of plant settings given to a controller.
fn plant_settings_refused(given: &[&str]) -> Error {
    Error::Usage(format!(
        "{} describe(s) the plant or the run, not the controller: a controller stepped by its \
         caller runs against the caller's plant",
        given.join(", ")
    ))
}

/// A delay controller stepped by its caller: `command(t, q, q̇)` once per sample time
/// `t = k·Ts` from 0, returning what to send now.
pub struct StepController {
    inner: Box<dyn Stepper>,
    /// The arm's name.
    pub robot: String,
    /// Joint names, base to tip.
    pub joint_names: Vec<String>,
    /// The sampling period Ts (s).
    pub ts: f64,
    /// The delay the controller compensates (s): D, plus the measurement delay if one was
    /// given (a command computed from the measurement stamped t acts at t + D + S).
    pub delay: f64,
    /// The torque the plant must apply over [−D, 0), before the first command arrives.
    pub initial_torque: Vec<f64>,
    /// Whether the robot compensates its own gravity (the commands exclude G): the paper's
    /// torque mode and the robot-side loop modes; `false` with `initial = "gravity-hold"`.
    pub robot_compensates_gravity: bool,
    /// Whether the commands carry a set-point for a robot-side loop.
    pub robot_side_loop: bool,
    /// How far a step's time may be from its sample time k·Ts (s).
    pub tolerance: f64,
    steps: usize,
}

impl StepController {
    /// The controller `symdyn simulate` would run with `settings` (the robot, task, delay,
    /// scheme, gains, initial input, disturbance estimate and robot-side loop; the plant
    /// settings are refused). The step's time tolerance is a tenth of Ts.
    // `clone` of the arm: Baxter's type is a `Copy` unit struct, `Erased` an `Arc` and two
    // references; one macro arm serves both.
    #[allow(clippy::clone_on_copy)]
    pub fn new(settings: &SimulateSettings) -> Result<StepController, Error> {
        let given = plant_settings_given(settings);
        if !given.is_empty() {
            return Err(plant_settings_refused(&given));
        }
        crate::with_any_arm!(&settings.robot, |r| StepController::of(r.clone(), settings))
    }

    /// [`StepController::new`] on an arm already open (`settings.robot` is not read): a
    /// compiled-in robot's or a robot file's (JIT) evaluator.
    pub fn with_evaluator(
        robot: std::sync::Arc<crate::Evaluator>,
        settings: &SimulateSettings,
    ) -> Result<StepController, Error> {
        let given = plant_settings_given(settings);
        if !given.is_empty() {
            return Err(plant_settings_refused(&given));
        }
        crate::__with_joint_count!(robot, |r| StepController::of(r.clone(), settings); 1 2 3 4 5 6 7 8 9 10)
    }

    fn of<const N: usize, R>(robot: R, settings: &SimulateSettings) -> Result<Self, Error>
    where
        R: Robot<N> + Clone + Send + Sync + 'static,
    {
        let run = settings.run_settings::<N>()?;
        let task = crate::simulate::task(&robot, settings.trajectory.as_deref())?;
        // As `simulate` checks them: every limit the task is checked against, and the task.
        symdyn_experiments::require_limits(robot.name(), robot.joint_names(), robot.limits())?;
        task.validate(robot.joint_names(), robot.limits())?;
        let config = run.sim_config()?.controller;
        let names = robot.joint_names().iter().map(|s| s.to_string()).collect();
        let name = robot.name().to_string();
        let owned = Owned::new(robot, task, config)?;
        let ts = config.ts();
        Ok(StepController {
            initial_torque: owned.initial_torque().to_vec(),
            inner: Box::new(owned),
            robot: name,
            joint_names: names,
            ts,
            delay: config.delay.sampled_seconds(),
            robot_compensates_gravity: config.initial_input.plant_compensates_gravity(),
            robot_side_loop: config.robot_side_loop.is_some(),
            tolerance: 0.1 * ts,
            steps: 0,
        })
    }

    /// The arm's joint count.
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// Steps taken since construction or [`reset`](Self::reset).
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// One control step at time `t` (the next sample time, `steps()·Ts`) with the measured
    /// joint state, and optionally the torque the robot reports as having acted beyond its own
    /// gravity compensation (read by the disturbance estimate only): writes the command to
    /// send now into `out`. Allocates nothing.
    pub fn command(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        effort: Option<&[f64]>,
        out: &mut CommandOut,
    ) -> Result<(), StepError> {
        let n = self.dof();
        check_vector("q", q, n)?;
        check_vector("qd", qd, n)?;
        if let Some(e) = effort {
            check_vector("effort", e, n)?;
        }
        let lengths = [&out.tau, &out.start.0, &out.start.1, &out.end.0, &out.end.1];
        if let Some(v) = lengths.iter().find(|v| v.len() != n) {
            return Err(StepError::Shape {
                argument: "out",
                expected: n,
                found: v.len(),
            });
        }
        let expected = self.steps as f64 * self.ts;
        // NaN-aware: a NaN time is late.
        let on_time = (t - expected).abs() <= self.tolerance;
        if !on_time {
            return Err(StepError::Timing {
                step: self.steps + 1,
                expected,
                found: t,
                ts: self.ts,
                tolerance: self.tolerance,
            });
        }
        // The controller's clock is the sample grid: the caller's jitter stays outside it.
        self.inner.command(expected, q, qd, effort, out);
        self.steps += 1;
        Ok(())
    }

    /// The joint state the last step predicted for t + D (the measured state without a
    /// predictor; the initial pose before the first step).
    pub fn prediction(&self, q: &mut [f64], qd: &mut [f64]) {
        self.inner.prediction(q, qd)
    }

    /// Starts over: the initial input history, no disturbance estimate, the next step at t = 0.
    pub fn reset(&mut self) {
        self.inner.reset();
        self.steps = 0;
    }
}
