//! Series elastic actuators (SEA), as on Baxter: per joint a torsional spring of stiffness k
//! between the gearbox output (the motor side, angle θ, reflected inertia B) and the link (angle
//! q), and the robot's torque loop closed on the spring's deflection, the measured torque
//! `τ_s = k (θ − q)`. A plant effect the controller does not know
//! ([`PlantEffects::sea`](crate::PlantEffects::sea)).
//!
//! The plant is the flexible-joint model of Spong (1987), with the motor's kinetic energy of its
//! own rotation only:
//!
//! ```text
//! M(q) q̈ + C(q, q̇) q̇ + G(q) = τ_s + τ_ext        (link side)
//! B θ̈ + τ_s = τ_m − τ_f(θ̇)                        (motor side, gearbox friction τ_f)
//! τ_m = τ_d + K_τ (τ_d − τ_s) − D_τ τ̇_s            (the torque loop)
//! ```
//!
//! where τ_d is the torque the firmware asks of the joint (the delayed command plus its gravity
//! compensation, clamped: [`crate::plant::Firmware::total`]). This is the standard SEA torque
//! loop: a proportional loop on the spring torque (Pratt & Williamson, "Series elastic
//! actuators", IROS 1995), with the feed-forward of τ_d and a derivative term on the measured
//! torque as in the torque controller of the DLR lightweight arms (Albu-Schäffer, Ott &
//! Hirzinger, "A unified passivity-based control framework for position, torque and impedance
//! control of flexible joint robots", IJRR 26(1), 2007). With the link held still, the loop is
//! `B/k τ̈_s + D_τ τ̇_s + (1 + K_τ) τ_s = (1 + K_τ) τ_d − τ_f`: a static gearbox friction reaches
//! the link reduced by `1 / (1 + K_τ)`. The paper says as much of Baxter (section 5: "the series
//! elastic actuators act as filters helping to reduce both the friction and backlash through
//! low-cost gearbox"). D_τ is not a setting: it makes that loop critically damped,
//! `D_τ = 2 √(B (1 + K_τ) / k)`.
//!
//! The joint friction of the plant's effects ([`crate::JointFriction`]) is then the gearbox's: it
//! acts on θ̇, inside the torque loop, not on the link. The robot measures the link-side angle q
//! (Baxter's joint encoders sit after the spring) and reports the spring torque as its effort.
//!
//! The spring makes the plant stiff: its fastest mode is near `√(k ((1 + K_τ)/B + (M⁻¹)ᵢᵢ))`.
//! Each plant step is split into as many RK4 substeps as keep twice that frequency times the
//! substep at most 1 (RK4's stability limit on the imaginary axis is 2.83); a spring that would
//! need more than [`MAX_SEA_SUBSTEPS`] is refused.

use serde::Serialize;
use symdyn_runtime::Robot;

use crate::ControlError;
use crate::effects::JointFriction;

/// The largest spring stiffness accepted (N·m/rad): a hundred times Baxter's.
pub const MAX_SEA_STIFFNESS: f64 = 1.0e5;
/// The largest reflected motor inertia accepted (kg·m²).
pub const MAX_MOTOR_INERTIA: f64 = 100.0;
/// The largest torque-loop gain K_τ accepted.
pub const MAX_TORQUE_GAIN: f64 = 1000.0;
/// The most RK4 substeps of one plant step the spring may need.
pub const MAX_SEA_SUBSTEPS: usize = 256;

/// One joint's series elastic actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeaJoint {
    /// The spring's stiffness k (N·m/rad).
    pub stiffness: f64,
    /// The motor's inertia reflected through the gearbox, B (kg·m², at the joint).
    pub motor_inertia: f64,
    /// The torque loop's proportional gain K_τ (dimensionless).
    pub torque_gain: f64,
}

impl SeaJoint {
    /// Errors unless `0 < k ≤` [`MAX_SEA_STIFFNESS`], `0 < B ≤` [`MAX_MOTOR_INERTIA`] and
    /// `0 ≤ K_τ ≤` [`MAX_TORQUE_GAIN`], all finite.
    pub fn validate(&self) -> Result<(), ControlError> {
        let checks = [
            (
                "stiffness",
                "N·m/rad",
                self.stiffness,
                MAX_SEA_STIFFNESS,
                false,
            ),
            (
                "motor inertia",
                "kg·m²",
                self.motor_inertia,
                MAX_MOTOR_INERTIA,
                false,
            ),
            (
                "torque-loop gain",
                "",
                self.torque_gain,
                MAX_TORQUE_GAIN,
                true,
            ),
        ];
        for (what, unit, v, max, zero_ok) in checks {
            let low_ok = if zero_ok { v >= 0.0 } else { v > 0.0 };
            if !(v.is_finite() && low_ok && v <= max) {
                let low = if zero_ok { "from 0" } else { "positive" };
                return Err(ControlError::InvalidConfig(format!(
                    "series-elastic actuator {what} {v} {unit} must be {low}, at most {max}"
                )));
            }
        }
        Ok(())
    }

