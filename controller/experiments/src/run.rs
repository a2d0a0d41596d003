//! `simulate`: one closed-loop run of a task (the paper's Baxter task, or any trajectory) with
//! every setting exposed, against the controller's own model or another plant.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::paper::PREDICTOR_GAIN;
use crate::task::{PAPER_TS, TASK_DURATION, baxter_pick_and_place};
use symdyn_controller::Noise;
use symdyn_controller::analysis::min_delay_margin;
use symdyn_controller::integral::IntegralAction;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, Network, PlantEffects, QuinticTrajectory,
    RobotSideLoop, Sample, SampledDelay, Scheme, SimConfig, Summary,
};

/// The largest delay a run accepts (s): beyond it a run is minutes of simulation for a loop no
/// robot would run.
pub const MAX_DELAY: f64 = 10.0;
/// The longest simulated time a run accepts (s).
pub const MAX_DURATION: f64 = 600.0;

/// The settings of one run of the task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings<const N: usize> {
    /// Input delay D (s), a whole number of samples of `ts`: a command sent at t acts at
    /// t + D. The controller compensates D + [`measurement_delay`](Self::measurement_delay).
    pub delay: f64,
    /// The controller's sampling period (s).
    pub ts: f64,
    /// Prediction scheme, `None` for the plain law.
    pub predictor: Option<Scheme>,
    /// The gains.
    pub gains: Gains<N>,
    /// Simulated time (s).
    pub duration: f64,
    /// Input over `[−D, 0)`.
    pub initial_input: InitialInput,
    /// Plant masses and inertias relative to the model.
    pub mass_scale: f64,
    /// The plant's actual delay (s), if not D.
    pub plant_delay: Option<f64>,
    /// Measurement noise.
    pub noise: Option<Noise>,
    /// Window of [`Summary::max_err_window`] (s); `None`: the last second of the run.
    pub window: Option<[f64; 2]>,
    /// Time constant of the plant's first-order torque loop (s), if any.
    pub torque_lag: Option<f64>,
    /// Estimate and compensate a constant unmodelled torque with this filter time constant (s)
    /// ([`symdyn_controller::DisturbanceObserver`]); `None`: no estimate.
    pub disturbance_estimate: Option<f64>,
    /// The robot executes the commands with a joint loop on its side of the delay
    /// ([`symdyn_controller::RobotSideLoop`]); `None` (default): torque mode, the paper's setting.
    /// Needs the re-simulation predictor and [`InitialInput::Hold`]
    /// ([`with_robot_side_loop`](Self::with_robot_side_loop) sets both).
    pub robot_side_loop: Option<RobotSideLoop>,
    /// The open-loop ablation ([`SimConfig::open_loop`]): the commands from the model alone.
    pub open_loop: bool,
    /// What the plant has that the model does not (friction, a push, encoder quantization).
    pub effects: PlantEffects,
    /// Integral action on the measured error ([`symdyn_controller::integral`]); `None`: none.
    pub integral: Option<IntegralAction>,
    /// Network jitter and packet loss behind the robot's buffer ([`SimConfig::network`]).
    pub network: Option<Network>,
    /// Measurement delay S (s, a whole number of samples; [`SimConfig::measurement_delay`]).
    pub measurement_delay: f64,
    /// The robot's command-rate limit (N·m/s), unknown to the controller.
    pub command_rate_limit: Option<f64>,
}

impl<const N: usize> RunSettings<N> {
    /// D = `delay` s with `gains` at the paper's Ts, the default re-simulation predictor, the
    /// task's 6 s, and the paper's setting: torque commands (no robot-side loop), every
    /// feedback path through the delay, no control torque before D while the robot's firmware
    /// compensates its gravity with the nominal model ([`InitialInput::Zero`]); exact plant, no
    /// noise, error window the last second.
    pub fn new(delay: f64, gains: Gains<N>) -> Self {
        Self {
            delay,
            ts: PAPER_TS,
            predictor: Some(Scheme::default()),
            gains,
            duration: TASK_DURATION,
            initial_input: InitialInput::Zero,
            mass_scale: 1.0,
            plant_delay: None,
            noise: None,
            window: None,
            torque_lag: None,
            disturbance_estimate: None,
            robot_side_loop: None,
            open_loop: false,
            effects: PlantEffects::default(),
            integral: None,
            network: None,
            measurement_delay: 0.0,
            command_rate_limit: None,
        }
    }

