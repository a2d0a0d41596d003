//! The sampled controller: measurement in, saturated torque out, one call per sample, no heap
//! allocation after construction.

use symdyn_runtime::Robot;

use crate::delay::SampledDelay;
use crate::disturbance::{DisturbanceObserver, Offset, TorqueOffset};
use crate::integral::{IntegralAction, Integrator};
use crate::law::{TrackingLaw, saturate};
use crate::observer::PredictionErrorObserver;
use crate::plant::Adjusted;
use crate::predictor::Predictor;
use crate::servo::{Command, RobotSideLoop, Servo};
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
    /// Zero control torque while the robot's own position loop holds the initial pose until the
    /// first command arrives at t = D (then the torque stream takes over); gravity compensated
    /// by the robot as with [`Zero`](Self::Zero). The plant side is the simulator's.
    Hold,
}

impl InitialInput {
    /// Whether the plant's firmware compensates gravity in this mode.
    pub fn plant_compensates_gravity(self) -> bool {
        !matches!(self, InitialInput::GravityHold)
    }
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
    /// the law ([`DisturbanceObserver`](crate::DisturbanceObserver)): the estimate's filter time constant (s), `None` for no
    /// estimate. Needs the re-simulation predictor and D > 0.
    pub disturbance_filter: Option<f64>,
    /// The robot executes each command with a joint loop on its side of the delay
    /// ([`crate::servo::RobotSideLoop`]): the command carries the predicted state as a
    /// set-point, and the predictor models the loop. Needs the re-simulation predictor and
    /// [`InitialInput::Hold`] (the loop holds the pose until the first command arrives).
    /// `None` (default): torque mode, the paper's setting.
    /// With the disturbance estimate the robot must report the torque that acted
    /// ([`Controller::command_with_effort`]): the loop's share of it is known only to the robot.
    pub robot_side_loop: Option<RobotSideLoop>,
    /// Estimate the unmodelled torque from the prediction error instead
    /// ([`crate::observer`]): the filter time constant T_f (s; stable for `T_f > 2D/π`,
    /// [`crate::observer::filter_for_delay`] gives 6D/π), `None` for none. Needs the
    /// re-simulation predictor, D > 0, torque mode (no joint servo) and no
    /// [`disturbance_filter`](Self::disturbance_filter).
    pub prediction_observer: Option<f64>,
    /// Integral action on the measured tracking error ([`crate::integral`]), `None` for none.
    /// Torque mode only (no robot-side loop).
    pub integral: Option<IntegralAction>,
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
            disturbance_filter: None,
            robot_side_loop: None,
            prediction_observer: None,
            integral: None,
        }
    }

    /// Turns on the disturbance estimate with the default filter
    /// ([`DEFAULT_FILTER`](crate::disturbance::DEFAULT_FILTER)).
    pub fn with_disturbance_estimate(mut self) -> Self {
        self.disturbance_filter = Some(crate::disturbance::DEFAULT_FILTER);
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
    prediction_observer: Option<PredictionErrorObserver<N>>,
    integrator: Option<Integrator<N>>,
    /// The last command's torque and, per joint, whether it was clamped (anti-windup).
    last_clamped: ([f64; N], [bool; N]),
    servo: Option<Servo<N>>,
    initial: Command<N>,
}

