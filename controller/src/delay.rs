//! Delays as whole numbers of sampling periods.

use serde::Serialize;

use crate::ControlError;

/// A delay of a whole number of sampling periods: `samples × ts` seconds.
///
/// Constructed once from seconds by [`SampledDelay::new`], which validates the period and the
/// delay; everything downstream (controller, predictor, plant, experiments) works in samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampledDelay {
    samples: usize,
    ts: f64,
    seconds: f64,
}

impl SampledDelay {
    /// `delay` seconds at period `ts`, or an error if `ts` is not a positive finite number, if
    /// `delay` is negative or not finite, or if it is not a whole number of periods (to a
    /// relative tolerance of 1e-9).
    pub fn new(delay: f64, ts: f64) -> Result<Self, ControlError> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(ControlError::InvalidPeriod {
                name: "sampling period",
                value: ts,
            });
        }
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(ControlError::InvalidDelay(delay));
        }
        let n = (delay / ts).round();
        if (delay - n * ts).abs() > 1e-9 * (1.0 + delay.abs()) {
            let below = (delay / ts).floor() * ts;
            return Err(ControlError::DelayNotMultiple {
                delay,
                ts,
                below,
                above: below + ts,
            });
        }
        if n > 1e7 {
            return Err(ControlError::InvalidConfig(format!(
                "delay {delay} s is more than 10⁷ samples"
            )));
        }
        Ok(Self {
            samples: n as usize,
            ts,
            seconds: delay,
        })
    }

    /// No delay at period `ts` (errors like [`new`](Self::new) on a bad period).
    pub fn zero(ts: f64) -> Result<Self, ControlError> {
        Self::new(0.0, ts)
    }

    /// The delay in periods.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The period (s).
    pub fn ts(&self) -> f64 {
        self.ts
    }

    /// The delay in seconds as given (within 1e-9 relative of `samples × ts`; for reports).
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// `samples × ts` (s), the delay the computation uses.
    pub fn sampled_seconds(&self) -> f64 {
        self.samples as f64 * self.ts
    }
}

/// Number of periods `ts` in `delay`: [`SampledDelay::new`]`(delay, ts)?.samples()`.
pub fn delay_samples(delay: f64, ts: f64) -> Result<usize, ControlError> {
    Ok(SampledDelay::new(delay, ts)?.samples())
}
