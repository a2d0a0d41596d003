//! The two prediction schemes for `P(t) ≈ E(t + D)`.
//!
//! * [`Scheme::Resimulation`] (default), *anchored re-simulation*: starting from the state
//!   measured at t, integrate the model over the torques applied on `[t − D, t)` (which act on
//!   the plant over `[t, t + D)`), RK4 at step `Ts / substeps`. Every step restarts from the
//!   measurement, so prediction errors do not accumulate and there is no internal dynamics.
//! * [`Scheme::Eq9`], the paper's Eq. (9) taken literally, discretised by the left rectangle rule:
//!   `P_k = E_k + Ts Σ_{i=k−N}^{k−1} f(P_i, U_i)`, with the integrand stored for the last N
//!   samples and the initial window filled by Eq. (10) (Euler from E(0) over the initial input).
//!   *Known weakness*: the sum re-uses its own past outputs, so the prediction error
//!   `ε(θ) = P(θ) − E(θ + D)` has dynamics of its own: linearized,
//!   `ε(t) = ∫_{t−D}^{t} A_f ε(θ) dθ` with `A_f = ∂f/∂E` the *open-loop* Jacobian, and for each
//!   eigenvalue λ of A_f a mode `s = λ(1 − e^{−sD})` (in discrete time `z^N = Ts λ Σ_{j<N} z^j`).
//!   For a pure double integrator A_f is nilpotent and the modes are harmless, but gravity gives
//!   an arm real open-loop eigenvalues λ > 0 (toppling modes), and as soon as `λD > 1` the mode
//!   has a real positive root: the prediction drifts away from the measured state's future even
//!   with an exact model. On Baxter (α = β = 3) this breaks the loop from D ≈ 0.3 s, while the
//!   re-simulation, which restarts from the measurement each step, works to D = 2 s. It also
//!   carries the rectangle rule's `O(Ts)` error against
//!   RK4's `O(Ts⁴)`. Kept for comparison only.
//!
//! [`Predictor`] holds a scheme's state (the buffered torques, the Eq. (9) integrand) and runs
//! it; the [`Controller`](crate::Controller) calls it once per sample.

use symdyn_runtime::Robot;

use crate::Trajectory;
use crate::delay::SampledDelay;
use crate::history::RingBuffer;
use crate::law::{ErrorState, TrackingLaw};
use crate::plant::rk4_step;
use crate::servo::{Command, Servo, rk4_step_servo};

/// How the controller predicts the state D ahead.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Anchored re-simulation from the measured state over the buffered applied torques.
    Resimulation {
        /// RK4 steps per sampling period (1 = RK4 at Ts).
        substeps: usize,
        /// Evaluate κ at the middle of the hold interval `[t + D, t + D + Ts)` instead of its
        /// start: after predicting the state at t + D, advance it by Ts/2 under the torque κ
        /// gives there, then evaluate κ with the desired trajectory at `t + D + Ts/2`. Cancels
        /// the zero-order hold's Ts/2 lag to first order (an extra RK4 half step and κ).
        midpoint: bool,
    },
    /// The paper's Eq. (9) as a discrete sum over stored past predictions.
    Eq9,
    /// Smith-predictor-style baseline: the model linearized at the measured state
    /// ([`Linearized`](crate::analysis::Linearized)), RK4 at Ts over the buffered torques, κ at t + D.
    Linear,
}

/// The default: re-simulation, RK4 at Ts, κ at the middle of the hold interval.
impl Default for Scheme {
    fn default() -> Self {
        Scheme::Resimulation {
            substeps: 1,
            midpoint: true,
        }
    }
}

impl Scheme {
    /// Short name: `resim`, `resim-mid` (re-simulation with κ at the middle of the hold
    /// interval) or `eq9`.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Resimulation {
                midpoint: false, ..
            } => "resim",
            Scheme::Resimulation { midpoint: true, .. } => "resim-mid",
            Scheme::Eq9 => "eq9",
            Scheme::Linear => "linear",
        }
    }
}

