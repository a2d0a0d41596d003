//! Derivatives of inverse and forward dynamics by central differences of [`super::rnea`] and
//! [`super::forward_dynamics`]: a check on analytic derivatives that shares nothing with them.
//!
//! Each variable xⱼ is stepped by `h = STEP · max(1, |xⱼ|)` and by h/2, both ways, and the two
//! central differences `Dₕ = (f(x + h eⱼ) − f(x − h eⱼ)) / 2h` are combined by Richardson
//! extrapolation, `(4 D_{h/2} − Dₕ) / 3`, which cancels the h² term: the truncation error is
//! O(h⁴) and the rounding error about `ε |f| / h`. With [`STEP`] = 1e-3 both stay near 1e-11 of
//! the result's size for the compiled-in arms, even where M is ill-conditioned (wrists):
//! compare with a relative tolerance of 1e-7 of the matrix's size.

use super::{NumericError, Workspace, check_len, dof, forward_dynamics, rnea};
use crate::Model;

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

/// Central differences of `f(q, q̇, x) → n` with respect to `arg`, row-major into `out` (n²).
fn central(
    model: &Model,
    ws: &mut Workspace,
    args: [&[f64]; 3],
    arg: Arg,
    out: &mut [f64],
    f: Numeric,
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
        // Richardson: out = (4 D(h/2) − D(h)) / 3, accumulated as −D(h)/3 then + 4 D(h/2)/3.
        for (step, weight) in [(h, -1.0 / 3.0), (0.5 * h, 4.0 / 3.0)] {
            for (sign, buf) in [(1.0, &mut plus), (-1.0, &mut minus)] {
                x[j] = args[k][j] + sign * step;
                let mut a = args;
                a[k] = &x;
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
        x[j] = args[k][j];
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
