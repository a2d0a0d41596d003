//! Figures of merit of a simulated run.

use serde::Serialize;
use symdyn_runtime::JointLimits;

use crate::ControllerConfig;
use crate::linalg::max_abs;
use crate::sample::Sample;
use crate::servo::RobotSideLoop;

/// Settling band for [`Summary::settle_time`] (rad).
pub const SETTLE_BAND: f64 = 1e-3;
/// Fraction of the last second's samples with a saturated joint above which a bounded run whose
/// error exceeds 10 × [`SETTLE_BAND`] counts as a saturation-bounded limit cycle.
pub const LIMIT_CYCLE_SATURATION: f64 = 0.2;
/// How long the error must stay below the divergence threshold for an excursion above it to
/// count as recovered (s), and the span at the end of a run that decides divergence: the last
/// second, as [`Summary::final_err`]. An excursion is not divergence by itself: under a delay
/// D the plant holds still while the task moves on for the first D seconds, so a stable run at
/// D ≥ 5 s leaves the 1 rad band on the paper's task and comes back.
pub const RECOVERY_TIME: f64 = 1.0;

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
    /// Prediction scheme ([`Scheme::name`](crate::Scheme::name): `resim`, `resim-mid`,
    /// `incremental`, `incremental-mid`, `eq9`, `linear`), or `None` without a predictor.
    pub scheme: Option<String>,
    /// With the incremental predictor, what it did: its steps, full re-simulations and error
    /// figures ([`crate::incremental::IncrementalStats`]).
    pub incremental: Option<crate::incremental::IncrementalStats>,
    /// What of the measurement reaches the commands, through the delay: `"state"` (the
    /// predictor anchored on the measured state, or the plain law on it), `"state+disturbance"`
    /// (and a disturbance estimate from it), `"disturbance"` (open loop with the estimate:
    /// only the estimate reads the measurement) or `"none"` (open loop: the commands come
    /// from the model alone).
    pub feedback_through_delay: String,
    /// The loop on the robot's side of the delay, undelayed, that executes the commands
    /// (`null`: torque mode, the paper's setting).
    pub robot_side_loop: Option<RobotSideLoop>,
    /// Integral action on the measured error ([`crate::integral`]; it reads the state the
    /// predictor is anchored on, so it is part of `"state"` feedback, and of none in the
    /// open-loop ablation): its gain k_I (1/s³), `null` without.
    pub integral_gain: Option<f64>,
    /// The largest stable k_I of the linearized loop at the run's gains and D
    /// ([`crate::integral::min_integral_margin`]), `null` without integral action.
    pub integral_margin: Option<f64>,
    /// The gains.
    pub gains: GainsSummary,
    /// Plant mass scale relative to the model.
    pub mass_scale: f64,
    /// The time window of [`max_err_window`](Self::max_err_window), `[t0, t1]` (s).
    pub window: [f64; 2],
    /// max |e₁| over t ∈ `window`, all joints (rad); `None` if the run stopped before `t1`.
    pub max_err_window: Option<f64>,
    /// RMS of e₁ over all samples and joints up to the first non-finite sample (rad).
    pub rms_err: f64,
    /// Per joint, the largest |τ| acting on the joints (N·m): the total motor torque,
    /// gravity compensation included.
    pub peak_torque: Vec<f64>,
    /// Whether max |e₁| was above the divergence threshold in the last [`RECOVERY_TIME`] of
    /// the run (it left the band and never came back), or the state or a torque became
    /// non-finite, or the run was aborted.
    pub diverged: bool,
    /// When the excursion that never recovered began: the first time above the threshold
    /// with no [`RECOVERY_TIME`] below it afterwards (s); or the time of the first non-finite
    /// sample.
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

/// How a run was set up, for [`Summary::from_samples`].
#[derive(Debug, Clone, Copy)]
pub struct RunInfo<'a, const N: usize> {
    /// The controller's settings.
    pub controller: &'a ControllerConfig<N>,
    /// The model's joint limits (saturation is measured against their efforts).
    pub limits: &'a [JointLimits; N],
    /// The plant's actual delay (s).
    pub plant_delay: f64,
    /// Plant mass scale relative to the model.
    pub mass_scale: f64,
    /// `max |e₁|` above which the run counts as diverged (rad).
    pub divergence_threshold: f64,
    /// Whether the run stopped early.
    pub aborted: bool,
    /// The window `[t0, t1]` of [`Summary::max_err_window`] (s).
    pub window: [f64; 2],
    /// Whether the controller was fed a nominal simulation instead of the measured state
    /// (the open-loop ablation).
    pub open_loop: bool,
}

/// Sums over the finite samples of a run.
struct Stats {
    peak: Vec<f64>,
    sq: f64,
    count: usize,
    /// Start of the current excursion above the divergence threshold.
    excursion: Option<f64>,
    /// Time of the last sample above it.
    last_above: Option<f64>,
    in_window: Option<f64>,
    last_outside: Option<usize>,
    final_err: f64,
    sat_last: usize,
    n_last: usize,
}