/// A prediction scheme's state over the window `[t − D, t)`; no allocation after construction.
#[derive(Debug, Clone)]
pub struct Predictor<const N: usize> {
    scheme: Option<Scheme>,
    delay: SampledDelay,
    initial: Command<N>,
    torques: RingBuffer<Command<N>>,
    /// The robot-side loop, if the commands carry set-points (its law is modelled over the
    /// buffered commands).
    servo: Option<Servo<N>>,
    integrand: RingBuffer<ErrorState<N>>,
    eq9_started: bool,
    /// Torques recorded so far (saturating at the window length).
    recorded: usize,
    /// The torque the initial (not yet overwritten) entries stand for, if not their stored
    /// value (the robot holding its pose: minus the model's torque offset).
    pub initial_override: Option<[f64; N]>,
}

impl<const N: usize> Predictor<N> {
    /// `scheme` (`None`: no prediction) over `delay`, with `initial_torque` applied over `[−D, 0)`.
    pub fn new(scheme: Option<Scheme>, delay: SampledDelay, initial_torque: [f64; N]) -> Self {
        Self::with_servo(scheme, delay, Command::torque(initial_torque), None)
    }

    /// [`new`](Self::new) for a robot whose joint `servo` (if any) executes the commands; the
    /// `initial` command stands for `[−D, 0)`. With a servo only the re-simulation models its
    /// law (the [`Controller`](crate::Controller) refuses other schemes).
    pub fn with_servo(
        scheme: Option<Scheme>,
        delay: SampledDelay,
        initial: Command<N>,
        servo: Option<Servo<N>>,
    ) -> Self {
        let n = delay.samples();
        let eq9 = matches!(scheme, Some(Scheme::Eq9));
        Self {
            scheme,
            delay,
            initial,
            torques: RingBuffer::new(n, initial),
            servo,
            integrand: RingBuffer::new(if eq9 { n } else { 0 }, ErrorState::ZERO),
            eq9_started: false,
            recorded: 0,
            initial_override: None,
        }
    }

    /// Restarts with the initial input history.
    pub fn reset(&mut self) {
        self.torques.fill(self.initial);
        self.integrand.fill(ErrorState::ZERO);
        self.eq9_started = false;
        self.recorded = 0;
    }

