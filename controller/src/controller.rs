//! The sampled controller: measurement in, saturated torque out, one call per sample, no heap
//! allocation after construction.

use symdyn_runtime::Robot;

use crate::delay::delay_samples;
use crate::history::RingBuffer;
use crate::law::{ErrorState, TrackingLaw, saturate};
use crate::plant::rk4_step;
use crate::{ControlError, Gains, Scheme, Trajectory};

/// The torque assumed applied over `[−D, 0)`, before the controller's first command arrives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitialInput {
    /// The model's gravity torque `G(q₀)`, holding the arm still (default).
    #[default]
    GravityHold,
    /// Zero torque (the arm is stationary only if the plant compensates gravity itself, as the
    /// real Baxter does: "no control torque before t = D").
    Zero,
}

/// Settings of a [`Controller`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig<const N: usize> {
    /// Sampling period Ts in seconds (Baxter: 0.01).
    pub ts: f64,
    /// The input delay D the controller compensates, a whole number of samples.
    pub delay: f64,
    /// Prediction scheme, or `None` for the plain law `κ(E(t))` (no delay compensation).
    pub predictor: Option<Scheme>,
    /// The gains α, β.
    pub gains: Gains<N>,
    /// Clamp torques to the model's effort limits (the clamped torques are what is buffered).
    pub saturate: bool,
    /// Torque over `[−D, 0)`.
    pub initial_input: InitialInput,
}

impl<const N: usize> ControllerConfig<N> {
    /// Ts = 0.01 s, re-simulation predictor, saturation on, gravity-holding initial input.
    pub fn new(delay: f64, gains: Gains<N>) -> Self {
        Self {
            ts: crate::BAXTER_TS,
            delay,
            predictor: Some(Scheme::default()),
            gains,
            saturate: true,
            initial_input: InitialInput::GravityHold,
        }
    }
}

/// Predictor-based tracking controller for a plant whose input is delayed by D.
///
/// Call [`step`](Self::step) once per sample with the measured state; it returns the torque to
/// send now (it will act on the joints at `t + D`) and buffers it for the predictor.
#[derive(Debug, Clone)]
pub struct Controller<'a, const N: usize, M: ?Sized, T: ?Sized> {
    model: &'a M,
    trajectory: &'a T,
    law: TrackingLaw<N>,
    config: ControllerConfig<N>,
    samples: usize,
    initial_torque: [f64; N],
    torques: RingBuffer<[f64; N]>,
    integrand: RingBuffer<ErrorState<N>>,
    eq9_started: bool,
    predicted: ([f64; N], [f64; N]),
}

impl<'a, const N: usize, M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized> Controller<'a, N, M, T> {
    /// A controller for `model` tracking `trajectory`; `q0` is the pose over `[−D, 0)` (used for
    /// the gravity-holding initial input). Errors if D or Ts is invalid or D is not a whole
    /// number of samples.
    pub fn new(
        model: &'a M,
        trajectory: &'a T,
        config: ControllerConfig<N>,
        q0: &[f64; N],
    ) -> Result<Self, ControlError> {
        let samples = delay_samples(config.delay, config.ts)?;
        if let Some(Scheme::Resimulation { substeps: 0, .. }) = config.predictor {
            return Err(ControlError::InvalidConfig(
                "the re-simulation predictor needs at least one RK4 substep".into(),
            ));
        }
        let initial_torque = match config.initial_input {
            InitialInput::GravityHold => model.gravity(q0),
            InitialInput::Zero => [0.0; N],
        };
        let eq9 = matches!(config.predictor, Some(Scheme::Eq9));
        Ok(Self {
            model,
            trajectory,
            law: TrackingLaw::new(config.gains),
            config,
            samples,
            initial_torque,
            torques: RingBuffer::new(samples, initial_torque),
            integrand: RingBuffer::new(if eq9 { samples } else { 0 }, ErrorState::ZERO),
            eq9_started: false,
            predicted: (*q0, [0.0; N]),
        })
    }

