//! `sweep`: final tracking error against delay with and without the predictor, plus the
//! robustness runs and the scheme comparison, as one study.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::paper::PREDICTOR_GAIN;
use crate::robustness::{RobustnessPoint, robustness};
use crate::schemes::{SCHEME_DELAYS, SchemeComparison, compare_schemes};
use crate::task::{PAPER_TS, PAPER_WINDOW, TASK_DURATION, baxter_pick_and_place};
use symdyn_controller::analysis::min_delay_margin;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, SampledDelay, Scheme, SimConfig, Summary,
    Trajectory, simulate,
};

/// Final tracking error against delay, with and without a predictor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// D (s).
    pub delay: f64,
    /// Without a predictor.
    pub without: Summary,
    /// With the re-simulation predictor.
    pub with: Summary,
    /// With the Smith-predictor-style linearized prediction ([`Scheme::Linear`]).
    pub linear: Summary,
}

/// The default sweep grid: 0 … 0.1 s every 0.01 s, then to 2 s every 0.05 s.
pub fn default_sweep_delays() -> Vec<f64> {
    let mut d: Vec<f64> = (0..=10).map(|k| k as f64 / 100.0).collect();
    d.extend((3..=40).map(|k| (5 * k) as f64 / 100.0));
    d
}

/// Sweeps the delay: each point runs the task for `duration` s (make it longer than 6 s + the
/// largest delay to see the final error) without and with the predictor, both with `gains` and
/// neither with the half-sample hold correction (it would favour one side of the comparison).
/// `progress()` is called after each point.
pub fn delay_sweep<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delays: &[SampledDelay],
    gains: Gains<N>,
    duration: f64,
    progress: &mut dyn FnMut(),
) -> Result<Vec<SweepPoint>, ControlError> {
    let mut out = Vec::with_capacity(delays.len());
    for &d in delays {
        let mut cc = ControllerConfig::new(d, gains);
        cc.predictor = None;
        let without = simulate(robot, trajectory, &SimConfig::new(cc, duration))?.summary;
        cc.predictor = Some(Scheme::Resimulation {
            substeps: 1,
            midpoint: false,
        });
        let with = simulate(robot, trajectory, &SimConfig::new(cc, duration))?.summary;
        cc.predictor = Some(Scheme::Linear);
        let linear = simulate(robot, trajectory, &SimConfig::new(cc, duration))?.summary;
        out.push(SweepPoint {
            delay: d.seconds(),
            without,
            with,
            linear,
        });
        progress();
    }
    Ok(out)
}

/// The settings of [`sweep`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepSettings {
    /// Largest delay of the sweep and of the scheme comparison (s).
    pub max_delay: f64,
    /// Simulated time per sweep and scheme run (s).
    pub duration: f64,
    /// α = β of every run.
    pub gain: f64,
    /// Delay of the robustness runs (s).
    pub robust_delay: f64,
    /// The controller's sampling period (s).
    pub ts: f64,
}

impl Default for SweepSettings {
    /// Up to 2 s, 10 s runs, α = β = [`PREDICTOR_GAIN`], robustness at 1 s, the paper's Ts.
    fn default() -> Self {
        Self {
            max_delay: 2.0,
            duration: 10.0,
            gain: PREDICTOR_GAIN,
            robust_delay: 1.0,
            ts: PAPER_TS,
        }
    }
}

/// Where [`sweep`] is: the stage (`sweep`, `robustness`, `schemes`) and runs done of the total.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// The stage running now.
    pub stage: &'static str,
    /// Steps done.
    pub done: usize,
    /// Steps in all.
    pub total: usize,
}

/// Everything `symdyn sweep` reports (serialized as its summary.json).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepStudy {
    /// The robot's name.
    pub robot: String,
    /// α = β of every run.
    pub gain: f64,
    /// The controller's sampling period (s).
    pub ts: f64,
    /// Delay of the robustness runs (s).
    pub robust_delay: f64,
    /// Linearized delay margin of the gains without a predictor (s).
    pub delay_margin_without_predictor: f64,
    /// Smallest swept delay at which the loop without a predictor was unstable (s).
    pub simulated_onset_without_predictor: Option<f64>,
    /// Smallest swept delay at which the loop with the predictor was unstable (s).
    pub simulated_onset_with_predictor: Option<f64>,
    /// Smallest swept delay at which the loop with the linearized (Smith-style) predictor was
    /// unstable (s).
    pub simulated_onset_linear: Option<f64>,
    /// The delay sweep.
    pub sweep: Vec<SweepPoint>,
    /// Robustness runs, gravity-holding history first, then zero torque with compensation.
    pub robustness: Vec<RobustnessPoint>,
    /// The scheme comparison.
    pub schemes: Vec<SchemeComparison>,
}

fn grid(delays: &[f64], s: &SweepSettings) -> Result<Vec<SampledDelay>, ControlError> {
    delays
        .iter()
        .filter(|&&d| d <= s.max_delay + 1e-9)
        .map(|&d| SampledDelay::new(d, s.ts))
        .collect()
}

/// The delay sweep ([`default_sweep_delays`] up to `max_delay`), the robustness runs at
/// `robust_delay` over the task's 6 s (errors over 4–6 s) in both initial-input modes, and the
/// scheme comparison at [`SCHEME_DELAYS`] up to `max_delay`, on the Baxter task. Validates all
/// settings before the first run; reports `progress` after every step.
pub fn sweep<R: Robot<7> + ?Sized>(
    robot: &R,
    settings: &SweepSettings,
    progress: &mut dyn FnMut(Progress),
) -> Result<SweepStudy, ControlError> {
    let s = settings;
    let robust_delay = SampledDelay::new(s.robust_delay, s.ts)?;
    let gains = Gains::uniform(s.gain, s.gain)?;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let delays = grid(&default_sweep_delays(), s)?;
    let scheme_delays = grid(&SCHEME_DELAYS, s)?;
    let total = delays.len() + 2 + scheme_delays.len();
    let mut done = 0;
    let mut step = |stage| {
        done += 1;
        progress(Progress { stage, done, total });
    };
    let sweep = delay_sweep(robot, &traj, &delays, gains, s.duration, &mut || {
        step("sweep")
    })?;
    let mut robust = Vec::new();
    for init in [InitialInput::GravityHold, InitialInput::Zero] {
        let window = Some(PAPER_WINDOW);
        let runs = robustness(
            robot,
            &traj,
            robust_delay,
            gains,
            TASK_DURATION,
            window,
            init,
        )?;
        robust.extend(runs);
        step("robustness");
    }
    let mut schemes = Vec::new();
    for d in &scheme_delays {
        schemes.extend(compare_schemes(robot, &traj, &[*d], gains, s.duration)?);
        step("schemes");
    }
    Ok(SweepStudy {
        robot: robot.name().to_string(),
        gain: s.gain,
        ts: s.ts,
        robust_delay: robust_delay.seconds(),
        delay_margin_without_predictor: min_delay_margin(&gains),
        simulated_onset_without_predictor: sweep
            .iter()
            .find(|p| p.without.unstable)
            .map(|p| p.delay),
        simulated_onset_with_predictor: sweep.iter().find(|p| p.with.unstable).map(|p| p.delay),
        simulated_onset_linear: sweep.iter().find(|p| p.linear.unstable).map(|p| p.delay),
        sweep,
        robustness: robust,
        schemes,
    })
}
