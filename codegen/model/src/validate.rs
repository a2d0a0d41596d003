//! The checks of [`Model::new_with`](crate::Model::new_with): errors for impossible figures,
//! warnings for unusual ones.

use nalgebra::Vector3;

use crate::bounds::{self, MAX_GRAVITY, MAX_LENGTH, SMOOTHING_RANGE};
use crate::{InvalidReason, Joint, MAX_DOF, ModelError, ModelOptions, Warning, names};

/// Checks everything but the mass matrix's rank; returns `prior` (the reader's warnings) and the
/// model's own warnings (with `strict`, only those of acknowledged kinds).
pub(crate) fn validate(
    context: &str,
    name: &str,
    gravity: &Vector3<f64>,
    joints: &[Joint],
    options: &ModelOptions,
    prior: Vec<Warning>,
) -> Result<Vec<Warning>, ModelError> {
    names::validate_robot_name(context, "name", name)?;
    if joints.is_empty() {
        return Err(ModelError::NoJoints {
            file: context.to_string(),
        });
    }
    if joints.len() > MAX_DOF {
        return Err(ModelError::TooManyJoints {
            file: context.to_string(),
            count: joints.len(),
            max: MAX_DOF,
        });
    }
    for i in 0..3 {
        bounds::check(
            context,
            "model",
            &format!("gravity[{i}]"),
            gravity[i],
            MAX_GRAVITY,
        )?;
    }
    let eps = options.friction_smoothing;
    if !(SMOOTHING_RANGE.0..=SMOOTHING_RANGE.1).contains(&eps) {
        let (min, max) = SMOOTHING_RANGE;
        let reason = if eps.is_finite() {
            InvalidReason::OutOfRange {
                value: eps,
                min,
                max,
            }
        } else {
            InvalidReason::NotFinite
        };
        return Err(ModelError::invalid(
            context,
            "robot",
            "friction_smoothing",
            reason,
        ));
    }
    let mut seen = std::collections::HashSet::new();
    let mut warnings = prior;
    for (i, j) in joints.iter().enumerate() {
        let elem = format!("joint {} ({})", i + 1, j.name);
        if j.name.is_empty() {
            return Err(ModelError::invalid(
                context,
                &elem,
                "joint",
                InvalidReason::EmptyName,
            ));
        }
        if !seen.insert(j.name.clone()) {
            let reason = InvalidReason::DuplicateJoint;
            return Err(ModelError::invalid(context, &elem, "joint", reason));
        }
        warnings.extend(joint(context, &elem, j)?);
    }
    let moves = joints
        .iter()
        .any(|j| j.body.mass > 0.0 || j.body.inertia.abs().max() > 0.0);
    if !moves {
        return Err(ModelError::NoMovingMass {
            file: context.to_string(),
        });
    }
    if options.strict
        && let Some(w) = warnings
            .iter()
            .find(|w| !options.acknowledge.contains(w.code()))
    {
        return Err(ModelError::Strict(w.clone()));
    }
    Ok(warnings)
}

/// One joint: origin, axis, body, limits and drive.
fn joint(context: &str, elem: &str, j: &Joint) -> Result<Vec<Warning>, ModelError> {
    let bad = |field: &str, reason| Err(ModelError::invalid(context, elem, field, reason));
    j.origin.validate(context, elem)?;
    for k in 0..3 {
        let field = format!("origin.translation[{k}]");
        bounds::check(context, elem, &field, j.origin.translation[k], MAX_LENGTH)?;
    }
    let n = j.axis.norm();
    if !n.is_finite() || (n - 1.0).abs() > 1e-9 {
        return bad("axis", InvalidReason::NotUnitAxis);
    }
    let warnings = j.body.validate(context, elem)?;
    let l = &j.limits;
    if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
        return bad("limits.position", InvalidReason::LimitsReversed);
    }
    if l.velocity.is_nan() || l.velocity <= 0.0 {
        return bad("limits.velocity", InvalidReason::NotPositive);
    }
    if l.effort.is_nan() || l.effort <= 0.0 {
        return bad("limits.effort", InvalidReason::NotPositive);
    }
    j.drive.validate(context, elem, "")?;
    Ok(warnings)
}
