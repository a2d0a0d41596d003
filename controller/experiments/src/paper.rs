//! The paper's cases: its gains, its delays and one run per case.
//!
//! Gains. With an exact model the loop without a predictor is far more delay-tolerant than the
//! paper's hardware: at α = β = 5 its delay margin is 0.13 s (see [`symdyn_controller::analysis`]), so the
//! claim "stable at 0.01 s, unstable at 0.02 s" only reproduces with high gains.
//! * [`NO_PREDICTOR_GAIN`] (α = β = 30, margin 0.0216 s): puts the continuous-time margin between
//!   the paper's two cases once the zero-order hold's extra lag of about Ts/2 = 5 ms is added —
//!   0.01 s + 5 ms is inside the margin, 0.02 s + 5 ms is outside.
//! * [`PREDICTOR_GAIN`] (α = β = 3): the predictor removes the delay, so the gains only set the
//!   convergence after t = D (e₂ ~ e^{−3t}: below 1e-3 rad by ≈ 3.8 s, before the paper's 4 s
//!   mark) and the catch-up torque at t = D (s1 peaks at ≈ 49 of its 50 N·m with the
//!   gravity-holding history). Robustness decides against higher gains: the predicted feedback
//!   is `K e^{AD}` applied to the measured state, whose derivative gain `(α+β) + αβD` grows with
//!   D, so a delay mismatch δ acts like an uncompensated delay on a gain of `αβD`; with Baxter's
//!   own gravity compensation ±5 % delay mismatch at D = 1 s is stable at α = β = 3 and
//!   unstable at 4–5 (simulated), ±10 % mass mismatch is stable at all of them.
//!
//! Measured on the generated Baxter arm (1 kHz plant, exact model, gravity-holding history):
//! without a predictor at α = β = 30 the task is tracked at D = 0 and 0.01 s (max |e₁| over
//! 4–6 s 8e-5 and 2.7e-4 rad), a saturation-bounded limit cycle at 0.02 s (0.37 rad) and
//! diverges at 0.04 s (|e₁| > 1 rad at 0.67 s); with the predictor at α = β = 3, D = 0.8, 0.9,
//! 1.0 s settle into 1e-3 rad at 3.56, 3.70, 3.83 s. Eq. (9) fails from D = 0.3 s; the
//! re-simulation works to 2 s. See `tests/paper.rs`.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::task::{PAPER_TS, PAPER_WINDOW, TASK_DURATION};
use symdyn_controller::analysis::min_delay_margin;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, Sample, SampledDelay, Scheme, SimConfig,
    Summary, Trajectory, simulate,
};

/// α = β for the paper's no-predictor cases (see the [module documentation](self)).
pub const NO_PREDICTOR_GAIN: f64 = 30.0;
/// α = β for the paper's predictor cases (see the [module documentation](self)).
pub const PREDICTOR_GAIN: f64 = 3.0;
/// Delays of the paper's no-predictor cases (s).
pub const NO_PREDICTOR_DELAYS: [f64; 4] = [0.0, 0.01, 0.02, 0.04];
/// Delays of the paper's predictor cases (s).
pub const PREDICTOR_DELAYS: [f64; 3] = [0.8, 0.9, 1.0];

/// One experiment: a delay, with or without a predictor, and its gains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case<const N: usize> {
    /// File-friendly name, e.g. `nopred_d0.02`.
    pub name: String,
    /// Input delay D, the same in plant and controller, at the paper's Ts.
    pub delay: SampledDelay,
    /// Prediction scheme, `None` for the plain law.
    #[serde(skip)]
    pub predictor: Option<Scheme>,
    /// Gains.
    #[serde(skip)]
    pub gains: Gains<N>,
    /// Why these gains.
    pub gains_reason: String,
    /// Torque over `[−D, 0)`.
    #[serde(skip)]
    pub initial_input: InitialInput,
    /// Simulated time (s).
    pub duration: f64,
    /// Window of [`Summary::max_err_window`] (s).
    pub window: [f64; 2],
}

impl<const N: usize> Case<N> {
    /// The simulation settings of this case (1 kHz plant, exact model, no noise).
    pub fn sim_config(&self) -> SimConfig<N> {
        let mut cc = ControllerConfig::new(self.delay, self.gains);
        cc.predictor = self.predictor;
        cc.initial_input = self.initial_input;
        let mut cfg = SimConfig::new(cc, self.duration);
        cfg.window = Some(self.window);
        cfg
    }
}

/// A case's time series and summary, with the delay margin of its gains.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult<const N: usize> {
    /// The case.
    #[serde(flatten)]
    pub case: Case<N>,
    /// One sample per control period (not serialized; written as CSV).
    #[serde(skip)]
    pub samples: Vec<Sample<N>>,
    /// Figures of merit.
    pub summary: Summary,
    /// Delay margin of the gains without a predictor (s).
    #[serde(rename = "delay_margin_without_predictor")]
    pub delay_margin: f64,
}

/// The paper's seven cases for a 7-joint arm at Ts = [`PAPER_TS`]: no predictor at
/// D ∈ {0, 0.01, 0.02, 0.04} s with α = β = [`NO_PREDICTOR_GAIN`], the re-simulation predictor
/// at D ∈ {0.8, 0.9, 1.0} s with α = β = [`PREDICTOR_GAIN`]; errors over 4–6 s.
pub fn paper_cases(initial_input: InitialInput) -> Result<Vec<Case<7>>, ControlError> {
    let hi = Gains::uniform(NO_PREDICTOR_GAIN, NO_PREDICTOR_GAIN)?;
    let lo = Gains::uniform(PREDICTOR_GAIN, PREDICTOR_GAIN)?;
    let hi_reason = format!(
        "high gains: delay margin {:.4} s lies between 0.01 s and 0.02 s once the ZOH lag (≈ Ts/2) is added, reproducing the paper's onset of instability",
        min_delay_margin(&hi)
    );
    let lo_reason = String::from(
        "modest gains: the predictor removes the delay, so gains only set the post-D convergence (e₂ ~ e^(-3t), settled before 4 s) and the catch-up torque at t = D; higher gains lose robustness to a 5 % delay mismatch (predicted gain grows as αβD)",
    );
    let case = |name: String, d: f64, predictor, gains, reason: &String| {
        Ok(Case {
            name,
            delay: SampledDelay::new(d, PAPER_TS)?,
            predictor,
            gains,
            gains_reason: reason.clone(),
            initial_input,
            duration: TASK_DURATION,
            window: PAPER_WINDOW,
        })
    };
    let nopred = NO_PREDICTOR_DELAYS
        .iter()
        .map(|&d| case(format!("nopred_d{d:.2}"), d, None, hi, &hi_reason));
    let pred = PREDICTOR_DELAYS.iter().map(|&d| {
        let scheme = Some(Scheme::default());
        case(format!("pred_d{d:.2}"), d, scheme, lo, &lo_reason)
    });
    nopred.chain(pred).collect()
}

/// Runs one case.
pub fn run_case<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    case: &Case<N>,
) -> Result<CaseResult<N>, ControlError> {
    let r = simulate(robot, trajectory, &case.sim_config())?;
    Ok(CaseResult {
        case: case.clone(),
        samples: r.samples,
        summary: r.summary,
        delay_margin: min_delay_margin(&case.gains),
    })
}
