//! The incremental predictor: the anchored re-simulation kept up to date across steps instead of
//! redone, with an error monitor that falls back to the full re-simulation.
//!
//! Step k re-simulates N samples from the measured state `y_k` over the buffered torques
//! `u_{k−N} … u_{k−1}`; step k − 1 did the same from `y_{k−1}` over `u_{k−1−N} … u_{k−2}`. The two
//! windows share N − 1 torques, so the new trajectory is the old one shifted by a sample, moved
//! by the mismatch `δ = y_k − X_1` between the measurement and the old trajectory's state at the
//! same time, plus one new RK4 step at the end. To first order in δ the move is the sensitivity
//! along the old trajectory:
//!
//! ```text
//! X'_0 = y_k,   X'_i = X_{i+1} + A_i ⋯ A_1 δ   (i = 1 … N−1),   X'_N = Φ(X'_{N−1}, u_{k−1}),
//! ```
//!
//! with `A_i = ∂Φ(X_i, u)/∂X_i` the Jacobian of one RK4 step of the model. Each `A_i` is RK4
//! applied to the model linearized at the middle of its step (the mean of its ends),
//! `I + hJ + (hJ)²/2 + (hJ)³/6 + (hJ)⁴/24` with `J = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`: an O(h³)
//! error per step against the RK4 step's exact tangent. `∂q̈/∂x` is taken by forward
//! differences of the model's forward dynamics (any [`Robot`], so a model with an offset or
//! scaled parameters works as well as generated code). One new `A` is computed per step, for
//! the new last step.
//!
//! So a step costs one RK4 step, one Jacobian (2n + 1 forward-dynamics calls) and N − 1
//! products of a 2n × 2n matrix with a vector, where the full re-simulation costs N RK4 steps.
//! With an exact model and no noise δ is the plant integrator's rounding, and the incremental
//! prediction is the re-simulation's to about that.
//!
//! # The error monitor
//!
//! The update leaves out what is first order in the Jacobians' error and second order in the
//! corrections. Each step's correction is measured as the largest `|δq| + Ts |δq̇|` (max norm)
//! along the window, and accumulated since the last full re-simulation (sum, sum of squares,
//! largest). Each full re-simulation also runs the update from the same measurement and
//! measures the gap `e` between their predicted joint angles. The estimate of a later step's
//! error is the smaller of the corrections' sum and `e` scaled by the
//! growth of the accumulated corrections; it is unknown when a step's correction is more than
//! [`JUMP`] times the largest `e` was measured after. The full re-simulation runs when the
//! estimate exceeds [`IncrementalSettings::tolerance`] and at least every
//! [`IncrementalSettings::refresh_every`] steps; it replaces the trajectory and keeps the
//! Jacobians, each of which is retaken once its step's start has drifted by [`JACOBIAN_DRIFT`]
//! (at most [`MAX_RETAKES`] per step). After [`BACKOFF_AFTER`] refused steps in a row the
//! update is suspended (the plain re-simulation, nothing kept) for [`FIRST_SUSPENSION`] steps,
//! doubling up to [`MAX_SUSPENSION`], and then starts afresh.
//!
//! The estimate is not a bound: [`IncrementalSettings::audit`] measures the gap at every step.

use symdyn_runtime::Robot;

use crate::plant::rk4_step;

mod jacobian;
mod monitor;
mod settings;

use jacobian::{StepJacobian, step_jacobian};
use monitor::{Accumulated, Backoff};
pub use monitor::{
    BACKOFF_AFTER, FIRST_SUSPENSION, JACOBIAN_DRIFT, JUMP, MAX_RETAKES, MAX_SUSPENSION, ROUNDING,
};
pub use settings::{
    DEFAULT_INCREMENTAL_TOLERANCE, DEFAULT_REFRESH_EVERY, IncrementalSettings, IncrementalStats,
    MAX_WINDOW,
};

type State<const N: usize> = ([f64; N], [f64; N]);

/// The largest correction `|δq| + h |δq̇|` (max norm), the monitor's measure of a correction.
fn size<const N: usize>(d: &State<N>, h: f64) -> f64 {
    let m = |a: &[f64; N]| a.iter().fold(0.0f64, |m, x| m.max(magnitude(*x)));
    m(&d.0) + h * m(&d.1)
}