impl Stats {
    fn collect<const N: usize>(good: &[Sample<N>], info: &RunInfo<'_, N>) -> Self {
        let end = good.last().map_or(0.0, |s| s.t);
        let [t0, t1] = info.window;
        let mut st = Stats {
            peak: vec![0.0; N],
            sq: 0.0,
            count: 0,
            excursion: None,
            last_above: None,
            in_window: None,
            last_outside: None,
            final_err: 0.0,
            sat_last: 0,
            n_last: 0,
        };
        for (k, s) in good.iter().enumerate() {
            // Every sample here is finite, so `max` cannot drop a NaN.
            let err = max_abs(&s.e1);
            for i in 0..N {
                st.peak[i] = st.peak[i].max(s.tau[i].abs());
                st.sq += s.e1[i] * s.e1[i];
                st.count += 1;
            }
            if err > info.divergence_threshold {
                // A new excursion begins unless the previous one is less than the recovery
                // time ago.
                if st.last_above.is_none_or(|t| s.t - t > RECOVERY_TIME) {
                    st.excursion = Some(s.t);
                }
                st.last_above = Some(s.t);
            }
            if s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9 {
                st.in_window = Some(st.in_window.unwrap_or(0.0).max(err));
            }
            if s.t >= end - 1.0 - 1e-9 {
                st.final_err = st.final_err.max(err);
                st.n_last += 1;
                if (0..N).any(|i| s.tau[i].abs() >= info.limits[i].effort * (1.0 - 1e-9)) {
                    st.sat_last += 1;
                }
            }
            if err >= SETTLE_BAND {
                st.last_outside = Some(k);
            }
        }
        st
    }

    /// The start of an excursion that lasted into the final [`RECOVERY_TIME`] of a run ending
    /// at `end`.
    fn diverged_at(&self, end: f64) -> Option<f64> {
        match self.last_above {
            Some(t) if t >= end - RECOVERY_TIME - 1e-9 => self.excursion,
            _ => None,
        }
    }
}

impl Summary {
    /// Summary of a recorded run. Only the samples before the first non-finite one (state, error
    /// or torque) enter the figures of merit; a non-finite sample makes the run diverged (at its
    /// time) and aborted, so no field is ever NaN.
    pub fn from_samples<const N: usize>(samples: &[Sample<N>], info: &RunInfo<'_, N>) -> Self {
        let cc = info.controller;
        let bad = samples.iter().position(|s| !s.is_finite());
        let good = &samples[..bad.unwrap_or(samples.len())];
        let aborted = info.aborted || bad.is_some();
        let st = Stats::collect(good, info);
        // The time of the first bad sample, or of the last good one if its time is what is bad.
        let last_good_t = good.last().map_or(0.0, |s| s.t);
        let bad_t = bad.map(|k| {
            Some(samples[k].t)
                .filter(|t| t.is_finite())
                .unwrap_or(last_good_t)
        });
        let diverged_at = st.diverged_at(last_good_t).or(bad_t);
        let end = bad_t.unwrap_or_else(|| samples.last().map_or(0.0, |s| s.t));
        let settle_time = match st.last_outside {
            None if !aborted => good.first().map(|s| s.t),
            Some(k) if k + 1 < good.len() && !aborted => Some(good[k + 1].t),
            _ => None,
        };
        let reached = !aborted && end >= info.window[1] - 1e-9;
        let diverged = diverged_at.is_some() || aborted;
        let saturated_fraction_last_s = if st.n_last > 0 {
            st.sat_last as f64 / st.n_last as f64
        } else {
            0.0
        };
        let limit_cycle = !diverged
            && saturated_fraction_last_s > LIMIT_CYCLE_SATURATION
            && st.final_err > 10.0 * SETTLE_BAND;
        Self {
            delay: cc.delay.seconds(),
            plant_delay: info.plant_delay,
            predictor: cc.predictor.is_some(),
            scheme: cc.predictor.map(|p| p.name().to_string()),
            incremental: None,
            feedback_through_delay: feedback_through_delay(
                info.open_loop,
                cc.disturbance_filter.is_some(),
            )
            .to_string(),
            robot_side_loop: cc.robot_side_loop,
            integral_gain: cc.integral.map(|i| i.gain),
            integral_margin: cc.integral.map(|_| {
                crate::integral::min_integral_margin(&cc.gains, cc.delay.sampled_seconds())
            }),
            gains: GainsSummary {
                alpha: cc.gains.alpha().to_vec(),
                beta: cc.gains.beta().to_vec(),
            },
            mass_scale: info.mass_scale,
            window: info.window,
            max_err_window: if reached { st.in_window } else { None },
            rms_err: if st.count > 0 {
                (st.sq / st.count as f64).sqrt()
            } else {
                0.0
            },
            peak_torque: st.peak,
            diverged,
            diverged_at,
            settle_time,
            final_err: if aborted { None } else { Some(st.final_err) },
            duration: end,
            aborted,
            saturated_fraction_last_s,
            limit_cycle,
            unstable: diverged || limit_cycle,
        }
    }
}

/// The summary's `feedback_through_delay` for a run that is open loop or not, with or
/// without a disturbance estimate.
pub fn feedback_through_delay(open_loop: bool, disturbance_estimate: bool) -> &'static str {
    match (open_loop, disturbance_estimate) {
        (false, false) => "state",
        (false, true) => "state+disturbance",
        (true, true) => "disturbance",
        (true, false) => "none",
    }
}
