//! The incremental predictor's settings and what it reports.

use crate::ControlError;

/// Default [`IncrementalSettings::tolerance`]: 1e-6 rad, well below the tracking error the
/// exact model reaches on Baxter at D = 1 s (≈ 5e-5 rad).
pub const DEFAULT_INCREMENTAL_TOLERANCE: f64 = 1e-6;

/// Default [`IncrementalSettings::refresh_every`]: a full re-simulation at least every 100
/// samples (1 s at 100 Hz).
pub const DEFAULT_REFRESH_EVERY: usize = 100;

/// The longest window the incremental predictor keeps (samples): 10 000 (100 s at 100 Hz). Its
/// state is (N + 1)·(2n)² numbers, 16 MB for a 7-joint arm at this length.
pub const MAX_WINDOW: usize = 10_000;

/// Settings of the incremental predictor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IncrementalSettings {
    /// Run the full re-simulation when the estimated error of the predicted joint angles
    /// exceeds this (rad, > 0).
    pub tolerance: f64,
    /// Run the full re-simulation at least every this many steps (≥ 1; 1 is the full
    /// re-simulation every step).
    pub refresh_every: usize,
    /// Also run the full re-simulation at every step and record how far the incremental
    /// prediction is from it ([`IncrementalStats::max_audited`]): for tests and studies, at
    /// the full re-simulation's cost.
    pub audit: bool,
}

impl Default for IncrementalSettings {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_INCREMENTAL_TOLERANCE,
            refresh_every: DEFAULT_REFRESH_EVERY,
            audit: false,
        }
    }
}

impl IncrementalSettings {
    /// Errors unless the tolerance is a positive finite number and the period at least 1.
    pub fn validate(&self) -> Result<(), ControlError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) || self.refresh_every == 0 {
            return Err(ControlError::InvalidConfig(format!(
                "the incremental predictor needs a tolerance > 0 rad and a refresh period of at \
                 least 1 step (got {:e} rad, {} steps)",
                self.tolerance, self.refresh_every
            )));
        }
        Ok(())
    }
}

/// What the incremental predictor did so far (since construction or the last reset).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct IncrementalStats {
    /// Predictions made.
    pub steps: usize,
    /// Full re-simulations run: the first prediction's and each one after a suspension or a
    /// non-finite update (which also take every Jacobian), and those the monitor asked for.
    pub full: usize,
    /// Of those, the ones the error estimate (or a non-finite update) asked for.
    pub by_tolerance: usize,
    /// Of those, the ones the refresh period asked for.
    pub by_period: usize,
    /// Step Jacobians computed (one per step for the new last step, the first prediction's
    /// whole window, and those retaken after drifting by [`JACOBIAN_DRIFT`](super::JACOBIAN_DRIFT)).
    pub jacobians: usize,
    /// Steps run as the plain re-simulation while the update was suspended (after
    /// [`BACKOFF_AFTER`](super::BACKOFF_AFTER) refused steps in a row); not counted in `full`.
    pub suspended: usize,
    /// The largest error estimate of a prediction that was used (rad).
    pub max_estimate: f64,
    /// The largest difference measured between the incremental and the full re-simulation's
    /// predicted joint angles, at the full re-simulations (rad).
    pub max_measured: f64,
    /// With [`IncrementalSettings::audit`]: the largest difference between the predicted joint
    /// angles used and the full re-simulation's at the same step, over every step where the
    /// latter is finite (rad).
    pub max_audited: Option<f64>,
}
