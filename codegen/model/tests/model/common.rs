//! Test helpers: forward kinematics over a canonical model, written from the chain definition
//! (`T_0i = T_0(i-1) · origin_i · motion(axis_i, q_i)`) independently of the generators.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use symdyn_model::{JointKind, Model, ModelError, parse_robot_str};

/// World-frame quantities of one body at a configuration.
#[derive(Debug, Clone)]
pub struct BodyState {
    /// Body frame rotation in the base.
    pub rotation: Matrix3<f64>,
    /// Joint frame origin in the base.
    pub joint_pos: Vector3<f64>,
    /// Joint axis in the base.
    pub axis: Vector3<f64>,
    /// Centre of mass in the base.
    pub com: Vector3<f64>,
    /// Inertia about the COM, base axes.
    pub inertia: Matrix3<f64>,
    /// Mass.
    pub mass: f64,
}

/// Forward kinematics of every body.
pub fn fk(model: &Model, q: &[f64]) -> Vec<BodyState> {
    let mut rot = Matrix3::identity();
    let mut pos = Vector3::zeros();
    let mut out = Vec::new();
    for (j, &qi) in model.joints().iter().zip(q) {
        pos += rot * j.origin.translation;
        rot *= j.origin.rotation;
        let axis = rot * j.axis;
        let joint_pos = pos;
        match j.kind {
            JointKind::Revolute => {
                rot *= Rotation3::from_axis_angle(&Unit::new_normalize(j.axis), qi).into_inner()
            }
            JointKind::Prismatic => pos += rot * j.axis * qi,
        }
        out.push(BodyState {
            rotation: rot,
            joint_pos,
            axis,
            com: pos + rot * j.body.com,
            inertia: rot * j.body.inertia * rot.transpose(),
            mass: j.body.mass,
        });
    }
    out
}

/// Joint-space mass matrix from geometric Jacobians of the FK above.
pub fn mass_matrix(model: &Model, q: &[f64]) -> nalgebra::DMatrix<f64> {
    let n = model.dof();
    let s = fk(model, q);
    let mut m = nalgebra::DMatrix::zeros(n, n);
    for (b, body) in s.iter().enumerate() {
        let mut jv = nalgebra::DMatrix::zeros(3, n);
        let mut jw = nalgebra::DMatrix::zeros(3, n);
        for (k, jk) in s.iter().enumerate().take(b + 1) {
            match model.joints()[k].kind {
                JointKind::Revolute => {
                    let v = jk.axis.cross(&(body.com - jk.joint_pos));
                    jv.fixed_view_mut::<3, 1>(0, k).copy_from(&v);
                    jw.fixed_view_mut::<3, 1>(0, k).copy_from(&jk.axis);
                }
                JointKind::Prismatic => jv.fixed_view_mut::<3, 1>(0, k).copy_from(&jk.axis),
            }
        }
        let i = nalgebra::DMatrix::from_iterator(3, 3, body.inertia.iter().copied());
        m += jv.transpose() * &jv * body.mass + jw.transpose() * i * &jw;
    }
    m
}

pub use symdyn_test_support::Rng;

/// Largest absolute entry difference.
pub fn max_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The crate's test fixtures directory.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/support/fixtures")
}

/// The workspace's generated/robots directory.
pub fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots")
}

/// Writes `urdf` to a fresh temporary directory and loads it through a URDF robot file whose
/// extra keys are `extra` (TOML lines).
pub fn load_urdf_str(
    tag: &str,
    urdf: &str,
    base: &str,
    tip: &str,
    extra: &str,
) -> Result<Model, ModelError> {
    let dir = symdyn_test_support::Scratch::new(&format!("urdf-{tag}"));
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    let toml = format!(
        "name = \"t\"\nurdf = \"robot.urdf\"\nbase_link = \"{base}\"\ntip_link = \"{tip}\"\n{extra}\n"
    );
    parse_robot_str("robot.toml", &dir, &toml)
}
