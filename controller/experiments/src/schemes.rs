//! The two prediction schemes compared: anchored re-simulation against the paper's Eq. (9).

use serde::Serialize;
use symdyn_runtime::Robot;

use symdyn_controller::{
    ControlError, ControllerConfig, Gains, Sample, SampledDelay, Scheme, SimConfig, Summary,
    Trajectory, simulate,
};

/// Delays of the scheme comparison in `symdyn sweep` (s).
pub const SCHEME_DELAYS: [f64; 8] = [0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0];

/// The two prediction schemes at one delay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SchemeComparison {
    /// D (s).
    pub delay: f64,
    /// Anchored re-simulation.
    pub resim: Summary,
    /// The paper's Eq. (9).
    pub eq9: Summary,
    /// RMS over time and joints of (predicted q for t + D) − (plant q at t + D), re-simulation
    /// (rad; `None` if a prediction or state was non-finite).
    pub resim_prediction_rms: Option<f64>,
    /// The same for Eq. (9) (rad; `None` if the run stopped early or was non-finite).
    pub eq9_prediction_rms: Option<f64>,
}

/// RMS prediction error of a run: `q_pred` at k against `q` at k + `delay_samples`; `None` if any
/// of the values compared is non-finite (NaN-aware: never computed from NaN samples).
pub fn prediction_rms<const N: usize>(samples: &[Sample<N>], delay_samples: usize) -> Option<f64> {
    let mut sq = 0.0;
    let mut n = 0usize;
    for k in 0..samples.len().saturating_sub(delay_samples) {
        for i in 0..N {
            let e = samples[k].q_pred[i] - samples[k + delay_samples].q[i];
            if !e.is_finite() {
                return None;
            }
            sq += e * e;
            n += 1;
        }
    }
    Some(if n == 0 { 0.0 } else { (sq / n as f64).sqrt() })
}

/// Runs both schemes at each delay with the same gains.
pub fn compare_schemes<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delays: &[SampledDelay],
    gains: Gains<N>,
    duration: f64,
) -> Result<Vec<SchemeComparison>, ControlError> {
    delays
        .iter()
        .map(|&d| {
            let n = d.samples();
            let mut cc = ControllerConfig::new(d, gains);
            cc.predictor = Some(Scheme::default());
            let r = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
            cc.predictor = Some(Scheme::Eq9);
            let e = simulate(robot, trajectory, &SimConfig::new(cc, duration))?;
            Ok(SchemeComparison {
                delay: d.seconds(),
                resim_prediction_rms: prediction_rms(&r.samples, n),
                eq9_prediction_rms: if e.summary.aborted {
                    None
                } else {
                    prediction_rms(&e.samples, n)
                },
                resim: r.summary,
                eq9: e.summary,
            })
        })
        .collect()
}