/// `|x|`, NaN as infinity: a max over components must not drop a NaN (`f64::max` does).
#[inline]
fn magnitude(x: f64) -> f64 {
    if x.is_nan() { f64::INFINITY } else { x.abs() }
}

/// The largest difference of the joint angles of `a` and `b` (rad).
fn max_gap<const N: usize>(a: &State<N>, b: &State<N>) -> f64 {
    (0..N).fold(0.0f64, |m, j| m.max(magnitude(a.0[j] - b.0[j])))
}

/// The state `n` RK4 steps of `h` from `x` under `tau(i)` (the full re-simulation, stored
/// nowhere).
fn resimulated<const N: usize, M: Robot<N> + ?Sized>(
    model: &M,
    tau: impl Fn(usize) -> [f64; N],
    x: &State<N>,
    h: f64,
    n: usize,
) -> State<N> {
    let (mut q, mut qd) = *x;
    for i in 0..n {
        rk4_step(model, &mut q, &mut qd, &tau(i), h);
    }
    (q, qd)
}

/// The incremental predictor's state: the trajectory over the window and each step's Jacobian,
/// preallocated at construction (no allocation per step).
#[derive(Debug, Clone)]
pub(crate) struct Incremental<const N: usize> {
    settings: IncrementalSettings,
    /// `X_0 … X_N` in a ring of N + 1 starting at `head`.
    states: Vec<State<N>>,
    /// `A_0 … A_{N−1}` in a ring of N + 1 (one slot unused) starting at `head`.
    jacobians: Vec<StepJacobian<N>>,
    /// Per Jacobian, how far its step's start has moved since it was taken.
    drift: Vec<f64>,
    head: usize,
    /// Whether `states` and `jacobians` hold the previous step's window.
    ready: bool,
    steps_since_full: usize,
    /// The corrections since the last full re-simulation.
    accumulated: Accumulated,
    /// The last measured error and the (non-zero) corrections it was measured after.
    calibration: Option<(f64, Accumulated)>,
    backoff: Backoff,
    stats: IncrementalStats,
}

impl<const N: usize> Incremental<N> {
    /// The state for a window of `samples` steps.
    pub(crate) fn new(settings: IncrementalSettings, samples: usize) -> Self {
        Self {
            settings,
            states: vec![([0.0; N], [0.0; N]); samples + 1],
            jacobians: vec![StepJacobian::IDENTITY; samples + 1],
            drift: vec![0.0; samples + 1],
            head: 0,
            ready: false,
            steps_since_full: 0,
            accumulated: Accumulated::default(),
            calibration: None,
            backoff: Backoff::default(),
            stats: IncrementalStats::default(),
        }
    }

    /// What it did so far.
    pub(crate) fn stats(&self) -> IncrementalStats {
        self.stats
    }

    /// Forgets the trajectory: the next prediction is a full re-simulation.
    pub(crate) fn reset(&mut self) {
        self.ready = false;
        self.calibration = None;
        self.accumulated = Accumulated::default();
        self.steps_since_full = 0;
        self.backoff = Backoff::default();
        self.stats = IncrementalStats::default();
    }

    fn window(&self) -> usize {
        self.states.len() - 1
    }

    fn slot(&self, i: usize) -> usize {
        (self.head + i) % self.states.len()
    }