    /// The delay in samples, N = D / Ts.
    pub fn delay_samples(&self) -> usize {
        self.samples
    }

    /// The settings.
    pub fn config(&self) -> &ControllerConfig<N> {
        &self.config
    }

    /// The torque assumed applied over `[−D, 0)` (the plant must apply the same).
    pub fn initial_torque(&self) -> [f64; N] {
        self.initial_torque
    }

    /// The joint state `(q, q̇)` the last step predicted for `t + D` (the measured state when
    /// there is no predictor).
    pub fn prediction(&self) -> ([f64; N], [f64; N]) {
        self.predicted
    }

    /// Restarts with the initial input history (as after construction).
    pub fn reset(&mut self) {
        self.torques.fill(self.initial_torque);
        self.integrand.fill(ErrorState::ZERO);
        self.eq9_started = false;
    }

    /// One control step at time `t` with the measured joint state: returns the (saturated)
    /// torque to apply now. Allocation-free.
    pub fn step(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let d = self.samples as f64 * self.config.ts;
        let mut tau = match self.config.predictor {
            None => {
                self.predicted = (*q, *qd);
                let des = self.trajectory.sample(t);
                self.law.torque(self.model, q, qd, &des)
            }
            Some(Scheme::Resimulation { substeps, midpoint }) => {
                let (mut pq, mut pqd) = (*q, *qd);
                let h = self.config.ts / substeps as f64;
                for u in self.torques.iter() {
                    for _ in 0..substeps {
                        rk4_step(self.model, &mut pq, &mut pqd, &u, h);
                    }
                }
                self.predicted = (pq, pqd);
                let des = self.trajectory.sample(t + d);
                let tau = self.law.torque(self.model, &pq, &pqd, &des);
                if midpoint {
                    rk4_step(self.model, &mut pq, &mut pqd, &tau, 0.5 * self.config.ts);
                    let des = self.trajectory.sample(t + d + 0.5 * self.config.ts);
                    self.law.torque(self.model, &pq, &pqd, &des)
                } else {
                    tau
                }
            }
            Some(Scheme::Eq9) => {
                let e = self.law.error_state(q, qd, &self.trajectory.sample(t));
                if !self.eq9_started {
                    self.start_eq9(t, &e);
                }
                let mut p = e;
                for f in self.integrand.iter() {
                    p = p.add_scaled(self.config.ts, &f);
                }
                let des = self.trajectory.sample(t + d);
                let (pq, pqd) = self.law.joint_state(&p, &des);
                self.predicted = (pq, pqd);
                self.law.torque(self.model, &pq, &pqd, &des)
            }
        };
        if self.config.saturate {
            saturate(&mut tau, self.model.limits());
        }
        self.torques.push(tau);
        if matches!(self.config.predictor, Some(Scheme::Eq9)) && !self.integrand.is_empty() {
            let (pq, pqd) = self.predicted;
            let des = self.trajectory.sample(t + d);
            let p = self.law.error_state(&pq, &pqd, &des);
            let f = self.law.error_rate_fd(self.model, &p, &tau, &des);
            self.integrand.push(f);
        }
        tau
    }

    /// Eq. (10): fills the integrand window over θ ∈ [t₀ − D, t₀) by Euler from P(t₀ − D) = E(t₀)
    /// under the initial input.
    fn start_eq9(&mut self, t0: f64, e0: &ErrorState<N>) {
        self.eq9_started = true;
        let ts = self.config.ts;
        let d = self.samples as f64 * ts;
        let mut p = *e0;
        for i in 0..self.samples {
            let theta = t0 - d + i as f64 * ts;
            let des = self.trajectory.sample(theta + d);
            let f = self
                .law
                .error_rate_fd(self.model, &p, &self.initial_torque, &des);
            self.integrand.push(f);
            p = p.add_scaled(ts, &f);
        }
    }
}
