//! The command-line arguments of the control commands, and their conversion into the
//! experiments' settings.

use std::path::PathBuf;

use symdyn_controller::{Gains, InitialInput, RobotSideLoop};
use symdyn_experiments::{PREDICTOR_GAIN, RunSettings, SweepSettings, TASK_DURATION};
use symdyn_session::{SchemeChoice, SimulateSettings, check_duration};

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
    /// The re-simulation kept up to date by its sensitivity to the measurement's mismatch, with
    /// an error monitor that re-simulates in full when needed (an extension beyond the paper).
    Incremental,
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
            SchemeArg::Incremental => SchemeChoice::Incremental,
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

/// A `--robot-side-loop` value: `off` (`None`) or a loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopArg(pub Option<RobotSideLoop>);

/// Parses `--robot-side-loop` (and its hidden alias `--servo`): `off`, `mhat:OMEGA`,
/// `diagonal:OMEGA`, `diagonal:KP,KD`, or a bare bandwidth `OMEGA` (= `mhat:OMEGA`, the old
/// `--servo OMEGA`); the firmware's rate is checked by the run.
pub fn parse_loop(s: &str) -> Result<LoopArg, String> {
    symdyn_session::parse_robot_side_loop(s).map(LoopArg)
}

/// Arguments of `symdyn simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    /// Robot to control: a compiled-in name or a robot file (JIT), 1 to 10 joints.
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
    /// `--scheme incremental`: re-simulate in full when the estimated error of the predicted
    /// joint angles exceeds this (rad) [default: 1e-6].
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub incremental_tolerance: Option<f64>,
    /// `--scheme incremental`: re-simulate in full at least every this many samples
    /// [default: 100].
    #[arg(long, value_name = "STEPS")]
    pub incremental_refresh: Option<usize>,
    /// `--scheme incremental`: also run the full re-simulation at every step and report the
    /// largest gap to it (`incremental.max_audited` in summary.json).
    #[arg(long)]
    pub incremental_audit: bool,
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
    /// Input over [−D, 0) (and whether the plant compensates its gravity) [default: `zero`,
    /// the paper's "no control torque before t = D" with gravity compensated by the robot;
    /// `hold` with a robot-side loop].
    #[arg(long, value_enum)]
    pub initial: Option<InitialArg>,
    /// The plant's dynamics: another compiled-in robot or a robot file (default: the model's).
    #[arg(long)]
    pub plant_model: Option<String>,
    /// Relative error of every plant link's mass, centre of mass and inertia (0 … 0.5).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub param_error: f64,
    /// Unmodelled point mass at the plant's last link frame (kg).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub payload: f64,
    /// Pick the payload up at this time (s) instead of carrying it from the start (the
    /// plant's dynamics change mid-task; the controller is not told).
    #[arg(long, allow_negative_numbers = true)]
    pub payload_at: Option<f64>,
    /// Viscous (N·m·s/rad) and Coulomb (N·m) friction on every plant joint, unknown to the
    /// controller: `VISCOUS,COULOMB` (typical geared joints: 0.1–1 each).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub plant_friction: Vec<f64>,
    /// A step external torque on the plant: `JOINT,NM,T0,T1` (0-based joint, N·m, over
    /// [T0, T1) s).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub push: Vec<f64>,
    /// Encoder resolution of the measured angles (rad; a 14-bit encoder: 3.8e-4).
    #[arg(long, allow_negative_numbers = true)]
    pub encoder_resolution: Option<f64>,
    /// Series elastic actuators on the plant, unknown to the controller: a spring between each
    /// motor and link, the robot's torque loop closed on its deflection, the plant friction in
    /// the gearboxes. Alone (or `baxter`): Baxter's (843 N·m/rad shoulder and elbow, 250 wrist;
    /// 7-joint arms); `K,B,KTAU`: stiffness (N·m/rad), reflected motor inertia (kg·m²) and
    /// torque-loop gain on every joint (a value beginning with `-` needs `--plant-sea=…`).
    #[arg(long, value_name = "baxter|K,B,KTAU", num_args = 0..=1, default_missing_value = "baxter", value_parser = symdyn_session::parse_plant_sea)]
    pub plant_sea: Option<symdyn_controller::sea::SeriesElastic>,
    /// Resolution of the joint torque sensors behind the effort the robot reports (N·m).
    #[arg(long, allow_negative_numbers = true)]
    pub torque_sensor_resolution: Option<f64>,
    /// Standard deviation of the torque sensors' noise (N·m; seeded by --seed).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub torque_sensor_noise: f64,
    /// Open-loop ablation: the same controller (and robot-side loop) computes its commands
    /// from the model alone from t = 0, never reading the measured state.
    #[arg(long)]
    pub open_loop: bool,
    /// Time constant of the plant's first-order torque loop (s).
    #[arg(long, allow_negative_numbers = true)]
    pub torque_lag: Option<f64>,
    /// Estimate a constant unmodelled torque and compensate it in the predictor and the law.
    #[arg(long)]
    pub disturbance_estimate: bool,
    /// Time constant of the disturbance estimate's filter (s).
    #[arg(long, default_value_t = symdyn_controller::DEFAULT_FILTER, allow_negative_numbers = true)]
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
    /// Seed of the measurement noise, of the parameter errors, of the network's draws and of
    /// the torque sensors' noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The smallest network delay D_net_min (s) of the link to the robot.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub network_delay: f64,
    /// Network jitter (s): each command's network delay is uniform on [D_net_min, D_net_min +
    /// JITTER], at most D; the robot buffers the commands and applies each at exactly t + D.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub delay_jitter: f64,
    /// Probability that a command is lost, in [0, 1) (seeded by --seed); the robot holds the
    /// last command it applied. The controller is not told.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub packet_loss: f64,
    /// Measurement delay S (s, a whole number of samples): the controller reads the state of
    /// t − S and compensates D + S (--delay stays the input delay).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub measurement_delay: f64,
    /// The robot's limit on how fast the applied torque changes (N·m/s per joint, e.g. 1000,
    /// Franka's), clamped at every plant step; unknown to the controller.
    #[arg(long, allow_negative_numbers = true)]
    pub command_rate_limit: Option<f64>,
    /// A joint loop on the robot's side of the delay, undelayed, executing the commands as
    /// set-points: `off` (torque mode, the paper's setting), `mhat:OMEGA` (inertia-shaped,
    /// bandwidth ω rad/s, at most 100 at the plant's 1 kHz), `diagonal:OMEGA` (per-joint PD,
    /// gains from the nominal inertia's diagonal at the initial pose), `diagonal:KP,KD`
    /// (per-joint PD, the same gains on every joint) [default: off]. `--servo` is a hidden
    /// alias (a bare `OMEGA` is `mhat:OMEGA`).
    #[arg(long, alias = "servo", value_parser = parse_loop, default_value = "off", allow_negative_numbers = true)]
    pub robot_side_loop: LoopArg,
    /// Integral action on the measured error, added to the law at the predicted state (torque
    /// mode; an extension beyond the paper): `KI` (1/s³) or `auto` (a third of the integral
    /// gain margin of the linearized loop at the gains and D; summary.json reports both).
    #[arg(long, value_parser = symdyn_session::IntegralGain::parse, allow_negative_numbers = true)]
    pub integral: Option<symdyn_session::IntegralGain>,
    /// Write simulation.csv, summary.json and the figures into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `symdyn robustness`.
