//! The paper's experiments and the studies around them, as functions returning data (the CLI
//! writes them to CSV, SVG and JSON).
//!
//! Gains. With an exact model the loop without a predictor is far more delay-tolerant than the
//! paper's hardware: at α = β = 5 its delay margin is 0.13 s (see [`symdyn_controller::margin`]), so the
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
//! without a predictor at α = β = 30 the task is tracked at D = 0 and 0.01 s (max |e₁| after 4 s
//! 8e-5 and 2.7e-4 rad), a saturation-bounded limit cycle at 0.02 s (0.37 rad) and diverges at
//! 0.04 s (|e₁| > 1 rad at 0.67 s); with the predictor at α = β = 3, D = 0.8, 0.9, 1.0 s settle
//! into 1e-3 rad at 3.56, 3.70, 3.83 s. Eq. (9) fails from D = 0.3 s; the re-simulation works to
//! 2 s. See `tests/paper.rs`.

use symdyn_runtime::Robot;

use crate::task::baxter_pick_and_place;
use symdyn_controller::margin::{DelayMargin, joint_delay_margins, min_delay_margin};
use symdyn_controller::sim::Noise;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, Sample, Scheme, SimConfig, Summary,
    Trajectory, simulate,
};

/// α = β for the paper's no-predictor cases (see the [module documentation](self)).
pub const NO_PREDICTOR_GAIN: f64 = 30.0;
/// α = β for the paper's predictor cases (see the [module documentation](self)).
pub const PREDICTOR_GAIN: f64 = 3.0;
/// Duration of the task and of the paper's runs (s).
pub const TASK_DURATION: f64 = 6.0;
/// Delays of the paper's no-predictor cases (s).
pub const NO_PREDICTOR_DELAYS: [f64; 4] = [0.0, 0.01, 0.02, 0.04];
/// Delays of the paper's predictor cases (s).
pub const PREDICTOR_DELAYS: [f64; 3] = [0.8, 0.9, 1.0];

/// One experiment: a delay, with or without a predictor, and its gains.
#[derive(Debug, Clone, PartialEq)]
pub struct Case<const N: usize> {
    /// File-friendly name, e.g. `nopred_d0.02`.
    pub name: String,
    /// Input delay D (s), the same in plant and controller.
    pub delay: f64,
    /// Prediction scheme, `None` for the plain law.
    pub predictor: Option<Scheme>,
    /// Gains.
    pub gains: Gains<N>,
    /// Why these gains.
    pub gains_reason: String,
    /// Torque over `[−D, 0)`.
    pub initial_input: InitialInput,
    /// Simulated time (s).
    pub duration: f64,
}

impl<const N: usize> Case<N> {
    /// The simulation settings of this case (1 kHz plant, exact model, no noise).
    pub fn sim_config(&self) -> SimConfig<N> {
        let mut cc = ControllerConfig::new(self.delay, self.gains);
        cc.predictor = self.predictor;
        cc.initial_input = self.initial_input;
        SimConfig::new(cc, self.duration)
    }
}

/// A case's time series and summary, with the delay margin of its gains.
#[derive(Debug, Clone)]
pub struct CaseResult<const N: usize> {
    /// The case.
    pub case: Case<N>,
    /// One sample per control period.
    pub samples: Vec<Sample<N>>,
    /// Figures of merit.
    pub summary: Summary,
    /// Delay margin of the gains without a predictor (s).
    pub delay_margin: f64,
}

/// The paper's seven cases for a 7-joint arm: no predictor at D ∈ {0, 0.01, 0.02, 0.04} s with
/// α = β = [`NO_PREDICTOR_GAIN`], the re-simulation predictor at D ∈ {0.8, 0.9, 1.0} s with
/// α = β = [`PREDICTOR_GAIN`].
pub fn paper_cases(initial_input: InitialInput) -> Vec<Case<7>> {
    let hi = Gains::uniform(NO_PREDICTOR_GAIN, NO_PREDICTOR_GAIN).expect("positive gains");
    let lo = Gains::uniform(PREDICTOR_GAIN, PREDICTOR_GAIN).expect("positive gains");
    let hi_reason = format!(
        "high gains: delay margin {:.4} s lies between 0.01 s and 0.02 s once the ZOH lag (≈ Ts/2) is added, reproducing the paper's onset of instability",
        min_delay_margin(&hi)
    );
    let lo_reason = String::from(
        "modest gains: the predictor removes the delay, so gains only set the post-D convergence (e₂ ~ e^(-3t), settled before 4 s) and the catch-up torque at t = D; higher gains lose robustness to a 5 % delay mismatch (predicted gain grows as αβD)",
    );
    let mut cases = Vec::new();
    for &d in &NO_PREDICTOR_DELAYS {
        cases.push(Case {
            name: format!("nopred_d{d:.2}"),
            delay: d,
            predictor: None,
            gains: hi,
            gains_reason: hi_reason.clone(),
            initial_input,
            duration: TASK_DURATION,
        });
    }
    for &d in &PREDICTOR_DELAYS {
        cases.push(Case {
            name: format!("pred_d{d:.2}"),
            delay: d,
            predictor: Some(Scheme::default()),
            gains: lo,
            gains_reason: lo_reason.clone(),
            initial_input,
            duration: TASK_DURATION,
        });
    }
    cases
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

/// The computed delay margin next to the simulated onset of instability.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MarginReport {
    /// α = β of the loop without a predictor.
    pub gain: f64,
    /// Per-joint linearized margins (equal for uniform gains).
    pub joints: Vec<DelayMargin>,
    /// The loop's margin, min over joints (s).
    pub delay_margin: f64,
    /// The margin minus the ZOH's lag of Ts/2, the continuous-time estimate for the sampled loop (s).
    pub delay_margin_minus_half_ts: f64,
    /// Largest delay on the Ts grid at which the simulated task was stable (s).
    pub simulated_last_stable: Option<f64>,
    /// Smallest delay on the Ts grid at which the simulated task was unstable (diverged or a
    /// saturation-bounded limit cycle, see [`Summary::unstable`]) (s).
    pub simulated_onset: Option<f64>,
}