    /// These settings with the robot executing the commands with `l` (`None`: torque mode);
    /// the loop holds the pose until the first command ([`InitialInput::Hold`]), torque mode
    /// keeps the initial input it has unless it was `Hold`, which becomes the paper's `Zero`.
    pub fn with_robot_side_loop(mut self, l: Option<RobotSideLoop>) -> Self {
        self.robot_side_loop = l;
        self.initial_input = match (l, self.initial_input) {
            (Some(_), _) => InitialInput::Hold,
            (None, InitialInput::Hold) => InitialInput::Zero,
            (None, i) => i,
        };
        self
    }

    /// The simulator's settings (validates the delay, and caps it at [`MAX_DELAY`] and the
    /// duration at [`MAX_DURATION`]).
    pub fn sim_config(&self) -> Result<SimConfig<N>, ControlError> {
        for (what, v) in [
            ("delay", self.delay),
            ("plant delay", self.plant_delay.unwrap_or(0.0)),
            ("measurement delay", self.measurement_delay),
        ] {
            if v > MAX_DELAY {
                return Err(ControlError::InvalidConfig(format!(
                    "{what} {v} s is above the cap of {MAX_DELAY} s"
                )));
            }
        }
        if self.duration > MAX_DURATION {
            return Err(ControlError::InvalidConfig(format!(
                "duration {} s is above the cap of {MAX_DURATION} s",
                self.duration
            )));
        }
        // The controller compensates the input and the measurement delay together.
        let compensated = if self.measurement_delay > 0.0 {
            SampledDelay::new(self.delay, self.ts)?;
            self.delay + self.measurement_delay
        } else {
            self.delay
        };
        if compensated > MAX_DELAY {
            return Err(ControlError::InvalidConfig(format!(
                "the delay compensated, {} s of input delay + {} s of measurement delay, is \
                 above the cap of {MAX_DELAY} s",
                self.delay, self.measurement_delay
            )));
        }
        let mut cc = ControllerConfig::new(SampledDelay::new(compensated, self.ts)?, self.gains);
        cc.predictor = self.predictor;
        cc.initial_input = self.initial_input;
        cc.disturbance_filter = self.disturbance_estimate;
        cc.robot_side_loop = self.robot_side_loop;
        cc.integral = self.integral;
        let mut cfg = SimConfig::new(cc, self.duration);
        cfg.mass_scale = self.mass_scale;
        cfg.plant_delay = match self.plant_delay {
            None if self.measurement_delay > 0.0 => Some(self.delay),
            d => d,
        };
        cfg.network = self.network;
        cfg.measurement_delay = self.measurement_delay;
        cfg.command_rate_limit = self.command_rate_limit;
        cfg.noise = self.noise;
        cfg.window = self.window;
        cfg.torque_lag = self.torque_lag;
        cfg.open_loop = self.open_loop;
        cfg.effects = self.effects;
        Ok(cfg)
    }
}

impl RunSettings<7> {
    /// [`new`](Self::new) with α = β = [`PREDICTOR_GAIN`] on every joint.
    pub fn paper(delay: f64) -> Result<Self, ControlError> {
        Ok(Self::new(
            delay,
            Gains::uniform(PREDICTOR_GAIN, PREDICTOR_GAIN)?,
        ))
    }
}

/// What the plant of a run was, as `summary.json` reports it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlantSpec {
    /// The robot whose dynamics the plant integrates (the controller's own by default).
    pub model: String,
    /// Relative error of every link's mass, centre of mass and inertia (0 = exact).
    pub param_error: f64,
    /// Seed of the parameter errors, if any.
    pub seed: Option<u64>,
    /// Unmodelled point mass at the last link's frame origin (kg).
    pub payload: f64,
    /// When the payload is picked up (s); `None`: carried from the start.
    pub payload_at: Option<f64>,
}

impl PlantSpec {
    /// The controller's own model, unchanged.
    pub fn nominal(model: &str) -> Self {
        Self {
            model: model.to_string(),
            param_error: 0.0,
            seed: None,
            payload: 0.0,
            payload_at: None,
        }
    }
}