#[derive(Debug, Clone, clap::Args)]
pub struct RobustnessArgs {
    /// Robot to control: a compiled-in name or a robot file (JIT), 1 to 10 joints.
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Task file (default: the robot's built-in task; required for robots without one).
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s, at most 10 s.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub delay: f64,
    /// The robot-side loop of the robot-side-loop columns (as `simulate --robot-side-loop`;
    /// `--servo OMEGA` is a hidden alias).
    #[arg(long, alias = "servo", value_parser = parse_loop, default_value = "mhat:20", allow_negative_numbers = true)]
    pub robot_side_loop: LoopArg,
    /// Another robot (compiled-in or a robot file) as a plant: one row each.
    #[arg(long)]
    pub other_plant: Vec<String>,
    /// Print the study as JSON instead of the Markdown table.
    #[arg(long)]
    pub json: bool,
}

impl RobustnessArgs {
    /// The base settings of every run (α = β = 3, the task's 6 s) and the robot-side loop's.
    pub fn settings<const N: usize>(
        &self,
    ) -> Result<(RunSettings<N>, RobotSideLoop), ControlCmdError> {
        let servo = self.robot_side_loop.0.ok_or_else(|| {
            ControlCmdError::Usage("--robot-side-loop: the robustness table needs a loop".into())
        })?;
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
    /// Output directory: sweep.csv/svg, robustness.csv, schemes.csv/svg, margins.csv,
    /// margin_pickup_bound.csv, margin_<family>.svg (the margin curves), summary.json.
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
    /// Step of the margin curves' delays, 0 to 1 s (s; in (0, 1]); their cost is linear in the
    /// number of delays (0.1: twice the default's).
    #[arg(long, default_value_t = symdyn_experiments::margin_curves::DEFAULT_DELAY_STEP, allow_negative_numbers = true)]
    pub margin_delay_step: f64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl SimulateArgs {
    /// The session's settings of the run these flags ask for.
    pub fn settings(&self) -> Result<SimulateSettings, symdyn_session::Error> {
        fn opt<T>(
            v: &[f64],
            f: fn(&[f64]) -> Result<T, symdyn_session::Error>,
        ) -> Result<Option<T>, symdyn_session::Error> {
            if v.is_empty() {
                Ok(None)
            } else {
                f(v).map(Some)
            }
        }
        Ok(SimulateSettings {
            robot: self.robot.clone(),
            trajectory: self.trajectory.clone(),
            delay: self.delay,
            no_predictor: self.no_predictor,
            scheme: self.scheme.into(),
            no_midpoint: self.no_midpoint,
            incremental_tolerance: self.incremental_tolerance,
            incremental_refresh: self.incremental_refresh,
            incremental_audit: self.incremental_audit,
            alpha: self.alpha.clone(),
            beta: self.beta.clone(),
            duration: self.duration,
            initial: self.initial.map(Into::into),
            plant_model: self.plant_model.clone(),
            param_error: self.param_error,
            payload: self.payload,
            payload_at: self.payload_at,
            plant_friction: opt(&self.plant_friction, symdyn_session::friction_from)?,
            push: opt(&self.push, symdyn_session::push_from)?,
            encoder_resolution: self.encoder_resolution,
            plant_sea: self.plant_sea,
            torque_sensor_resolution: self.torque_sensor_resolution,
            torque_sensor_noise: self.torque_sensor_noise,
            open_loop: self.open_loop,
            torque_lag: self.torque_lag,
            disturbance_estimate: self.disturbance_estimate,
            disturbance_filter: self.disturbance_filter,
            mass_scale: self.mass_scale,
            plant_delay: self.plant_delay,
            noise: self.noise,
            seed: self.seed,
            robot_side_loop: self.robot_side_loop.0,
            integral: self.integral,
            network_delay: self.network_delay,
            delay_jitter: self.delay_jitter,
            packet_loss: self.packet_loss,
            measurement_delay: self.measurement_delay,
            command_rate_limit: self.command_rate_limit,
        })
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
