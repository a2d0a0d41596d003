//! Robot names: they become a Rust module (`my_arm`) and a type (`MyArm`), so they must be
//! identifiers that clash with nothing generated around them.

use crate::ModelError;
use crate::error::{InvalidReason, Reserved};

/// Rust keywords (strict, reserved and `_`); none can name a module.
pub const KEYWORDS: &[&str] = &[
    "_", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
    "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if",
    "impl", "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub",
    "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Primitive types, which a module of the same name would shadow.
pub const PRIMITIVES: &[&str] = &[
    "bool", "char", "str", "f32", "f64", "i8", "i16", "i32", "i64", "i128", "isize", "u8", "u16",
    "u32", "u64", "u128", "usize",
];

/// Items generated beside the robot modules: `robots.rs` (`ROBOTS`, `robot`) and what the
/// runtime exports at the root of a crate that re-exports it (as symdyn-generated does).
pub const BESIDE_MODULES: &[&str] = &[
    "ROBOTS",
    "robot",
    "math",
    "Robot",
    "ForwardDynamics",
    "InverseDynamics",
    "AnyRobot",
    "CallError",
    "Dynamics",
    "JointLimits",
    "DimensionError",
    "Function",
    "RobotNalgebra",
    "impl_any_robot",
    "InertialParameters",
];

/// Items generated inside a robot's module, beside its type (the `*_partN` helpers of split
/// functions are lowercase and cannot clash with a type name).
pub const IN_MODULE: &[&str] = &[
    "DOF",
    "JOINT_NAMES",
    "LIMITS",
    "GRAVITY",
    "SOURCE_FILES",
    "forward_dynamics_derivatives",
    "inverse_dynamics_derivatives",
    "tool_pose_jacobian",
    "tool_jacobian",
    "link_poses",
    "forward_dynamics_derivatives_flat",
    "inverse_dynamics_derivatives_flat",
    "inverse_dynamics",
    "tool_jacobian_dot_qd",
    "tool_pose_jacobian_flat",
    "tool_jacobian_flat",
    "link_poses_flat",
    "tool_pose",
    "mass_matrix",
    "coriolis_matrix",
    "gravity",
    "mass_matrix_inverse",
    "bias",
    "forward_dynamics",
    "forward_dynamics_aba",
    "dynamics",
    "friction",
    "friction_smooth",
    "BASE_PARAMETER_COUNT",
    "INERTIAL_PARAMETERS",
    "regressor",
    "regressor_flat",
    "base_regressor",
    "base_regressor_flat",
    "generic",
    "sse2",
    "avx2",
    "avx512",
    "DYNAMICS_LEN",
    "dynamics_batch",
    "dynamics_batch_f32",
    "dynamics_batch_soa",
    "dynamics_batch_soa_f32",
    "FORWARD_DYNAMICS_LEN",
    "forward_dynamics_batch",
    "forward_dynamics_batch_f32",
    "forward_dynamics_batch_soa",
    "forward_dynamics_batch_soa_f32",
    "INVERSE_DYNAMICS_LEN",
    "inverse_dynamics_batch",
    "inverse_dynamics_batch_f32",
    "inverse_dynamics_batch_soa",
    "inverse_dynamics_batch_soa_f32",
    "BIAS_LEN",
    "bias_batch",
    "bias_batch_f32",
    "bias_batch_soa",
    "bias_batch_soa_f32",
    "GRAVITY_LEN",
    "gravity_batch",
    "gravity_batch_f32",
    "gravity_batch_soa",
    "gravity_batch_soa_f32",
    "MASS_MATRIX_LEN",
    "mass_matrix_batch",
    "mass_matrix_batch_f32",
    "mass_matrix_batch_soa",
    "mass_matrix_batch_soa_f32",
    "TOOL_POSE_JACOBIAN_LEN",
    "tool_pose_jacobian_batch",
    "tool_pose_jacobian_batch_f32",
    "tool_pose_jacobian_batch_soa",
    "tool_pose_jacobian_batch_soa_f32",
    "BASE_REGRESSOR_LEN",
    "base_regressor_batch",
    "base_regressor_batch_f32",
    "base_regressor_batch_soa",
    "base_regressor_batch_soa_f32",
    "INVERSE_DYNAMICS_DERIVATIVES_LEN",
    "inverse_dynamics_derivatives_batch",
    "inverse_dynamics_derivatives_batch_f32",
    "inverse_dynamics_derivatives_batch_soa",
    "inverse_dynamics_derivatives_batch_soa_f32",
    "FORWARD_DYNAMICS_DERIVATIVES_LEN",
    "forward_dynamics_derivatives_batch",
    "forward_dynamics_derivatives_batch_f32",
];

/// The type generated for robot `name`: `baxter_left` → `BaxterLeft`.
pub fn type_name(name: &str) -> String {
    let mut out = String::new();
    let mut upper = true;
    for ch in name.chars() {
        if ch == '_' {
            upper = true;
        } else if upper {
            out.extend(ch.to_uppercase());
            upper = false;
        } else {
            out.push(ch);
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'R');
    }
    out
}

/// Why `name` cannot name a generated robot, if it cannot.
fn reserved(name: &str) -> Option<Reserved> {
    if KEYWORDS.contains(&name) {
        return Some(Reserved::Keyword);
    }
    if PRIMITIVES.contains(&name) {
        return Some(Reserved::Primitive);
    }
    if BESIDE_MODULES.contains(&name) {
        return Some(Reserved::BesideModules);
    }
    let ty = type_name(name);
    IN_MODULE
        .iter()
        .chain(BESIDE_MODULES)
        .any(|&i| i == ty)
        .then_some(Reserved::TypeName)
}

/// Robot names become Rust module and type names.
pub(crate) fn validate_robot_name(file: &str, field: &str, name: &str) -> Result<(), ModelError> {
    let ok = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ok {
        let reason = InvalidReason::NotIdentifier {
            name: name.to_string(),
        };
        return Err(ModelError::invalid(file, "robot", field, reason));
    }
    match reserved(name) {
        None => Ok(()),
        Some(why) => {
            let reason = InvalidReason::ReservedName {
                name: name.to_string(),
                why,
            };
            Err(ModelError::invalid(file, "robot", field, reason))
        }
    }
}