    /// The predicted joint state `(q, q̇)` at `t + D` from the measured one at `t`, and the
    /// (unsaturated) torque κ for it. Without a scheme the prediction is the measurement.
    pub fn predict<M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
        &mut self,
        model: &M,
        trajectory: &T,
        law: &TrackingLaw<N>,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> (([f64; N], [f64; N]), [f64; N]) {
        let (ts, d) = (self.delay.ts(), self.delay.sampled_seconds());
        match self.scheme {
            None => ((*q, *qd), law.torque(model, q, qd, &trajectory.sample(t))),
            Some(Scheme::Resimulation { substeps, midpoint }) => {
                let (mut pq, mut pqd) = (*q, *qd);
                let h = ts / substeps as f64;
                let initial = self.torques.len() - self.recorded;
                for (i, mut u) in self.torques.iter().enumerate() {
                    if i < initial
                        && let Some(hold) = self.initial_override
                    {
                        u.tau = hold;
                    }
                    match &self.servo {
                        None => (0..substeps)
                            .for_each(|_| rk4_step(model, &mut pq, &mut pqd, &u.tau, h)),
                        Some(servo) if servo.firmware_steps().is_some() => {
                            // A per-joint loop: modelled as the firmware runs it, its torque
                            // held over each firmware step (stiff for RK4 at Ts otherwise).
                            let n = servo.firmware_steps().unwrap_or(1);
                            let dtheta = 1.0 / n as f64;
                            for j in 0..n {
                                let theta = j as f64 * dtheta;
                                let tau = servo.torque(model, &u, theta, ts, &pq, &pqd);
                                rk4_step(model, &mut pq, &mut pqd, &tau, dtheta * ts);
                            }
                        }
                        Some(servo) => {
                            let dtheta = 1.0 / substeps as f64;
                            for j in 0..substeps {
                                let theta = j as f64 * dtheta;
                                rk4_step_servo(
                                    model, servo, &u, &mut pq, &mut pqd, theta, dtheta, ts,
                                );
                            }
                        }
                    }
                }
                let predicted = (pq, pqd);
                let tau = law.torque(model, &pq, &pqd, &trajectory.sample(t + d));
                if !midpoint {
                    return (predicted, tau);
                }
                rk4_step(model, &mut pq, &mut pqd, &tau, 0.5 * ts);
                let des = trajectory.sample(t + d + 0.5 * ts);
                (predicted, law.torque(model, &pq, &pqd, &des))
            }
            Some(Scheme::Linear) => {
                let lin = crate::linear::Linearized::at(model, q, qd, &self.acting_torque());
                let (mut pq, mut pqd) = (*q, *qd);
                for u in self.torques.iter() {
                    lin.rk4_step(&mut pq, &mut pqd, &u.tau, ts);
                }
                let tau = law.torque(model, &pq, &pqd, &trajectory.sample(t + d));
                ((pq, pqd), tau)
            }
            Some(Scheme::Eq9) => {
                let e = law.error_state(q, qd, &trajectory.sample(t));
                if !self.eq9_started {
                    self.start_eq9(model, trajectory, law, t, &e);
                }
                let mut p = e;
                for f in self.integrand.iter() {
                    p = p.add_scaled(ts, &f);
                }
                let des = trajectory.sample(t + d);
                let (pq, pqd) = law.joint_state(&p, &des);
                ((pq, pqd), law.torque(model, &pq, &pqd, &des))
            }
        }
    }

    /// The torque acting on the plant over the coming sample: the oldest buffered one, sent D
    /// ago (the initial torque before any was sent).
    pub fn acting_torque(&self) -> [f64; N] {
        if self.torques.is_empty() {
            self.initial.tau
        } else {
            self.torques.get(0).tau
        }
    }

    /// Buffers the command `cmd` sent at `t` (and, for Eq. (9), the integrand at the predicted
    /// state).
    pub fn record<M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
        &mut self,
        model: &M,
        trajectory: &T,
        law: &TrackingLaw<N>,
        t: f64,
        predicted: &([f64; N], [f64; N]),
        cmd: &Command<N>,
    ) {
        let tau = &cmd.tau;
        self.torques.push(*cmd);
        self.recorded = (self.recorded + 1).min(self.torques.len());
        if matches!(self.scheme, Some(Scheme::Eq9)) && !self.integrand.is_empty() {
            let des = trajectory.sample(t + self.delay.sampled_seconds());
            let p = law.error_state(&predicted.0, &predicted.1, &des);
            self.integrand.push(law.error_rate_fd(model, &p, tau, &des));
        }
    }

    /// Eq. (10): fills the integrand window over θ ∈ [t₀ − D, t₀) by Euler from P(t₀ − D) = E(t₀)
    /// under the initial input.
    fn start_eq9<M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
        &mut self,
        model: &M,
        trajectory: &T,
        law: &TrackingLaw<N>,
        t0: f64,
        e0: &ErrorState<N>,
    ) {
        self.eq9_started = true;
        let (ts, d) = (self.delay.ts(), self.delay.sampled_seconds());
        let mut p = *e0;
        for i in 0..self.delay.samples() {
            let theta = t0 - d + i as f64 * ts;
            let des = trajectory.sample(theta + d);
            let f = law.error_rate_fd(model, &p, &self.initial.tau, &des);
            self.integrand.push(f);
            p = p.add_scaled(ts, &f);
        }
    }
}