    /// The state predicted N steps of `h` ahead of the measured `x`, where `tau(i)` is the torque
    /// over step i (0 = the oldest buffered).
    pub(crate) fn predict<M: Robot<N> + ?Sized>(
        &mut self,
        model: &M,
        tau: impl Fn(usize) -> [f64; N],
        x: &State<N>,
        h: f64,
    ) -> State<N> {
        self.stats.steps += 1;
        if self.window() == 0 {
            return *x;
        }
        if self.backoff.suspended > 0 {
            // Backed off: the plain re-simulation, nothing kept; a fresh start after it.
            self.backoff.suspended -= 1;
            self.stats.suspended += 1;
            return resimulated(model, tau, x, h, self.window());
        }
        if self.settings.refresh_every == 1 {
            // The full re-simulation every step: nothing to update or measure.
            self.stats.full += 1;
            self.stats.by_period += 1;
            return resimulated(model, tau, x, h, self.window());
        }
        if !self.ready {
            return self.start(model, &tau, x, h);
        }
        let end = self.advance(model, &tau, x, h);
        self.steps_since_full += 1;
        let estimate = self.estimate();
        let by_period = self.steps_since_full >= self.settings.refresh_every;
        let finite = end.0.iter().chain(&end.1).all(|x| x.is_finite());
        if estimate <= self.settings.tolerance && !by_period && finite {
            self.stats.max_estimate = self.stats.max_estimate.max(estimate);
            self.backoff.accepted();
            if self.settings.audit {
                let exact = resimulated(model, tau, x, h, self.window());
                // A re-simulation that diverged gives no reference to measure against.
                let gap = max_gap(&exact, &end);
                if gap.is_finite() {
                    let worst = self.stats.max_audited.map_or(gap, |w| w.max(gap));
                    self.stats.max_audited = Some(worst);
                }
            }
            return end;
        }
        if !finite {
            // A non-finite update (a non-finite measurement, say) may have left non-finite
            // Jacobians behind: the next step starts afresh.
            self.ready = false;
        }
        let exact = self.resimulate(model, &tau, x, h);
        let measured = max_gap(&exact, &end);
        if by_period {
            self.stats.by_period += 1;
        } else {
            self.stats.by_tolerance += 1;
            if self.backoff.refused() {
                self.ready = false;
            }
        }
        self.after_full(Some(measured));
        exact
    }

    /// The first prediction: the full re-simulation and every step's Jacobian along it.
    fn start<M: Robot<N> + ?Sized>(
        &mut self,
        model: &M,
        tau: &impl Fn(usize) -> [f64; N],
        x: &State<N>,
        h: f64,
    ) -> State<N> {
        self.head = 0;
        let end = self.resimulate(model, tau, x, h);
        for i in 0..self.window() {
            let (s, e) = (self.slot(i), self.slot(i + 1));
            let (x, end) = (self.states[s], self.states[e]);
            self.jacobians[s] = step_jacobian(model, &x, &end, &tau(i), h);
            self.drift[s] = 0.0;
            self.stats.jacobians += 1;
        }
        self.ready = true;
        self.after_full(None);
        end
    }

    /// The estimated error of the prediction just made (rad).
    ///
    /// The smaller of two: the corrections themselves (their sum: an update cannot be off by
    /// much more than the corrections it made since the trajectory was exact), and the last
    /// measured error scaled by how much more correction has accumulated since, linearly,
    /// quadratically in the sum and linearly in the sum of squares, whichever is largest. The
    /// second is unknown (infinite) before the first measurement and when a step's correction
    /// is more than [`JUMP`] times the largest the measurement saw: a sudden change is not
    /// extrapolated from a quiet past.
    fn estimate(&self) -> f64 {
        let a = &self.accumulated;
        let scaled = match self.calibration {
            Some((e, c)) if a.squares.is_finite() && a.peak <= JUMP * c.peak => {
                let (r, rq) = (a.sum / c.sum, a.squares / c.squares);
                e.max(ROUNDING) * r.max(r * r).max(rq)
            }
            _ => f64::INFINITY,
        };
        a.sum.min(scaled)
    }

    /// Bookkeeping after a full re-simulation that found the incremental prediction off by
    /// `measured` (rad; `None` for the first).
    fn after_full(&mut self, measured: Option<f64>) {
        self.stats.full += 1;
        if let Some(e) = measured {
            if e.is_finite() {
                self.stats.max_measured = self.stats.max_measured.max(e);
            }
            // A measurement at no correction says nothing of how the error grows with it.
            let a = self.accumulated;
            if !(e.is_finite() && a.squares.is_finite()) {
                self.calibration = None;
            } else if a.sum > 0.0 {
                self.calibration = Some((e, self.accumulated));
            } else if e > 0.0 {
                self.calibration = None;
            }
        }
        self.accumulated = Accumulated::default();
        self.steps_since_full = 0;
    }

    /// The full re-simulation from `x`: rewrites `X_0 … X_N`, adds how far each step's start
    /// moved to its Jacobian's drift, and returns `X_N`.
    fn resimulate<M: Robot<N> + ?Sized>(
        &mut self,
        model: &M,
        tau: &impl Fn(usize) -> [f64; N],
        x: &State<N>,
        h: f64,
    ) -> State<N> {
        let (mut q, mut qd) = *x;
        let s0 = self.slot(0);
        self.states[s0] = *x;
        for i in 0..self.window() {
            rk4_step(model, &mut q, &mut qd, &tau(i), h);
            let s = self.slot(i + 1);
            let old = self.states[s];
            let moved: State<N> = (
                std::array::from_fn(|j| q[j] - old.0[j]),
                std::array::from_fn(|j| qd[j] - old.1[j]),
            );
            self.drift[s] += size(&moved, h);
            self.states[s] = (q, qd);
        }
        (q, qd)
    }

