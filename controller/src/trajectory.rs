//! Desired joint trajectories: quintic segments through waypoints, held before the start and
//! after the end, validated against joint limits (the paper's task is in `symdyn-experiments`).

use symdyn_runtime::JointLimits;

use crate::ControlError;

/// Desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesiredState<const N: usize> {
    /// q_des (rad).
    pub q: [f64; N],
    /// q̇_des (rad/s).
    pub qd: [f64; N],
    /// q̈_des (rad/s²).
    pub qdd: [f64; N],
}

/// A desired joint trajectory defined for all times (bounded q, q̇, q̈: the paper's Assumption 1).
pub trait Trajectory<const N: usize> {
    /// The desired state at time `t` (any real `t`; trajectories hold their end poses).
    fn sample(&self, t: f64) -> DesiredState<N>;
    /// Time after which the trajectory stays at rest, in seconds.
    fn end_time(&self) -> f64;
}

impl<const N: usize, T: Trajectory<N> + ?Sized> Trajectory<N> for &T {
    fn sample(&self, t: f64) -> DesiredState<N> {
        (**self).sample(t)
    }
    fn end_time(&self) -> f64 {
        (**self).end_time()
    }
}

/// Piecewise quintic joint trajectory through waypoints: position and velocity are interpolated
/// exactly at every knot, acceleration is zero at every knot, so q, q̇ and q̈ are continuous.
/// Interior knot velocities are the mean of the neighbouring chord slopes when both have the same
/// sign, zero otherwise (no overshoot at turning points). Before the first knot and after the last
/// the trajectory rests at the first / last waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticTrajectory<const N: usize> {
    times: Vec<f64>,
    points: Vec<[f64; N]>,
    velocities: Vec<[f64; N]>,
}

impl<const N: usize> QuinticTrajectory<N> {
    /// Trajectory through `points` at strictly increasing `times` (at least two of each).
    pub fn new(times: Vec<f64>, points: Vec<[f64; N]>) -> Result<Self, ControlError> {
        if times.len() != points.len() || times.len() < 2 {
            return Err(ControlError::InvalidTrajectory(format!(
                "need matching knot times and waypoints, at least two (got {} and {})",
                times.len(),
                points.len()
            )));
        }
        if times.iter().any(|t| !t.is_finite()) || points.iter().flatten().any(|x| !x.is_finite()) {
            return Err(ControlError::InvalidTrajectory(
                "knot times and waypoints must be finite".into(),
            ));
        }
        if times.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ControlError::InvalidTrajectory(
                "knot times must be strictly increasing".into(),
            ));
        }
        let n = times.len();
        let mut velocities = vec![[0.0; N]; n];
        for k in 1..n - 1 {
            for j in 0..N {
                let s0 = (points[k][j] - points[k - 1][j]) / (times[k] - times[k - 1]);
                let s1 = (points[k + 1][j] - points[k][j]) / (times[k + 1] - times[k]);
                velocities[k][j] = if s0 * s1 > 0.0 { 0.5 * (s0 + s1) } else { 0.0 };
            }
        }
        Ok(Self {
            times,
            points,
            velocities,
        })
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Waypoints.
    pub fn points(&self) -> &[[f64; N]] {
        &self.points
    }

    /// Checks positions (and speeds, against the velocity limits) every millisecond over the
    /// whole trajectory; error naming the first violation.
    pub fn validate(
        &self,
        names: &'static [&'static str; N],
        limits: &[JointLimits; N],
    ) -> Result<(), ControlError> {
        let t0 = self.times[0];
        let t1 = self.end_time();
        let steps = ((t1 - t0) / 1e-3).ceil() as usize;
        for k in 0..=steps {
            let t = (t0 + k as f64 * 1e-3).min(t1);
            let s = self.sample(t);
            for j in 0..N {
                let l = &limits[j];
                if !(s.q[j] >= l.lower && s.q[j] <= l.upper) {
                    return Err(ControlError::TrajectoryOutsideLimits {
                        joint: j,
                        name: names[j],
                        quantity: "position",
                        t,
                        value: s.q[j],
                        lower: l.lower,
                        upper: l.upper,
                    });
                }
                if s.qd[j].abs() > l.velocity {
                    return Err(ControlError::TrajectoryOutsideLimits {
                        joint: j,
                        name: names[j],
                        quantity: "velocity",
                        t,
                        value: s.qd[j],
                        lower: -l.velocity,
                        upper: l.velocity,
                    });
                }
            }
        }
        Ok(())
    }
}

impl<const N: usize> Trajectory<N> for QuinticTrajectory<N> {
    fn sample(&self, t: f64) -> DesiredState<N> {
        let n = self.times.len();
        let rest = |p: [f64; N]| DesiredState {
            q: p,
            qd: [0.0; N],
            qdd: [0.0; N],
        };
        if t.is_nan() || t <= self.times[0] {
            return rest(self.points[0]);
        }
        if t >= self.times[n - 1] {
            return rest(self.points[n - 1]);
        }
        let mut k = 0;
        while self.times[k + 1] <= t {
            k += 1;
        }
        let h = self.times[k + 1] - self.times[k];
        let s = t - self.times[k];
        let mut out = rest([0.0; N]);
        for j in 0..N {
            let p0 = self.points[k][j];
            let p1 = self.points[k + 1][j];
            let v0 = self.velocities[k][j];
            let v1 = self.velocities[k + 1][j];
            let d = p1 - p0;
            let c3 = (20.0 * d - (8.0 * v1 + 12.0 * v0) * h) / (2.0 * h.powi(3));
            let c4 = (-30.0 * d + (14.0 * v1 + 16.0 * v0) * h) / (2.0 * h.powi(4));
            let c5 = (12.0 * d - 6.0 * (v1 + v0) * h) / (2.0 * h.powi(5));
            out.q[j] = p0 + s * (v0 + s * s * (c3 + s * (c4 + s * c5)));
            out.qd[j] = v0 + s * s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5));
            out.qdd[j] = s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
        }
        out
    }

    fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }
}
