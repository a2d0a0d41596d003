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
pub(super) fn friction_into(model: &Model, qd: &[f64], out: &mut [f64]) {
    for ((o, j), v) in out.iter_mut().zip(model.joints()).zip(qd) {
        *o = j.drive.viscous * v + j.drive.coulomb * sign(*v);
    }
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
    for ((o, j), v) in f.iter_mut().zip(model.joints()).zip(qd) {
        *o = j.drive.viscous * v + j.drive.coulomb * (v / eps).tanh();
    }
    Ok(())
}
