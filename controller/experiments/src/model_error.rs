//! `robustness` (the table of docs/src/guide/controller.md): every way the plant can differ
//! from the model — another robot file, inertial-parameter errors, masses, payloads, delay,
//! torque lag, noise — against every way of running the robot (torque mode from rest, held,
//! with the disturbance estimate, gravity-holding history; the joint servo, with and without
//! the estimate).

use serde::Serialize;
use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::{perturbed, with_payload};
use symdyn_controller::sim::Noise;
use symdyn_controller::{ControlError, InitialInput, QuinticTrajectory, ServoSettings, Summary};
use symdyn_runtime::Robot;

use crate::run::{PlantSpec, RunSettings, simulate_task};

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
    /// Whether the robot executes the commands with its joint servo.
    pub servo: bool,
}

/// The columns: the four torque-mode variants of before and the joint servo.
pub const MODES: [Mode; 6] = [
    mode("zero (paper)", InitialInput::Zero, false, false),
    mode("hold", InitialInput::Hold, false, false),
    mode("hold + d̂", InitialInput::Hold, true, false),
    mode("gravity-hold", InitialInput::GravityHold, false, false),
    mode("servo", InitialInput::Hold, false, true),
    mode("servo + d̂", InitialInput::Hold, true, true),
];

const fn mode(name: &'static str, initial: InitialInput, dhat: bool, servo: bool) -> Mode {
    Mode {
        name,
        initial,
        disturbance_estimate: dhat,
        servo,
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
}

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
        MassScale(1.1),
        MassScale(0.9),
        Payload(0.1),
        Payload(0.5),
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
    /// The servo's settings in the servo columns.
    pub servo: ServoSettings,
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
    }
}

/// What the rows are made from, and the servo of the servo columns.
#[derive(Clone, Copy)]
pub struct Plants<'a, const N: usize> {
    /// The controller's model as a robot file, perturbed for the parameter and payload rows.
    pub nominal: &'a symdyn_model::Model,
    /// Other robots as plants, named ([`Perturbation::Plant`] indexes them).
    pub others: &'a [(String, &'a dyn Robot<N>)],
    /// The servo's settings in the servo columns.
    pub servo: ServoSettings,
}

/// Runs every row in every mode on the `N`-joint `model` (the controller's; `plants` says what
/// the rows perturb) tracking `task` at `base` (delay, gains,
/// duration; its own initial input, estimate and servo are replaced per column of `modes`,
/// usually [`MODES`]).
pub fn model_error_study<const N: usize, R: Robot<N>>(
    model: &R,
    plants: &Plants<'_, N>,
    task: &QuinticTrajectory<N>,
    base: &RunSettings<N>,
    rows: &[Perturbation],
    modes: &[Mode],
) -> Result<ModelErrorStudy, ControlError> {
    let Plants {
        nominal,
        others,
        servo,
    } = *plants;
    let mut out = Vec::with_capacity(rows.len());
    for p in rows {
        let numeric = match p {
            Perturbation::ParamError(f, s) => Some(perturbed(nominal, *f, *s)?),
            Perturbation::Payload(kg) => Some(with_payload(nominal, *kg)?),
            _ => None,
        }
        .map(NumericRobot::<N>::new)
        .transpose()?;
        let plant: &dyn Robot<N> = match (p, &numeric) {
            (_, Some(n)) => n,
            (Perturbation::Plant(i), _) => others[*i].1,
            _ => model,
        };
        let mut cells = Vec::with_capacity(modes.len());
        for &m in modes {
            let mut s = *base;
            s.initial_input = m.initial;
            s.disturbance_estimate = m
                .disturbance_estimate
                .then_some(symdyn_controller::disturbance::DEFAULT_FILTER);
            s.servo = m.servo.then_some(servo);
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
                _ => {}
            }
            let spec = PlantSpec::nominal(plant.name());
            cells.push(simulate_task(model, plant, spec, task, &s)?.summary);
        }
        out.push(Row {
            perturbation: p.clone(),
            label: label(p, others),
            cells,
        });
    }
    Ok(ModelErrorStudy {
        robot: model.name().to_string(),
        delay: base.delay,
        modes: modes.to_vec(),
        servo,
        rows: out,
    })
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
