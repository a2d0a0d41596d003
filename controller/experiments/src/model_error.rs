//! `robustness` (the table of docs/src/guide/controller.md): every way the plant can differ from the model — another
//! robot file, inertial-parameter errors, masses, payloads (carried, or picked up mid-task),
//! friction, a push, delay, torque lag, noise — against every way of running the robot: the
//! paper's torque mode and its open-loop ablation (the same controller fed its own nominal
//! simulation, so the difference is what feedback through the delay does), held, with the
//! disturbance estimate, gravity-holding history; the robot-side loop closed, open loop and
//! with the estimate.

use rayon::prelude::*;
use serde::Serialize;
use symdyn_controller::Noise;
use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::{perturbed, with_payload};
use symdyn_controller::{
    ControlError, InitialInput, JointFriction, Push, QuinticTrajectory, RobotSideLoop, Summary,
};
use symdyn_runtime::Robot;

use crate::run::{PlantSpec, RunSettings, simulate_task_switched};

/// One way of running the robot: a column of the table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Column name.
    pub name: &'static str,
    /// Input over `[−D, 0)` (and whether the firmware compensates gravity).
    #[serde(skip)]
    pub initial: InitialInput,
    /// Whether the controller estimates a constant unmodelled torque.
    pub disturbance_estimate: bool,
    /// Whether the robot executes the commands with its robot-side loop.
    pub robot_side_loop: bool,
    /// The open-loop ablation: the commands from the model alone ([`RunSettings::open_loop`]).
    pub open_loop: bool,
}

/// The columns: the paper's torque mode and its open-loop ablation first, the torque-mode
/// variants, then the robot-side loop closed and open loop (what the predictor's feedback adds
/// on top of the undelayed loop is the difference of those two).
pub const MODES: [Mode; 8] = [
    mode(
        "paper (torque, zero)",
        InitialInput::Zero,
        false,
        false,
        false,
    ),
    mode("open loop", InitialInput::Zero, false, false, true),
    mode("hold", InitialInput::Hold, false, false, false),
    mode("hold + d̂", InitialInput::Hold, true, false, false),
    mode(
        "gravity-hold",
        InitialInput::GravityHold,
        false,
        false,
        false,
    ),
    mode("robot-side loop", InitialInput::Hold, false, true, false),
    mode(
        "robot-side loop, open loop",
        InitialInput::Hold,
        false,
        true,
        true,
    ),
    mode("robot-side loop + d̂", InitialInput::Hold, true, true, false),
];

const fn mode(
    name: &'static str,
    initial: InitialInput,
    dhat: bool,
    robot_side_loop: bool,
    open_loop: bool,
) -> Mode {
    Mode {
        name,
        initial,
        disturbance_estimate: dhat,
        robot_side_loop,
        open_loop,
    }
}

/// What differs from the model in one row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Perturbation {
    /// Nothing.
    Exact,
    /// Another robot as the plant (index into the `others` argument).
    Plant(usize),
    /// Inertial-parameter errors ±frac with a seed.
    ParamError(f64, u64),
    /// Every mass and inertia × k.
    MassScale(f64),
    /// A point mass at the last link (kg).
    Payload(f64),
    /// The plant's delay relative to D.
    DelayFactor(f64),
    /// A first-order torque loop (s).
    TorqueLag(f64),
    /// Angle noise (rad; 10× in rad/s).
    Noise(f64),
    /// Viscous (N·m·s/rad) and Coulomb (N·m) friction on every joint.
    Friction(f64, f64),
    /// A point mass at the last link (kg) picked up at a time (s); the run lasts
    /// [`PICKUP_TAIL`] s beyond it (at least the base duration).
    PickUp(f64, f64),
    /// A step torque (N·m) on a joint (0-based) over `[t0, t1)` s.
    Push(usize, f64, f64, f64),
}

/// How long a pick-up row runs past the pick-up (s): 1 kg at 3 s runs 8 s.
pub const PICKUP_TAIL: f64 = 5.0;