/// Margin of α = β = `gain` and the simulated onset: runs the task without a predictor at
/// D = 0, Ts, 2Ts, … up to `max_delay` until the first divergence.
pub fn margin_report<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    gain: f64,
    max_delay: f64,
    duration: f64,
) -> Result<MarginReport, ControlError> {
    let gains = Gains::<N>::uniform(gain, gain)?;
    let ts = symdyn_controller::BAXTER_TS;
    let joints = joint_delay_margins(&gains).to_vec();
    let dm = min_delay_margin(&gains);
    let mut last_stable = None;
    let mut onset = None;
    let steps = (max_delay / ts).round() as usize;
    for k in 0..=steps {
        let d = k as f64 * ts;
        let mut cc = ControllerConfig::new(d, gains);
        cc.predictor = None;
        let r = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
        if r.summary.unstable {
            onset = Some(d);
            break;
        }
        last_stable = Some(d);
    }
    Ok(MarginReport {
        gain,
        joints,
        delay_margin: dm,
        delay_margin_minus_half_ts: dm - 0.5 * ts,
        simulated_last_stable: last_stable,
        simulated_onset: onset,
    })
}

/// Everything `symdyn reproduce` reports.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// The seven paper cases.
    pub cases: Vec<CaseResult<7>>,
    /// Margin of the no-predictor gains against the simulated onset.
    pub margin: MarginReport,
}

/// Runs the paper's seven cases on `robot` with the Baxter pick-and-place task, plus the margin
/// report for the no-predictor gains.
pub fn reproduce<R: Robot<7> + ?Sized>(
    robot: &R,
    initial_input: InitialInput,
) -> Result<Reproduction, ControlError> {
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let cases = paper_cases(initial_input)
        .iter()
        .map(|c| run_case(robot, &traj, c))
        .collect::<Result<Vec<_>, _>>()?;
    let margin = margin_report(robot, &traj, NO_PREDICTOR_GAIN, 0.1, TASK_DURATION)?;
    Ok(Reproduction { cases, margin })
}

/// Final tracking error against delay, with and without a predictor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// D (s).
    pub delay: f64,
    /// Without a predictor.
    pub without: Summary,
    /// With the re-simulation predictor.
    pub with: Summary,
}

/// The default sweep grid: 0 … 0.1 s every 0.01 s, then to 2 s every 0.05 s.
pub fn default_sweep_delays() -> Vec<f64> {
    let mut d: Vec<f64> = (0..=10).map(|k| k as f64 / 100.0).collect();
    d.extend((3..=40).map(|k| (5 * k) as f64 / 100.0));
    d
}

/// Sweeps the delay: each point runs the task for `duration` s (make it longer than 6 s + the
/// largest delay to see the final error) without and with the predictor, both with `gains`.
/// `progress(done, total)` is called after each point.
pub fn sweep<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delays: &[f64],
    gains: Gains<N>,
    duration: f64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<SweepPoint>, ControlError> {
    let mut out = Vec::with_capacity(delays.len());
    for (i, &d) in delays.iter().enumerate() {
        let mut cc = ControllerConfig::new(d, gains);
        cc.predictor = None;
        let without = simulate(robot, trajectory, &SimConfig::new(cc, duration))?.summary;
        cc.predictor = Some(Scheme::default());
        let with = simulate(robot, trajectory, &SimConfig::new(cc, duration))?.summary;
        out.push(SweepPoint {
            delay: d,
            without,
            with,
        });
        progress(i + 1, delays.len());
    }
    Ok(out)
}

/// One robustness run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RobustnessPoint {
    /// What was perturbed.
    pub label: String,
    /// `gravity-hold` or `zero+compensation`.
    pub initial_input: String,
    /// Plant mass scale relative to the model.
    pub mass_scale: f64,
    /// Plant delay (s); the controller compensates `Summary::delay`.
    pub plant_delay: f64,
    /// Result.
    pub summary: Summary,
}

