//! The sampled controller: measurement in, saturated torque out, one call per sample, no heap
//! allocation after construction.

use symdyn_runtime::Robot;

use crate::delay::SampledDelay;
use crate::disturbance::{DisturbanceObserver, Offset, TorqueOffset};
use crate::law::{TrackingLaw, saturate};
use crate::plant::Adjusted;
use crate::predictor::Predictor;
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
    /// The input delay D the controller compensates, with the sampling period Ts.
    pub delay: SampledDelay,
    /// Prediction scheme, or `None` for the plain law `κ(E(t))` (no delay compensation).
    pub predictor: Option<Scheme>,
    /// The gains α, β.
    pub gains: Gains<N>,
    /// Clamp torques to the model's effort limits (the clamped torques are what is buffered).
    pub saturate: bool,
    /// Torque over `[−D, 0)`.
    pub initial_input: InitialInput,
    /// Estimate a constant unmodelled torque d̂ and add it to the model in the predictor and
    /// the law ([`crate::disturbance`]): the integrator gain g (1/s), `None` for no estimate.
    /// Needs the re-simulation predictor and D > 0; stable for `g D < π/2`.
    pub disturbance_gain: Option<f64>,
}

impl<const N: usize> ControllerConfig<N> {
    /// Compensates `delay` (which carries the sampling period) with the default re-simulation
    /// predictor, saturation on and the gravity-holding initial input.
    pub fn new(delay: SampledDelay, gains: Gains<N>) -> Self {
        Self {
            delay,
            predictor: Some(Scheme::default()),
            gains,
            saturate: true,
            initial_input: InitialInput::GravityHold,
            disturbance_gain: None,
        }
    }

    /// Turns on the disturbance estimate with the default gain `g = 0.5 / D`.
    pub fn with_disturbance_estimate(mut self) -> Self {
        let d = self.delay.sampled_seconds().max(self.delay.ts());
        self.disturbance_gain = Some(crate::disturbance::DEFAULT_GAIN_DELAY_PRODUCT / d);
        self
    }

    /// The sampling period Ts (s).
    pub fn ts(&self) -> f64 {
        self.delay.ts()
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
    initial_torque: [f64; N],
    predictor: Predictor<N>,
    predicted: ([f64; N], [f64; N]),
    observer: Option<DisturbanceObserver<N>>,
}

impl<'a, const N: usize, M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized> Controller<'a, N, M, T> {
    /// A controller for `model` tracking `trajectory`; `q0` is the pose over `[−D, 0)` (used for
    /// the gravity-holding initial input). Errors if the re-simulation has no substeps.
    pub fn new(
        model: &'a M,
        trajectory: &'a T,
        config: ControllerConfig<N>,
        q0: &[f64; N],
    ) -> Result<Self, ControlError> {
        if let Some(Scheme::Resimulation { substeps: 0, .. }) = config.predictor {
            return Err(ControlError::InvalidConfig(
                "the re-simulation predictor needs at least one RK4 substep".into(),
            ));
        }
        let observer = Self::observer(&config)?;
        let initial_torque = match config.initial_input {
            InitialInput::GravityHold => model.gravity(q0),
            InitialInput::Zero => [0.0; N],
        };
        Ok(Self {
            model,
            trajectory,
            law: TrackingLaw::new(config.gains),
            config,
            initial_torque,
            predictor: Predictor::new(config.predictor, config.delay, initial_torque),
            predicted: (*q0, [0.0; N]),
            observer,
        })
    }

    fn observer(
        config: &ControllerConfig<N>,
    ) -> Result<Option<DisturbanceObserver<N>>, ControlError> {
        let Some(g) = config.disturbance_gain else {
            return Ok(None);
        };
        let n = config.delay.samples();
        let resim = matches!(config.predictor, Some(Scheme::Resimulation { .. }));
        let d = config.delay.sampled_seconds();
        if !resim || n == 0 || !(g.is_finite() && g > 0.0 && g * d < std::f64::consts::FRAC_PI_2) {
            return Err(ControlError::InvalidConfig(format!(
                "the disturbance estimate needs the re-simulation predictor, D > 0 and a gain g > 0 \
                 with g·D < π/2 (got g = {g} 1/s, D = {d} s)"
            )));
        }
        Ok(Some(DisturbanceObserver::new(n, config.delay.ts(), g)))
    }

    /// The current disturbance estimate d̂ (N·m; zero without the estimate).
    pub fn disturbance_estimate(&self) -> [f64; N] {
        self.observer.as_ref().map_or([0.0; N], |o| o.estimate())
    }

    /// The delay in samples, N = D / Ts.
    pub fn delay_samples(&self) -> usize {
        self.config.delay.samples()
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
        self.predictor.reset();
        if let Some(o) = self.observer.as_mut() {
            o.reset();
        }
    }

    /// One control step at time `t` with the measured joint state: returns the (saturated)
    /// torque to apply now. Allocation-free.
    pub fn step(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let (trajectory, law) = (self.trajectory, &self.law);
        if let Some(o) = self.observer.as_mut() {
            o.update(self.model, q, qd);
        }
        let model: Offset<'_, M, N> =
            Adjusted::with(self.model, TorqueOffset(self.disturbance_estimate()));
        let (predicted, mut tau) = self.predictor.predict(&model, trajectory, law, t, q, qd);
        if self.config.saturate {
            saturate(&mut tau, self.model.limits());
        }
        self.predictor
            .record(&model, trajectory, law, t, &predicted, &tau);
        if let Some(o) = self.observer.as_mut() {
            o.record(&predicted.1);
        }
        self.predicted = predicted;
        tau
    }
}
