//! The error coordinates and the feedback-linearizing law κ of the paper (Eqs. 4, 5, 15, 16, 26).

use symdyn_runtime::Robot;

use crate::linalg::mat_vec;
use crate::{DesiredState, Gains};

/// The error state `E = [e₁, e₂]` with `e₁ = q_des − q` and `e₂ = ė₁ + αe₁`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorState<const N: usize> {
    /// e₁ = q_des − q (rad).
    pub e1: [f64; N],
    /// e₂ = ė₁ + αe₁ (rad/s).
    pub e2: [f64; N],
}

impl<const N: usize> ErrorState<N> {
    /// The zero error.
    pub const ZERO: Self = Self {
        e1: [0.0; N],
        e2: [0.0; N],
    };

    /// `self + k · other`, componentwise.
    pub fn add_scaled(&self, k: f64, other: &Self) -> Self {
        let mut out = *self;
        for i in 0..N {
            out.e1[i] += k * other.e1[i];
            out.e2[i] += k * other.e2[i];
        }
        out
    }
}

/// The tracking law `τ = κ(E) = M(h + (β + α)e₂)` for diagonal gains, which turns the
/// delay-free error dynamics into `ė₁ = e₂ − αe₁`, `ė₂ = −βe₂`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingLaw<const N: usize> {
    gains: Gains<N>,
}

impl<const N: usize> TrackingLaw<N> {
    /// The law with the given gains.
    pub fn new(gains: Gains<N>) -> Self {
        Self { gains }
    }

    /// The gains.
    pub fn gains(&self) -> &Gains<N> {
        &self.gains
    }

    /// E from the joint state and the desired state at the same instant.
    pub fn error_state(&self, q: &[f64; N], qd: &[f64; N], des: &DesiredState<N>) -> ErrorState<N> {
        let a = self.gains.alpha();
        let mut e = ErrorState::ZERO;
        for i in 0..N {
            e.e1[i] = des.q[i] - q[i];
            e.e2[i] = (des.qd[i] - qd[i]) + a[i] * e.e1[i];
        }
        e
    }

    /// Joint state `(q, q̇)` from E and the desired state at the same instant.
    pub fn joint_state(&self, e: &ErrorState<N>, des: &DesiredState<N>) -> ([f64; N], [f64; N]) {
        let a = self.gains.alpha();
        let mut q = [0.0; N];
        let mut qd = [0.0; N];
        for i in 0..N {
            q[i] = des.q[i] - e.e1[i];
            qd[i] = des.qd[i] - (e.e2[i] - a[i] * e.e1[i]);
        }
        (q, qd)
    }

    /// κ evaluated from the joint state: algebraically equal to `M(h + (β + α)e₂)` (the `C q̇_des`,
    /// `Cαe₁`, `−Ce₂` terms of h combine to `C q̇` and `−α²e₁ + (α + β)αe₁ = αβe₁`), i.e.
    /// `τ = M (q̈_des + (α + β)ė₁ + αβ e₁) + C q̇ + G`, without forming M⁻¹.
    pub fn torque<R: Robot<N> + ?Sized>(
        &self,
        robot: &R,
        q: &[f64; N],
        qd: &[f64; N],
        des: &DesiredState<N>,
    ) -> [f64; N] {
        let a = self.gains.alpha();
        let b = self.gains.beta();
        let mut v = [0.0; N];
        for i in 0..N {
            let e1 = des.q[i] - q[i];
            let e1d = des.qd[i] - qd[i];
            v[i] = des.qdd[i] + (a[i] + b[i]) * e1d + a[i] * b[i] * e1;
        }
        let m = robot.mass_matrix(q);
        let mut tau = robot.bias(q, qd);
        let mv = mat_vec(&m, &v);
        for i in 0..N {
            tau[i] += mv[i];
        }
        tau
    }

