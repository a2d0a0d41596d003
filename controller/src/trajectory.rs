//! Desired joint trajectories: quintic segments through waypoints, held before the start and
//! after the end, validated against joint limits (the paper's task is in `symdyn-experiments`).

use symdyn_runtime::JointLimits;

use crate::ControlError;
use crate::poly;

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

/// Piecewise quintic joint trajectory through waypoints: position, velocity and acceleration are
/// interpolated exactly at every knot, so q, q̇ and q̈ are continuous. With [`new`](Self::new)
/// the knot accelerations are zero and interior knot velocities are the mean of the neighbouring
/// chord slopes when both have the same sign, zero otherwise (no overshoot at turning points);
/// [`with_derivatives`](Self::with_derivatives) takes them given. Before the first knot and
/// after the last the trajectory rests at the first / last waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticTrajectory<const N: usize> {
    times: Vec<f64>,
    points: Vec<[f64; N]>,
    velocities: Vec<[f64; N]>,
    accelerations: Vec<[f64; N]>,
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
        let accelerations = vec![[0.0; N]; n];
        Ok(Self {
            times,
            points,
            velocities,
            accelerations,
        })
    }

    /// Trajectory through `points` at strictly increasing `times` with the given knot velocities
    /// and accelerations (all finite, one per knot). The first and last knot velocities and
    /// accelerations should be zero for the trajectory to rest smoothly outside its span.
    pub fn with_derivatives(
        times: Vec<f64>,
        points: Vec<[f64; N]>,
        velocities: Vec<[f64; N]>,
        accelerations: Vec<[f64; N]>,
    ) -> Result<Self, ControlError> {
        let mut t = Self::new(times, points)?;
        let n = t.times.len();
        if velocities.len() != n || accelerations.len() != n {
            return Err(ControlError::InvalidTrajectory(format!(
                "need one velocity and one acceleration per knot ({n}), got {} and {}",
                velocities.len(),
                accelerations.len()
            )));
        }
        if velocities
            .iter()
            .chain(&accelerations)
            .flatten()
            .any(|x| !x.is_finite())
        {
            return Err(ControlError::InvalidTrajectory(
                "knot velocities and accelerations must be finite".into(),
            ));
        }
        t.velocities = velocities;
        t.accelerations = accelerations;
        Ok(t)
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Waypoints.
    pub fn points(&self) -> &[[f64; N]] {
        &self.points
    }

    /// Checks positions and speeds (against the velocity limits) over the whole trajectory;
    /// error naming the first violation. Each segment's extremes are found exactly (the roots
    /// of its derivative), so a segment of any length is checked at a cost independent of its
    /// duration: sampling on a fixed grid missed segments shorter than its step and cost time
    /// in proportion to the task's length (a waypoint at t = 1e20 s never finished).
    pub fn validate(
        &self,
        names: &'static [&'static str; N],
        limits: &[JointLimits; N],
    ) -> Result<(), ControlError> {
        for k in 0..self.times.len() - 1 {
            let (t0, h) = (self.times[k], self.times[k + 1] - self.times[k]);
            for j in 0..N {
                let l = &limits[j];
                let q = self.coefficients(k, j);
                let qd = poly::derivative(&q);
                let outside = |quantity, p: &poly::Poly, lower: f64, upper: f64| {
                    let (min, max) = poly::coarse_range(p, h);
                    if min >= lower && max <= upper {
                        return None;
                    }
                    poly::critical_points(p, 0.0, h).into_iter().find_map(|s| {
                        let value = poly::eval(p, s);
                        (!(value >= lower && value <= upper)).then_some(
                            ControlError::TrajectoryOutsideLimits {
                                joint: j,
                                name: names[j],
                                quantity,
                                t: t0 + s,
                                value,
                                lower,
                                upper,
                            },
                        )
                    })
                };
                if let Some(e) = outside("position", &q, l.lower, l.upper)
                    .or_else(|| outside("velocity", &qd, -l.velocity, l.velocity))
                {
                    return Err(e);
                }
            }
        }
        Ok(())
    }

    /// The polynomial of joint `j` on segment `k`, in the time `s` since the segment's start:
    /// q(s) = p0 + v0 s + a0 s²/2 + c3 s³ + c4 s⁴ + c5 s⁵, matching p1, v1, a1 at its end.
    fn coefficients(&self, k: usize, j: usize) -> poly::Poly {
        let h = self.times[k + 1] - self.times[k];
        let p0 = self.points[k][j];
        let p1 = self.points[k + 1][j];
        let (v0, v1) = (self.velocities[k][j], self.velocities[k + 1][j]);
        let (a0, a1) = (self.accelerations[k][j], self.accelerations[k + 1][j]);
        let a = p1 - p0 - v0 * h - 0.5 * a0 * h * h;
        let b = v1 - v0 - a0 * h;
        let c = a1 - a0;
        let c3 = (20.0 * a - 8.0 * b * h + c * h * h) / (2.0 * h.powi(3));
        let c4 = (-30.0 * a + 14.0 * b * h - 2.0 * c * h * h) / (2.0 * h.powi(4));
        let c5 = (12.0 * a - 6.0 * b * h + c * h * h) / (2.0 * h.powi(5));
        [p0, v0, 0.5 * a0, c3, c4, c5]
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
        // The segment holding t: the last knot at or before it (binary search, so a task
        // with many waypoints costs no more per sample than one with two).
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let s = t - self.times[k];
        let mut out = rest([0.0; N]);
        for j in 0..N {
            // Written out (not `poly::eval`) to keep the rounding of earlier releases.
            let [p0, v0, half_a0, c3, c4, c5] = self.coefficients(k, j);
            let a0 = self.accelerations[k][j];
            out.q[j] = p0 + s * (v0 + s * (half_a0 + s * (c3 + s * (c4 + s * c5))));
            out.qd[j] = v0 + s * (a0 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
            out.qdd[j] = a0 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
        }
        out
    }

    fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }
}
