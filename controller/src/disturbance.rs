//! An estimate d̂ of a constant unmodelled joint torque (payload, gravity residual), compatible
//! with the predictor: the plant obeys `M q̈ + C q̇ + G = τ + d`, the controller's model is the
//! nominal one plus d̂ ([`TorqueOffset`]), inside the predictor and the law alike (the
//! prediction holds d̂ constant over the horizon).
//!
//! The estimate compares the velocity measured now with the one the model predicts for now from
//! the previous sample under the torque that acted in between (known: it is the oldest entry of
//! the predictor's buffer): `d_raw = M(q) (q̇ₖ − q̇ₖ₋₁)/Ts + C q̇ + G − τ_acting`, low-pass filtered
//! with time constant `T_f`. The estimator's own loop has no delay (the torque that acted is
//! known when the measurement arrives), so it is stable for any `T_f > 0`; a constant d is
//! estimated exactly in steady state, which removes its steady tracking error. The estimate
//! also absorbs inertia errors times the acceleration, fed back through the delay: a larger
//! `T_f` keeps that term small (the cost in delay robustness is measured by the sweep).

use symdyn_runtime::{Dynamics, Robot};

use crate::plant::{Adjusted, Adjustment};

/// Default time constant of the estimate's low-pass filter, `T_f` (s).
pub const DEFAULT_FILTER: f64 = 0.5;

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

/// The estimator's state: the previous measurement, the torque that acted since, and d̂.
#[derive(Debug, Clone)]
pub struct DisturbanceObserver<const N: usize> {
    previous: Option<([f64; N], [f64; N])>,
    acting: [f64; N],
    estimate: [f64; N],
    ts: f64,
    blend: f64,
    fast_steps: usize,
    steps: usize,
}

/// Time constant of the estimate's filter while the robot holds its pose before the first
/// command arrives (s): the arm is held, so the estimate can be fast without feeding back the
/// closed loop's inertia errors.
pub const HOLD_FILTER: f64 = 0.1;

impl<const N: usize> DisturbanceObserver<N> {
    /// An observer sampled every `ts` seconds with filter time constant `filter` (s, > 0),
    /// [`HOLD_FILTER`] over its first `fast_steps` samples (the robot holding its pose).
    pub fn new(ts: f64, filter: f64, fast_steps: usize) -> Self {
        Self {
            previous: None,
            acting: [0.0; N],
            estimate: [0.0; N],
            ts,
            blend: ts / (filter + ts),
            fast_steps,
            steps: 0,
        }
    }

    /// The current estimate d̂ (N·m).
    pub fn estimate(&self) -> [f64; N] {
        self.estimate
    }

    /// Restarts from d̂ = 0.
    pub fn reset(&mut self) {
        self.previous = None;
        self.estimate = [0.0; N];
        self.steps = 0;
    }

    /// Updates d̂ from the measured state now (`model` is the controller's nominal model,
    /// without d̂); `effort`: the joint torque the robot reports as having acted over the last
    /// sample beyond its own gravity compensation, if it reports one (else the torque the
    /// controller knows it sent D earlier). Allocation-free.
    pub fn update<M: Robot<N> + ?Sized>(
        &mut self,
        model: &M,
        q: &[f64; N],
        qd: &[f64; N],
        effort: Option<&[f64; N]>,
    ) {
        let Some(prev) = self.previous else {
            return;
        };
        if let Some(e) = effort {
            self.acting = *e;
        }
        self.steps += 1;
        let blend = if self.steps <= self.fast_steps {
            self.ts / (HOLD_FILTER + self.ts)
        } else {
            self.blend
        };
        // M and the bias at the middle of the sample: the raw estimate is then second order.
        let qm: [f64; N] = std::array::from_fn(|i| 0.5 * (q[i] + prev.0[i]));
        let vm: [f64; N] = std::array::from_fn(|i| 0.5 * (qd[i] + prev.1[i]));
        let m = model.mass_matrix(&qm);
        let b = model.bias(&qm, &vm);
        for i in 0..N {
            let mut raw = b[i] - self.acting[i];
            for j in 0..N {
                raw += m[i][j] * (qd[j] - prev.1[j]) / self.ts;
            }
            let next = self.estimate[i] + blend * (raw - self.estimate[i]);
            // A non-finite measurement must not poison the estimate for good.
            if next.is_finite() {
                self.estimate[i] = next;
            }
        }
    }

    /// Stores the measured state and the torque acting on the joints until the next sample.
    pub fn record(&mut self, q: &[f64; N], qd: &[f64; N], acting: &[f64; N]) {
        self.previous = Some((*q, *qd));
        self.acting = *acting;
    }
}
