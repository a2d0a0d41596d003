//! The simulated robot's input side: the delay line of commands (with the network's losses,
//! [`crate::network`]), the robot's own position hold before the first command arrives, its
//! robot-side loop ([`crate::servo`]), the command-rate limit ([`crate::rate_limit`]), the
//! first-order torque loop, the firmware's gravity compensation and clamp of the total torque
//! ([`Firmware`]), the series elastic actuators if any ([`crate::sea`]), and the effort the robot
//! reports (through its torque sensors, [`TorqueSensor`]).

use symdyn_runtime::Robot;

use crate::effects::{PlantEffects, TorqueSensor};
use crate::plant::{Adjusted, Firmware, rk4_step};
use crate::rate_limit::RateLimit;
use crate::rng::Rng;
use crate::sea::Elastic;
use crate::servo::{Command, Servo};

/// Bandwidth of the simulated robot's position hold before t = D (rad/s).
pub const HOLD_BANDWIDTH: f64 = 10.0;

/// The robot's own joint position loop that holds the initial pose before the torque stream
/// arrives ([`InitialInput::Hold`](crate::InitialInput::Hold) without a robot-side loop): per joint
/// `K_p (q₀ − q) − K_d q̇` with `K_p = m_ii ω²`, `K_d = 2 m_ii ω` (critically damped at
/// [`HOLD_BANDWIDTH`] for the diagonal of the nominal M(q₀)), undelayed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HoldLoop<const N: usize> {
    kp: [f64; N],
    kd: [f64; N],
}

impl<const N: usize> HoldLoop<N> {
    pub(crate) fn new<R: Robot<N> + ?Sized>(model: &R, q0: &[f64; N]) -> Self {
        let m = model.mass_matrix(q0);
        let w = HOLD_BANDWIDTH;
        Self {
            kp: std::array::from_fn(|i| m[i][i] * w * w),
            kd: std::array::from_fn(|i| 2.0 * m[i][i] * w),
        }
    }

    fn torque(&self, q0: &[f64; N], q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| self.kp[i] * (q0[i] - q[i]) - self.kd[i] * qd[i])
    }
}

/// The plant's input side (see the module): applies the delayed commands at the plant's step.
pub(crate) struct Actuator<const N: usize> {
    sub: usize,
    delay_steps: usize,
    ts: f64,
    h: f64,
    initial: Command<N>,
    /// `1 − e^(−h/τ)` of the torque loop (1: ideal).
    lag: f64,
    pub(crate) acting: [f64; N],
    /// The torque that acted over the last sample (mean over its plant steps).
    pub(crate) effort: [f64; N],
    hold: Option<HoldLoop<N>>,
    servo: Option<Servo<N>>,
    q0: [f64; N],
    /// The plant step at which the first command acts (the hold loop holds until then).
    hold_steps: usize,
    /// Per command slot, the command the robot applies ([`crate::network::applied_indices`]);
    /// `None`: every command arrives.
    pub(crate) network: Option<Vec<Option<usize>>>,
    /// The command-rate limit, if any, and the torque it let through at the last plant step.
    pub(crate) rate: Option<RateLimit>,
    limited: [f64; N],
    /// The series elastic actuators' motor side, if the plant has them.
    pub(crate) sea: Option<Elastic<N>>,
    /// The torque sensors of the reported effort and their noise's generator, if not ideal.
    pub(crate) sensor: Option<(TorqueSensor, Rng)>,
}

/// The actuator's settings, from the simulator's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ActuatorSetup {
    /// Plant steps per control period.
    pub(crate) sub: usize,
    /// The plant's delay in plant steps.
    pub(crate) delay_steps: usize,
    /// The control period (s).
    pub(crate) ts: f64,
    /// The plant's step (s).
    pub(crate) h: f64,
    /// `1 − e^(−h/τ)` of the torque loop (1: ideal).
    pub(crate) lag: f64,
    /// The plant step at which the first command acts: the delay, plus the measurement
    /// delay's samples during which no measurement had arrived to compute one.
    pub(crate) hold_steps: usize,
}

impl<const N: usize> Actuator<N> {
    pub(crate) fn new(
        setup: ActuatorSetup,
        initial: Command<N>,
        hold: Option<HoldLoop<N>>,
        servo: Option<Servo<N>>,
        q0: [f64; N],
    ) -> Self {
        Self {
            sub: setup.sub,
            delay_steps: setup.delay_steps,
            ts: setup.ts,
            h: setup.h,
            initial,
            lag: setup.lag,
            acting: initial.tau,
            effort: initial.tau,
            hold,
            servo,
            q0,
            hold_steps: setup.hold_steps,
            network: None,
            rate: None,
            limited: initial.tau,
            sea: None,
            sensor: None,
        }
    }

    /// The plant effects on the actuator's side: the series elastic actuators on `plant`
    /// (starting at `(q0, q̇0)` with the springs carrying the firmware's initial torque, the
    /// effects' friction in their gearboxes) and the torque sensors.
    pub(crate) fn add_effects<P: Robot<N> + ?Sized, G: Robot<N> + ?Sized>(
        &mut self,
        effects: &PlantEffects,
        plant: &P,
        firmware: &Firmware<'_, G, N>,
        start: (&[f64; N], &[f64; N]),
    ) -> Result<(), crate::ControlError> {
        if let Some(spec) = &effects.sea {
            let tau0 = firmware.total(start.0, &self.acting);
            let f = effects.friction;
            self.sea = Some(Elastic::new(spec, plant, start, &tau0, f, self.h)?);
        }
        self.sensor = effects.torque_sensor.map(|t| (t, t.rng()));
        Ok(())
    }

    /// Plant steps per control period.
    pub(crate) fn substeps(&self) -> usize {
        self.sub
    }

