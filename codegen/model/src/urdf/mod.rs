//! URDF chains (read with urdf-rs), reduced to the canonical joint chain.
//!
//! The chain runs from `base_link` to `tip_link`. Its revolute, continuous and prismatic joints
//! become the model's joints; fixed joints on the chain are merged into the transforms. Every
//! link that moves rigidly with a chain body is lumped into that body (mass, centre of mass and
//! inertia, honouring `<inertial><origin rpy>`): links attached through fixed joints (also after
//! the tip: hand, sensors), and subtrees hanging off a moving body through joints that are not
//! on the chain (gripper fingers), which are locked at 0 or at the robot file's `locked`
//! positions. Subtrees that hang off the fixed base (other arm, head) are left out. The fixed
//! joints between the last moving joint and `tip_link` make up the tool frame
//! ([`Model::tool`]), so the tool is the frame the robot file names. The reduction is recorded
//! in [`Provenance::steps`](crate::Provenance::steps).
//!
//! Only the kinematic and inertial elements reach urdf-rs (`strip`): geometry, materials and
//! extension elements never refuse a file. Xacro and nesting are checked on tags alone (`lex`),
//! so comments and CDATA are never read as markup.

mod lex;
mod mimic;
mod reduce;
mod scan;
mod spec;
mod strip;
mod tree;

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use urdf_rs::JointType;

pub use spec::UrdfSpec;

use crate::{Frame, InputFile, InputKind, Model, ModelError, UrdfReason};

/// The deepest element nesting a URDF may have (a URDF needs 4 levels: robot, link, inertial,
/// origin). The XML parsers recurse per level; this keeps them far from the stack's end.
pub const MAX_DEPTH: usize = 64;

/// The most `<link>` (and, separately, `<joint>`) elements a URDF may have. Real robots have
/// tens to a few hundred; the reduction is linear, but composing thousands of fixed
/// transforms loses accuracy (about 1e-12 per transform), so longer files are refused.
pub const MAX_ELEMENTS: usize = 4096;

/// Joint types of the URDF specification.
pub const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

fn type_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

fn pose_frame(p: &urdf_rs::Pose) -> Frame {
    Frame::from_rpy_xyz(p.rpy.0, p.xyz.0)
}

/// The joint's unit axis; a zero axis is an error.
fn unit_axis(file: &str, j: &urdf_rs::Joint) -> Result<Vector3<f64>, ModelError> {
    let a = Vector3::from(j.axis.xyz.0);
    let n = a.norm();
    if n < 1e-12 {
        let elem = format!("joint \"{}\" <axis>", j.name);
        return Err(ModelError::urdf(file, &elem, UrdfReason::ZeroAxis));
    }
    Ok(a / n)
}

/// `origin · motion(q)` for a joint held at position `q`.
fn held(j: &urdf_rs::Joint, axis: Vector3<f64>, q: f64) -> Frame {
    let motion = match j.joint_type {
        JointType::Revolute | JointType::Continuous => Frame {
            rotation: Rotation3::from_axis_angle(&Unit::new_unchecked(axis), q).into_inner(),
            translation: Vector3::zeros(),
        },
        JointType::Prismatic => Frame {
            rotation: Matrix3::identity(),
            translation: axis * q,
        },
        _ => Frame::identity(),
    };
    pose_frame(&j.origin).then(&motion)
}

/// Extracts the chain `spec.base_link → spec.tip_link` from the URDF a robot file points at.
///
/// `context` names the robot file (used for errors in its own keys); `dir` resolves
/// `spec.urdf`, which is read from `files`. Errors about the URDF name the URDF file and the element. The URDF is recorded
/// in the model's [`Provenance::inputs`](crate::Provenance::inputs).
pub fn load_chain(
    context: &str,
    dir: &Path,
    spec: &UrdfSpec,
    files: &dyn crate::Files,
) -> Result<Model, ModelError> {
    let path = dir.join(&spec.urdf);
    let file = path.display().to_string();
    if spec.urdf.ends_with(".xacro") {
        return Err(ModelError::urdf(&file, "robot", UrdfReason::XacroPath));
    }
    let text = files.read(&path)?;
    let scan = scan::scan(&file, &text)?;
    let robot = urdf_rs::read_from_string(&scan.kinematic).map_err(|e| {
        let message = e.to_string();
        ModelError::urdf(&file, "robot", UrdfReason::Malformed { message })
    })?;
    let mut model = reduce::reduce(context, &path, spec, &robot, &scan)?;
    model.provenance.inputs.push(InputFile {
        path,
        kind: InputKind::Urdf,
    });
    Ok(model)
}
