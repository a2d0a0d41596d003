//! Feedback through the delay that survives (an extension beyond the paper). Baxter, D = 1 s, torque mode (the
//! firmware compensates gravity with the *nominal* model, no control torque before D:
//! [`InitialInput::Zero`]), no joint servo, the measured state fed back through the delay. Every
//! case (a plant the controller does not know) against every method (a column):
//!
//! * `paper`: the nominal model, nothing else.
//! * `paper + d̂ 1-step`: the one-step estimate of [`symdyn_controller::DisturbanceObserver`] (T_f 0.5 s).
//! * `paper + observer`: the prediction-error observer ([`symdyn_controller::observer`],
//!   T_f = 6D/π from its delay margin).
//! * `identified`: the controller's model identified on the plant (excitation designed on the
//!   nominal regressor, torques measured on the *plant* with Gaussian noise σ, base parameters and
//!   viscous + Coulomb friction by least squares, a physically consistent robot file,
//!   `symdyn_identify`), evaluated by the numeric reference with the identified friction
//!   ([`JointFriction`]) under the firmware's nominal gravity compensation ([`FirmwareGravity`]).
//!   Only plant data enter: this is the `excite → measure → identify` workflow.
//! * `identified + observer`: both.
//!
//! The pick-up case identifies the arm before the pick-up (the payload is unknown until it is
//! picked up); its plant switches to the loaded arm at `t = at` ([`Pickup`]).
//!
//! # Results (release build, `examples/robust_table.rs`)
//!
//! max |e₁| over the last second (rad), D = 1 s, identification data 30 s at 100 Hz with torque
//! noise σ = 0.01 N·m (`abort@t`: the e-stop at π rad):
//!
//! | case                       | paper     | + d̂ 1-step | + observer | identified | identified + obs. | exact (ref) |
//! |----------------------------|-----------|------------|------------|------------|-------------------|-------------|
//! | viscous 0.1 + Coulomb 0.1  | abort@5.5 | abort@4.1  | abort@5.4  | 5.28e-2    | 5.26e-2           | 5.09e-2     |
//! | viscous 0.1                | 5.12e-1   | abort@5.6  | 5.17e-1    | 8.68e-4    | 1.83e-3           | 4.86e-5     |
//! | Coulomb 0.1                | 1.38      | abort@4.1  | 1.82       | 1.56e-1    | 1.50e-1           | 1.30e-1     |
//! | params ±10 % seed 1        | abort@1.9 | abort@1.8  | abort@1.9  | 2.34e-3    | 2.08e-1           | 2.37e-4     |
//! | params ±10 % seed 2        | abort@1.9 | abort@1.7  | abort@1.9  | 4.76e-3    | 3.80e-2           | 1.19e-4     |
//! | params ±10 % seed 3        | abort@1.2 | abort@1.2  | abort@1.2  | 1.04e-2    | 6.65e-2           | 2.53e-4     |
//! | params ±10 % seed 4        | abort@1.8 | abort@2.9  | abort@1.8  | 4.22e-3    | 1.87e-2           | 1.76e-4     |
//! | params ±10 % seed 5        | abort@2.6 | abort@2.5  | abort@2.7  | 1.18e-3    | 4.46e-3           | 1.32e-4     |
//! | payload 0.5 kg             | 1.41      | abort@4.8  | abort@5.8  | 1.52e-3    | 7.56e-3           | 1.39e-4     |
//! | pick up 0.05 kg at 3 s     | 1.87e-1   | 6.45e-2    | 1.89e-1    | 1.87e-1    | 1.92e-1           | 1.87e-1     |
//! | pick up 0.1 kg at 3 s      | 3.16e-1   | 1.00e-1    | 1.91e-1    | 3.13e-1    | 1.93e-1           | 3.16e-1     |
//! | pick up 0.2 kg at 3 s      | 7.11e-1   | 6.95e-1    | 4.70e-1    | 7.12e-1    | 4.67e-1           | 7.11e-1     |
//! | pick up 1 kg at 3 s        | abort@4.5 | abort@4.2  | abort@4.5  | abort@4.6  | abort@4.6         | abort@4.5   |
//!
//! With σ = 0.1 N·m the identified column is 2.5e-1, 2.5e-1, 4.5e-1, 2.0e-1, 1.2e-2 (params) and
//! 2.1e-2 (payload): the identified model is the method, and its accuracy is the limit.
//!
//! What is out of reach, and why: (1) a step torque change at t₀ is answered at t₀ + D at the
//! earliest, so over `[t₀, t₀ + D]` every causal controller leaves the same free response,
//! ≈ ½ M⁻¹Δd D² — for the 1 kg pick-up 3.5 rad at D = 1 s (0.87 at 0.5 s, 0.14 at 0.2 s): the
//! e-stop at π is unavoidable; (2) an integral estimate through the delay is stable only for
//! `T_f > 2D/π` and settles in several `T_f`, ≈ 10 s at D = 1 s, longer than the 4 s the pick-up
//! case leaves; (3) Coulomb friction on Baxter's light wrist: the smooth sign that keeps the
//! predictor's RK4 stable at Ts = 10 ms differs from the plant's sign by up to c near every
//! velocity reversal, ≈ 10 rad/s² on a 0.01 kg·m² link — even the exact model gives 0.13 rad.

