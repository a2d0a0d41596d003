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
//! * [`Scheme::Incremental`], the re-simulation (RK4 at Ts) kept up to date across steps by its
//!   sensitivity to the measurement's mismatch, with an error monitor that runs the full
//!   re-simulation when needed ([`crate::incremental`]): on an exact model a step costs a
//!   tenth of it or less.
//!
//! [`Predictor`] holds a scheme's state (the buffered torques, the Eq. (9) integrand) and runs
//! it; the [`Controller`](crate::Controller) calls it once per sample.

use symdyn_runtime::Robot;

use crate::Trajectory;
use crate::delay::SampledDelay;
use crate::history::RingBuffer;
use crate::incremental::{Incremental, IncrementalSettings, IncrementalStats};
use crate::law::{ErrorState, TrackingLaw};
use crate::plant::rk4_step;
use crate::servo::{Command, Servo, rk4_step_servo};

/// How the controller predicts the state D ahead.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// The re-simulation at RK4 step Ts, updated from the previous step's trajectory to first
    /// order in the measurement's mismatch with it, and fully redone when the estimated error
    /// exceeds the tolerance and every `refresh_every` steps ([`crate::incremental`]). Torque
    /// mode with a fixed model only: no robot-side loop and no disturbance estimate.
    Incremental {
        /// κ at the middle of the hold interval, as [`Scheme::Resimulation`]'s `midpoint`.
        midpoint: bool,
        /// The error monitor's tolerance and refresh period.
        settings: IncrementalSettings,
    },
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
    /// interval), `incremental`, `incremental-mid`, `eq9` or `linear`.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Resimulation {
                midpoint: false, ..
            } => "resim",
            Scheme::Resimulation { midpoint: true, .. } => "resim-mid",
            Scheme::Incremental {
                midpoint: false, ..
            } => "incremental",
            Scheme::Incremental { midpoint: true, .. } => "incremental-mid",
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
    incremental: Option<Incremental<N>>,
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
        let incremental = match scheme {
            Some(Scheme::Incremental { settings, .. }) => Some(Incremental::new(settings, n)),
            _ => None,
        };
        Self {
            scheme,
            delay,
            initial,
            torques: RingBuffer::new(n, initial),
            servo,
            integrand: RingBuffer::new(if eq9 { n } else { 0 }, ErrorState::ZERO),
            eq9_started: false,
            incremental,
            recorded: 0,
            initial_override: None,
        }
    }

    /// What the incremental predictor did so far (`None` for another scheme).
    pub fn incremental_stats(&self) -> Option<IncrementalStats> {
        self.incremental.as_ref().map(Incremental::stats)
    }

    /// The buffered torque over step `i` of the window (0 = the oldest), the initial entries
    /// replaced by [`initial_override`](Self::initial_override) if set.
    fn torque_at(&self, i: usize) -> [f64; N] {
        buffered_torque(&self.torques, self.initial_override, self.recorded, i)
    }

    /// The full re-simulation from `(q, q̇)` over the buffered torques, RK4 at Ts, without a
    /// robot-side loop: the state at `t + D` that [`Scheme::Resimulation`] with one substep
    /// predicts and [`Scheme::Incremental`] approximates (what its tests compare with).
    pub fn resimulated<M: Robot<N> + ?Sized>(
        &self,
        model: &M,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        let (mut pq, mut pqd) = (*q, *qd);
        for i in 0..self.torques.len() {
            rk4_step(
                model,
                &mut pq,
                &mut pqd,
                &self.torque_at(i),
                self.delay.ts(),
            );
        }
        (pq, pqd)
    }

    /// Restarts with the initial input history.
    pub fn reset(&mut self) {
        self.torques.fill(self.initial);
        self.integrand.fill(ErrorState::ZERO);
        self.eq9_started = false;
        self.recorded = 0;
        if let Some(i) = self.incremental.as_mut() {
            i.reset();
        }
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
                self.law_at((pq, pqd), midpoint, (model, trajectory, law), t + d)
            }
            Some(Scheme::Incremental { midpoint, .. }) => {
                let (torques, hold, recorded) =
                    (&self.torques, self.initial_override, self.recorded);
                let tau = |i| buffered_torque(torques, hold, recorded, i);
                let predicted = match self.incremental.as_mut() {
                    Some(inc) => inc.predict(model, tau, &(*q, *qd), ts),
                    None => self.resimulated(model, q, qd), // not reached: built with the scheme
                };
                self.law_at(predicted, midpoint, (model, trajectory, law), t + d)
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

    /// κ for the state `predicted` at `at` (= t + D), or with `midpoint` at the middle of the
    /// hold interval from it; returns the prediction with it.
    fn law_at<M: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
        &self,
        predicted: ([f64; N], [f64; N]),
        midpoint: bool,
        (model, trajectory, law): (&M, &T, &TrackingLaw<N>),
        at: f64,
    ) -> (([f64; N], [f64; N]), [f64; N]) {
        let (mut pq, mut pqd) = predicted;
        let tau = law.torque(model, &pq, &pqd, &trajectory.sample(at));
        if !midpoint {
            return (predicted, tau);
        }
        let ts = self.delay.ts();
        rk4_step(model, &mut pq, &mut pqd, &tau, 0.5 * ts);
        let des = trajectory.sample(at + 0.5 * ts);
        (predicted, law.torque(model, &pq, &pqd, &des))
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

/// Entry `i` of `torques` (0 = the oldest), or `hold` for the `len − recorded` initial entries
/// if it is set.
fn buffered_torque<const N: usize>(
    torques: &RingBuffer<Command<N>>,
    hold: Option<[f64; N]>,
    recorded: usize,
    i: usize,
) -> [f64; N] {
    match hold {
        Some(hold) if i < torques.len() - recorded => hold,
        _ => torques.get(i).tau,
    }
}