    /// The first-order update: shifts the window by a step, moves it by the sensitivity to the
    /// mismatch at its new start (retaking a Jacobian whose step start has drifted by more than
    /// [`JACOBIAN_DRIFT`]), and adds the new last step. Returns the new `X_N`.
    fn advance<M: Robot<N> + ?Sized>(
        &mut self,
        model: &M,
        tau: &impl Fn(usize) -> [f64; N],
        x: &State<N>,
        h: f64,
    ) -> State<N> {
        let n = self.window();
        // The old X_1 is the new X_0's prediction; the ring's new start is there.
        self.head = self.slot(1);
        let s0 = self.slot(0);
        let prev = &self.states[s0];
        let mut d: State<N> = (
            std::array::from_fn(|j| x.0[j] - prev.0[j]),
            std::array::from_fn(|j| x.1[j] - prev.1[j]),
        );
        self.states[s0] = *x;
        let mut largest = 0.0f64;
        let mut retakes = 0;
        for i in 1..n {
            // d is the correction at X'_{i−1}, already applied there.
            let (a, s) = (self.slot(i - 1), self.slot(i));
            let moved = size(&d, h);
            largest = largest.max(moved);
            self.drift[a] += moved;
            let mut next = self.jacobians[a].apply(&d.0, &d.1);
            if self.drift[a] > JACOBIAN_DRIFT && retakes < MAX_RETAKES {
                retakes += 1;
                // Retaken over the corrected step: from X'_{i−1} to X_i moved by the old
                // Jacobian's correction.
                let old = &self.states[s];
                let end: State<N> = (
                    std::array::from_fn(|j| old.0[j] + next.0[j]),
                    std::array::from_fn(|j| old.1[j] + next.1[j]),
                );
                self.jacobians[a] = step_jacobian(model, &self.states[a], &end, &tau(i - 1), h);
                self.drift[a] = 0.0;
                self.stats.jacobians += 1;
                next = self.jacobians[a].apply(&d.0, &d.1);
            }
            d = next;
            let xi = &mut self.states[s];
            for j in 0..N {
                xi.0[j] += d.0[j];
                xi.1[j] += d.1[j];
            }
        }
        largest = largest.max(size(&d, h));
        self.accumulated.add(largest);
        let last = self.slot(n - 1);
        let u = tau(n - 1);
        let start = self.states[last];
        let (mut q, mut qd) = start;
        rk4_step(model, &mut q, &mut qd, &u, h);
        let end = self.slot(n);
        self.states[end] = (q, qd);
        self.jacobians[last] = step_jacobian(model, &start, &(q, qd), &u, h);
        self.drift[last] = 0.0;
        self.stats.jacobians += 1;
        (q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use symdyn_test_support::arms::TwoLinkArm;

    #[test]
    fn one_update_is_the_resimulation_to_a_thousandth_of_the_mismatch() {
        // The update is first order; what it leaves is the step Jacobians' O(h³) error
        // (linear in the mismatch, ≈ 4e-4 of it here) and the second-order term.
        let arm = TwoLinkArm::STANDARD;
        let h = 0.01;
        let n = 30;
        let torques: Vec<[f64; 2]> = (0..=n).map(|i| [1.0 + 0.1 * i as f64, -0.5]).collect();
        let x0 = ([0.2, 0.4], [0.5, -0.3]);
        for e in [1e-3, 1e-4] {
            let mut inc = Incremental::<2>::new(IncrementalSettings::default(), n);
            inc.predict(&arm, |i| torques[i], &x0, h);
            let s1 = inc.slot(1);
            let mut y = inc.states[s1];
            y.0[0] += e;
            y.1[1] -= e;
            let shifted = |i: usize| torques[i + 1];
            let got = inc.advance(&arm, &shifted, &y, h);
            let exact = resimulated(&arm, shifted, &y, h, n);
            let gap = max_gap(&got, &exact);
            eprintln!("mismatch {e:e}: {gap:e}");
            assert!(gap < 1e-3 * e, "mismatch {e:e}: {gap:e}");
        }
    }
}
