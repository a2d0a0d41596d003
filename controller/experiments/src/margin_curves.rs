//! The margin curves of `sweep` (feature `numeric`): the largest plant error the paper's torque
//! mode tolerates, against the delay, with and without integral action
//! ([`symdyn_controller::integral`], gain a third of its margin), and the free-fall bound of a
//! payload picked up mid-task.
//!
//! Every run is the paper's setting ([`RunSettings::paper`]: torque commands, feedback through
//! the delay, the firmware compensating gravity with the nominal model, no control torque
//! before D) on the Baxter task. "Tolerated": the run is stable (not diverged, no limit cycle)
//! and max |e₁| over the last second is at most [`TARGET`]. The largest tolerated magnitude is
//! found by geometric bisection between the family's bounds, assuming that a plant tolerated at
//! x is tolerated below x (true of every measured curve; a non-monotone family would make the
//! figure an estimate of the first failure). The runs are independent and run in parallel.
//!
//! **The pick-up bound.** A payload picked up at t₀ changes the plant's gravity by ΔG; the
//! commands acting over `[t₀, t₀ + D)` were all sent before t₀, so every causal controller leaves
//! the arm the free response `Δq ≈ ½ M⁻¹ΔG D²` over that window. Where it exceeds the e-stop
//! (π rad) no controller can recover: the tolerated mass is below `π / f₁(D)` with `f₁` the fall
//! per kg ([`fall_per_kg`]; ΔG is linear in the point mass, M⁻¹ nearly so).

use rayon::prelude::*;
use serde::Serialize;
use symdyn_controller::integral::{IntegralAction, gain_for_delay};
use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::{perturbed, with_payload};
use symdyn_controller::{
    ControlError, JointFriction, QuinticTrajectory, Summary, Trajectory, simulate_plant,
    simulate_plants,
};
use symdyn_model::Model;
use symdyn_runtime::{InverseDynamics, Robot};

use crate::run::RunSettings;

/// The target: max |e₁| over the last second (rad).
pub const TARGET: f64 = 1e-2;

/// A one-parameter family of plants the controller does not know.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Perturbation {
    /// Inertial-parameter errors up to ±x (fraction) of every link, the seeded perturbation of
    /// `--param-error`.
    ParamError,
    /// Viscous friction x (N·m·s/rad) on every joint.
    Viscous,
    /// Coulomb friction x (N·m) on every joint.
    Coulomb,
    /// A payload of x kg at the last link from the start.
    Payload,
    /// A payload of x kg picked up at [`MarginSettings::pickup_at`] (an 8 s run).
    Pickup,
}

impl Perturbation {
    /// Every family, in the figure's order.
    pub const ALL: [Perturbation; 5] = [
        Perturbation::ParamError,
        Perturbation::Viscous,
        Perturbation::Coulomb,
        Perturbation::Payload,
        Perturbation::Pickup,
    ];

    /// The name of the family (file names and CSV rows).
    pub fn name(&self) -> &'static str {
        match self {
            Perturbation::ParamError => "param_error",
            Perturbation::Viscous => "viscous",
            Perturbation::Coulomb => "coulomb",
            Perturbation::Payload => "payload",
            Perturbation::Pickup => "pickup",
        }
    }

    /// The magnitude's unit.
    pub fn unit(&self) -> &'static str {
        match self {
            Perturbation::ParamError => "fraction",
            Perturbation::Viscous => "N·m·s/rad",
            Perturbation::Coulomb => "N·m",
            Perturbation::Payload | Perturbation::Pickup => "kg",
        }
    }

    /// The bisection's bracket `[lo, hi]`.
    pub fn range(&self) -> (f64, f64) {
        match self {
            Perturbation::ParamError => (1e-4, 0.5),
            Perturbation::Viscous | Perturbation::Coulomb => (1e-4, 10.0),
            Perturbation::Payload | Perturbation::Pickup => (1e-3, 10.0),
        }
    }
}

/// The settings of [`margin_curves`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginSettings {
    /// The delays (s).
    pub delays: Vec<f64>,
    /// Halvings of the bracket's log-ratio after its ends are tried.
    pub steps: usize,
    /// Seed of the parameter errors.
    pub seed: u64,
    /// When the pick-up family picks its payload up (s).
    pub pickup_at: f64,
}

/// The default step of the delays (s).
pub const DEFAULT_DELAY_STEP: f64 = 0.2;

