//! The command-line arguments of the control commands, and their conversion into the
//! experiments' settings.

use std::path::PathBuf;

use symdyn_controller::{Gains, InitialInput, ServoSettings};
use symdyn_experiments::{PREDICTOR_GAIN, RunSettings, SweepSettings, TASK_DURATION};
use symdyn_session::{SchemeChoice, ServoChoice, SimulateSettings, check_duration};

use super::ControlCmdError;

/// Prediction scheme on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SchemeArg {
    /// Anchored re-simulation from the measured state (default).
    Resim,
    /// The paper's Eq. (9) taken literally (unstable for large D; for comparison).
    Eq9,
    /// Smith-predictor-style: the model linearized at the measured state (a baseline).
    Linear,
}

/// Input over [−D, 0) on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InitialArg {
    /// Gravity-holding torque G(q₀), plant without gravity compensation.
    GravityHold,
    /// Zero torque; the plant compensates its gravity with the controller's nominal model
    /// (Baxter's torque mode, the paper's "no control torque before t = D").
    Zero,
    /// As `zero`, and the robot's own position loop holds the initial pose until the first
    /// torque command arrives at t = D.
    Hold,
}

impl From<SchemeArg> for SchemeChoice {
    fn from(a: SchemeArg) -> Self {
        match a {
            SchemeArg::Resim => SchemeChoice::Resim,
            SchemeArg::Eq9 => SchemeChoice::Eq9,
            SchemeArg::Linear => SchemeChoice::Linear,
        }
    }
}

impl From<InitialArg> for InitialInput {
    fn from(a: InitialArg) -> Self {
        match a {
            InitialArg::GravityHold => InitialInput::GravityHold,
            InitialArg::Zero => InitialInput::Zero,
            InitialArg::Hold => InitialInput::Hold,
        }
    }
}

/// Parses `--servo`: `off` or a positive, finite bandwidth (the firmware's rate is checked by
/// the run).
pub fn parse_servo(s: &str) -> Result<ServoChoice, String> {
    ServoChoice::parse(s)
}

/// Arguments of `symdyn simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    /// Compiled-in robot to control, 6 or 7 joints (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Task file: TOML `[[waypoint]]` tables with `t` (s), `q` (rad) and optional `qd`, `qdd`
    /// (default: the paper's task on Baxter; required for other robots).
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s, at most 10 s.
    #[arg(long, allow_negative_numbers = true)]
    pub delay: f64,
    /// Run the plain law κ(E(t)) without a predictor.
    #[arg(long)]
    pub no_predictor: bool,
    /// Prediction scheme.
    #[arg(long, value_enum, default_value = "resim")]
    pub scheme: SchemeArg,
    /// Evaluate κ at the start of each hold interval instead of its middle (re-simulation only).
    #[arg(long)]
    pub no_midpoint: bool,
    /// α: one value for every joint or one comma-separated value per joint
    /// [default: 3 with a predictor, 30 without].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub alpha: Vec<f64>,
    /// β: one value or one per joint [default: as α].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub beta: Vec<f64>,
    /// Simulated time (s); the summary's error window is its last second.
    #[arg(long, default_value_t = TASK_DURATION, allow_negative_numbers = true)]
    pub duration: f64,
    /// Input over [−D, 0) (and whether the plant compensates its gravity).
    #[arg(long, value_enum, default_value = "hold")]
    pub initial: InitialArg,
    /// The plant's dynamics: another compiled-in robot or a robot file (default: the model's).
    #[arg(long)]
    pub plant_model: Option<String>,
    /// Relative error of every plant link's mass, centre of mass and inertia (0 … 0.5).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub param_error: f64,
    /// Unmodelled point mass at the plant's last link frame (kg).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub payload: f64,
    /// Time constant of the plant's first-order torque loop (s).
    #[arg(long, allow_negative_numbers = true)]
    pub torque_lag: Option<f64>,
    /// Estimate a constant unmodelled torque and compensate it in the predictor and the law.
    #[arg(long)]
    pub disturbance_estimate: bool,
    /// Time constant of the disturbance estimate's filter (s).
    #[arg(long, default_value_t = symdyn_controller::disturbance::DEFAULT_FILTER, allow_negative_numbers = true)]
    pub disturbance_filter: f64,
    /// Plant masses and inertias relative to the model (model mismatch).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub mass_scale: f64,
    /// The plant's actual delay (s), if not D (delay mismatch; a multiple of 1 ms).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_delay: Option<f64>,
    /// Standard deviation of the angle measurement noise (rad; velocity noise is 10× in rad/s).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Seed of the measurement noise and of the parameter errors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The robot's joint servo: its bandwidth ω (rad/s, at most 100 at the plant's 1 kHz), or
    /// `off` for torque mode [default: on at 20 rad/s with the re-simulation predictor and
    /// `--initial hold`, else off].
    #[arg(long, value_parser = parse_servo, allow_negative_numbers = true)]
    pub servo: Option<ServoChoice>,
    /// Write simulation.csv, summary.json and the figures into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `symdyn robustness`.