    /// D_τ (s) that makes the torque loop against a still link critically damped.
    pub fn torque_damping(&self) -> f64 {
        2.0 * (self.motor_inertia * (1.0 + self.torque_gain) / self.stiffness).sqrt()
    }

    /// The torque loop's natural frequency against a still link, `√(k (1 + K_τ) / B)` (rad/s).
    pub fn torque_bandwidth(&self) -> f64 {
        (self.stiffness * (1.0 + self.torque_gain) / self.motor_inertia).sqrt()
    }

    /// The motor torque τ_m of the loop for the desired torque `desired`, the spring torque
    /// `spring` and its rate `spring_rate`.
    pub fn motor_torque(&self, desired: f64, spring: f64, spring_rate: f64) -> f64 {
        desired + self.torque_gain * (desired - spring) - self.torque_damping() * spring_rate
    }
}

/// Baxter's actuators, base to tip (s0, s1, e0, e1, w0, w1, w2). The stiffnesses are the figures
/// commonly cited for Baxter's two SEA sizes, 843 N·m/rad on the shoulder and elbow and 250
/// N·m/rad on the wrist; they could not be confirmed against a Rethink datasheet here and are
/// assumptions. The reflected motor inertias (0.1 and 0.02 kg·m²) and the torque-loop gain (4)
/// are assumptions too: orders of magnitude for geared joints of this size, giving torque-loop
/// bandwidths of ≈ 33 and ≈ 40 Hz, of the order published for SEA torque loops.
pub const BAXTER_SEA: [SeaJoint; 7] = {
    const BIG: SeaJoint = SeaJoint {
        stiffness: 843.0,
        motor_inertia: 0.1,
        torque_gain: 4.0,
    };
    const SMALL: SeaJoint = SeaJoint {
        stiffness: 250.0,
        motor_inertia: 0.02,
        torque_gain: 4.0,
    };
    [BIG, BIG, BIG, BIG, SMALL, SMALL, SMALL]
};

/// The series elastic actuators of a plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeriesElastic {
    /// [`BAXTER_SEA`] (a 7-joint arm only).
    Baxter,
    /// The same actuator on every joint.
    Uniform(SeaJoint),
}

impl SeriesElastic {
    /// Errors on an invalid actuator, or the Baxter preset on an arm of other than 7 joints.
    pub fn validate(&self, n: usize) -> Result<(), ControlError> {
        match self {
            SeriesElastic::Baxter if n != BAXTER_SEA.len() => {
                Err(ControlError::InvalidConfig(format!(
                    "the Baxter series-elastic actuators are for a 7-joint arm, not {n} joints: \
                     give K,B,KTAU for every joint"
                )))
            }
            SeriesElastic::Baxter => Ok(()),
            SeriesElastic::Uniform(j) => j.validate(),
        }
    }

    /// The actuator of joint `i` (of a validated arm).
    pub fn joint(&self, i: usize) -> SeaJoint {
        match self {
            SeriesElastic::Baxter => BAXTER_SEA[i],
            SeriesElastic::Uniform(j) => *j,
        }
    }
}

/// In a summary: `{"preset": "baxter" | "uniform", "joints": [...]}` (one entry for `uniform`,
/// which every joint has), each joint with its derived damping and bandwidth.
impl Serialize for SeriesElastic {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Joint {
            #[serde(flatten)]
            joint: SeaJoint,
            torque_damping: f64,
            torque_bandwidth: f64,
        }
        #[derive(Serialize)]
        struct Report {
            preset: &'static str,
            joints: Vec<Joint>,
        }
        let (preset, joints): (_, &[SeaJoint]) = match self {
            SeriesElastic::Baxter => ("baxter", &BAXTER_SEA),
            SeriesElastic::Uniform(j) => ("uniform", std::slice::from_ref(j)),
        };
        let joints = joints
            .iter()
            .map(|&joint| Joint {
                joint,
                torque_damping: joint.torque_damping(),
                torque_bandwidth: joint.torque_bandwidth(),
            })
            .collect();
        Report { preset, joints }.serialize(s)
    }
}

/// The joint and motor state of a plant with SEA: `q, θ, q̇, θ̇`.
#[derive(Debug, Clone, Copy)]
struct State<const N: usize> {
    q: [f64; N],
    th: [f64; N],
    qd: [f64; N],
    thd: [f64; N],
}

impl<const N: usize> State<N> {
    /// `self + h d`.
    fn plus(&self, h: f64, d: &State<N>) -> State<N> {
        let f = |a: &[f64; N], b: &[f64; N]| std::array::from_fn(|i| a[i] + h * b[i]);
        State {
            q: f(&self.q, &d.q),
            th: f(&self.th, &d.th),
            qd: f(&self.qd, &d.qd),
            thd: f(&self.thd, &d.thd),
        }
    }
}

/// The motor side of a plant with SEA during a run (the link side is the caller's `q, q̇`).
#[derive(Debug, Clone)]
pub(crate) struct Elastic<const N: usize> {
    joints: [SeaJoint; N],
    /// The gearbox friction, on θ̇.
    friction: Option<JointFriction>,
    theta: [f64; N],
    theta_dot: [f64; N],
    substeps: usize,
}