    /// κ(E) exactly as printed in the paper: `M(h + (β + α)e₂)` with
    /// `h = q̈_des − α²e₁ + M⁻¹(C q̇_des + G + Cαe₁ − Ce₂)` (Eqs. 15, 26). Slower than
    /// [`torque`](Self::torque); kept to check it.
    pub fn torque_paper<R: Robot<N> + ?Sized>(
        &self,
        robot: &R,
        e: &ErrorState<N>,
        des: &DesiredState<N>,
    ) -> [f64; N] {
        let a = self.gains.alpha();
        let b = self.gains.beta();
        let (q, qd) = self.joint_state(e, des);
        let d = robot.dynamics(&q, &qd);
        let h = self.h(&d.c, &d.g, &d.minv, e, des);
        let mut inner = [0.0; N];
        for i in 0..N {
            inner[i] = h[i] + (b[i] + a[i]) * e.e2[i];
        }
        mat_vec(&d.m, &inner)
    }

    /// The error dynamics `Ė = f(E, τ)` of Eq. (16): `ė₁ = e₂ − αe₁`, `ė₂ = αe₂ + h − M⁻¹τ`,
    /// with M, C, G at the joint state that E and `des` describe.
    pub fn error_rate<R: Robot<N> + ?Sized>(
        &self,
        robot: &R,
        e: &ErrorState<N>,
        tau: &[f64; N],
        des: &DesiredState<N>,
    ) -> ErrorState<N> {
        let a = self.gains.alpha();
        let (q, qd) = self.joint_state(e, des);
        let d = robot.dynamics(&q, &qd);
        let h = self.h(&d.c, &d.g, &d.minv, e, des);
        let mt = mat_vec(&d.minv, tau);
        let mut out = ErrorState::ZERO;
        for i in 0..N {
            out.e1[i] = e.e2[i] - a[i] * e.e1[i];
            out.e2[i] = a[i] * e.e2[i] + h[i] - mt[i];
        }
        out
    }

    /// `Ė = f(E, τ)` computed through the forward dynamics instead of Eq. (16)'s h (the same
    /// function; one forward-dynamics call, used by the Eq. (9) predictor).
    pub fn error_rate_fd<R: Robot<N> + ?Sized>(
        &self,
        robot: &R,
        e: &ErrorState<N>,
        tau: &[f64; N],
        des: &DesiredState<N>,
    ) -> ErrorState<N> {
        let a = self.gains.alpha();
        let (q, qd) = self.joint_state(e, des);
        let qdd = robot.forward_dynamics(&q, &qd, tau);
        let mut out = ErrorState::ZERO;
        for i in 0..N {
            let e1d = e.e2[i] - a[i] * e.e1[i];
            out.e1[i] = e1d;
            out.e2[i] = des.qdd[i] - qdd[i] + a[i] * e1d;
        }
        out
    }

    /// h of Eq. (15).
    fn h(
        &self,
        c: &[[f64; N]; N],
        g: &[f64; N],
        minv: &[[f64; N]; N],
        e: &ErrorState<N>,
        des: &DesiredState<N>,
    ) -> [f64; N] {
        let a = self.gains.alpha();
        let mut w = [0.0; N];
        for i in 0..N {
            w[i] = des.qd[i] + a[i] * e.e1[i] - e.e2[i];
        }
        let mut inner = mat_vec(c, &w);
        for i in 0..N {
            inner[i] += g[i];
        }
        let mi = mat_vec(minv, &inner);
        let mut h = [0.0; N];
        for i in 0..N {
            h[i] = des.qdd[i] - a[i] * a[i] * e.e1[i] + mi[i];
        }
        h
    }
}

/// Clamps each torque to `±effort` of its joint; returns whether any was clamped.
pub fn saturate<const N: usize>(
    tau: &mut [f64; N],
    limits: &[symdyn_runtime::JointLimits; N],
) -> bool {
    let mut clamped = false;
    for i in 0..N {
        let e = limits[i].effort;
        if tau[i] > e {
            tau[i] = e;
            clamped = true;
        } else if tau[i] < -e {
            tau[i] = -e;
            clamped = true;
        }
    }
    clamped
}