#[derive(Debug, Clone, clap::Args)]
pub struct RobustnessArgs {
    /// Compiled-in robot to control, 6 or 7 joints (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Task file (default: the robot's built-in task; required for robots without one).
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s, at most 10 s.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub delay: f64,
    /// Bandwidth of the joint servo in the servo columns (rad/s).
    #[arg(long, default_value_t = symdyn_controller::servo::DEFAULT_OMEGA, allow_negative_numbers = true)]
    pub servo: f64,
    /// Another robot (compiled-in or a robot file) as a plant: one row each.
    #[arg(long)]
    pub other_plant: Vec<String>,
    /// Print the study as JSON instead of the Markdown table.
    #[arg(long)]
    pub json: bool,
}

impl RobustnessArgs {
    /// The base settings of every run (α = β = 3, the task's 6 s) and the servo's.
    pub fn settings<const N: usize>(
        &self,
    ) -> Result<(RunSettings<N>, ServoSettings), ControlCmdError> {
        let servo = ServoSettings::new(self.servo).map_err(symdyn_session::Error::from)?;
        let gains =
            Gains::uniform(PREDICTOR_GAIN, PREDICTOR_GAIN).map_err(symdyn_session::Error::from)?;
        Ok((RunSettings::new(self.delay, gains), servo))
    }
}

/// Arguments of `symdyn reproduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceArgs {
    /// Compiled-in 7-joint robot to control (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Output directory: a CSV and three figures per case, the paper-style overlays and summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Input over [−D, 0).
    #[arg(long, value_enum, default_value = "gravity-hold")]
    pub initial: InitialArg,
}

/// Arguments of `symdyn sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Compiled-in 7-joint robot to control (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Output directory: sweep.csv/svg, robustness.csv, schemes.csv/svg, summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Largest delay of the sweep (s); the grid is 0…0.1 s by 0.01 s, then by 0.05 s.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub max_delay: f64,
    /// Simulated time per run (s); the final error is the max over the last second.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// α = β of every run (with and without predictor).
    #[arg(long, default_value_t = PREDICTOR_GAIN, allow_negative_numbers = true)]
    pub gain: f64,
    /// Delay of the robustness runs (s).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub robust_delay: f64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl SimulateArgs {
    /// The session's settings of the run these flags ask for.
    pub fn settings(&self) -> SimulateSettings {
        SimulateSettings {
            robot: self.robot.clone(),
            trajectory: self.trajectory.clone(),
            delay: self.delay,
            no_predictor: self.no_predictor,
            scheme: self.scheme.into(),
            no_midpoint: self.no_midpoint,
            alpha: self.alpha.clone(),
            beta: self.beta.clone(),
            duration: self.duration,
            initial: self.initial.into(),
            plant_model: self.plant_model.clone(),
            param_error: self.param_error,
            payload: self.payload,
            torque_lag: self.torque_lag,
            disturbance_estimate: self.disturbance_estimate,
            disturbance_filter: self.disturbance_filter,
            mass_scale: self.mass_scale,
            plant_delay: self.plant_delay,
            noise: self.noise,
            seed: self.seed,
            servo: self.servo,
        }
    }
}

impl SweepArgs {
    /// The study's settings, with the argument checks of `--duration` and `--max-delay`.
    pub fn settings(&self) -> Result<SweepSettings, ControlCmdError> {
        check_duration(self.duration)?;
        if !(self.max_delay.is_finite() && self.max_delay >= 0.0 && self.max_delay <= 10.0) {
            return Err(ControlCmdError::Usage(format!(
                "--max-delay {} must be between 0 and 10 s",
                self.max_delay
            )));
        }
        Ok(SweepSettings {
            max_delay: self.max_delay,
            duration: self.duration,
            gain: self.gain,
            robust_delay: self.robust_delay,
            ..SweepSettings::default()
        })
    }
}
