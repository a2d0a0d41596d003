//! Figures of merit of a simulated run.

use serde::Serialize;
use symdyn_runtime::JointLimits;

use crate::ControllerConfig;
use crate::linalg::max_abs;
use crate::sim::Sample;

/// Settling band for [`Summary::settle_time`] (rad).
pub const SETTLE_BAND: f64 = 1e-3;
/// Fraction of the last second's samples with a saturated joint above which a bounded run whose
/// error exceeds 10 × [`SETTLE_BAND`] counts as a saturation-bounded limit cycle.
pub const LIMIT_CYCLE_SATURATION: f64 = 0.2;

/// The gains in a summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainsSummary {
    /// Diagonal of α.
    pub alpha: Vec<f64>,
    /// Diagonal of β.
    pub beta: Vec<f64>,
}

/// What a run achieved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The delay the controller compensates, D (s).
    pub delay: f64,
    /// The plant's actual delay (s).
    pub plant_delay: f64,
    /// Whether the controller used a predictor.
    pub predictor: bool,
    /// Prediction scheme (`resim`, `resim-mid`, `eq9`), or `None` without a predictor.
    pub scheme: Option<String>,
    /// The gains.
    pub gains: GainsSummary,
    /// Plant mass scale relative to the model.
    pub mass_scale: f64,
    /// max |e₁| over t ∈ [4, 6] s, all joints (rad); `None` if the run stopped before 6 s.
    pub max_err_after_4s: Option<f64>,
    /// RMS of e₁ over all samples and joints (rad).
    pub rms_err: f64,
    /// Per joint, the largest |τ| acting on the joints (N·m).
    pub peak_torque: Vec<f64>,
    /// Whether max |e₁| exceeded the divergence threshold or became non-finite.
    pub diverged: bool,
    /// When it first did (s).
    pub diverged_at: Option<f64>,
    /// First time after which max |e₁| stays below [`SETTLE_BAND`] to the end (s).
    pub settle_time: Option<f64>,
    /// max |e₁| over the last second simulated (rad); `None` if the run stopped early.
    pub final_err: Option<f64>,
    /// Simulated time actually reached (s).
    pub duration: f64,
    /// Whether the run stopped early at the abort threshold.
    pub aborted: bool,
    /// Fraction of the last second's samples in which some joint's torque is at its limit.
    pub saturated_fraction_last_s: f64,
    /// Bounded only by saturation: not diverged, yet in the last second the torque is saturated
    /// in more than [`LIMIT_CYCLE_SATURATION`] of the samples and max |e₁| > 10 × [`SETTLE_BAND`]
    /// (the linear loop is unstable; the torque limits cap its growth).
    pub limit_cycle: bool,
    /// `diverged || limit_cycle`.
    pub unstable: bool,
}

impl Summary {
    /// Summary of a recorded run.
    pub fn from_samples<const N: usize>(
        samples: &[Sample<N>],
        cc: &ControllerConfig<N>,
        limits: &[JointLimits; N],
        plant_delay: f64,
        mass_scale: f64,
        divergence_threshold: f64,
        aborted: bool,
    ) -> Self {
        let mut peak = vec![0.0_f64; N];
        let mut sq = 0.0;
        let mut count = 0usize;
        let mut diverged_at = None;
        let mut after4: Option<f64> = None;
        let mut last_outside: Option<usize> = None;
        let end = samples.last().map_or(0.0, |s| s.t);
        let mut final_err = 0.0_f64;
        let (mut sat_last, mut n_last) = (0usize, 0usize);
        for (k, s) in samples.iter().enumerate() {
            let err = max_abs(&s.e1);
            for i in 0..N {
                peak[i] = peak[i].max(s.tau[i].abs());
                sq += s.e1[i] * s.e1[i];
                count += 1;
            }
            if diverged_at.is_none() && (!err.is_finite() || err > divergence_threshold) {
                diverged_at = Some(s.t);
            }
            if s.t >= 4.0 - 1e-9 && s.t <= 6.0 + 1e-9 {
                after4 = Some(after4.unwrap_or(0.0).max(err));
            }
            if s.t >= end - 1.0 - 1e-9 {
                final_err = final_err.max(err);
                n_last += 1;
                if (0..N).any(|i| s.tau[i].abs() >= limits[i].effort * (1.0 - 1e-9)) {
                    sat_last += 1;
                }
            }
            if err.is_nan() || err >= SETTLE_BAND {
                last_outside = Some(k);
            }
        }
        let settle_time = match last_outside {
            None => samples.first().map(|s| s.t),
            Some(k) if k + 1 < samples.len() && !aborted => Some(samples[k + 1].t),
            Some(_) => None,
        };
        let reached_6 = !aborted && end >= 6.0 - 1e-9;
        let diverged = diverged_at.is_some() || aborted;
        let saturated_fraction_last_s = if n_last > 0 {
            sat_last as f64 / n_last as f64
        } else {
            0.0
        };
        let limit_cycle = !diverged
            && saturated_fraction_last_s > LIMIT_CYCLE_SATURATION
            && final_err > 10.0 * SETTLE_BAND;
        Self {
            delay: cc.delay,
            plant_delay,
            predictor: cc.predictor.is_some(),
            scheme: cc.predictor.map(|p| p.name().to_string()),
            gains: GainsSummary {
                alpha: cc.gains.alpha().to_vec(),
                beta: cc.gains.beta().to_vec(),
            },
            mass_scale,
            max_err_after_4s: if reached_6 { after4 } else { None },
            rms_err: if count > 0 {
                (sq / count as f64).sqrt()
            } else {
                0.0
            },
            peak_torque: peak,
            diverged,
            diverged_at,
            settle_time,
            final_err: if aborted { None } else { Some(final_err) },
            duration: end,
            aborted,
            saturated_fraction_last_s,
            limit_cycle,
            unstable: diverged || limit_cycle,
        }
    }
}
