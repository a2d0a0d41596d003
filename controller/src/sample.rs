//! One recorded control sample of a closed-loop run.

/// One recorded control sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// True joint angles (rad).
    pub q: [f64; N],
    /// True joint velocities (rad/s).
    pub qd: [f64; N],
    /// Desired angles (rad).
    pub q_des: [f64; N],
    /// Desired velocities (rad/s).
    pub qd_des: [f64; N],
    /// Tracking error e₁ = q_des − q (rad).
    pub e1: [f64; N],
    /// Torque the controller sends at t (acts at t + D).
    pub tau_cmd: [f64; N],
    /// Torque acting on the joints at t (the delayed command; the initial input before D).
    pub tau: [f64; N],
    /// The controller's predicted joint angles for t + D.
    pub q_pred: [f64; N],
    /// The effort the robot reported with this sample (the torque beyond its gravity
    /// compensation, mean over the last period, through its torque sensors; the initial torque
    /// at t = 0): what the disturbance estimate reads.
    pub effort: [f64; N],
}

impl<const N: usize> Sample<N> {
    /// The largest |e₁| over the joints, NaN if any joint's error is NaN (`f64::max` would drop
    /// it, and a diverged sample must not read as a small error).
    pub fn max_abs_e1(&self) -> f64 {
        crate::linalg::max_abs(&self.e1)
    }

    /// The sample at `t` of the joint state `(q, q̇)` against the desired `des`, with the torque
    /// sent (`tau_cmd`), the torque acting (`tau`), the predicted angles and the effort
    /// reported.
    pub fn at(
        t: f64,
        (q, qd): ([f64; N], [f64; N]),
        des: &crate::DesiredState<N>,
        (tau_cmd, tau): ([f64; N], [f64; N]),
        q_pred: [f64; N],
        effort: [f64; N],
    ) -> Self {
        Self {
            t,
            q,
            qd,
            q_des: des.q,
            qd_des: des.qd,
            e1: std::array::from_fn(|i| des.q[i] - q[i]),
            tau_cmd,
            tau,
            q_pred,
            effort,
        }
    }

    /// Whether the state, the error, both torques and the effort are all finite.
    pub fn is_finite(&self) -> bool {
        use crate::linalg::all_finite;
        // Every field: a prediction or a desired state gone non-finite is as much a failed
        // run as a non-finite measurement.
        self.t.is_finite()
            && [
                self.q,
                self.qd,
                self.q_des,
                self.qd_des,
                self.e1,
                self.tau,
                self.tau_cmd,
                self.q_pred,
                self.effort,
            ]
            .iter()
            .all(|a| all_finite(a))
    }
}