impl Default for MarginSettings {
    /// D = 0, 0.2, …, 1 s, six halvings (a bracket of 10⁵ ends within a factor 1.2), seed 1,
    /// pick-up at 3 s: at most 8 runs per point, 480 in all, within the budget of `sweep`
    /// (measured in docs/src/benchmarks/controller.md).
    fn default() -> Self {
        Self::with_delay_step(DEFAULT_DELAY_STEP, 1.0).expect("the default step is valid")
    }
}

impl MarginSettings {
    /// The default settings with the delays `0, step, 2·step, …` up to `max_delay` (s); an error
    /// unless `0 < step ≤ 1` and `max_delay ≥ 0` (both finite). The cost is linear in the
    /// number of delays (`step = 0.1`: twice the default's).
    pub fn with_delay_step(step: f64, max_delay: f64) -> Result<Self, ControlError> {
        if !(step > 0.0 && step <= 1.0 && max_delay >= 0.0 && max_delay.is_finite()) {
            return Err(ControlError::InvalidConfig(format!(
                "the margin curves' delay step must be in (0, 1] s and the largest delay finite \
                 and ≥ 0 (got {step} and {max_delay})"
            )));
        }
        // The grid's points as multiples of the step (no accumulated rounding), the last one
        // allowed a hair over the end, rounded to the nanosecond so that 3 × 0.2 is written 0.6.
        let count = (max_delay / step + 1e-9).floor() as usize;
        Ok(Self {
            delays: (0..=count)
                .map(|k| (k as f64 * step * 1e9).round() / 1e9)
                .collect(),
            steps: 6,
            seed: 1,
            pickup_at: 3.0,
        })
    }
}

/// One point of a curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginPoint {
    /// The family.
    pub perturbation: Perturbation,
    /// D (s).
    pub delay: f64,
    /// The integral gain k_I (1/s³), `None` for the paper's law.
    pub integral_gain: Option<f64>,
    /// The largest tolerated magnitude; `None` if even the bracket's low end fails.
    pub tolerated: Option<f64>,
    /// The smallest magnitude tried that failed (`None`: the bracket's high end passed).
    pub failed_at: Option<f64>,
    /// Runs of the bisection.
    pub runs: usize,
}

/// The pick-up's free-fall bound at one delay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PickupBound {
    /// D (s).
    pub delay: f64,
    /// ½ max|M⁻¹ΔG| D² for 1 kg (rad).
    pub fall_per_kg: f64,
    /// π / `fall_per_kg`: above this mass every causal controller reaches the e-stop (kg);
    /// `None` at D = 0.
    pub mass_bound: Option<f64>,
}

/// Everything [`margin_curves`] reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginStudy {
    /// The settings.
    pub settings: MarginSettings,
    /// The target (rad).
    pub target: f64,
    /// Every curve's points: per family and delay, the paper's law then integral action.
    pub points: Vec<MarginPoint>,
    /// The pick-up bound per delay.
    pub pickup_bound: Vec<PickupBound>,
}

/// The free response of the arm to a payload of 1 kg picked up at `at` on `task`, over a delay
/// `delay`: `½ max_i |(M_loaded⁻¹ (G_loaded − G_nominal))_i| D²` at the desired pose (rad).
pub fn fall_per_kg(
    model: &Model,
    task: &QuinticTrajectory<7>,
    at: f64,
    delay: f64,
) -> Result<f64, ControlError> {
    let q = task.sample(at).q;
    let nominal = NumericRobot::<7>::new(model.clone())?;
    let loaded = NumericRobot::<7>::new(with_payload(model, 1.0)?)?;
    let (g1, g0) = (loaded.gravity(&q), nominal.gravity(&q));
    let dg: [f64; 7] = std::array::from_fn(|i| g1[i] - g0[i]);
    // forward_dynamics(q, 0, τ) = M⁻¹(τ − G): the difference of two calls is M⁻¹ΔG.
    let a = loaded.forward_dynamics(&q, &[0.0; 7], &dg);
    let a0 = loaded.forward_dynamics(&q, &[0.0; 7], &[0.0; 7]);
    let peak = (0..7).map(|i| (a[i] - a0[i]).abs()).fold(0.0, f64::max);
    Ok(0.5 * peak * delay * delay)
}

/// Whether the summary meets the target.
fn tolerated(s: &Summary) -> bool {
    !s.unstable && s.max_err_window.is_some_and(|e| e <= TARGET)
}

