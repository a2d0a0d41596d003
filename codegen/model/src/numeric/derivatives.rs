//! Derivatives of inverse and forward dynamics by central differences of [`super::rnea`] and
//! [`super::forward_dynamics`]: a check on analytic derivatives that shares nothing with them.
//!
//! Each variable xⱼ is stepped by `hⱼ = STEP · max(1, |xⱼ|)` both ways:
//! `∂f/∂xⱼ ≈ (f(x + hⱼ eⱼ) − f(x − hⱼ eⱼ)) / 2hⱼ`. The truncation error is `hⱼ² |f'''| / 6` and
//! the rounding error about `ε |f| / hⱼ`; [`STEP`] ≈ ε^⅓ balances them, so results carry about
//! ten significant digits: compare with a relative tolerance of 1e-6 of the matrix's size.

use super::{NumericError, Workspace, check_len, dof, forward_dynamics, rnea};
use crate::Model;

/// The relative central-difference step (≈ cube root of the machine epsilon).
pub const STEP: f64 = 6e-6;

/// Which argument of a function of `(q, q̇, x)` is differentiated.
#[derive(Clone, Copy)]
enum Arg {
    Q,
    Qd,
    Third,
}

/// Central differences of `f(q, q̇, x) → n` with respect to `arg`, row-major into `out` (n²).
fn central(
    model: &Model,
    ws: &mut Workspace,
    args: [&[f64]; 3],
    arg: Arg,
    out: &mut [f64],
    f: fn(&Model, &mut Workspace, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), NumericError>,
) -> Result<(), NumericError> {
    let n = model.dof();
    // The scratch vectors leave the workspace while `f` borrows it; taking a Vec moves no heap.
    let mut x = std::mem::take(&mut ws.dx);
    let mut plus = std::mem::take(&mut ws.fplus);
    let mut minus = std::mem::take(&mut ws.fminus);
    let k = arg as usize;
    x.copy_from_slice(args[k]);
    let mut result = Ok(());
    for j in 0..n {
        let h = STEP * args[k][j].abs().max(1.0);
        for (sign, buf) in [(1.0, &mut plus), (-1.0, &mut minus)] {
            x[j] = args[k][j] + sign * h;
            let mut a = args;
            a[k] = &x;
            result = result.and(f(model, ws, a[0], a[1], a[2], buf));
        }
        x[j] = args[k][j];
        for i in 0..n {
            out[i * n + j] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    ws.dx = x;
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
    central(model, ws, [q, qd, qdd], Arg::Q, dtau_dq, rnea)?;
    central(model, ws, [q, qd, qdd], Arg::Qd, dtau_dqd, rnea)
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
    central(model, ws, args, Arg::Q, dqdd_dq, forward_dynamics)?;
    central(model, ws, args, Arg::Qd, dqdd_dqd, forward_dynamics)?;
    central(model, ws, args, Arg::Third, dqdd_dtau, forward_dynamics)
}
