//! An estimate d̂ of a constant unmodelled joint torque (payload, gravity residual), compatible
//! with the predictor: the plant obeys `M q̈ + C q̇ + G = τ + d`, the controller's model is the
//! nominal one plus d̂ ([`TorqueOffset`]), inside the predictor and the law alike.
//!
//! The estimate compares, at each sample t ≥ D, the velocity the predictor forecast D ago for
//! *now* with the velocity measured now. Over the horizon the forecast used d̂(t − D), so for a
//! constant d the residual is `Δq̇ ≈ M⁻¹ (d − d̂(t − D)) D`, and the update
//! `d̂ ← d̂ + g Ts M Δq̇ / D` is the delayed integrator `ḋ̂ = g (d − d̂(t − D))`: stable for
//! `g D < π/2`, well damped at the default `g D = 0.5`, and exact in steady state (no steady
//! error for a constant disturbance).

use symdyn_runtime::{Dynamics, Robot};

use crate::history::RingBuffer;
use crate::plant::{Adjusted, Adjustment};

/// Default `g·D` of the estimate's delayed integrator (phase margin ≈ 60°).
pub const DEFAULT_GAIN_DELAY_PRODUCT: f64 = 0.5;

/// A constant extra joint torque d added to every applied torque: `M q̈ + C q̇ + G = τ + d`
/// (so G and the bias appear reduced by d).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueOffset<const N: usize>(pub [f64; N]);

impl<const N: usize> Adjustment<N> for TorqueOffset<N> {
    fn gravity<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N]) -> [f64; N] {
        let g = r.gravity(q);
        std::array::from_fn(|i| g[i] - self.0[i])
    }
    fn bias<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let b = r.bias(q, qd);
        std::array::from_fn(|i| b[i] - self.0[i])
    }
    fn forward_dynamics<R: Robot<N> + ?Sized>(
        &self,
        r: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> [f64; N] {
        let t: [f64; N] = std::array::from_fn(|i| tau[i] + self.0[i]);
        r.forward_dynamics(q, qd, &t)
    }
    fn dynamics<R: Robot<N> + ?Sized>(&self, r: &R, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = r.dynamics(q, qd);
        for i in 0..N {
            d.g[i] -= self.0[i];
        }
        d
    }
}

/// A robot model with a constant torque offset ([`TorqueOffset`]).
pub type Offset<'a, R, const N: usize> = Adjusted<'a, R, TorqueOffset<N>>;

/// The estimator's state: the last N predictions (for t, …, t + D − Ts) and d̂.
#[derive(Debug, Clone)]
pub struct DisturbanceObserver<const N: usize> {
    predictions: RingBuffer<[f64; N]>,
    estimate: [f64; N],
    steps: usize,
    gain_ts_over_d: f64,
}

impl<const N: usize> DisturbanceObserver<N> {
    /// An observer for a delay of `samples` samples of `ts` seconds with integrator gain
    /// `gain` (1/s); `samples` must be at least 1.
    pub fn new(samples: usize, ts: f64, gain: f64) -> Self {
        let d = samples as f64 * ts;
        Self {
            predictions: RingBuffer::new(samples, [0.0; N]),
            estimate: [0.0; N],
            steps: 0,
            gain_ts_over_d: gain * ts / d,
        }
    }

    /// The current estimate d̂ (N·m).
    pub fn estimate(&self) -> [f64; N] {
        self.estimate
    }

    /// Restarts from d̂ = 0.
    pub fn reset(&mut self) {
        self.predictions.fill([0.0; N]);
        self.estimate = [0.0; N];
        self.steps = 0;
    }

    /// Updates d̂ from the measured velocity now and the velocity predicted D ago for now
    /// (only once a full window of real predictions exists). Allocation-free.
    pub fn update<M: Robot<N> + ?Sized>(&mut self, model: &M, q: &[f64; N], qd: &[f64; N]) {
        if self.steps < self.predictions.len() {
            return;
        }
        let forecast = self.predictions.get(0);
        let m = model.mass_matrix(q);
        for i in 0..N {
            let mut r = 0.0;
            for j in 0..N {
                r += m[i][j] * (qd[j] - forecast[j]);
            }
            let next = self.estimate[i] + self.gain_ts_over_d * r;
            // A non-finite measurement must not poison the estimate for good.
            if next.is_finite() {
                self.estimate[i] = next;
            }
        }
    }

    /// Stores the velocity predicted now for t + D.
    pub fn record(&mut self, predicted_qd: &[f64; N]) {
        self.predictions.push(*predicted_qd);
        self.steps += 1;
    }
}
