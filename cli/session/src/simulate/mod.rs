//! One closed-loop run of the delay controller (`symdyn simulate`, `symdyn.simulate`): typed
//! settings with the command's defaults, the run on any compiled-in arm, and its samples as
//! columns for callers that pick the robot at run time.

use std::path::PathBuf;

mod checks;
mod scheme;

pub use checks::parse_plant_sea;
pub use scheme::SchemeChoice;

use symdyn_controller::Noise;
use symdyn_controller::{Gains, InitialInput, JointFriction, PlantEffects, Push, RobotSideLoop};
use symdyn_experiments::{NO_PREDICTOR_GAIN, PREDICTOR_GAIN, RunSettings, TASK_DURATION};
use symdyn_generated::{InverseDynamics, Robot};

use crate::Error;

/// Input over `[−D, 0)` by name: `gravity-hold`, `zero` or `hold`.
pub fn initial_input_from_name(name: &str) -> Option<InitialInput> {
    match name {
        "gravity-hold" | "gravity_hold" => Some(InitialInput::GravityHold),
        "zero" => Some(InitialInput::Zero),
        "hold" => Some(InitialInput::Hold),
        _ => None,
    }
}

/// Parses a robot-side loop: `off`, `mhat:OMEGA`, `diagonal:OMEGA`, `diagonal:KP,KD`, or a bare
/// bandwidth (the old `--servo OMEGA`, the inertia-shaped loop); `None` is `off`.
pub fn parse_robot_side_loop(s: &str) -> Result<Option<RobotSideLoop>, String> {
    RobotSideLoop::parse(s)
}

/// `VISCOUS,COULOMB` friction from two numbers.
pub fn friction_from(v: &[f64]) -> Result<JointFriction, Error> {
    match v {
        [viscous, coulomb] => {
            let f = JointFriction {
                viscous: *viscous,
                coulomb: *coulomb,
            };
            f.validate()?;
            Ok(f)
        }
        _ => Err(Error::Usage(format!(
            "--plant-friction takes VISCOUS,COULOMB (two numbers), got {} value(s)",
            v.len()
        ))),
    }
}

/// `JOINT,NM,T0,T1` push from four numbers (the joint a whole number, 0-based).
pub fn push_from(v: &[f64]) -> Result<Push, Error> {
    match v {
        [j, nm, t0, t1] => {
            if !(j.is_finite() && *j >= 0.0 && j.fract() == 0.0 && *j < 64.0) {
                return Err(Error::Usage(format!(
                    "--push: joint `{j}` must be a 0-based joint index"
                )));
            }
            Ok(Push {
                joint: *j as usize,
                torque: *nm,
                t0: *t0,
                t1: *t1,
            })
        }
        _ => Err(Error::Usage(format!(
            "--push takes JOINT,NM,T0,T1 (four numbers), got {} value(s)",
            v.len()
        ))),
    }
}

/// The gain of `--integral` (integral action on the measured error,
/// [`symdyn_controller::integral`]): a number k_I (1/s³) or `auto`, a third of the loop's
/// integral gain margin at the run's gains and D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegralGain {
    /// A third of [`symdyn_controller::integral::min_integral_margin`].
    Auto,
    /// This k_I (1/s³, finite, ≥ 0).
    Value(f64),
}

impl IntegralGain {
    /// `auto` or a finite non-negative number.
    pub fn parse(s: &str) -> Result<IntegralGain, String> {
        if s == "auto" {
            return Ok(IntegralGain::Auto);
        }
        match s.parse::<f64>() {
            Ok(k) if k.is_finite() && k >= 0.0 => Ok(IntegralGain::Value(k)),
            _ => Err(format!(
                "`{s}`: the integral gain is `auto` or a finite number ≥ 0 (1/s³)"
            )),
        }
    }
}