/// The table's rows, with one [`Perturbation::Plant`] row per other plant (`others` of them).
pub fn default_rows(others: usize) -> Vec<Perturbation> {
    use Perturbation::*;
    let mut rows = vec![Exact];
    rows.extend((0..others).map(Plant));
    rows.extend([
        ParamError(0.03, 1),
        ParamError(0.03, 2),
        ParamError(0.1, 1),
        ParamError(0.1, 2),
        ParamError(0.1, 3),
        ParamError(0.1, 4),
        ParamError(0.1, 5),
        MassScale(1.1),
        MassScale(0.9),
        Payload(0.1),
        Payload(0.5),
        PickUp(1.0, 3.0),
        Friction(0.1, 0.1),
        Push(1, 5.0, 3.0, 4.0),
        DelayFactor(1.05),
        DelayFactor(0.95),
        TorqueLag(0.01),
        Noise(5e-4),
    ]);
    rows
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// What differs.
    pub perturbation: Perturbation,
    /// Its description.
    pub label: String,
    /// One summary per mode (column).
    pub cells: Vec<Summary>,
}

/// The table: [`MODES`] as columns, one [`Row`] per perturbation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelErrorStudy {
    /// The robot.
    pub robot: String,
    /// D (s).
    pub delay: f64,
    /// The columns.
    pub modes: Vec<Mode>,
    /// The robot-side loop of the robot-side-loop columns.
    pub robot_side_loop: RobotSideLoop,
    /// The rows.
    pub rows: Vec<Row>,
}

fn label<const N: usize>(p: &Perturbation, others: &[(String, &dyn Robot<N>)]) -> String {
    match p {
        Perturbation::Exact => "exact model".into(),
        Perturbation::Plant(i) => format!("plant = {}", others[*i].0),
        Perturbation::ParamError(f, s) => format!("param error ±{:.0} %, seed {s}", f * 100.0),
        Perturbation::MassScale(k) => format!("masses ×{k}"),
        Perturbation::Payload(kg) => format!("payload {kg} kg"),
        Perturbation::DelayFactor(k) => format!("delay {:+.0} %", (k - 1.0) * 100.0),
        Perturbation::TorqueLag(t) => format!("torque lag {} ms", t * 1e3),
        Perturbation::Noise(n) => format!("noise {} mrad", n * 1e3),
        Perturbation::Friction(v, c) => format!("friction {v} N·m·s/rad + {c} N·m"),
        Perturbation::PickUp(kg, t) => format!("{kg} kg picked up at {t} s"),
        Perturbation::Push(j, nm, t0, t1) => format!("push {nm} N·m on joint {j}, {t0}–{t1} s"),
    }
}

/// What the rows are made from, and the loop of the robot-side-loop columns.
#[derive(Clone, Copy)]
pub struct Plants<'a, const N: usize> {
    /// The controller's model as a robot file, perturbed for the parameter and payload rows.
    pub nominal: &'a symdyn_model::Model,
    /// Other robots as plants, named ([`Perturbation::Plant`] indexes them).
    pub others: &'a [(String, &'a dyn Robot<N>)],
    /// The robot-side loop of the robot-side-loop columns.
    pub robot_side_loop: RobotSideLoop,
}

/// Runs every row in every mode on the `N`-joint `model` (the controller's; `plants` says what
/// the rows perturb) tracking `task` at `base` (delay, gains,
/// duration; its own initial input, estimate, loop and open loop are replaced per column of
/// `modes`, usually [`MODES`]). The cells run in parallel (rayon), each with its own plant.
pub fn model_error_study<const N: usize, R: Robot<N>>(
    model: &R,
    plants: &Plants<'_, N>,
    task: &QuinticTrajectory<N>,
    base: &RunSettings<N>,
    rows: &[Perturbation],
    modes: &[Mode],
) -> Result<ModelErrorStudy, ControlError> {
    let cells: Vec<(usize, usize)> = (0..rows.len())
        .flat_map(|r| (0..modes.len()).map(move |m| (r, m)))
        .collect();
    let results: Vec<Result<Summary, ControlError>> = cells
        .par_iter()
        .map(|&(r, m)| cell(model, plants, task, base, &rows[r], &modes[m]))
        .collect();
    let mut results = results.into_iter();
    let mut out = Vec::with_capacity(rows.len());
    for p in rows {
        let cells = (0..modes.len())
            .map(|_| results.next().expect("one result per cell"))
            .collect::<Result<Vec<_>, _>>()?;
        out.push(Row {
            perturbation: p.clone(),
            label: label(p, plants.others),
            cells,
        });
    }
    Ok(ModelErrorStudy {
        robot: model.name().to_string(),
        delay: base.delay,
        modes: modes.to_vec(),
        robot_side_loop: plants.robot_side_loop,
        rows: out,
    })
}

