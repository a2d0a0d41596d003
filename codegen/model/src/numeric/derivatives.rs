//! Derivatives of inverse and forward dynamics by central differences of [`super::rnea`] and
//! [`super::forward_dynamics`]: a check on analytic derivatives that shares nothing with them.
//!
//! Each variable xⱼ is stepped by h and by h/2, both ways, and the two central differences
//! `Dₕ = (f(x + h eⱼ) − f(x − h eⱼ)) / 2h` are combined by Richardson extrapolation,
//! `(4 D_{h/2} − Dₕ) / 3`, which cancels the h² term: the truncation error is O(h⁴) and the
//! rounding error about `ε |f| / h`. With [`STEP`] = 1e-3 both stay near 1e-11 of the result's
//! size for the compiled-in arms, even where M is ill-conditioned (wrists): compare with a
//! relative tolerance of 1e-7 of the matrix's size.
//!
//! The step is `h = STEP · max(1, |xⱼ|)`, except for a revolute joint's angle: the dynamics are
//! 2π-periodic in it, so the angle is first wrapped into [−π, π] and stepped by `STEP` itself
//! (a step relative to q = 1000 rad would be 1 rad wide, and its truncation error 0.4 of the
//! result).
//!
//! Coulomb friction follows the generated code's convention: the derivative of sign(q̇) is 0
//! everywhere (the generated `sign` is a branch-free node whose derivative is zero; only the
//! smooth `tanh` variant has a slope). Differencing across q̇ = 0 would give 2 · coulomb / 2h
//! instead (−1482 where the convention gives −0.27), so in ∂q̈/∂q̇ the Coulomb term is held at
//! its value at the state's own q̇: the torque argument of each stepped evaluation is adjusted
//! by coulomb ⊙ (sign(q̇ + h) − sign(q̇)).

use super::{NumericError, Workspace, check_len, dof, forward_dynamics, rnea};
use crate::{JointKind, Model};

/// The relative step of the extrapolated central differences.
pub const STEP: f64 = 1e-3;

/// A numeric function of `(q, q̇, x)` writing n values, like [`rnea`] and [`forward_dynamics`].
type Numeric =
    fn(&Model, &mut Workspace, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), NumericError>;

/// Which argument of a function of `(q, q̇, x)` is differentiated.
#[derive(Clone, Copy)]
enum Arg {
    Q,
    Qd,
    Third,
}

/// sign(x) with sign(0) = 0, as the friction of [`forward_dynamics`] takes it.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `x` wrapped into [−π, π] for a revolute joint (the dynamics are 2π-periodic in its angle),
/// unchanged for a prismatic one.
fn wrapped(model: &Model, j: usize, x: f64) -> f64 {
    use std::f64::consts::TAU;
    // A mimic joint following `j` by a multiplier that is not an integer is not 2π-periodic.
    if model.coupling().is_some() {
        return x;
    }
    match model.joints()[j].kind {
        JointKind::Revolute => x - TAU * (x / TAU).round(),
        JointKind::Prismatic => x,
    }
}

/// How [`central`] treats the differentiated argument.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// Steps relative to the value.
    Plain,
    /// Revolute angles wrapped and stepped absolutely (`Arg::Q`).
    Angles,
    /// q̇ of forward dynamics: the Coulomb term held at the state's own q̇.
    FrozenCoulomb,
}

