//! The joint ranges an excitation must stay in, and fitting a trajectory's shape into them.

use serde::Serialize;
use symdyn_runtime::JointLimits;

use super::fourier::TrigTable;
use super::{ExciteError, ExciteOptions};

/// What one joint's excitation may use: the robot's limits (or the documented defaults where
/// the robot file gives none), shrunk by the safety margin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointRange {
    /// Lowest position (rad or m).
    pub lower: f64,
    /// Highest position (rad or m).
    pub upper: f64,
    /// Largest speed (rad/s or m/s).
    pub velocity: f64,
    /// Largest acceleration (rad/s² or m/s²); infinite unless
    /// [`ExciteOptions::acceleration_limit`] is set.
    pub acceleration: f64,
    /// Whether the position range is the default one (the robot gives no position limit).
    pub default_position: bool,
    /// Whether the speed is the default one (the robot gives no velocity limit).
    pub default_velocity: bool,
}

/// The ranges of every joint. A missing position limit becomes
/// [`ExciteOptions::default_range`] about zero (both missing), or that span from the one given;
/// a missing velocity limit becomes [`ExciteOptions::default_velocity`]. The margin takes
/// `margin × (upper − lower)` off each end and `margin × velocity` off the speed.
pub(crate) fn joint_ranges(
    limits: &[JointLimits],
    o: &ExciteOptions,
) -> Result<Vec<JointRange>, ExciteError> {
    limits
        .iter()
        .enumerate()
        .map(|(joint, l)| {
            let span = 2.0 * o.default_range;
            let (lower, upper, default_position) = match (l.lower.is_finite(), l.upper.is_finite())
            {
                (true, true) => (l.lower, l.upper, false),
                (true, false) => (l.lower, l.lower + span, true),
                (false, true) => (l.upper - span, l.upper, true),
                (false, false) => (-o.default_range, o.default_range, true),
            };
            let default_velocity = !l.velocity.is_finite();
            let velocity = if default_velocity {
                o.default_velocity
            } else {
                l.velocity
            };
            let width = upper - lower;
            let cut = o.margin * width;
            let range = JointRange {
                lower: lower + cut,
                upper: upper - cut,
                velocity: velocity * (1.0 - o.margin),
                acceleration: o.acceleration_limit.unwrap_or(f64::INFINITY),
                default_position,
                default_velocity,
            };
            if !(width > 0.0 && range.velocity > 0.0) {
                return Err(ExciteError::EmptyRange {
                    joint,
                    lower: l.lower,
                    upper: l.upper,
                    velocity,
                });
            }
            Ok(range)
        })
        .collect()
}

/// A joint's trajectory fitted into its range: the factor its shape's coefficients are scaled
/// by and the offset q₀.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fit {
    pub(crate) scale: f64,
    pub(crate) q0: f64,
}

/// Scales the shape `(a, b)` as far as the range allows and centres it in the position range.
///
/// The extremes are taken on `dense` (at least 64 H phases per period) and widened by the
/// largest amount a trigonometric polynomial of degree H can exceed its samples by: at a maximum
/// of |p|, p' = 0 and |p''| ≤ H² max|p| (Bernstein), so with phase spacing h every value lies
/// within `δ = (H h)²/8 · max|p|` of a sample, and `max|p| ≤ max_k|p(θₖ)| / (1 − (H h)²/8)`.
/// The fitted trajectory therefore respects the range at every instant, not only on the grid.
pub(crate) fn fit(dense: &TrigTable, omega: f64, a: &[f64], b: &[f64], r: &JointRange) -> Fit {
    let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut vmax, mut amax) = (0.0f64, 0.0f64);
    for k in 0..dense.samples() {
        let (p, v, acc) = dense.joint(k, omega, a, b);
        pmin = pmin.min(p);
        pmax = pmax.max(p);
        vmax = vmax.max(v.abs());
        amax = amax.max(acc.abs());
    }
    let h = std::f64::consts::TAU / dense.samples() as f64;
    let e = (dense.harmonics as f64 * h).powi(2) / 8.0;
    let widen = |sampled_max: f64| sampled_max / (1.0 - e);
    let dp = e * widen(pmin.abs().max(pmax.abs()));
    let excursion = pmax - pmin + 2.0 * dp;
    let limits = [
        ((r.upper - r.lower), excursion),
        (r.velocity, widen(vmax)),
        (r.acceleration, widen(amax)),
    ];
    let scale = limits
        .iter()
        .filter(|(_, x)| *x > 0.0)
        .map(|(allowed, x)| allowed / x)
        .fold(f64::INFINITY, f64::min);
    // A shape that does not move (all coefficients zero) stays at the centre.
    let scale = if scale.is_finite() { scale } else { 0.0 };
    let mid = 0.5 * (r.lower + r.upper);
    Fit {
        scale,
        q0: mid - scale * 0.5 * (pmax + pmin),
    }
}
