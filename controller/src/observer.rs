//! A disturbance observer driven by the *prediction error*, stable through the delay.
//!
//! The plant obeys `M q̈ + C q̇ + G = τ(t − D) + d` with an unknown, slowly varying joint torque d
//! (payload, gravity residual, what the model misses). The controller's model adds the estimate
//! d̂ ([`TorqueOffset`](crate::disturbance::TorqueOffset)) in the predictor and in the law, held
//! constant over the horizon.
//!
//! **What is measured.** The prediction made at `t − D` for the state at t used the torques that
//! actually acted over `[t − D, t)` (all of them were already sent) and the estimate of then,
//! `d̂(t − D)`; so its velocity error is, for a slowly varying M,
//! `ε_v(t) = q̇(t) − q̇̂_{t−D}(t) ≈ M⁻¹ ∫_{t−D}^{t} (d(s) − d̂(t − D)) ds`, and `M ε_v / D` is the
//! window's mean of `d − d̂(t − D)`. This is the error a Smith predictor feeds back through its
//! filter (Normey-Rico & Camacho, *Control of Dead-time Processes*, 2007, ch. 7, the filtered
//! Smith predictor) and the correction term `x(t) − P(t − D)` of Léchappé, Moulay, Plestan,
//! Glumineau & Chriette, *New predictive scheme for the control of LTI systems with input delay
//! and unknown disturbances*, Automatica 52 (2015); here it drives an integral estimate of d
//! instead of correcting the prediction directly (cf. the disturbance-estimating predictor of
//! Sanz, Garcia & Albertos, *Enhanced disturbance rejection for a predictor-based control of LTI
//! systems with input delay*, Automatica 72 (2016)):
//!
//! `d̂ ← d̂ + (Ts / T_f) · M(q) ε_v / D`.
//!
//! **Why the filter is chosen from the delay.** For a constant d the estimate obeys
//! `T_f ḋ̂(t) = d − d̂(t − D)`: an integrator closed through the delay, loop `e^{−sD}/(s T_f)`,
//! with crossover `1/T_f` and phase margin `π/2 − D/T_f`. It is stable iff `T_f > 2D/π`
//! ([`critical_filter`]); [`filter_for_delay`] takes a 60° phase margin, `T_f = 6D/π`
//! (≈ 1.9 s at D = 1 s). A constant d is then removed exactly in steady state, whatever D.
//!
//! **Why the one-step estimate of [`DisturbanceObserver`](crate::DisturbanceObserver) destabilizes at D = 1 s.** Its raw
//! estimate is undelayed, but its compensation is not: a residual that depends on the state
//! (viscous friction `−b q̇`, an inertia error `−ΔM q̈`, a gravity-stiffness error) is estimated
//! at t and cancelled at `t + D`, which leaves `r(t + D) − F(s) r(t)` instead of `r(t + D)`; near
//! the loop's crossover `|1 − F e^{−jωD}|` reaches 2, and at low frequency a viscous term
//! `b q̇` turns into an apparent inertia `b (T_f + D)` that the predictor does not model — on
//! Baxter's wrist (link inertia ≈ 0.01–0.1 kg·m²) a viscous 0.1 N·m·s/rad is an inertia error of
//! several hundred percent. No constant-d̂ scheme removes that: a friction the model does not
//! carry must be identified ([`crate::robust::JointFriction`]); the observer is for what remains.
//!
//! **Measured** (`symdyn_experiments::robust_study`, Baxter, D = 1 s): the loop's crossover
//! `1/T_f ≈ 0.5 rad/s` makes it settle in ≈ 10 s, so within a 6 s task it mostly adds the ringing
//! of the large transients (the arm falling during `[0, D)`) to the tracking error; it reduces
//! the error of a payload picked up at 3 s (0.2 kg: 0.71 → 0.47 rad by 7–8 s) but does not reach
//! 1e-2 rad. It removes a constant torque exactly in steady state (tests/observer.rs).
//!
//! Allocation-free after construction (the window of predicted velocities is preallocated).

use symdyn_runtime::Robot;

use crate::ControlError;
use crate::history::RingBuffer;

/// The smallest filter time constant for which the prediction-error estimate of a constant
/// disturbance is stable at delay `delay` (s): `2D/π` (loop `e^{−sD}/(s T_f)`).
pub fn critical_filter(delay: f64) -> f64 {
    2.0 * delay / std::f64::consts::PI
}

/// The filter time constant used by default at delay `delay` (s): a 60° phase margin of the
/// estimate's loop, `T_f = 6D/π`, three times [`critical_filter`].
pub fn filter_for_delay(delay: f64) -> f64 {
    6.0 * delay / std::f64::consts::PI
}

/// The observer's state: the velocities predicted over the last D, and d̂.
#[derive(Debug, Clone)]
pub struct PredictionErrorObserver<const N: usize> {
    predicted: RingBuffer<[f64; N]>,
    recorded: usize,
    estimate: [f64; N],
    ts: f64,
    delay: f64,
    filter: f64,
}

impl<const N: usize> PredictionErrorObserver<N> {
    /// An observer for a controller sampled every `ts` with a delay of `samples` periods
    /// (≥ 1), filter time constant `filter` (s, finite, > 0).
    pub fn new(ts: f64, samples: usize, filter: f64) -> Result<Self, ControlError> {
        if samples == 0 || !(filter.is_finite() && filter > 0.0) || !(ts.is_finite() && ts > 0.0) {
            return Err(ControlError::InvalidConfig(format!(
                "the prediction-error observer needs D > 0 and a filter time constant > 0 (got \
                 {samples} samples, T_f = {filter} s)"
            )));
        }
        Ok(Self {
            predicted: RingBuffer::new(samples, [0.0; N]),
            recorded: 0,
            estimate: [0.0; N],
            ts,
            delay: samples as f64 * ts,
            filter,
        })
    }

    /// The filter time constant T_f (s).
    pub fn filter(&self) -> f64 {
        self.filter
    }

    /// The current estimate d̂ (N·m).
    pub fn estimate(&self) -> [f64; N] {
        self.estimate
    }

    /// Restarts from d̂ = 0 and an empty window.
    pub fn reset(&mut self) {
        self.predicted.fill([0.0; N]);
        self.recorded = 0;
        self.estimate = [0.0; N];
    }

    /// Updates d̂ from the state measured now and the velocity predicted for now one delay ago
    /// (`model`: the controller's model without d̂). No update until a full window has been
    /// predicted. Allocation-free.
    pub fn update<M: Robot<N> + ?Sized>(&mut self, model: &M, q: &[f64; N], qd: &[f64; N]) {
        if self.recorded < self.predicted.len() {
            return;
        }
        let predicted = self.predicted.get(0);
        let m = model.mass_matrix(q);
        let k = self.ts / (self.filter * self.delay);
        let mut next = self.estimate;
        for i in 0..N {
            let mut mean = 0.0;
            for j in 0..N {
                mean += m[i][j] * (qd[j] - predicted[j]);
            }
            next[i] += k * mean;
        }
        // A non-finite measurement must not poison the estimate for good.
        if next.iter().all(|x| x.is_finite()) {
            self.estimate = next;
        }
    }

    /// Stores the velocity predicted now for `t + D`.
    pub fn record(&mut self, predicted_qd: &[f64; N]) {
        self.predicted.push(*predicted_qd);
        self.recorded = (self.recorded + 1).min(self.predicted.len());
    }
}
