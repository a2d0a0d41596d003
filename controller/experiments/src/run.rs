//! `simulate`: one closed-loop run of the Baxter task with every setting exposed.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::paper::PREDICTOR_GAIN;
use crate::task::{PAPER_TS, TASK_DURATION, baxter_pick_and_place};
use symdyn_controller::margin::min_delay_margin;
use symdyn_controller::sim::Noise;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, Sample, SampledDelay, Scheme, SimConfig,
    Summary,
};

/// The settings of one run of the task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings<const N: usize> {
    /// Input delay D the controller compensates (s), a whole number of samples of `ts`.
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
}

impl<const N: usize> RunSettings<N> {
    /// D = `delay` s with `gains` at the paper's Ts, the default re-simulation predictor, the
    /// task's 6 s, exact plant, no noise, error window the last second.
    pub fn new(delay: f64, gains: Gains<N>) -> Self {
        Self {
            delay,
            ts: PAPER_TS,
            predictor: Some(Scheme::default()),
            gains,
            duration: TASK_DURATION,
            initial_input: InitialInput::GravityHold,
            mass_scale: 1.0,
            plant_delay: None,
            noise: None,
            window: None,
        }
    }

    /// The simulator's settings (validates the delay).
    pub fn sim_config(&self) -> Result<SimConfig<N>, ControlError> {
        let mut cc = ControllerConfig::new(SampledDelay::new(self.delay, self.ts)?, self.gains);
        cc.predictor = self.predictor;
        cc.initial_input = self.initial_input;
        let mut cfg = SimConfig::new(cc, self.duration);
        cfg.mass_scale = self.mass_scale;
        cfg.plant_delay = self.plant_delay;
        cfg.noise = self.noise;
        cfg.window = self.window;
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

/// One run: its summary (serialized, as `symdyn simulate` prints it) and its time series.
#[derive(Debug, Clone, Serialize)]
pub struct Run<const N: usize> {
    /// The robot's name.
    pub robot: String,
    /// The controller's sampling period (s).
    pub ts: f64,
    /// Delay margin of the gains without a predictor (s).
    pub delay_margin_without_predictor: f64,
    /// Figures of merit.
    pub summary: Summary,
    /// One sample per control period (not serialized; written as CSV).
    #[serde(skip)]
    pub samples: Vec<Sample<N>>,
}

/// Runs the Baxter pick-and-place task on `robot` with `settings`; validates every setting
/// before simulating.
pub fn simulate<R: Robot<7> + ?Sized>(
    robot: &R,
    settings: &RunSettings<7>,
) -> Result<Run<7>, ControlError> {
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let cfg = settings.sim_config()?;
    let r = symdyn_controller::simulate(robot, &traj, &cfg)?;
    Ok(Run {
        robot: robot.name().to_string(),
        ts: cfg.controller.ts(),
        delay_margin_without_predictor: min_delay_margin(&settings.gains),
        summary: r.summary,
        samples: r.samples,
    })
}
