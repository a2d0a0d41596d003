//! URDF chains (read with urdf-rs), reduced to the canonical joint chain.
//!
//! The chain runs from `base_link` to `tip_link`. Its revolute, continuous and prismatic joints
//! become the model's joints; fixed joints on the chain are merged into the transforms. Every
//! link that moves rigidly with a chain body is lumped into that body (mass, centre of mass and
//! inertia, honouring `<inertial><origin rpy>`): links attached through fixed joints (also after
//! the tip: hand, sensors), and subtrees hanging off a moving body through joints that are not
//! on the chain (gripper fingers), which are locked at 0 or at the robot file's `locked`
//! positions. Subtrees that hang off the fixed base (other arm, head) are left out. The
//! reduction is recorded in [`Provenance::notes`](crate::Provenance::notes).

mod scan;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use urdf_rs::JointType;

use crate::robot_file::UrdfSpec;
use crate::{Frame, Inertial, Joint, JointKind, Limits, Model, ModelError, Provenance};

fn err(file: &str, element: &str, reason: impl Into<String>) -> ModelError {
    ModelError::Urdf {
        file: file.to_string(),
        element: element.to_string(),
        reason: reason.into(),
    }
}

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
        return Err(err(
            file,
            &format!("joint \"{}\" <axis>", j.name),
            "the axis is the zero vector",
        ));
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
/// `spec.urdf`. Errors about the URDF name the URDF file and the element.
pub fn load_chain(context: &str, dir: &Path, spec: &UrdfSpec) -> Result<Model, ModelError> {
    let path = dir.join(&spec.urdf);
    let file = path.display().to_string();
    if spec.urdf.ends_with(".xacro") {
        return Err(err(
            &file,
            "robot",
            "xacro files are not read directly; expand it first, e.g. \
             `xacro robot.urdf.xacro > robot.urdf`, and point `urdf` at the result",
        ));
    }
    let text = std::fs::read_to_string(&path).map_err(|source| ModelError::Io {
        file: path.clone(),
        source,
    })?;
    let scan = scan::scan(&file, &text)?;
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| err(&file, "robot", format!("malformed URDF: {e}")))?;
    reduce(context, &file, spec, &robot, &scan)
}

/// Which body a link moves with.
#[derive(Clone, Copy, PartialEq)]
enum Owner {
    /// Not yet reached.
    Unassigned,
    /// Fixed to the base (or not below `base_link`): left out.
    Base,
    /// Rigidly part of chain body `k` (0-based joint index).
    Body(usize),
}

