//! The Smith-predictor-style baseline, [`Scheme::Linear`](crate::Scheme::Linear): the state D
//! ahead predicted with the model *linearized at the measured state*,
//! `δẋ = A δx + B δu` with `x = (q, q̇)`, `A = ∂f/∂x` (forward differences of the forward
//! dynamics) and `B = M⁻¹(q)`, integrated by RK4 over the buffered torques. It is exact for a
//! linear plant and loses accuracy as the arm moves away from where it was linearized.

use symdyn_runtime::Robot;

/// The linearization of `q̈ = f(q, q̇, τ)` at one state and torque.
pub struct Linearized<const N: usize> {
    q: [f64; N],
    qd: [f64; N],
    tau: [f64; N],
    a0: [f64; N],
    /// ∂q̈/∂q, ∂q̈/∂q̇ (column j: derivative with respect to joint j).
    dq: [[f64; N]; N],
    dqd: [[f64; N]; N],
    minv: [[f64; N]; N],
}

impl<const N: usize> Linearized<N> {
    /// Linearizes `robot`'s forward dynamics at `(q, q̇, τ)` (2N + 1 evaluations and M⁻¹).
    pub fn at<R: Robot<N> + ?Sized>(
        robot: &R,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> Self {
        let a0 = robot.forward_dynamics(q, qd, tau);
        let h = 1e-6;
        let mut dq = [[0.0; N]; N];
        let mut dqd = [[0.0; N]; N];
        for j in 0..N {
            let mut qp = *q;
            qp[j] += h;
            let aq = robot.forward_dynamics(&qp, qd, tau);
            let mut vp = *qd;
            vp[j] += h;
            let av = robot.forward_dynamics(q, &vp, tau);
            for i in 0..N {
                dq[i][j] = (aq[i] - a0[i]) / h;
                dqd[i][j] = (av[i] - a0[i]) / h;
            }
        }
        Self {
            q: *q,
            qd: *qd,
            tau: *tau,
            a0,
            dq,
            dqd,
            minv: robot.mass_matrix_inverse(q),
        }
    }

    /// q̈ of the linear model at `(q, q̇)` under `τ`.
    pub fn acceleration(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| {
            let mut a = self.a0[i];
            for j in 0..N {
                a += self.dq[i][j] * (q[j] - self.q[j])
                    + self.dqd[i][j] * (qd[j] - self.qd[j])
                    + self.minv[i][j] * (tau[j] - self.tau[j]);
            }
            a
        })
    }

    /// One RK4 step of the linear model.
    pub fn rk4_step(&self, q: &mut [f64; N], qd: &mut [f64; N], tau: &[f64; N], h: f64) {
        let k1a = self.acceleration(q, qd, tau);
        let k1v = *qd;
        let q2: [f64; N] = std::array::from_fn(|i| q[i] + 0.5 * h * k1v[i]);
        let v2: [f64; N] = std::array::from_fn(|i| qd[i] + 0.5 * h * k1a[i]);
        let k2a = self.acceleration(&q2, &v2, tau);
        let q3: [f64; N] = std::array::from_fn(|i| q[i] + 0.5 * h * v2[i]);
        let v3: [f64; N] = std::array::from_fn(|i| qd[i] + 0.5 * h * k2a[i]);
        let k3a = self.acceleration(&q3, &v3, tau);
        let q4: [f64; N] = std::array::from_fn(|i| q[i] + h * v3[i]);
        let v4: [f64; N] = std::array::from_fn(|i| qd[i] + h * k3a[i]);
        let k4a = self.acceleration(&q4, &v4, tau);
        for i in 0..N {
            q[i] += h / 6.0 * (k1v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
        }
    }
}
