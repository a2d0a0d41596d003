//! One closed-loop run of the delay controller (`symdyn simulate`, `symdyn.simulate`): typed
//! settings with the command's defaults, the run on any compiled-in arm, and its samples as
//! columns for callers that pick the robot at run time.

use std::path::PathBuf;

use symdyn_controller::sim::Noise;
use symdyn_controller::{Gains, InitialInput, Scheme, ServoSettings};
use symdyn_experiments::{NO_PREDICTOR_GAIN, PREDICTOR_GAIN, RunSettings, TASK_DURATION};
use symdyn_generated::{InverseDynamics, Robot};

use crate::Error;

/// The prediction scheme of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SchemeChoice {
    /// Anchored re-simulation from the measured state (default).
    #[default]
    Resim,
    /// The paper's Eq. (9) taken literally (unstable for large D; for comparison).
    Eq9,
    /// Smith-predictor-style: the model linearized at the measured state (a baseline).
    Linear,
}

impl SchemeChoice {
    /// The choice of a name: `resim`, `eq9` or `linear`.
    pub fn from_name(name: &str) -> Option<SchemeChoice> {
        match name {
            "resim" => Some(SchemeChoice::Resim),
            "eq9" => Some(SchemeChoice::Eq9),
            "linear" => Some(SchemeChoice::Linear),
            _ => None,
        }
    }
}

/// Input over `[−D, 0)` by name: `gravity-hold`, `zero` or `hold`.
pub fn initial_input_from_name(name: &str) -> Option<InitialInput> {
    match name {
        "gravity-hold" | "gravity_hold" => Some(InitialInput::GravityHold),
        "zero" => Some(InitialInput::Zero),
        "hold" => Some(InitialInput::Hold),
        _ => None,
    }
}

/// The robot's joint servo in a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ServoChoice {
    /// Torque mode.
    Off,
    /// The joint servo at this bandwidth (rad/s).
    Omega(f64),
}

impl ServoChoice {
    /// Parses `off` or a positive, finite bandwidth (the firmware's rate is checked by the run).
    pub fn parse(s: &str) -> Result<ServoChoice, String> {
        if s == "off" {
            return Ok(ServoChoice::Off);
        }
        let w: f64 = s
            .parse()
            .map_err(|_| format!("`{s}` is neither `off` nor a bandwidth in rad/s"))?;
        ServoSettings::new(w)
            .map(|_| ServoChoice::Omega(w))
            .map_err(|e| e.to_string())
    }
}

/// Everything a run is asked for, with `symdyn simulate`'s defaults ([`SimulateSettings::new`]);
/// the command's flags and the Python keyword arguments are these fields.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateSettings {
    /// Compiled-in robot to control, 6 or 7 joints.
    pub robot: String,
    /// Task file (default: the robot's built-in task; required for robots without one).
    pub trajectory: Option<PathBuf>,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s, at most 10 s.
    pub delay: f64,
    /// Run the plain law κ(E(t)) without a predictor.
    pub no_predictor: bool,
    /// Prediction scheme.
    pub scheme: SchemeChoice,
    /// Evaluate κ at the start of each hold interval instead of its middle (re-simulation only).
    pub no_midpoint: bool,
    /// α: none (the default: 3 with a predictor, 30 without), one value for every joint, or one
    /// per joint.
    pub alpha: Vec<f64>,
    /// β: none (as α), one value, or one per joint.
    pub beta: Vec<f64>,
    /// Simulated time (s); the summary's error window is its last second.
    pub duration: f64,
    /// Input over `[−D, 0)` (and whether the plant compensates its gravity).
    pub initial: InitialInput,
    /// The plant's dynamics: another compiled-in robot or a robot file (default: the model's).
    pub plant_model: Option<String>,
    /// Relative error of every plant link's mass, centre of mass and inertia (0 … 0.5).
    pub param_error: f64,
    /// Unmodelled point mass at the plant's last link frame (kg).
    pub payload: f64,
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
    /// Seed of the measurement noise and of the parameter errors.
    pub seed: u64,
    /// The robot's joint servo; `None`: on at its default bandwidth with the re-simulation
    /// predictor and [`InitialInput::Hold`], else off.
    pub servo: Option<ServoChoice>,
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
            alpha: Vec::new(),
            beta: Vec::new(),
            duration: TASK_DURATION,
            initial: InitialInput::Hold,
            plant_model: None,
            param_error: 0.0,
            payload: 0.0,
            torque_lag: None,
            disturbance_estimate: false,
            disturbance_filter: symdyn_controller::disturbance::DEFAULT_FILTER,
            mass_scale: 1.0,
            plant_delay: None,
            noise: 0.0,
            seed: 1,
            servo: None,
        }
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
        s.initial_input = self.initial;
        s.predictor = match (self.no_predictor, self.scheme) {
            (true, _) => None,
            (false, SchemeChoice::Resim) => Some(Scheme::Resimulation {
                substeps: 1,
                midpoint: !self.no_midpoint,
            }),
            (false, SchemeChoice::Eq9) => Some(Scheme::Eq9),
            (false, SchemeChoice::Linear) => Some(Scheme::Linear),
        };
        s.mass_scale = self.mass_scale;
        s.plant_delay = self.plant_delay;
        s.torque_lag = self.torque_lag;
        s.disturbance_estimate = self.disturbance_estimate.then_some(self.disturbance_filter);
        s.servo = match self.servo {
            Some(ServoChoice::Off) => None,
            Some(ServoChoice::Omega(w)) => Some(ServoSettings::new(w)?),
            // The default where it applies: the servo needs the re-simulation predictor and the
            // robot holding its pose before the first command.
            None => (matches!(s.predictor, Some(Scheme::Resimulation { .. }))
                && s.initial_input == InitialInput::Hold)
                .then(ServoSettings::default),
        };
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

/// A run's duration: positive, at most 600 s.
pub fn check_duration(d: f64) -> Result<(), Error> {
    if d.is_finite() && d > 0.0 && d <= 600.0 {
        Ok(())
    } else {
        Err(Error::Usage(format!(
            "--duration {d} must be a positive number of seconds, at most 600"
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
    let (plant, spec) = crate::plant::resolve::<N>(robot.name(), settings)?;
    Ok(match &plant {
        Some(p) => symdyn_experiments::simulate_task(robot, p.as_ref(), spec, &task, &run)?,
        None => symdyn_experiments::simulate_task(robot, robot, spec, &task, &run)?,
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
    /// `q_des`, `qd_des`, `e1`, `tau_cmd`, `tau`, `q_pred`), row-major samples × joints.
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
            ],
        })
    }
}

/// One run of the arm `settings.robot` (a compiled-in 6- or 7-joint robot), returned as columns.
pub fn simulate(settings: &SimulateSettings) -> Result<Simulation, Error> {
    crate::with_any_arm!(&settings.robot, |r| {
        simulate_run(r, settings).and_then(|run| Simulation::from_run(&run, r.joint_names()))
    })
}