/// Everything a run is asked for, with `symdyn simulate`'s defaults ([`SimulateSettings::new`]);
/// the command's flags and the Python keyword arguments are these fields.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateSettings {
    /// Robot to control: a compiled-in name or a robot file (JIT), 1 to 10 joints.
    pub robot: String,
    /// Task file (default: the robot's built-in task; required for robots without one).
    pub trajectory: Option<PathBuf>,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s, at most 10 s: a command
    /// sent at t acts at t + D. With a measurement delay S the controller compensates D + S.
    pub delay: f64,
    /// Run the plain law κ(E(t)) without a predictor.
    pub no_predictor: bool,
    /// Prediction scheme.
    pub scheme: SchemeChoice,
    /// Evaluate κ at the start of each hold interval instead of its middle (re-simulation only).
    pub no_midpoint: bool,
    /// The incremental predictor's tolerance (rad; `None`: its default). Needs
    /// [`SchemeChoice::Incremental`].
    pub incremental_tolerance: Option<f64>,
    /// The incremental predictor's refresh period (steps; `None`: its default). Needs
    /// [`SchemeChoice::Incremental`].
    pub incremental_refresh: Option<usize>,
    /// Also run the full re-simulation at every step and report the incremental predictor's
    /// largest gap to it (`summary.json`'s `incremental.max_audited`). Needs
    /// [`SchemeChoice::Incremental`].
    pub incremental_audit: bool,
    /// α: none (the default: 3 with a predictor, 30 without), one value for every joint, or one
    /// per joint.
    pub alpha: Vec<f64>,
    /// β: none (as α), one value, or one per joint.
    pub beta: Vec<f64>,
    /// Simulated time (s); the summary's error window is its last second.
    pub duration: f64,
    /// Input over `[−D, 0)` (and whether the plant compensates its gravity); `None`: the
    /// paper's `zero` (no control torque before D, gravity compensated by the robot), or `hold`
    /// with a robot-side loop (the loop holds the pose until the first command).
    pub initial: Option<InitialInput>,
    /// The plant's dynamics: another compiled-in robot or a robot file (default: the model's).
    pub plant_model: Option<String>,
    /// Relative error of every plant link's mass, centre of mass and inertia (0 … 0.5).
    pub param_error: f64,
    /// Unmodelled point mass at the plant's last link frame (kg).
    pub payload: f64,
    /// When the payload is picked up (s); `None`: carried from the start.
    pub payload_at: Option<f64>,
    /// Viscous and Coulomb friction on every plant joint, unknown to the controller.
    pub plant_friction: Option<JointFriction>,
    /// A step external torque on one plant joint.
    pub push: Option<Push>,
    /// Encoder resolution of the measured angles (rad).
    pub encoder_resolution: Option<f64>,
    /// Series elastic actuators between the plant's motors and links, with the robot's torque
    /// loop closed on the springs ([`symdyn_controller::sea`]), unknown to the controller; the
    /// plant friction is then the gearboxes'.
    pub plant_sea: Option<symdyn_controller::sea::SeriesElastic>,
    /// Resolution of the torque sensors behind the reported effort (N·m).
    pub torque_sensor_resolution: Option<f64>,
    /// Standard deviation of the torque sensors' noise (N·m), seeded by `seed`.
    pub torque_sensor_noise: f64,
    /// The open-loop ablation: the commands from the model alone (the measured state is never
    /// read; with the disturbance estimate only the estimate reads it).
    pub open_loop: bool,
    /// Time constant of the plant's first-order torque loop (s).
    pub torque_lag: Option<f64>,
    /// Estimate a constant unmodelled torque and compensate it in the predictor and the law.
    pub disturbance_estimate: bool,
    /// Time constant of the disturbance estimate's filter (s).
    pub disturbance_filter: f64,
    /// Plant masses and inertias relative to the model (model mismatch).
    pub mass_scale: f64,
    /// The plant's actual delay (s), if not D (a multiple of 1 ms).
    pub plant_delay: Option<f64>,
    /// Standard deviation of the angle measurement noise (rad; velocity noise is 10× in rad/s).
    pub noise: f64,
    /// Seed of the measurement noise, of the parameter errors, of the network's draws and of
    /// the torque sensors' noise.
    pub seed: u64,
    /// The joint loop on the robot's side of the delay that executes the commands; `None`
    /// (default): torque mode, the paper's setting.
    pub robot_side_loop: Option<RobotSideLoop>,
    /// Integral action on the measured error, added to the law at the predicted state (torque
    /// mode only); `None` (default): none, the paper's law.
    pub integral: Option<IntegralGain>,
    /// The smallest network delay D_net_min (s); each command's network delay is uniform on
    /// `[network_delay, network_delay + delay_jitter]`, which must lie within D.
    pub network_delay: f64,
    /// The width of the network delay's distribution (s).
    pub delay_jitter: f64,
    /// The probability that a command is lost (`[0, 1)`); the robot holds the last one.
    pub packet_loss: f64,
    /// Measurement delay S (s, a whole number of samples): the controller reads the state of
    /// t − S and compensates D + S.
    pub measurement_delay: f64,
    /// The robot's limit on the rate of change of the applied torque (N·m/s, every joint),
    /// unknown to the controller.
    pub command_rate_limit: Option<f64>,
}