impl<const N: usize> Elastic<N> {
    /// The actuators `spec` on `plant` starting at rest relative to the link at `(q0, q̇0)`, the
    /// springs deflected to carry `tau0` (so the first plant step sees the rigid plant's torque),
    /// with `friction` in the gearboxes, integrated at plant steps of `h` s.
    pub(crate) fn new<P: Robot<N> + ?Sized>(
        spec: &SeriesElastic,
        plant: &P,
        (q0, qd0): (&[f64; N], &[f64; N]),
        tau0: &[f64; N],
        friction: Option<JointFriction>,
        h: f64,
    ) -> Result<Self, ControlError> {
        spec.validate(N)?;
        let joints: [SeaJoint; N] = std::array::from_fn(|i| spec.joint(i));
        let minv = plant.mass_matrix_inverse(q0);
        let mut substeps = 1;
        for (i, j) in joints.iter().enumerate() {
            let link = minv[i][i].abs();
            let rate =
                2.0 * (j.stiffness * ((1.0 + j.torque_gain) / j.motor_inertia + link)).sqrt();
            let need = (rate * h).ceil();
            // NaN-aware: a non-finite rate is refused too.
            if need.is_nan() || need > MAX_SEA_SUBSTEPS as f64 {
                return Err(ControlError::InvalidConfig(format!(
                    "series-elastic actuator of joint {}: its fastest mode (≈ {:.3e} rad/s) \
                     needs {need} substeps of the {h} s plant step, at most {MAX_SEA_SUBSTEPS}: \
                     soften the spring, lower the torque-loop gain or raise the motor inertia",
                    i + 1,
                    rate / 2.0
                )));
            }
            substeps = substeps.max(need as usize);
        }
        Ok(Self {
            joints,
            friction,
            theta: std::array::from_fn(|i| q0[i] + tau0[i] / joints[i].stiffness),
            theta_dot: *qd0,
            substeps,
        })
    }

    /// The spring torques `k (θ − q)` at the link angles `q`.
    pub(crate) fn spring_torque(&self, q: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| self.joints[i].stiffness * (self.theta[i] - q[i]))
    }

    /// The state's derivative under the desired torque `desired(q)` and the external torque.
    fn derivative<P: Robot<N> + ?Sized>(
        &self,
        plant: &P,
        s: &State<N>,
        desired: &impl Fn(&[f64; N]) -> [f64; N],
        external: &[f64; N],
    ) -> State<N> {
        let k = |i: usize| self.joints[i].stiffness;
        let spring: [f64; N] = std::array::from_fn(|i| k(i) * (s.th[i] - s.q[i]));
        let link: [f64; N] = std::array::from_fn(|i| spring[i] + external[i]);
        let qdd = plant.forward_dynamics(&s.q, &s.qd, &link);
        let td = desired(&s.q);
        let tf = self.friction.map_or([0.0; N], |f| f.torque(&s.thd));
        let thdd = std::array::from_fn(|i| {
            let j = &self.joints[i];
            let tm = j.motor_torque(td[i], spring[i], k(i) * (s.thd[i] - s.qd[i]));
            (tm - spring[i] - tf[i]) / j.motor_inertia
        });
        State {
            q: s.qd,
            th: s.thd,
            qd: qdd,
            thd: thdd,
        }
    }

    /// One plant step of `h` s of link and motors, in [`Self::substeps`] classical RK4 steps;
    /// `desired(q)` is the firmware's torque at the link angles `q` (continuously over the step,
    /// like its gravity compensation), `external` the world's torque on the links.
    pub(crate) fn step<P: Robot<N> + ?Sized>(
        &mut self,
        plant: &P,
        (q, qd): (&mut [f64; N], &mut [f64; N]),
        h: f64,
        desired: impl Fn(&[f64; N]) -> [f64; N],
        external: &[f64; N],
    ) {
        let dt = h / self.substeps as f64;
        let mut s = State {
            q: *q,
            th: self.theta,
            qd: *qd,
            thd: self.theta_dot,
        };
        for _ in 0..self.substeps {
            let k1 = self.derivative(plant, &s, &desired, external);
            let k2 = self.derivative(plant, &s.plus(0.5 * dt, &k1), &desired, external);
            let k3 = self.derivative(plant, &s.plus(0.5 * dt, &k2), &desired, external);
            let k4 = self.derivative(plant, &s.plus(dt, &k3), &desired, external);
            let sum = |a: &[f64; N], b: &[f64; N], c: &[f64; N], d: &[f64; N]| -> [f64; N] {
                std::array::from_fn(|i| a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i])
            };
            let d = State {
                q: sum(&k1.q, &k2.q, &k3.q, &k4.q),
                th: sum(&k1.th, &k2.th, &k3.th, &k4.th),
                qd: sum(&k1.qd, &k2.qd, &k3.qd, &k4.qd),
                thd: sum(&k1.thd, &k2.thd, &k3.thd, &k4.thd),
            };
            s = s.plus(dt / 6.0, &d);
        }
        (*q, *qd, self.theta, self.theta_dot) = (s.q, s.qd, s.th, s.thd);
    }
}