impl<'a, const N: usize, M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized> Controller<'a, N, M, T> {
    /// A controller for `model` tracking `trajectory`; `q0` is the pose over `[−D, 0)` (used for
    /// the gravity-holding initial input). Errors if the re-simulation has no substeps, or if
    /// saturation is on and a joint has no (finite) effort limit, naming the joint.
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
        // Saturation clamps at ±effort: a robot file without an effort limit cannot be saturated.
        if config.saturate
            && let Some((j, name)) = (model.limits().iter().zip(model.joint_names()))
                .find(|(l, _)| !l.effort.is_finite())
        {
            return Err(ControlError::InvalidConfig(format!(
                "robot `{}`: joint `{name}` has no effort limit (`limits.effort`), which torque \
                 saturation needs; add it to the robot file or turn saturation off (joint limits \
                 {j:?})",
                model.name()
            )));
        }
        Self::check_incremental(&config)?;
        let observer = Self::observer(&config)?;
        let prediction_observer = Self::prediction_observer(&config)?;
        let servo = Self::servo(model, &config, q0)?;
        let integrator = Self::integrator(&config)?;
        let initial_torque = match config.initial_input {
            InitialInput::GravityHold => model.gravity(q0),
            InitialInput::Zero | InitialInput::Hold => [0.0; N],
        };
        let initial = match servo {
            Some(_) => Command::hold(q0),
            None => Command::torque(initial_torque),
        };
        let predictor = Predictor::with_servo(config.predictor, config.delay, initial, servo);
        Ok(Self {
            model,
            trajectory,
            law: TrackingLaw::new(config.gains),
            config,
            initial_torque,
            predictor,
            predicted: (*q0, [0.0; N]),
            observer,
            prediction_observer,
            integrator,
            last_clamped: ([0.0; N], [false; N]),
            servo,
            initial,
        })
    }

    /// The incremental predictor updates a trajectory of a fixed model: a model that changes
    /// every step (the disturbance estimates add d̂ to it) or a robot-side loop (not in its
    /// linearization) would leave it wrong, so they are refused.
    fn check_incremental(config: &ControllerConfig<N>) -> Result<(), ControlError> {
        let Some(Scheme::Incremental { settings, .. }) = config.predictor else {
            return Ok(());
        };
        settings.validate()?;
        let window = config.delay.samples();
        if window > crate::incremental::MAX_WINDOW {
            return Err(ControlError::InvalidConfig(format!(
                "the incremental predictor keeps at most {} samples of delay (got {window}: \
                 D = {} s at Ts = {} s); use the re-simulation predictor",
                crate::incremental::MAX_WINDOW,
                config.delay.sampled_seconds(),
                config.ts()
            )));
        }
        if config.robot_side_loop.is_some()
            || config.disturbance_filter.is_some()
            || config.prediction_observer.is_some()
        {
            return Err(ControlError::InvalidConfig(
                "the incremental predictor is for torque mode with a fixed model: no robot-side \
                 loop, no disturbance estimate and no prediction observer (use the \
                 re-simulation predictor with them)"
                    .into(),
            ));
        }
        Ok(())
    }

    /// What the incremental predictor did so far (`None` with another scheme).
    pub fn incremental_stats(&self) -> Option<crate::incremental::IncrementalStats> {
        self.predictor.incremental_stats()
    }

    /// The full re-simulation's prediction from the measured `(q, q̇)` over the torques buffered
    /// now (RK4 at Ts, the model with the current d̂): what the next [`step`](Self::step) at this
    /// measurement predicts with [`Scheme::Resimulation`] (one substep, no robot-side loop), and
    /// what [`Scheme::Incremental`] approximates. Call it before that step.
    pub fn resimulated_prediction(&self, q: &[f64; N], qd: &[f64; N]) -> ([f64; N], [f64; N]) {
        let model: Offset<'_, M, N> =
            Adjusted::with(self.model, TorqueOffset(self.disturbance_estimate()));
        self.predictor.resimulated(&model, q, qd)
    }

    fn integrator(config: &ControllerConfig<N>) -> Result<Option<Integrator<N>>, ControlError> {
        let Some(settings) = config.integral else {
            return Ok(None);
        };
        if config.robot_side_loop.is_some() {
            return Err(ControlError::InvalidConfig(
                "integral action is for torque mode: it needs no robot-side loop".into(),
            ));
        }
        Integrator::new(settings, config.ts(), config.delay.samples()).map(Some)
    }

    /// The integrator's state ζ = ∫ e₁ (rad·s; zero without integral action).
    pub fn integral_state(&self) -> [f64; N] {
        self.integrator.as_ref().map_or([0.0; N], |i| i.state())
    }

    fn servo(
        model: &M,
        config: &ControllerConfig<N>,
        q0: &[f64; N],
    ) -> Result<Option<Servo<N>>, ControlError> {
        let Some(settings) = config.robot_side_loop else {
            return Ok(None);
        };
        settings.validate()?;
        let resim = matches!(config.predictor, Some(Scheme::Resimulation { .. }));
        if !resim || config.initial_input != InitialInput::Hold {
            return Err(ControlError::InvalidConfig(format!(
                "the robot-side loop needs the re-simulation predictor (the only scheme that \
                 models it) and the `hold` initial input (got {:?}, {:?})",
                config.predictor.map(|s| s.name()),
                config.initial_input
            )));
        }
        Ok(Some(Servo::new(model, &settings, q0, config.ts())))
    }

    /// The robot-side loop the commands are meant for (its gains), if any.
    pub fn joint_servo(&self) -> Option<&Servo<N>> {
        self.servo.as_ref()
    }

    /// The command standing for `[−D, 0)` (the plant must apply the same).
    pub fn initial_command(&self) -> Command<N> {
        self.initial
    }

    fn observer(
        config: &ControllerConfig<N>,
    ) -> Result<Option<DisturbanceObserver<N>>, ControlError> {
        let Some(tf) = config.disturbance_filter else {
            return Ok(None);
        };
        let n = config.delay.samples();
        let resim = matches!(config.predictor, Some(Scheme::Resimulation { .. }));
        if !resim || n == 0 || !(tf.is_finite() && tf > 0.0) {
            return Err(ControlError::InvalidConfig(format!(
                "the disturbance estimate needs the re-simulation predictor, D > 0 and a filter \
                 time constant > 0 (got {tf} s, D = {} s)",
                config.delay.sampled_seconds()
            )));
        }
        let fast = if config.initial_input == InitialInput::Hold {
            n
        } else {
            0
        };
        Ok(Some(DisturbanceObserver::new(config.delay.ts(), tf, fast)))
    }

    fn prediction_observer(
        config: &ControllerConfig<N>,
    ) -> Result<Option<PredictionErrorObserver<N>>, ControlError> {
        let Some(tf) = config.prediction_observer else {
            return Ok(None);
        };
        let resim = matches!(config.predictor, Some(Scheme::Resimulation { .. }));
        if !resim || config.robot_side_loop.is_some() || config.disturbance_filter.is_some() {
            return Err(ControlError::InvalidConfig(
                "the prediction-error observer needs the re-simulation predictor, torque mode \
                 (no joint servo) and no one-step disturbance estimate"
                    .into(),
            ));
        }
        PredictionErrorObserver::new(config.delay.ts(), config.delay.samples(), tf).map(Some)
    }

    /// The current disturbance estimate d̂ (N·m; zero without an estimate): the one-step
    /// estimate's or the prediction-error observer's.
    pub fn disturbance_estimate(&self) -> [f64; N] {
        if let Some(o) = &self.prediction_observer {
            return o.estimate();
        }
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
        if let Some(o) = self.prediction_observer.as_mut() {
            o.reset();
        }
        if let Some(i) = self.integrator.as_mut() {
            i.reset();
        }
        self.last_clamped = ([0.0; N], [false; N]);
    }

    /// One control step at time `t` with the measured joint state: returns the (saturated)
    /// torque to apply now. Allocation-free.
    pub fn step(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.step_with_effort(t, q, qd, None)
    }

    /// [`step`](Self::step) with the joint torque the robot reports as having acted over the
    /// last sample beyond its own gravity compensation (used by the disturbance estimate; with
    /// [`InitialInput::Hold`] it is how the holding effort, and so the disturbance, is seen
    /// before the first command arrives). Allocation-free.
    pub fn step_with_effort(
        &mut self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
        effort: Option<&[f64; N]>,
    ) -> [f64; N] {
        self.command_with_effort(t, q, qd, effort).tau
    }

    /// [`step_with_effort`](Self::step_with_effort) returning the whole command: the torque
    /// and, for a robot with a robot-side loop, its set-point segment (the predicted state at
    /// `t + D` and the model's motion from it under the torque over one period).
    /// Allocation-free.
    pub fn command_with_effort(
        &mut self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
        effort: Option<&[f64; N]>,
    ) -> Command<N> {
        self.command_anchored(t, (q, qd), (q, qd), effort)
    }

    /// [`command_with_effort`](Self::command_with_effort) with the predictor anchored on
    /// `anchor` instead of the measurement, while the disturbance estimate (if any) reads the
    /// `measured` state: the open-loop ablation feeds the anchor from a nominal simulation
    /// (the model under the same commands), so the measured state reaches the commands only
    /// through the estimate, or not at all. Allocation-free.
    pub fn command_anchored(
        &mut self,
        t: f64,
        anchor: (&[f64; N], &[f64; N]),
        measured: (&[f64; N], &[f64; N]),
        effort: Option<&[f64; N]>,
    ) -> Command<N> {
        let (q, qd) = anchor;
        let (trajectory, law) = (self.trajectory, &self.law);
        if let Some(o) = self.observer.as_mut() {
            let (q, qd) = measured;
            o.update(self.model, q, qd, effort);
            // The torque acting until the next sample was sent D ago: the oldest buffered one.
            o.record(q, qd, &self.predictor.acting_torque());
        }
        if let Some(o) = self.prediction_observer.as_mut() {
            o.update(self.model, q, qd);
        }
        let dhat = self.disturbance_estimate();
        if self.config.initial_input == InitialInput::Hold && self.servo.is_none() {
            // Until the first command arrives the robot holds its pose: in the model (which adds
            // d̂) that is the torque −d̂.
            self.predictor.initial_override = Some(dhat.map(|x| -x));
        }
        let model: Offset<'_, M, N> = Adjusted::with(self.model, TorqueOffset(dhat));
        let (predicted, mut tau) = self.predictor.predict(&model, trajectory, law, t, q, qd);
        if let Some(i) = self.integrator.as_mut() {
            // ζ integrates the anchor's error (the measurement; the nominal twin in the
            // open-loop ablation), and acts at the predicted state through M̂.
            let des = trajectory.sample(t).q;
            let e1: [f64; N] = std::array::from_fn(|j| des[j] - q[j]);
            i.update(&e1, &self.last_clamped.1, &self.last_clamped.0);
            let m = self.model.mass_matrix(&predicted.0);
            let extra = crate::linalg::mat_vec(&m, &i.acceleration());
            tau.iter_mut().zip(extra).for_each(|(t, x)| *t += x);
        }
        if self.config.saturate {
            let unclamped = tau;
            saturate(&mut tau, self.model.limits());
            self.last_clamped = (tau, std::array::from_fn(|j| tau[j] != unclamped[j]));
        }
        let mut cmd = Command::torque(tau);
        if self.servo.is_some() {
            // The set-point: the predicted state, and where the model (with d̂) takes it under
            // the torque over the hold period; with an exact model the arm follows it exactly.
            let (mut eq, mut eqd) = predicted;
            crate::plant::rk4_step(&model, &mut eq, &mut eqd, &tau, self.config.ts());
            cmd.start = predicted;
            cmd.end = (eq, eqd);
        }
        self.predictor
            .record(&model, trajectory, law, t, &predicted, &cmd);
        if let Some(o) = self.prediction_observer.as_mut() {
            o.record(&predicted.1);
        }
        self.predicted = predicted;
        cmd
    }
}