use serde::Serialize;
use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::observer::filter_for_delay;
use symdyn_controller::perturb::{perturbed, with_payload};
use symdyn_controller::plant::Adjusted;
use symdyn_controller::robust::{COULOMB_SMOOTHING, FirmwareGravity, JointFriction};
use symdyn_controller::{
    ControlError, InitialInput, QuinticTrajectory, Scheme, Summary, simulate_plant,
};
use symdyn_identify::TrajectoryPoint;
use symdyn_model::{Drive, Model};
use symdyn_runtime::{AnyRobot, Robot};

use crate::run::RunSettings;

mod identified;
pub mod incremental;
mod pickup;

pub use identified::{IdentifiedModel, excitation, identify_plant};
pub use pickup::Pickup;

/// A plant the controller does not know: a row of the table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Case {
    /// The same viscous (N·m·s/rad) and Coulomb (N·m) friction on every joint.
    Friction(f64, f64),
    /// Inertial-parameter errors up to ±frac, seeded.
    ParamError(f64, u64),
    /// A point mass at the last link (kg) from the start.
    Payload(f64),
    /// A point mass (kg) picked up at a time (s).
    Pickup(f64, f64),
}

impl Case {
    /// The rows of the target.
    pub fn targets() -> Vec<Case> {
        let mut v = vec![Case::Friction(0.1, 0.1)];
        v.extend((1..=5).map(|s| Case::ParamError(0.1, s)));
        v.push(Case::Payload(0.5));
        v.push(Case::Pickup(1.0, 3.0));
        v
    }

    /// A short description.
    pub fn label(&self) -> String {
        match self {
            Case::Friction(v, c) => format!("viscous {v} + Coulomb {c}"),
            Case::ParamError(f, s) => format!("params ±{:.0} % seed {s}", f * 100.0),
            Case::Payload(kg) => format!("payload {kg} kg"),
            Case::Pickup(kg, at) => format!("pick up {kg} kg at {at} s"),
        }
    }

    /// Simulated time: 8 s for the pick-up, the task's 6 s otherwise.
    pub fn duration(&self) -> f64 {
        match self {
            Case::Pickup(..) => 8.0,
            _ => crate::TASK_DURATION,
        }
    }

    /// The plant before (and, for a pick-up, after) the change.
    pub fn plants(&self, nominal: &Model) -> Result<(Model, Option<Model>), ControlError> {
        Ok(match *self {
            Case::Friction(v, c) => {
                let mut m = nominal.clone();
                for i in 0..m.dof() {
                    let drive = Drive {
                        viscous: v,
                        coulomb: c,
                        ..m.joints()[i].drive
                    };
                    m = m.with_drive(i, drive);
                }
                (m, None)
            }
            Case::ParamError(f, s) => (perturbed(nominal, f, s)?, None),
            Case::Payload(kg) => (with_payload(nominal, kg)?, None),
            Case::Pickup(kg, _) => (nominal.clone(), Some(with_payload(nominal, kg)?)),
        })
    }
}

/// A way of running the controller: a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Method {
    /// The nominal model.
    Paper,
    /// The nominal model and the one-step d̂.
    PaperOneStep,
    /// The nominal model and the prediction-error observer.
    PaperObserver,
    /// The model identified on the plant.
    Identified,
    /// The identified model and the prediction-error observer.
    IdentifiedObserver,
    /// Reference, not a causal method: the plant's own model (before a pick-up), friction
    /// included; what an exact model gives in the same loop.
    Exact,
}