impl SimulateSettings {
    /// `symdyn simulate --delay DELAY` with every other flag at its default.
    pub fn new(delay: f64) -> SimulateSettings {
        SimulateSettings {
            robot: "baxter_left".into(),
            trajectory: None,
            delay,
            no_predictor: false,
            scheme: SchemeChoice::Resim,
            no_midpoint: false,
            incremental_tolerance: None,
            incremental_refresh: None,
            incremental_audit: false,
            alpha: Vec::new(),
            beta: Vec::new(),
            duration: TASK_DURATION,
            initial: None,
            plant_model: None,
            param_error: 0.0,
            payload: 0.0,
            payload_at: None,
            plant_friction: None,
            push: None,
            encoder_resolution: None,
            plant_sea: None,
            torque_sensor_resolution: None,
            torque_sensor_noise: 0.0,
            open_loop: false,
            torque_lag: None,
            disturbance_estimate: false,
            disturbance_filter: symdyn_controller::DEFAULT_FILTER,
            mass_scale: 1.0,
            plant_delay: None,
            noise: 0.0,
            seed: 1,
            robot_side_loop: None,
            integral: None,
            network_delay: 0.0,
            delay_jitter: 0.0,
            packet_loss: 0.0,
            measurement_delay: 0.0,
            command_rate_limit: None,
        }
    }

    /// Every file the run reads: the task file, and the robot files (and the URDFs they point
    /// at) of the robot and of the plant. An output of the run must replace none of them and an
    /// output folder must hold none ([`crate::output`]).
    pub fn inputs(&self) -> crate::output::Inputs {
        let mut inputs = crate::output::Inputs::new();
        if let Some(t) = &self.trajectory {
            inputs.add(t);
        }
        for name in std::iter::once(&self.robot).chain(&self.plant_model) {
            // An unknown robot is the run's own error, reported where it is resolved.
            if let Ok(sel) = crate::source::select(name) {
                inputs.add_selected(&sel);
            }
        }
        inputs
    }

    /// The run's settings (the delay and plant settings are validated by the run itself).
    pub fn run_settings<const N: usize>(&self) -> Result<RunSettings<N>, Error> {
        let default_gain = if self.no_predictor {
            NO_PREDICTOR_GAIN
        } else {
            PREDICTOR_GAIN
        };
        let gains = gains_from(&self.alpha, &self.beta, default_gain)?;
        check_duration(self.duration)?;
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return Err(Error::Usage(format!(
                "--noise {} must be a non-negative number",
                self.noise
            )));
        }
        let mut s = RunSettings::new(self.delay, gains);
        s.duration = self.duration;
        s = s.with_robot_side_loop(self.robot_side_loop);
        if let Some(i) = self.initial {
            s.initial_input = i;
        }
        s.predictor = scheme::predictor(self)?;
        s.mass_scale = self.mass_scale;
        s.plant_delay = self.plant_delay;
        s.torque_lag = self.torque_lag;
        s.disturbance_estimate = self.disturbance_estimate.then_some(self.disturbance_filter);
        s.open_loop = self.open_loop;
        s.integral = self.integral_action(&gains)?;
        s.effects = PlantEffects {
            friction: self.plant_friction,
            push: self.push,
            encoder_resolution: self.encoder_resolution,
            sea: self.checked_sea(N)?,
            torque_sensor: self.torque_sensor()?,
        };
        s.effects.validate(N)?;
        if let Some(t) = self.payload_at
            && !(t.is_finite() && t >= 0.0 && self.payload > 0.0)
        {
            return Err(Error::Usage(format!(
                "--payload-at {t} needs a time ≥ 0 s and a --payload > 0"
            )));
        }
        s.network = self.network()?;
        s.measurement_delay = self.checked_measurement_delay()?;
        s.command_rate_limit = self.command_rate_limit;
        if let Some(l) = self.command_rate_limit
            && !(l.is_finite() && l > 0.0)
        {
            return Err(Error::Usage(format!(
                "--command-rate-limit {l} N·m/s must be a positive number"
            )));
        }
        s.noise = (self.noise > 0.0).then_some(Noise {
            q_std: self.noise,
            qd_std: 10.0 * self.noise,
            seed: self.seed,
        });
        Ok(s)
    }
}

/// Gains of `N` joints from `--alpha`/`--beta` lists (none, one, or one per joint).
pub fn gains_from<const N: usize>(
    alpha: &[f64],
    beta: &[f64],
    default: f64,
) -> Result<Gains<N>, Error> {
    fn expand<const N: usize>(
        v: &[f64],
        fallback: [f64; N],
        name: &str,
    ) -> Result<[f64; N], Error> {
        match v.len() {
            0 => Ok(fallback),
            1 => Ok([v[0]; N]),
            n if n == N => Ok(v.try_into().expect("N values")),
            n => Err(Error::Usage(format!(
                "--{name} takes one value or {N} comma-separated values (one per joint), got {n}"
            ))),
        }
    }
    let a = expand(alpha, [default; N], "alpha")?;
    let b = expand(beta, a, "beta")?;
    Ok(Gains::new(a, b)?)
}

