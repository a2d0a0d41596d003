//! `reproduce`: the paper's seven cases and the delay margin of the no-predictor gains against
//! the simulated onset of instability.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::paper::{CaseResult, NO_PREDICTOR_GAIN, paper_cases, run_case};
use crate::task::{PAPER_TS, TASK_DURATION, baxter_pick_and_place};
use symdyn_controller::analysis::{DelayMargin, joint_delay_margins, min_delay_margin};
use symdyn_controller::analysis::{delay_margin_with_gravity, gravity_stiffness};
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, SampledDelay, SimConfig, Trajectory,
    simulate,
};

/// The computed delay margin next to the simulated onset of instability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginReport {
    /// α = β of the loop without a predictor.
    pub gain: f64,
    /// Per-joint linearized margins (equal for uniform gains).
    pub joints: Vec<DelayMargin>,
    /// The loop's margin, min over joints (s).
    pub delay_margin: f64,
    /// The margin minus the ZOH's lag of Ts/2, the continuous-time estimate for the sampled loop (s).
    pub delay_margin_minus_half_ts: f64,
    /// Range of the gravity stiffness, the eigenvalues of M⁻¹∂G/∂q over the task's poses
    /// (every 0.5 s), `[min, max]` (1/s²; negative: toppling).
    pub gravity_stiffness: [f64; 2],
    /// The margin with that gravity stiffness
    /// ([`delay_margin_with_gravity`]),
    /// min over the poses and modes (s).
    pub delay_margin_with_gravity: f64,
    /// Largest delay on the Ts grid at which the simulated task was stable (s).
    pub simulated_last_stable: Option<f64>,
    /// Smallest delay on the Ts grid at which the simulated task was unstable (diverged or a
    /// saturation-bounded limit cycle, see [`symdyn_controller::Summary::unstable`]) (s).
    pub simulated_onset: Option<f64>,
}

/// Margin of α = β = `gain` and the simulated onset: runs the task without a predictor at
/// D = 0, Ts, 2Ts, … up to `max_delay` until the first instability.
pub fn margin_report<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    gain: f64,
    max_delay: f64,
    duration: f64,
    ts: f64,
) -> Result<MarginReport, ControlError> {
    let gains = Gains::<N>::uniform(gain, gain)?;
    let dm = min_delay_margin(&gains);
    let mut last_stable = None;
    let mut onset = None;
    let steps = (max_delay / ts).round() as usize;
    for k in 0..=steps {
        let d = k as f64 * ts;
        let mut cc = ControllerConfig::new(SampledDelay::new(d, ts)?, gains);
        cc.predictor = None;
        let r = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
        if r.summary.unstable {
            onset = Some(d);
            break;
        }
        last_stable = Some(d);
    }
    let (mut kmin, mut kmax, mut dg) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    let poses = (trajectory.end_time() / 0.5).ceil() as usize;
    for i in 0..=poses {
        let q = trajectory.sample(i as f64 * 0.5).q;
        for k in gravity_stiffness(robot, &q) {
            kmin = kmin.min(k);
            kmax = kmax.max(k);
            dg = dg.min(delay_margin_with_gravity(gain, gain, k));
        }
    }
    Ok(MarginReport {
        gain,
        gravity_stiffness: [kmin, kmax],
        delay_margin_with_gravity: dg,
        joints: joint_delay_margins(&gains).to_vec(),
        delay_margin: dm,
        delay_margin_minus_half_ts: dm - 0.5 * ts,
        simulated_last_stable: last_stable,
        simulated_onset: onset,
    })
}

/// Everything `symdyn reproduce` reports (serialized as its summary.json; the cases' time series
/// are not serialized).
#[derive(Debug, Clone, Serialize)]
pub struct Reproduction {
    /// The robot's name.
    pub robot: String,
    /// The controller's sampling period (s).
    pub ts: f64,
    /// The input over `[−D, 0)` (`GravityHold` or `Zero`).
    pub initial_input: String,
    /// Margin of the no-predictor gains against the simulated onset.
    pub margin: MarginReport,
    /// The seven paper cases.
    pub cases: Vec<CaseResult<7>>,
}

impl Reproduction {
    /// The cases without a predictor at a positive delay (the paper's Figs. 4, 5).
    pub fn no_predictor_cases(&self) -> Vec<&CaseResult<7>> {
        let delayed = |c: &&CaseResult<7>| c.case.delay.samples() > 0;
        self.cases
            .iter()
            .filter(|c| c.case.predictor.is_none())
            .filter(delayed)
            .collect()
    }

    /// The cases with a predictor (the paper's Figs. 6–9).
    pub fn predictor_cases(&self) -> Vec<&CaseResult<7>> {
        self.cases
            .iter()
            .filter(|c| c.case.predictor.is_some())
            .collect()
    }
}

/// Runs the paper's seven cases on `robot` with the Baxter pick-and-place task, plus the margin
/// report for the no-predictor gains (delays up to 0.1 s).
pub fn reproduce<R: Robot<7> + ?Sized>(
    robot: &R,
    initial_input: InitialInput,
) -> Result<Reproduction, ControlError> {
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let cases = paper_cases(initial_input)?
        .iter()
        .map(|c| run_case(robot, &traj, c))
        .collect::<Result<Vec<_>, _>>()?;
    let margin = margin_report(
        robot,
        &traj,
        NO_PREDICTOR_GAIN,
        0.1,
        TASK_DURATION,
        PAPER_TS,
    )?;
    Ok(Reproduction {
        robot: robot.name().to_string(),
        ts: PAPER_TS,
        initial_input: format!("{initial_input:?}"),
        margin,
        cases,
    })
}
