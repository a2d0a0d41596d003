//! The Jacobian of one RK4 step of the model, `∂x⁺/∂x`, from the model's forward dynamics.

use symdyn_runtime::Robot;

use super::State;

/// `∂x⁺/∂x` of one RK4 step for `x = (q, q̇)`, as four n × n blocks stored by columns
/// (`qv[k]` is `∂q⁺/∂q̇_k`), so that products with it are sums of whole columns (vectorized
/// over the rows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepJacobian<const N: usize> {
    qq: [[f64; N]; N],
    qv: [[f64; N]; N],
    vq: [[f64; N]; N],
    vv: [[f64; N]; N],
}

/// `acc += a · x`, elementwise.
#[inline(always)]
fn axpy<const N: usize>(acc: &mut [f64; N], a: f64, x: &[f64; N]) {
    for (y, x) in acc.iter_mut().zip(x) {
        *y += a * x;
    }
}

impl<const N: usize> StepJacobian<N> {
    pub(super) const IDENTITY: Self = {
        let mut qq = [[0.0; N]; N];
        let mut i = 0;
        while i < N {
            qq[i][i] = 1.0;
            i += 1;
        }
        Self {
            qq,
            qv: [[0.0; N]; N],
            vq: [[0.0; N]; N],
            vv: qq,
        }
    };

    /// RK4 over `h` on `ẋ = J x`, `J = [[0, I], [P, V]]` with `p[k]`, `v[k]` the columns of
    /// `P = ∂q̈/∂q`, `V = ∂q̈/∂q̇`: the Taylor polynomial of `e^{hJ}` to fourth order, by
    /// Horner's rule `I + hJ(I + hJ/2(I + hJ/3(I + hJ/4)))`.
    fn rk4(p: &[[f64; N]; N], v: &[[f64; N]; N], h: f64) -> Self {
        // I + (h/4) J, written out: J's column for q_k is (0, P_k), for q̇_k (e_k, V_k).
        let c = 0.25 * h;
        let mut w = Self::IDENTITY;
        for k in 0..N {
            w.qv[k][k] = c;
            axpy(&mut w.vq[k], c, &p[k]);
            axpy(&mut w.vv[k], c, &v[k]);
        }
        for c in [h / 3.0, 0.5 * h, h] {
            w = w.one_plus_scaled_j_times(p, v, c);
        }
        w
    }

    /// `I + c J W` for `W = self`, column by column: `J (a, b) = (b, P a + V b)`.
    fn one_plus_scaled_j_times(&self, p: &[[f64; N]; N], v: &[[f64; N]; N], c: f64) -> Self {
        let mut out = Self::IDENTITY;
        let column = |a: &[f64; N], b: &[f64; N], q: &mut [f64; N], w: &mut [f64; N]| {
            axpy(q, c, b);
            let mut jb = [0.0; N];
            for k in 0..N {
                axpy(&mut jb, a[k], &p[k]);
                axpy(&mut jb, b[k], &v[k]);
            }
            axpy(w, c, &jb);
        };
        for k in 0..N {
            column(&self.qq[k], &self.vq[k], &mut out.qq[k], &mut out.vq[k]);
            column(&self.qv[k], &self.vv[k], &mut out.qv[k], &mut out.vv[k]);
        }
        out
    }

    /// `self · (dq, dv)`.
    #[inline]
    pub(super) fn apply(&self, dq: &[f64; N], dv: &[f64; N]) -> State<N> {
        let mut out = ([0.0; N], [0.0; N]);
        for k in 0..N {
            axpy(&mut out.0, dq[k], &self.qq[k]);
            axpy(&mut out.1, dq[k], &self.vq[k]);
            axpy(&mut out.0, dv[k], &self.qv[k]);
            axpy(&mut out.1, dv[k], &self.vv[k]);
        }
        out
    }

    /// Entry `(i, j)` of the 2n × 2n matrix (tests).
    #[cfg(test)]
    fn entry(&self, i: usize, j: usize) -> f64 {
        let block = match (i < N, j < N) {
            (true, true) => &self.qq,
            (true, false) => &self.qv,
            (false, true) => &self.vq,
            (false, false) => &self.vv,
        };
        block[j % N][i % N]
    }
}