/// The plant options of a run, in its summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlantReport {
    /// Where the plant's dynamics come from.
    #[serde(flatten)]
    pub spec: PlantSpec,
    /// Plant masses and inertias relative to the model, on top of the errors above.
    pub mass_scale: f64,
    /// The plant's actual delay (s).
    pub plant_delay: f64,
    /// Whether the plant compensates its gravity with the controller's nominal model.
    pub gravity_compensation: bool,
    /// Time constant of the torque loop (s), if any.
    pub torque_lag: Option<f64>,
    /// The disturbance estimate's filter time constant (s), if the controller estimated one.
    pub disturbance_estimate: Option<f64>,
    /// The loop on the robot's side of the delay that executes the commands as set-points
    /// (its kind and gains); `null`: torque mode.
    pub robot_side_loop: Option<RobotSideLoop>,
    /// Friction, push and encoder quantization of the plant.
    pub effects: PlantEffects,
    /// The network's delay distribution, loss probability and seed; `null`: every command
    /// arrives.
    pub network: Option<Network>,
    /// The measurement delay S (s); the summary's `delay` is the D + S compensated.
    pub measurement_delay: f64,
    /// The robot's command-rate limit (N·m/s), if any.
    pub command_rate_limit: Option<f64>,
}

/// One run: its summary (serialized, as `symdyn simulate` prints it) and its time series.
#[derive(Debug, Clone, Serialize)]
pub struct Run<const N: usize> {
    /// The robot's name.
    pub robot: String,
    /// The controller's sampling period (s).
    pub ts: f64,
    /// Delay margin of the gains without a predictor (s).
    pub delay_margin_without_predictor: f64,
    /// The plant.
    pub plant: PlantReport,
    /// Figures of merit.
    pub summary: Summary,
    /// One sample per control period (not serialized; written as CSV).
    #[serde(skip)]
    pub samples: Vec<Sample<N>>,
}

/// Runs the Baxter pick-and-place task on `robot` (as its own plant) with `settings`; validates
/// every setting before simulating.
pub fn simulate<R: Robot<7> + ?Sized>(
    robot: &R,
    settings: &RunSettings<7>,
) -> Result<Run<7>, ControlError> {
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let spec = PlantSpec::nominal(robot.name());
    simulate_task(robot, robot, spec, &traj, settings)
}

/// Runs `task` with the controller's model `model` against `plant` (described by `spec`);
/// refuses a model without finite position, velocity and effort limits, and validates every
/// setting before simulating.
pub fn simulate_task<const N: usize, R, P>(
    model: &R,
    plant: &P,
    spec: PlantSpec,
    task: &QuinticTrajectory<N>,
    settings: &RunSettings<N>,
) -> Result<Run<N>, ControlError>
where
    R: Robot<N> + ?Sized,
    P: Robot<N> + ?Sized,
{
    simulate_task_switched(model, plant, None::<(f64, &P)>, spec, task, settings)
}

/// [`simulate_task`] with the plant becoming `after.1` at time `after.0` (a payload picked up
/// mid-task), unknown to the controller.
pub fn simulate_task_switched<const N: usize, R, P, Q>(
    model: &R,
    plant: &P,
    after: Option<(f64, &Q)>,
    spec: PlantSpec,
    task: &QuinticTrajectory<N>,
    settings: &RunSettings<N>,
) -> Result<Run<N>, ControlError>
where
    R: Robot<N> + ?Sized,
    P: Robot<N> + ?Sized,
    Q: Robot<N> + ?Sized,
{
    crate::task_file::require_limits(model.name(), model.joint_names(), model.limits())?;
    task.validate(model.joint_names(), model.limits())?;
    let cfg = settings.sim_config()?;
    let r = symdyn_controller::simulate_plants(model, plant, after, task, &cfg)?;
    Ok(Run {
        robot: model.name().to_string(),
        ts: cfg.controller.ts(),
        delay_margin_without_predictor: min_delay_margin(&settings.gains),
        plant: PlantReport {
            spec,
            mass_scale: settings.mass_scale,
            plant_delay: r.summary.plant_delay,
            gravity_compensation: settings.initial_input.plant_compensates_gravity(),
            torque_lag: settings.torque_lag,
            disturbance_estimate: settings.disturbance_estimate,
            robot_side_loop: settings.robot_side_loop,
            effects: settings.effects,
            network: settings.network,
            measurement_delay: settings.measurement_delay,
            command_rate_limit: settings.command_rate_limit,
        },
        summary: r.summary,
        samples: r.samples,
    })
}