/// One run of the task at `delay` against the plant `p(x)`, with integral gain `k_i`.
#[allow(clippy::too_many_arguments)]
fn passes<R: Robot<7> + ?Sized>(
    robot: &R,
    model: &Model,
    task: &QuinticTrajectory<7>,
    settings: &MarginSettings,
    p: Perturbation,
    x: f64,
    delay: f64,
    k_i: Option<f64>,
) -> Result<bool, ControlError> {
    let mut s = RunSettings::paper(delay)?;
    if p == Perturbation::Pickup {
        s.duration = 8.0;
    }
    s.integral = k_i.map(IntegralAction::new);
    s.effects.friction = match p {
        Perturbation::Viscous => Some(JointFriction {
            viscous: x,
            coulomb: 0.0,
        }),
        Perturbation::Coulomb => Some(JointFriction {
            viscous: 0.0,
            coulomb: x,
        }),
        _ => None,
    };
    let cfg = s.sim_config()?;
    let summary = match p {
        Perturbation::ParamError | Perturbation::Payload => {
            let plant = if p == Perturbation::Payload {
                with_payload(model, x)?
            } else {
                perturbed(model, x, settings.seed)?
            };
            let plant = NumericRobot::<7>::new(plant)?;
            simulate_plant(robot, &plant, task, &cfg)?.summary
        }
        Perturbation::Pickup => {
            let after = NumericRobot::<7>::new(with_payload(model, x)?)?;
            let after = Some((settings.pickup_at, &after));
            simulate_plants(robot, robot, after, task, &cfg)?.summary
        }
        Perturbation::Viscous | Perturbation::Coulomb => {
            simulate_plant(robot, robot, task, &cfg)?.summary
        }
    };
    Ok(tolerated(&summary))
}

/// The largest tolerated magnitude of `p` at `delay` by geometric bisection.
fn bisect<R: Robot<7> + ?Sized>(
    robot: &R,
    model: &Model,
    task: &QuinticTrajectory<7>,
    settings: &MarginSettings,
    (p, delay, k_i): (Perturbation, f64, Option<f64>),
) -> Result<MarginPoint, ControlError> {
    let run = |x: f64| passes(robot, model, task, settings, p, x, delay, k_i);
    let (lo, hi) = p.range();
    let mut point = MarginPoint {
        perturbation: p,
        delay,
        integral_gain: k_i,
        tolerated: None,
        failed_at: Some(lo),
        runs: 1,
    };
    if !run(lo)? {
        return Ok(point);
    }
    point.runs += 1;
    if run(hi)? {
        point.tolerated = Some(hi);
        point.failed_at = None;
        return Ok(point);
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..settings.steps {
        let m = (a * b).sqrt();
        point.runs += 1;
        if run(m)? {
            a = m;
        } else {
            b = m;
        }
    }
    point.tolerated = Some(a);
    point.failed_at = Some(b);
    Ok(point)
}

/// The margin curves of every [`Perturbation`] at every delay of `settings`, the paper's law and
/// integral action, on `robot` (the controller's model, generated code) whose robot file is
/// `model` (the plants' base), tracking `task`; and the pick-up bound.
pub fn margin_curves<R: Robot<7> + Sync + ?Sized>(
    robot: &R,
    model: &Model,
    task: &QuinticTrajectory<7>,
    settings: &MarginSettings,
) -> Result<MarginStudy, ControlError> {
    let gains = RunSettings::paper(0.0)?.gains;
    let mut jobs = Vec::new();
    for p in Perturbation::ALL {
        for &d in &settings.delays {
            // Validates the delay before any run.
            RunSettings::paper(d)?.sim_config()?;
            jobs.push((p, d, None));
            jobs.push((p, d, Some(gain_for_delay(&gains, d))));
        }
    }
    let points = jobs
        .into_par_iter()
        .map(|job| bisect(robot, model, task, settings, job))
        .collect::<Result<Vec<_>, _>>()?;
    let pickup_bound = settings
        .delays
        .iter()
        .map(|&d| {
            let fall = fall_per_kg(model, task, settings.pickup_at, d)?;
            Ok(PickupBound {
                delay: d,
                fall_per_kg: fall,
                mass_bound: (fall > 0.0).then(|| std::f64::consts::PI / fall),
            })
        })
        .collect::<Result<Vec<_>, ControlError>>()?;
    Ok(MarginStudy {
        settings: settings.clone(),
        target: TARGET,
        points,
        pickup_bound,
    })
}
