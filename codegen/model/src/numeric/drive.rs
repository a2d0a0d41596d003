//! Joint friction of the drives, computed directly from the model's [`Drive`](crate::Drive)
//! terms (the armature is added in the CRBA and the RNEA).

use super::{NumericError, check_len};
use crate::Model;

/// sign(x) with sign(0) = 0 (and sign(NaN) = NaN, so that a NaN velocity is not hidden).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// Friction without length checks (`out` has n entries).
/// (A chain with mimic joints feels `Aᵀ F_chain(A q̇)`: each joint's own drive at its own rate.)
pub(super) fn friction_into(model: &Model, qd: &[f64], out: &mut [f64]) {
    super::coupled::friction(model, qd, out, |d, v| d.viscous * v + d.coulomb * sign(v));
}

/// Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇) (sign(0) = 0), written to `f`.
pub fn friction(model: &Model, qd: &[f64], f: &mut [f64]) -> Result<(), NumericError> {
    let n = model.dof();
    check_len("qd", qd.len(), n)?;
    check_len("f", f.len(), n)?;
    friction_into(model, qd, f);
    Ok(())
}

/// Smooth joint friction viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε), ε =
/// [`Model::friction_smoothing`], written to `f`.
pub fn friction_smooth(model: &Model, qd: &[f64], f: &mut [f64]) -> Result<(), NumericError> {
    let n = model.dof();
    check_len("qd", qd.len(), n)?;
    check_len("f", f.len(), n)?;
    let eps = model.friction_smoothing();
    super::coupled::friction(model, qd, f, |d, v| {
        d.viscous * v + d.coulomb * (v / eps).tanh()
    });
    Ok(())
}