    /// The series elastic actuators' spring torques at the link angles `q`, if the plant has
    /// them: the torque acting on the links.
    pub(crate) fn spring_torque(&self, q: &[f64; N]) -> Option<[f64; N]> {
        self.sea.as_ref().map(|e| e.spring_torque(q))
    }

    /// The delayed command at plant step `j` and the fraction of its hold period elapsed. A
    /// command the network lost leaves the last applied one in force, at the end of its
    /// set-point segment (θ = 1; the torque is the same).
    fn input(&self, commands: &[Command<N>], j: usize) -> (Command<N>, f64) {
        if j < self.delay_steps {
            return (self.initial, 0.0);
        }
        let k = j - self.delay_steps;
        let (slot, theta) = (k / self.sub, (k % self.sub) as f64 / self.sub as f64);
        match self.network.as_ref().map(|n| n[slot]) {
            None => (commands[slot], theta),
            Some(Some(i)) if i == slot => (commands[slot], theta),
            Some(Some(i)) => (commands[i], 1.0),
            Some(None) => (self.initial, 0.0),
        }
    }

    /// `wanted` through the command-rate limit after the torque applied at the last plant
    /// step (itself without a limit).
    fn limit(&self, wanted: [f64; N]) -> [f64; N] {
        match &self.rate {
            Some(r) => r.apply(&self.limited, &wanted),
            None => wanted,
        }
    }

    /// The torque a sample reports as acting at plant step `j` (the first of a period):
    /// [`Self::reported`] through the rate limit.
    pub(crate) fn reported_limited<M: Robot<N> + ?Sized>(
        &self,
        nominal: &M,
        commands: &[Command<N>],
        j: usize,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        self.limit(self.reported(nominal, commands, j, q, qd))
    }

    /// The torque the robot applies at plant step `j` in the state `(q, q̇)` (beyond its
    /// gravity compensation; `nominal`: the firmware's model, for the servo's M̂(q)): the
    /// position hold before the first command, else what [`Self::reported`] gives (the servo
    /// law or the commanded torque).
    pub(crate) fn torque<M: Robot<N> + ?Sized>(
        &self,
        nominal: &M,
        commands: &[Command<N>],
        j: usize,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        if let Some(hl) = &self.hold
            && j < self.hold_steps
        {
            return hl.torque(&self.q0, q, qd);
        }
        self.reported(nominal, commands, j, q, qd)
    }

    /// The torque a sample reports as acting at plant step `j`: the command's torque (the
    /// initial one before the first command arrives, whatever holds the pose), or with a joint
    /// servo the servo's torque in the state `(q, q̇)`.
    pub(crate) fn reported<M: Robot<N> + ?Sized>(
        &self,
        nominal: &M,
        commands: &[Command<N>],
        j: usize,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> [f64; N] {
        let (cmd, theta) = self.input(commands, j);
        match &self.servo {
            Some(sv) => sv.torque(nominal, &cmd, theta, self.ts, q, qd),
            None => cmd.tau,
        }
    }

    /// Integrates control period `k` of the plant; the firmware samples the joint state and
    /// holds its torque over each plant step (its own 1 kHz loop), adds its gravity
    /// compensation and clamps the total torque ([`Firmware`], continuously over the step),
    /// and the world adds the plant effects' external torque. With series elastic actuators the
    /// clamped total is the torque loop's set-point and the springs drive the links. The effort
    /// reported is the mean over the period of the torque at each plant step's start (the
    /// springs' with SEA) beyond the gravity compensation, read by the torque sensors.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn period<P: Robot<N> + ?Sized, M: Robot<N> + ?Sized, G: Robot<N> + ?Sized>(
        &mut self,
        plant: &P,
        nominal: &M,
        firmware: &Firmware<'_, G, N>,
        effects: &PlantEffects,
        commands: &[Command<N>],
        k: usize,
        q: &mut [f64; N],
        qd: &mut [f64; N],
    ) {
        let h = self.h;
        let mut compensation = [0.0; N];
        for s in 0..self.sub {
            let j = k * self.sub + s;
            let u = self.limit(self.torque(nominal, commands, j, q, qd));
            self.limited = u;
            // First-order torque loop, exact for an input held over the plant step.
            for i in 0..N {
                self.acting[i] += self.lag * (u[i] - self.acting[i]);
            }
            let fw = Firmware {
                external: effects.external(j as f64 * h),
                ..*firmware
            };
            // What the robot reports: the torque beyond its gravity compensation, after the
            // clamp of the total (with SEA: the spring's torque).
            let c = fw.compensation(q);
            let spring = self.spring_torque(q);
            for i in 0..N {
                let total = match &spring {
                    Some(t) => t[i],
                    None => (self.acting[i] + c[i]).clamp(-fw.effort[i], fw.effort[i]),
                };
                let prev = if s == 0 { 0.0 } else { self.effort[i] };
                self.effort[i] = prev + (total - c[i]) / self.sub as f64;
                compensation[i] += c[i] / self.sub as f64;
            }
            let acting = self.acting;
            match self.sea.as_mut() {
                None => rk4_step(&Adjusted::with(plant, fw), q, qd, &acting, h),
                Some(e) => e.step(plant, (q, qd), h, |q| fw.total(q, &acting), &fw.external),
            }
        }
        if let Some((sensor, rng)) = self.sensor.as_mut() {
            // The sensors read the joint torque, gravity compensation included; the firmware
            // subtracts its own (exact) compensation afterwards.
            let mut reading: [f64; N] = std::array::from_fn(|i| self.effort[i] + compensation[i]);
            sensor.read(rng, &mut reading);
            self.effort = std::array::from_fn(|i| reading[i] - compensation[i]);
        }
    }
}