impl Method {
    /// Every column.
    pub const ALL: [Method; 6] = [
        Method::Paper,
        Method::PaperOneStep,
        Method::PaperObserver,
        Method::Identified,
        Method::IdentifiedObserver,
        Method::Exact,
    ];

    /// The column name.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::PaperOneStep => "paper + d̂ 1-step",
            Method::PaperObserver => "paper + observer",
            Method::Identified => "identified",
            Method::IdentifiedObserver => "identified + observer",
            Method::Exact => "exact plant model (ref)",
        }
    }

    fn identified(&self) -> bool {
        matches!(self, Method::Identified | Method::IdentifiedObserver)
    }
}

/// What the study needs of the robot: the compiled-in nominal arm (the firmware's model and the
/// `paper` columns' model), its robot file as a [`Model`] and its base regressor.
pub struct Setup<'a, R: Robot<7>> {
    /// The nominal arm (generated code).
    pub nominal: &'a R,
    /// The compiled-in robot (base regressor and robot file text).
    pub compiled: &'static dyn AnyRobot,
    /// The nominal robot file as a model.
    pub model: &'a Model,
    /// The task.
    pub task: &'a QuinticTrajectory<7>,
    /// Torque noise σ of the identification data (N·m).
    pub sigma: f64,
    /// Duration of the excitation (s, sampled at 100 Hz).
    pub excitation_seconds: f64,
    /// The predictor of every run ([`Scheme::default`], the re-simulation, for the table; the
    /// [`incremental`] study compares [`Scheme::Incremental`] with it).
    pub scheme: Scheme,
}

/// One cell.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// The column.
    pub method: Method,
    /// The run's summary.
    pub summary: Summary,
    /// Mean wall time of one control step over the run, µs (controller and plant together
    /// divided by the samples: an upper bound on the controller's).
    pub step_us: f64,
}

/// One row.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The case.
    pub case: Case,
    /// Its label.
    pub label: String,
    /// The identification of its plant (before the pick-up).
    pub identified: Option<IdentifiedModel>,
    /// One cell per method.
    pub cells: Vec<Cell>,
}

/// The settings of one run: torque mode, D, the estimate the method asks for.
pub fn settings(delay: f64, duration: f64, method: Method) -> Result<RunSettings<7>, ControlError> {
    let mut s = RunSettings::paper(delay)?;
    s.robot_side_loop = None;
    s.initial_input = InitialInput::Zero;
    s.duration = duration;
    if method == Method::PaperOneStep {
        s.disturbance_estimate = Some(symdyn_controller::DEFAULT_FILTER);
    }
    Ok(s)
}

fn observer(method: Method) -> bool {
    matches!(method, Method::PaperObserver | Method::IdentifiedObserver)
}

/// Runs `task` with the controller's `model` and predictor `scheme` against `plant` for
/// `method` at `delay`.
pub fn run_one<M: Robot<7> + ?Sized, P: Robot<7> + ?Sized>(
    model: &M,
    plant: &P,
    task: &QuinticTrajectory<7>,
    (delay, duration): (f64, f64),
    method: Method,
    scheme: Scheme,
) -> Result<(Summary, f64), ControlError> {
    let mut s = settings(delay, duration, method)?;
    s.predictor = Some(scheme);
    let mut cfg = s.sim_config()?;
    if observer(method) {
        cfg.controller.prediction_observer = Some(filter_for_delay(delay));
    }
    let t0 = std::time::Instant::now();
    let r = simulate_plant(model, plant, task, &cfg)?;
    let us = t0.elapsed().as_secs_f64() * 1e6 / r.samples.len().max(1) as f64;
    Ok((r.summary, us))
}

/// The plant's integration step of [`settings`] (s).
fn plant_step(delay: f64) -> Result<f64, ControlError> {
    let cfg = settings(delay, 1.0, Method::Paper)?.sim_config()?;
    Ok(cfg.controller.ts() / cfg.plant_substeps as f64)
}