/// The predictor at delay `delay` with: the exact plant; plant masses ±10 %; plant delay ±5 %
/// (rounded to the plant's 1 ms step); measurement noise (0.5 mrad, 5 mrad/s, seeded).
///
/// With [`InitialInput::GravityHold`] the commanded torque carries the model's gravity term, so
/// a mass mismatch leaves ≈ 10 % of the gravity torque unbalanced (≈ 4 N·m on s1): the arm sags
/// during `[0, D)` and the anchored predictor, which does not model that disturbance, keeps
/// mispredicting. With [`InitialInput::Zero`] the plant compensates its own gravity (Baxter's
/// torque mode) and only the inertia mismatch remains.
pub fn robustness_runs<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delay: f64,
    gains: Gains<N>,
    duration: f64,
    initial_input: InitialInput,
) -> Result<Vec<(RobustnessPoint, Vec<Sample<N>>)>, ControlError> {
    let mut cc = ControllerConfig::new(delay, gains);
    cc.initial_input = initial_input;
    let round_ms = |d: f64| (d * 1000.0).round() / 1000.0;
    let variants: Vec<(String, f64, f64, Option<Noise>)> = vec![
        ("exact".into(), 1.0, delay, None),
        ("mass -10%".into(), 0.9, delay, None),
        ("mass +10%".into(), 1.1, delay, None),
        ("delay -5%".into(), 1.0, round_ms(0.95 * delay), None),
        ("delay +5%".into(), 1.0, round_ms(1.05 * delay), None),
        (
            "noise".into(),
            1.0,
            delay,
            Some(Noise {
                q_std: 5e-4,
                qd_std: 5e-3,
                seed: 7,
            }),
        ),
    ];
    variants
        .into_iter()
        .map(|(label, k, dp, noise)| {
            let mut cfg = SimConfig::new(cc, duration);
            cfg.mass_scale = k;
            cfg.plant_delay = Some(dp);
            cfg.noise = noise;
            let run = simulate(robot, trajectory, &cfg)?;
            let summary = run.summary;
            Ok((
                RobustnessPoint {
                    label,
                    initial_input: match initial_input {
                        InitialInput::GravityHold => "gravity-hold".into(),
                        InitialInput::Zero => "zero+compensation".into(),
                    },
                    mass_scale: k,
                    plant_delay: dp,
                    summary,
                },
                run.samples,
            ))
        })
        .collect()
}

/// [`robustness_runs`] without the time series.
pub fn robustness<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delay: f64,
    gains: Gains<N>,
    duration: f64,
    initial_input: InitialInput,
) -> Result<Vec<RobustnessPoint>, ControlError> {
    Ok(
        robustness_runs(robot, trajectory, delay, gains, duration, initial_input)?
            .into_iter()
            .map(|(p, _)| p)
            .collect(),
    )
}

/// The two prediction schemes at one delay.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SchemeComparison {
    /// D (s).
    pub delay: f64,
    /// Anchored re-simulation.
    pub resim: Summary,
    /// The paper's Eq. (9).
    pub eq9: Summary,
    /// RMS over time and joints of (predicted q for t + D) − (plant q at t + D), re-simulation (rad).
    pub resim_prediction_rms: f64,
    /// The same for Eq. (9) (rad; `None` if the run stopped early).
    pub eq9_prediction_rms: Option<f64>,
}

/// RMS prediction error of a run: `q_pred` at k against `q` at k + D/Ts.
pub fn prediction_rms<const N: usize>(samples: &[Sample<N>], delay_samples: usize) -> f64 {
    let mut sq = 0.0;
    let mut n = 0usize;
    for k in 0..samples.len().saturating_sub(delay_samples) {
        for i in 0..N {
            let e = samples[k].q_pred[i] - samples[k + delay_samples].q[i];
            sq += e * e;
            n += 1;
        }
    }
    if n == 0 { 0.0 } else { (sq / n as f64).sqrt() }
}

/// Runs both schemes at each delay with the same gains.
pub fn compare_schemes<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delays: &[f64],
    gains: Gains<N>,
    duration: f64,
) -> Result<Vec<SchemeComparison>, ControlError> {
    delays
        .iter()
        .map(|&d| {
            let n = symdyn_controller::delay::delay_samples(d, symdyn_controller::BAXTER_TS)?;
            let mut cc = ControllerConfig::new(d, gains);
            cc.predictor = Some(Scheme::default());
            let r = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
            cc.predictor = Some(Scheme::Eq9);
            let e = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
            Ok(SchemeComparison {
                delay: d,
                resim_prediction_rms: prediction_rms(&r.samples, n),
                eq9_prediction_rms: (!e.summary.aborted).then(|| prediction_rms(&e.samples, n)),
                resim: r.summary,
                eq9: e.summary,
            })
        })
        .collect()
}