/// A run's duration: at least one sampling period (a shorter run has no sample after t = 0
/// and an empty summary window, so its summary would say nothing), at most 600 s.
pub fn check_duration(d: f64) -> Result<(), Error> {
    let ts = symdyn_experiments::PAPER_TS;
    if d.is_finite() && d >= ts && d <= symdyn_experiments::MAX_DURATION {
        Ok(())
    } else {
        Err(Error::Usage(format!(
            "--duration {d:?} must be a number of seconds from one sampling period ({ts} s) \
             to {}",
            symdyn_experiments::MAX_DURATION
        )))
    }
}

/// The task of a run: the task file of `settings`, or the robot's built-in task.
pub fn task<const N: usize, R: Robot<N>>(
    robot: &R,
    trajectory: Option<&std::path::Path>,
) -> Result<symdyn_controller::QuinticTrajectory<N>, Error> {
    let (names, limits) = (robot.joint_names(), robot.limits());
    Ok(match trajectory {
        Some(path) => symdyn_experiments::load_task(path, names, limits)?,
        None => symdyn_experiments::default_task(robot.name(), names, limits)?,
    })
}

/// The run of `symdyn simulate` on the `N`-joint `robot`: validates everything (task, delay
/// grid, gains, plant settings), then simulates.
pub fn simulate_run<const N: usize, R: Robot<N>>(
    robot: &R,
    settings: &SimulateSettings,
) -> Result<symdyn_experiments::Run<N>, Error> {
    let run = settings.run_settings::<N>()?;
    let task = task(robot, settings.trajectory.as_deref())?;
    let (plant, after, spec) = crate::plant::resolve::<N>(robot.name(), settings)?;
    let after = after.as_ref().map(|(t, p)| (*t, p.as_ref()));
    Ok(match &plant {
        Some(p) => {
            symdyn_experiments::simulate_task_switched(robot, p.as_ref(), after, spec, &task, &run)?
        }
        None => symdyn_experiments::simulate_task_switched(robot, robot, after, spec, &task, &run)?,
    })
}

/// A run with its joint count erased, for callers that pick the robot at run time (the Python
/// package): the summary as `symdyn simulate` prints it, and the samples as columns.
pub struct Simulation {
    /// The run as JSON: `robot`, `ts`, `delay_margin_without_predictor`, `plant`, `summary`.
    pub report: serde_json::Value,
    /// Joint names, base to tip.
    pub joint_names: Vec<String>,
    /// Sample times (s), one per control period.
    pub t: Vec<f64>,
    /// `(name, values)` of each per-joint series of [`symdyn_controller::Sample`] (`q`, `qd`,
    /// `q_des`, `qd_des`, `e1`, `tau_cmd`, `tau`, `q_pred`, `effort`), row-major samples ×
    /// joints.
    pub series: Vec<(&'static str, Vec<f64>)>,
}

impl Simulation {
    /// The columns of `run` on joints `names`.
    pub fn from_run<const N: usize>(
        run: &symdyn_experiments::Run<N>,
        names: &[&str; N],
    ) -> Result<Self, Error> {
        let s = &run.samples;
        let col = |f: fn(&symdyn_controller::Sample<N>) -> &[f64; N]| -> Vec<f64> {
            s.iter().flat_map(|x| *f(x)).collect()
        };
        Ok(Simulation {
            report: serde_json::to_value(run).map_err(|e| Error::Usage(e.to_string()))?,
            joint_names: names.iter().map(|n| n.to_string()).collect(),
            t: s.iter().map(|x| x.t).collect(),
            series: vec![
                ("q", col(|x| &x.q)),
                ("qd", col(|x| &x.qd)),
                ("q_des", col(|x| &x.q_des)),
                ("qd_des", col(|x| &x.qd_des)),
                ("e1", col(|x| &x.e1)),
                ("tau_cmd", col(|x| &x.tau_cmd)),
                ("tau", col(|x| &x.tau)),
                ("q_pred", col(|x| &x.q_pred)),
                ("effort", col(|x| &x.effort)),
            ],
        })
    }
}

/// One run of the arm `settings.robot` (a compiled-in robot or a robot file, 1 to 10 joints),
/// returned as columns.
pub fn simulate(settings: &SimulateSettings) -> Result<Simulation, Error> {
    crate::with_any_arm!(&settings.robot, |r| {
        simulate_run(r, settings).and_then(|run| Simulation::from_run(&run, r.joint_names()))
    })
}