/// Runs one case in every method of `methods` at `delay`; `trajectory`: the excitation.
pub fn run_case<R: Robot<7>>(
    setup: &Setup<'_, R>,
    case: Case,
    methods: &[Method],
    delay: f64,
    trajectory: &[TrajectoryPoint],
) -> Result<Row, ControlError> {
    let (before, after) = case.plants(setup.model)?;
    let identified = if methods.iter().any(Method::identified) {
        Some(identify_plant(
            setup.compiled,
            &before,
            trajectory,
            setup.sigma,
            1,
        )?)
    } else {
        None
    };
    let exact = IdentifiedModel {
        viscous: std::array::from_fn(|j| before.joints()[j].drive.viscous),
        coulomb: std::array::from_fn(|j| before.joints()[j].drive.coulomb),
        rms: 0.0,
        file_residual: 0.0,
        model: None,
    };
    let exact_r = NumericRobot::<7>::new(before.without_drives())?;
    let before_r = NumericRobot::<7>::new(before)?;
    let after_r = after.map(NumericRobot::<7>::new).transpose()?;
    let id_robot = identified
        .as_ref()
        .and_then(|i| i.model.clone())
        .map(NumericRobot::<7>::new)
        .transpose()?;
    let duration = case.duration();
    let h = plant_step(delay)?;
    let mut cells = Vec::new();
    for &method in methods {
        let plant_run = |plant: &dyn Robot<7>| -> Result<(Summary, f64), ControlError> {
            let chosen = match (&identified, &id_robot) {
                _ if method == Method::Exact => Some((&exact, &exact_r)),
                (Some(id), Some(r)) if method.identified() => Some((id, r)),
                _ => None,
            };
            match chosen {
                Some((id, r)) => {
                    let friction = JointFriction {
                        viscous: id.viscous,
                        coulomb: id.coulomb,
                        smoothing: COULOMB_SMOOTHING,
                    };
                    let with_f = Adjusted::with(r, friction);
                    let model = Adjusted::with(
                        &with_f,
                        FirmwareGravity {
                            firmware: setup.nominal,
                        },
                    );
                    let times = (delay, duration);
                    run_one(&model, plant, setup.task, times, method, setup.scheme)
                }
                None => run_one(
                    setup.nominal,
                    plant,
                    setup.task,
                    (delay, duration),
                    method,
                    setup.scheme,
                ),
            }
        };
        let (summary, step_us) = match (&after_r, case) {
            (Some(a), Case::Pickup(_, at)) => plant_run(&Pickup::new(&before_r, a, at, h))?,
            _ => plant_run(&before_r)?,
        };
        cells.push(Cell {
            method,
            summary,
            step_us,
        });
    }
    Ok(Row {
        label: case.label(),
        case,
        identified,
        cells,
    })
}

/// The target: max |e₁| over the last second (rad).
pub const TARGET: f64 = 1e-2;

/// A one-parameter family of plants, for the largest tolerated error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Family {
    /// Parameter error ±x, seed 1.
    ParamError,
    /// Viscous friction x on every joint (no Coulomb).
    Viscous,
    /// A payload of x kg from the start.
    Payload,
}

impl Family {
    fn case(&self, x: f64) -> Case {
        match self {
            Family::ParamError => Case::ParamError(x, 1),
            Family::Viscous => Case::Friction(x, 0.0),
            Family::Payload => Case::Payload(x),
        }
    }
}

/// Whether `method` meets [`TARGET`] on the plant `family(x)` at `delay`.
pub fn passes<R: Robot<7>>(
    setup: &Setup<'_, R>,
    family: Family,
    x: f64,
    method: Method,
    delay: f64,
    trajectory: &[TrajectoryPoint],
) -> Result<bool, ControlError> {
    let row = run_case(setup, family.case(x), &[method], delay, trajectory)?;
    let s = &row.cells[0].summary;
    Ok(!s.diverged && s.max_err_window.is_some_and(|e| e <= TARGET))
}

/// The largest x in `[lo, hi]` (geometric bisection, `steps` halvings of the ratio) for which
/// `method` meets the target at `delay`: `lo` if even `lo` fails (then `None`).
pub fn largest_tolerated<R: Robot<7>>(
    setup: &Setup<'_, R>,
    family: Family,
    method: Method,
    delay: f64,
    (lo, hi): (f64, f64),
    steps: usize,
    trajectory: &[TrajectoryPoint],
) -> Result<Option<f64>, ControlError> {
    if !passes(setup, family, lo, method, delay, trajectory)? {
        return Ok(None);
    }
    if passes(setup, family, hi, method, delay, trajectory)? {
        return Ok(Some(hi));
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..steps {
        let m = (a * b).sqrt();
        if passes(setup, family, m, method, delay, trajectory)? {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(Some(a))
}