/// One cell: row `p` in mode `m`.
fn cell<const N: usize, R: Robot<N>>(
    model: &R,
    plants: &Plants<'_, N>,
    task: &QuinticTrajectory<N>,
    base: &RunSettings<N>,
    p: &Perturbation,
    m: &Mode,
) -> Result<Summary, ControlError> {
    let Plants {
        nominal,
        others,
        robot_side_loop,
    } = *plants;
    let numeric = match p {
        Perturbation::ParamError(f, s) => Some(perturbed(nominal, *f, *s)?),
        Perturbation::Payload(kg) => Some(with_payload(nominal, *kg)?),
        _ => None,
    }
    .map(NumericRobot::<N>::new)
    .transpose()?;
    let after = match p {
        Perturbation::PickUp(kg, t) => {
            Some((*t, NumericRobot::<N>::new(with_payload(nominal, *kg)?)?))
        }
        _ => None,
    };
    let plant: &dyn Robot<N> = match (p, &numeric) {
        (_, Some(n)) => n,
        (Perturbation::Plant(i), _) => others[*i].1,
        _ => model,
    };
    let mut s = *base;
    s.initial_input = m.initial;
    s.disturbance_estimate = m
        .disturbance_estimate
        .then_some(symdyn_controller::DEFAULT_FILTER);
    s.robot_side_loop = m.robot_side_loop.then_some(robot_side_loop);
    s.open_loop = m.open_loop;
    match p {
        Perturbation::MassScale(k) => s.mass_scale = *k,
        Perturbation::DelayFactor(k) => s.plant_delay = Some(round_ms(k * s.delay)),
        Perturbation::TorqueLag(t) => s.torque_lag = Some(*t),
        Perturbation::Noise(n) => {
            s.noise = Some(Noise {
                q_std: *n,
                qd_std: 10.0 * n,
                seed: 1,
            })
        }
        Perturbation::Friction(v, c) => {
            s.effects.friction = Some(JointFriction {
                viscous: *v,
                coulomb: *c,
            })
        }
        Perturbation::PickUp(_, t) => s.duration = s.duration.max(t + PICKUP_TAIL),
        Perturbation::Push(joint, torque, t0, t1) => {
            s.effects.push = Some(Push {
                joint: *joint,
                torque: *torque,
                t0: *t0,
                t1: *t1,
            })
        }
        _ => {}
    }
    let spec = PlantSpec::nominal(plant.name());
    let after = after.as_ref().map(|(t, r)| (*t, r as &dyn Robot<N>));
    Ok(simulate_task_switched(model, plant, after, spec, task, &s)?.summary)
}

/// A delay rounded to the plant's 1 ms step.
fn round_ms(d: f64) -> f64 {
    (d * 1e3).round() / 1e3
}

/// The table as Markdown (as in docs/src/guide/controller.md): "stable"/"**unstable**" and
/// max |e₁| over the window, `–` where the run stopped at |e₁| > π.
pub fn markdown(study: &ModelErrorStudy) -> String {
    let mut s = format!("| plant (D = {} s, {}) |", study.delay, study.robot);
    for m in &study.modes {
        s += &format!(" {} |", m.name);
    }
    s += "\n|---|";
    s += &"---|".repeat(study.modes.len());
    s += "\n";
    for r in &study.rows {
        s += &format!("| {} |", r.label);
        for c in &r.cells {
            let verdict = if c.unstable { "**unstable**" } else { "stable" };
            let err = c.max_err_window.map_or("–".into(), |e| format!("{e:.1e}"));
            s += &format!(" {verdict} {err} |");
        }
        s += "\n";
    }
    s
}