/// Central differences of `f(q, q̇, x) → n` with respect to `arg`, row-major into `out` (n²).
fn central(
    model: &Model,
    ws: &mut Workspace,
    args: [&[f64]; 3],
    (arg, mode): (Arg, Mode),
    out: &mut [f64],
    f: Numeric,
) -> Result<(), NumericError> {
    let n = model.dof();
    // The scratch vectors leave the workspace while `f` borrows it; taking a Vec moves no heap.
    let mut x = std::mem::take(&mut ws.dx);
    let mut x0 = std::mem::take(&mut ws.x0);
    let mut tau = std::mem::take(&mut ws.tau_adj);
    let mut plus = std::mem::take(&mut ws.fplus);
    let mut minus = std::mem::take(&mut ws.fminus);
    let k = arg as usize;
    for j in 0..n {
        x0[j] = if mode == Mode::Angles {
            wrapped(model, j, args[k][j])
        } else {
            args[k][j]
        };
    }
    x.copy_from_slice(&x0);
    tau.copy_from_slice(args[2]);
    let mut result = Ok(());
    for j in 0..n {
        let absolute = mode == Mode::Angles && model.joints()[j].kind == JointKind::Revolute;
        let h = if absolute {
            STEP
        } else {
            STEP * x0[j].abs().max(1.0)
        };
        let coulomb = super::coupled::coulomb(model, j);
        // Richardson: out = (4 D(h/2) − D(h)) / 3, accumulated as −D(h)/3 then + 4 D(h/2)/3.
        for (step, weight) in [(h, -1.0 / 3.0), (0.5 * h, 4.0 / 3.0)] {
            for (dir, buf) in [(1.0, &mut plus), (-1.0, &mut minus)] {
                x[j] = x0[j] + dir * step;
                if mode == Mode::FrozenCoulomb {
                    tau[j] = args[2][j] + coulomb * (sign(x[j]) - sign(x0[j]));
                }
                let mut a = args;
                a[k] = &x;
                if mode == Mode::FrozenCoulomb {
                    a[2] = &tau;
                }
                result = result.and(f(model, ws, a[0], a[1], a[2], buf));
            }
            for i in 0..n {
                let d = (plus[i] - minus[i]) / (2.0 * step);
                out[i * n + j] = if weight < 0.0 {
                    weight * d
                } else {
                    out[i * n + j] + weight * d
                };
            }
        }
        x[j] = x0[j];
        tau[j] = args[2][j];
    }
    ws.dx = x;
    ws.x0 = x0;
    ws.tau_adj = tau;
    ws.fplus = plus;
    ws.fminus = minus;
    result
}

/// `∂τ/∂q` and `∂τ/∂q̇` of [`rnea`] at `(q, q̇, q̈)`, row-major (`[i * n + j] = ∂τᵢ/∂xⱼ`).
pub fn inverse_dynamics_derivatives(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    dtau_dq: &mut [f64],
    dtau_dqd: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    for (name, v) in [("q", q), ("qd", qd), ("qdd", qdd)] {
        check_len(name, v.len(), n)?;
    }
    check_len("dtau_dq", dtau_dq.len(), n * n)?;
    check_len("dtau_dqd", dtau_dqd.len(), n * n)?;
    let args = [q, qd, qdd];
    central(model, ws, args, (Arg::Q, Mode::Angles), dtau_dq, rnea)?;
    central(model, ws, args, (Arg::Qd, Mode::Plain), dtau_dqd, rnea)
}

/// `∂q̈/∂q`, `∂q̈/∂q̇` and `∂q̈/∂τ` of [`forward_dynamics`] at `(q, q̇, τ)`, row-major.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics_derivatives(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    dqdd_dq: &mut [f64],
    dqdd_dqd: &mut [f64],
    dqdd_dtau: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    for (name, v) in [("q", q), ("qd", qd), ("tau", tau)] {
        check_len(name, v.len(), n)?;
    }
    for (name, v) in [
        ("dqdd_dq", &*dqdd_dq),
        ("dqdd_dqd", &*dqdd_dqd),
        ("dqdd_dtau", &*dqdd_dtau),
    ] {
        check_len(name, v.len(), n * n)?;
    }
    let args = [q, qd, tau];
    central(
        model,
        ws,
        args,
        (Arg::Q, Mode::Angles),
        dqdd_dq,
        forward_dynamics,
    )?;
    let frozen = (Arg::Qd, Mode::FrozenCoulomb);
    central(model, ws, args, frozen, dqdd_dqd, forward_dynamics)?;
    central(
        model,
        ws,
        args,
        (Arg::Third, Mode::Plain),
        dqdd_dtau,
        forward_dynamics,
    )
}