/// The columns of `∂q̈/∂q` and `∂q̈/∂q̇` (`p[k] = ∂q̈/∂q_k`) of `model`'s forward dynamics at
/// `(q, q̇, τ)` by forward differences, each coordinate stepped by `√ε · max(1, |x|)`.
fn forward_dynamics_jacobian<const N: usize, M: Robot<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
) -> ([[f64; N]; N], [[f64; N]; N]) {
    let base = model.forward_dynamics(q, qd, tau);
    let step = |x: f64| f64::EPSILON.sqrt() * x.abs().max(1.0);
    let (mut p, mut v) = ([[0.0; N]; N], [[0.0; N]; N]);
    for k in 0..N {
        let mut qk = *q;
        let hq = step(q[k]);
        qk[k] += hq;
        let fq = model.forward_dynamics(&qk, qd, tau);
        let mut vk = *qd;
        let hv = step(qd[k]);
        vk[k] += hv;
        let fv = model.forward_dynamics(q, &vk, tau);
        for i in 0..N {
            p[k][i] = (fq[i] - base[i]) / hq;
            v[k][i] = (fv[i] - base[i]) / hv;
        }
    }
    (p, v)
}

/// The Jacobian of the RK4 step from `x` to `end` under `tau` over `h`: RK4 on the model
/// linearized at the step's middle, taken as the mean of its ends (the second-order Magnus
/// approximation of the tangent flow, one Jacobian per step; its error is O(h³) per step
/// where the Jacobian at the step's start alone leaves O(h²)).
pub(super) fn step_jacobian<const N: usize, M: Robot<N> + ?Sized>(
    model: &M,
    x: &State<N>,
    end: &State<N>,
    tau: &[f64; N],
    h: f64,
) -> StepJacobian<N> {
    let q = std::array::from_fn(|j| 0.5 * (x.0[j] + end.0[j]));
    let qd = std::array::from_fn(|j| 0.5 * (x.1[j] + end.1[j]));
    let (p, v) = forward_dynamics_jacobian(model, &q, &qd, tau);
    StepJacobian::rk4(&p, &v, h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::rk4_step;
    use symdyn_test_support::arms::TwoLinkArm;

    fn rk4_jacobian_by_differences(
        arm: &TwoLinkArm,
        x: &State<2>,
        tau: &[f64; 2],
        h: f64,
    ) -> [[f64; 4]; 4] {
        let flat = |s: &State<2>| [s.0[0], s.0[1], s.1[0], s.1[1]];
        let mut out = [[0.0; 4]; 4];
        for j in 0..4 {
            let e = 1e-6;
            let mut plus = flat(x);
            let mut minus = flat(x);
            plus[j] += e;
            minus[j] -= e;
            let step = |v: [f64; 4]| {
                let (mut q, mut qd) = ([v[0], v[1]], [v[2], v[3]]);
                rk4_step(arm, &mut q, &mut qd, tau, h);
                flat(&(q, qd))
            };
            let (a, b) = (step(plus), step(minus));
            for i in 0..4 {
                out[i][j] = (a[i] - b[i]) / (2.0 * e);
            }
        }
        out
    }

    #[test]
    fn the_step_jacobian_is_the_rk4_steps_to_third_order_in_h() {
        let arm = TwoLinkArm::STANDARD;
        let x = ([0.3, -0.7], [1.2, -0.4]);
        let tau = [2.0, -1.0];
        for h in [0.01, 0.005] {
            let (mut q, mut qd) = x;
            rk4_step(&arm, &mut q, &mut qd, &tau, h);
            let a = step_jacobian(&arm, &x, &(q, qd), &tau, h);
            let b = rk4_jacobian_by_differences(&arm, &x, &tau, h);
            let mut worst = 0.0f64;
            for i in 0..4 {
                for j in 0..4 {
                    worst = worst.max((a.entry(i, j) - b[i][j]).abs());
                }
            }
            eprintln!("h = {h}: {worst:e}");
            assert!(worst < 100.0 * h * h * h, "h = {h}: {worst:e}");
        }
    }
}