fn reduce(
    context: &str,
    file: &str,
    spec: &UrdfSpec,
    robot: &urdf_rs::Robot,
    scan: &scan::Scan,
) -> Result<Model, ModelError> {
    let nl = robot.links.len();
    let link_idx: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let joint_idx: HashMap<&str, usize> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    // Tree structure: one parent joint per link.
    let mut parent_joint: Vec<Option<usize>> = vec![None; nl];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); nl];
    for (ji, j) in robot.joints.iter().enumerate() {
        let elem = format!("joint \"{}\"", j.name);
        let find = |role: &str, name: &str| {
            link_idx.get(name).copied().ok_or_else(|| {
                err(
                    file,
                    &elem,
                    format!("{role} link `{name}` is not defined (dangling joint)"),
                )
            })
        };
        let p = find("parent", &j.parent.link)?;
        let c = find("child", &j.child.link)?;
        if p == c {
            return Err(err(
                file,
                &elem,
                "parent and child are the same link (cycle)",
            ));
        }
        if let Some(other) = parent_joint[c] {
            return Err(err(
                file,
                &format!("link \"{}\"", j.child.link),
                format!(
                    "has two parents, through joints `{}` and `{}` (the URDF must be a tree)",
                    robot.joints[other].name, j.name
                ),
            ));
        }
        parent_joint[c] = Some(ji);
        child_joints[p].push(ji);
    }
    let parent_link =
        |l: usize| parent_joint[l].map(|j| link_idx[robot.joints[j].parent.link.as_str()]);
    for start in 0..nl {
        let mut l = start;
        for _ in 0..=nl {
            match parent_link(l) {
                Some(p) => l = p,
                None => break,
            }
        }
        if parent_link(l).is_some() {
            return Err(err(
                file,
                &format!("link \"{}\"", robot.links[start].name),
                "lies on a cycle of joints (the URDF must be a tree)",
            ));
        }
    }
    let find_link = |key: &str, name: &str| {
        link_idx.get(name).copied().ok_or_else(|| {
            err(
                context,
                &format!("{key} \"{name}\""),
                format!("the URDF {file} has no link named `{name}`"),
            )
        })
    };
    let base = find_link("base_link", &spec.base_link)?;
    let tip = find_link("tip_link", &spec.tip_link)?;
    // The chain: walk up from the tip to the base.
    let mut path = Vec::new();
    let mut l = tip;
    while l != base {
        match parent_joint[l] {
            Some(j) => {
                path.push(j);
                l = link_idx[robot.joints[j].parent.link.as_str()];
            }
            None => {
                return Err(err(
                    context,
                    &format!("tip_link \"{}\"", spec.tip_link),
                    format!(
                        "is not reachable from base_link `{}` in {file} (walking up from the tip \
                         ends at the root link `{}`)",
                        spec.base_link, robot.links[l].name
                    ),
                ));
            }
        }
    }
    path.reverse();
    let on_path: std::collections::HashSet<usize> = path.iter().copied().collect();
    for (name, &q) in &spec.locked {
        let elem = format!("locked \"{name}\"");
        let Some(&ji) = joint_idx.get(name.as_str()) else {
            return Err(err(
                context,
                &elem,
                format!("the URDF {file} has no joint named `{name}`"),
            ));
        };
        if on_path.contains(&ji) {
            return Err(err(
                context,
                &elem,
                "is a joint of the chain; only joints off the chain can be locked",
            ));
        }
        if !q.is_finite() {
            return Err(err(context, &elem, "the locked position must be finite"));
        }
    }

    let mut notes = vec![format!(
        "URDF {file}: chain {} -> {}",
        spec.base_link, spec.tip_link
    )];
    let mut owner = vec![Owner::Unassigned; nl];
    let mut pose = vec![Frame::identity(); nl]; // link frame in its owner's frame
    let mut joints: Vec<Joint> = Vec::new();
    let mut folded = Vec::new();
    owner[base] = Owner::Base;
    for &ji in &path {
        let j = &robot.joints[ji];
        let elem = format!("joint \"{}\"", j.name);
        let p = link_idx[j.parent.link.as_str()];
        let c = link_idx[j.child.link.as_str()];
        let to_joint = pose[p].then(&pose_frame(&j.origin));
        let kind = match j.joint_type {
            JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
            JointType::Prismatic => Some(JointKind::Prismatic),
            JointType::Fixed => None,
            ref t => {
                return Err(err(
                    file,
                    &elem,
                    format!(
                        "{} joints cannot be part of the chain; only revolute, continuous, \
                         prismatic and fixed joints can",
                        type_name(t)
                    ),
                ));
            }
        };
        let Some(kind) = kind else {
            owner[c] = owner[p];
            pose[c] = to_joint;
            if owner[p] == Owner::Base {
                folded.push(j.name.clone());
            }
            continue;
        };
        if let Some(target) = scan.mimic.get(&j.name) {
            return Err(err(
                file,
                &elem,
                format!(
                    "mimics joint `{target}`; mimic joints in the chain are not supported \
                     (symdyn needs independent coordinates)"
                ),
            ));
        }
        let axis = unit_axis(file, j)?;
        let has_limit = scan.has_limit.contains(&j.name);
        let positive = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
        let (lower, upper) = if j.joint_type == JointType::Continuous || !has_limit {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (j.limit.lower, j.limit.upper)
        };
        if !has_limit && j.joint_type != JointType::Continuous {
            notes.push(format!(
                "joint {} has no <limit>; its range, speed and effort are unbounded",
                j.name
            ));
        }
        let limits = if has_limit {
            Limits {
                lower,
                upper,
                velocity: positive(j.limit.velocity),
                effort: positive(j.limit.effort),
            }
        } else {
            Limits::UNBOUNDED
        };
        if !folded.is_empty() && joints.is_empty() {
            notes.push(format!(
                "fixed joints between {} and the first moving joint folded into the origin of {}: {}",
                spec.base_link,
                j.name,
                folded.join(", ")
            ));
        }
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            origin: to_joint.snapped(),
            axis,
            body: Inertial::massless(),
            limits,
        });
        owner[c] = Owner::Body(joints.len() - 1);
        pose[c] = Frame::identity();
    }

    // Everything hanging off the path: rigid (fixed) or locked joints keep it with the body of
    // the link it hangs from; off the base it is left out.
    let mut path_links: Vec<usize> = vec![base];
    path_links.extend(
        path.iter()
            .map(|&j| link_idx[robot.joints[j].child.link.as_str()]),
    );
    let mut stack: Vec<usize> = path_links.clone();
    while let Some(p) = stack.pop() {
        for &ji in &child_joints[p] {
            if on_path.contains(&ji) {
                continue;
            }
            let j = &robot.joints[ji];
            let c = link_idx[j.child.link.as_str()];
            owner[c] = owner[p];
            stack.push(c);
            let Owner::Body(k) = owner[p] else { continue };
            let body_of = &joints[k].name;
            let q = spec.locked.get(&j.name).copied().unwrap_or(0.0);
            match j.joint_type {
                JointType::Fixed => pose[c] = pose[p].then(&pose_frame(&j.origin)),
                JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                    let axis = unit_axis(file, j)?;
                    pose[c] = pose[p].then(&held(j, axis, q));
                    let mimic = scan
                        .mimic
                        .get(&j.name)
                        .map(|t| format!(" (its mimic of {t} is ignored)"))
                        .unwrap_or_default();
                    notes.push(format!(
                        "joint {} ({}) locked at {q}{mimic}; link {} lumped into the body of {body_of}",
                        j.name,
                        type_name(&j.joint_type),
                        j.child.link
                    ));
                }
                ref t => {
                    pose[c] = pose[p].then(&pose_frame(&j.origin));
                    notes.push(format!(
                        "joint {} ({}) locked at its origin; link {} lumped into the body of {body_of}",
                        j.name,
                        type_name(t),
                        j.child.link
                    ));
                }
            }
        }
    }

    for name in spec.locked.keys() {
        let j = &robot.joints[joint_idx[name.as_str()]];
        if !matches!(owner[link_idx[j.child.link.as_str()]], Owner::Body(_)) {
            notes.push(format!(
                "locked joint {name} does not move with the chain (its subtree is left out); \
                 its position is ignored"
            ));
        }
    }

    // Lump the inertials.
    let mut lumped: Vec<Vec<&str>> = vec![Vec::new(); joints.len()];
    let mut massless = Vec::new();
    for (li, link) in robot.links.iter().enumerate() {
        let Owner::Body(k) = owner[li] else { continue };
        lumped[k].push(&link.name);
        if !scan.has_inertial.contains(&link.name) {
            massless.push(link.name.as_str());
            continue;
        }
        let i = &link.inertial;
        let t = &i.inertia;
        let local = Inertial {
            mass: i.mass.value,
            com: Vector3::zeros(),
            inertia: Matrix3::new(
                t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
            ),
        };
        local.validate(file, &format!("link \"{}\" <inertial>", link.name))?;
        let in_body = local.transformed(&pose[li].then(&pose_frame(&i.origin)));
        joints[k].body = joints[k].body.combined(&in_body);
    }
    for (k, names) in lumped.iter().enumerate() {
        notes.push(format!(
            "body of {} lumps links: {}",
            joints[k].name,
            names.join(", ")
        ));
    }
    let left_out: Vec<&str> = (0..nl)
        .filter(|&l| !matches!(owner[l], Owner::Body(_)))
        .map(|l| robot.links[l].name.as_str())
        .collect();
    if !left_out.is_empty() {
        notes.push(format!(
            "left out (fixed to the base, or not below {}): {}",
            spec.base_link,
            left_out.join(", ")
        ));
    }
    if !massless.is_empty() {
        notes.push(format!(
            "links without <inertial> (massless, as the URDF spec says): {}",
            massless.join(", ")
        ));
    }
    let gravity = Vector3::from(spec.gravity.unwrap_or([0.0, 0.0, -9.81]));
    Model::new(
        file,
        &spec.name,
        gravity,
        joints,
        Provenance {
            source: None,
            notes,
        },
    )
}
