//! Reducing a URDF tree to the canonical chain: chain joints, locked side branches, lumped
//! bodies. Each step records what it did as a [`Reduction`].

use std::collections::HashSet;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use urdf_rs::JointType;

use super::scan::Scan;
use super::tree::Tree;
use super::{UrdfSpec, held, pose_frame, type_name, unit_axis};
use crate::{
    DegenerateLimit, Drive, Frame, Inertial, Joint, JointKind, Limits, Model, ModelError, Parts,
    Provenance, Reduction, UrdfReason, Warning, WarningKind,
};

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

/// The state of one reduction.
struct Reducer<'a> {
    /// The URDF, in errors.
    file: String,
    spec: &'a UrdfSpec,
    scan: &'a Scan,
    tree: Tree<'a>,
    /// The joints of the chain, base first.
    path: Vec<usize>,
    on_path: HashSet<usize>,
    steps: Vec<Reduction>,
    /// The body each link moves with.
    owner: Vec<Owner>,
    /// Each link's frame in its owner's frame.
    pose: Vec<Frame>,
    /// The nearest locked joint above each link (below its chain body), if any.
    locked_by: Vec<Option<usize>>,
    joints: Vec<Joint>,
    /// What the reduction read other than as written (inertia noise, degenerate limits).
    warnings: Vec<Warning>,
}

/// Reduces the URDF `robot` at `urdf` to the chain `spec` selects; `context` is the robot file.
pub(super) fn reduce(
    context: &str,
    urdf: &Path,
    spec: &UrdfSpec,
    robot: &urdf_rs::Robot,
    scan: &Scan,
) -> Result<Model, ModelError> {
    let file = urdf.display().to_string();
    let tree = Tree::new(&file, robot)?;
    let (base, path) = tree.chain(context, &file, spec)?;
    let nl = robot.links.len();
    let mut r = Reducer {
        on_path: path.iter().copied().collect(),
        steps: vec![Reduction::UrdfChain {
            urdf: urdf.to_path_buf(),
            base: spec.base_link.clone(),
            tip: spec.tip_link.clone(),
        }],
        owner: vec![Owner::Unassigned; nl],
        pose: vec![Frame::identity(); nl],
        locked_by: vec![None; nl],
        joints: Vec::new(),
        warnings: Vec::new(),
        file,
        spec,
        scan,
        tree,
        path,
    };
    r.check_locked(context)?;
    r.chain(base)?;
    r.side_branches(base)?;
    r.note_ignored_locks();
    r.lump(context)?;
    r.note_left_out();
    r.apply_drives(context)?;
    let gravity = Vector3::from(spec.gravity(context)?);
    let tool = r.tool_frame();
    let provenance = Provenance {
        inputs: Vec::new(),
        steps: r.steps,
    };
    let options = spec.options(context)?;
    let parts = Parts {
        name: &spec.name,
        gravity,
        joints: r.joints,
        provenance,
    };
    let chain = Model::assemble(&r.file, parts, &options, r.warnings)?.with_tool(&r.file, tool)?;
    super::mimic::couple(&r.file, spec, robot, chain)
}

impl Reducer<'_> {
    /// The `tip_link` frame in the last body's frame: the fixed joints after the last moving
    /// joint, composed by [`Reducer::chain`] (identity when the tip is that joint's child).
    fn tool_frame(&self) -> Frame {
        let tip = self.path.last().map(|&j| self.tree.child_of(j));
        match tip.map(|t| (self.owner[t], t)) {
            Some((Owner::Body(_), t)) => self.pose[t].snapped(),
            _ => Frame::identity(),
        }
    }

    /// Applies the robot file's `drives` table: every key must name a chain joint, and every
    /// value must be a valid drive term (errors name the robot file, the joint and the key).
    fn apply_drives(&mut self, context: &str) -> Result<(), ModelError> {
        for (name, entry) in &self.spec.drives {
            let elem = format!("drives \"{name}\"");
            let Some(j) = self.joints.iter_mut().find(|j| &j.name == name) else {
                let reason = if self.tree.robot.joints.iter().any(|j| &j.name == name) {
                    UrdfReason::DriveOffChain
                } else {
                    let urdf = self.file.clone();
                    let joint = name.clone();
                    UrdfReason::NoSuchJoint { urdf, joint }
                };
                return Err(ModelError::urdf(context, &elem, reason));
            };
            let drive = entry.apply(j.drive);
            drive.validate(context, &elem, "")?;
            j.drive = drive;
        }
        Ok(())
    }

    /// Every `locked` key names a joint off the chain, at a finite position within its limits.
    fn check_locked(&self, context: &str) -> Result<(), ModelError> {
        for (name, &q) in &self.spec.locked {
            let elem = format!("locked \"{name}\"");
            let fail = |reason| Err(ModelError::urdf(context, &elem, reason));
            let Some(&ji) = self.tree.joint_idx.get(name.as_str()) else {
                let urdf = self.file.clone();
                let joint = name.clone();
                return fail(UrdfReason::NoSuchJoint { urdf, joint });
            };
            if self.on_path.contains(&ji) {
                return fail(UrdfReason::LockedOnChain);
            }
            if !q.is_finite() {
                return fail(UrdfReason::LockedNotFinite);
            }
            let j = &self.tree.robot.joints[ji];
            let bounded = matches!(j.joint_type, JointType::Revolute | JointType::Prismatic);
            let (lower, upper) = (j.limit.lower, j.limit.upper);
            if bounded && self.scan.has_limit.contains(name) && !(lower <= q && q <= upper) {
                return fail(UrdfReason::LockedOutOfRange {
                    position: q,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }

    /// Walks the chain from the base: moving joints become model joints, fixed ones fold into
    /// the next origin.
    fn chain(&mut self, base: usize) -> Result<(), ModelError> {
        self.owner[base] = Owner::Base;
        let mut folded = Vec::new();
        let mut after_last = Vec::new();
        for &ji in &self.path.clone() {
            let j = &self.tree.robot.joints[ji];
            let (p, c) = (self.tree.parent_of(ji), self.tree.child_of(ji));
            let to_joint = self.pose[p].then(&pose_frame(&j.origin));
            let Some(kind) = self.chain_kind(j)? else {
                self.owner[c] = self.owner[p];
                self.pose[c] = to_joint;
                if self.owner[p] == Owner::Base {
                    folded.push(j.name.clone());
                } else {
                    after_last.push(j.name.clone());
                }
                continue;
            };
            after_last.clear();
            let limits = self.chain_limits(j);
            if !folded.is_empty() && self.joints.is_empty() {
                self.steps.push(Reduction::FixedFolded {
                    base: self.spec.base_link.clone(),
                    joint: j.name.clone(),
                    fixed: std::mem::take(&mut folded),
                });
            }
            self.joints.push(Joint {
                name: j.name.clone(),
                kind,
                origin: to_joint.snapped(),
                axis: unit_axis(&self.file, j)?,
                body: Inertial::massless(),
                limits,
                drive: urdf_drive(j),
            });
            self.owner[c] = Owner::Body(self.joints.len() - 1);
            self.pose[c] = Frame::identity();
        }
        if let (false, Some(last)) = (after_last.is_empty(), self.joints.last()) {
            self.steps.push(Reduction::ToolFrame {
                tip: self.spec.tip_link.clone(),
                joint: last.name.clone(),
                fixed: after_last,
            });
        }
        Ok(())
    }

    /// The model joint kind of a chain joint, `None` for a fixed one; other types are errors
    /// (mimic joints are coupled afterwards, `super::mimic`).
    fn chain_kind(&self, j: &urdf_rs::Joint) -> Result<Option<JointKind>, ModelError> {
        let elem = format!("joint \"{}\"", j.name);
        let kind = match j.joint_type {
            JointType::Revolute | JointType::Continuous => JointKind::Revolute,
            JointType::Prismatic => JointKind::Prismatic,
            JointType::Fixed => return Ok(None),
            ref t => {
                let reason = UrdfReason::UnsupportedChainJoint { kind: type_name(t) };
                return Err(ModelError::urdf(&self.file, &elem, reason));
            }
        };
        Ok(Some(kind))
    }

    /// A chain joint's limits (unbounded without `<limit>`, which is noted); a degenerate
    /// limit (`lower == upper`, a velocity or effort that is not positive) is read as none, with
    /// a warning.
    fn chain_limits(&mut self, j: &urdf_rs::Joint) -> Limits {
        let continuous = j.joint_type == JointType::Continuous;
        if !self.scan.has_limit.contains(&j.name) {
            if !continuous {
                let joint = j.name.clone();
                self.steps.push(Reduction::Unbounded { joint });
            }
            return Limits::UNBOUNDED;
        }
        let l = &j.limit;
        let mut degenerate = Vec::new();
        let (mut lower, mut upper) = (l.lower, l.upper);
        if continuous {
            (lower, upper) = (f64::NEG_INFINITY, f64::INFINITY);
        } else if lower == upper {
            degenerate.push(("lower", DegenerateLimit::Position { lower, upper }));
            (lower, upper) = (f64::NEG_INFINITY, f64::INFINITY);
        }
        let mut positive = |v: f64, field: &'static str, what: DegenerateLimit| {
            if v > 0.0 {
                return v;
            }
            degenerate.push((field, what));
            f64::INFINITY
        };
        let velocity = positive(
            l.velocity,
            "velocity",
            DegenerateLimit::Velocity { value: l.velocity },
        );
        let effort = positive(
            l.effort,
            "effort",
            DegenerateLimit::Effort { value: l.effort },
        );
        for (field, limit) in degenerate {
            self.warnings.push(Warning {
                file: self.file.clone(),
                element: format!("joint \"{}\" <limit>", j.name),
                field: field.to_string(),
                kind: WarningKind::DegenerateLimit { limit },
            });
        }
        Limits {
            lower,
            upper,
            velocity,
            effort,
        }
    }

    /// Everything hanging off the chain: rigid (fixed) or locked joints keep it with the body of
    /// the link it hangs from; off the base it is left out.
    fn side_branches(&mut self, base: usize) -> Result<(), ModelError> {
        let mut stack: Vec<usize> = vec![base];
        stack.extend(self.path.iter().map(|&j| self.tree.child_of(j)));
        while let Some(p) = stack.pop() {
            for ji in self.tree.child_joints[p].clone() {
                if self.on_path.contains(&ji) {
                    continue;
                }
                let c = self.tree.child_of(ji);
                self.owner[c] = self.owner[p];
                self.locked_by[c] = self.locked_by[p];
                stack.push(c);
                if let Owner::Body(k) = self.owner[p] {
                    self.hold(ji, p, c, k)?;
                }
            }
        }
        Ok(())
    }

    /// Places link `c` in body `k`'s frame through side joint `ji` (from link `p`), held at its
    /// locked position (default 0), and notes it.
    fn hold(&mut self, ji: usize, p: usize, c: usize, k: usize) -> Result<(), ModelError> {
        let j = &self.tree.robot.joints[ji];
        let position = match j.joint_type {
            JointType::Fixed => {
                self.pose[c] = self.pose[p].then(&pose_frame(&j.origin));
                return Ok(());
            }
            JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                let q = self.spec.locked.get(&j.name).copied().unwrap_or(0.0);
                if self.spec.locked.contains_key(&j.name) {
                    self.locked_by[c] = Some(ji);
                }
                self.pose[c] = self.pose[p].then(&held(j, unit_axis(&self.file, j)?, q));
                Some(q)
            }
            _ => {
                self.pose[c] = self.pose[p].then(&pose_frame(&j.origin));
                None
            }
        };
        self.steps.push(Reduction::Locked {
            joint: j.name.clone(),
            kind: type_name(&j.joint_type),
            position,
            mimic: self.scan.mimic.get(&j.name).cloned(),
            link: j.child.link.clone(),
            body: self.joints[k].name.clone(),
        });
        Ok(())
    }

    /// Notes `locked` keys whose joints ended up outside every moving body.
    fn note_ignored_locks(&mut self) {
        for name in self.spec.locked.keys() {
            let c = self.tree.child_of(self.tree.joint_idx[name.as_str()]);
            if !matches!(self.owner[c], Owner::Body(_)) {
                let joint = name.clone();
                self.steps.push(Reduction::LockedIgnored { joint });
            }
        }
    }

    /// Lumps every link's inertial into the body it moves with.
    fn lump(&mut self, context: &str) -> Result<(), ModelError> {
        let robot = self.tree.robot;
        let mut lumped: Vec<Vec<String>> = vec![Vec::new(); self.joints.len()];
        let mut massless = Vec::new();
        for (li, link) in robot.links.iter().enumerate() {
            let Owner::Body(k) = self.owner[li] else {
                continue;
            };
            lumped[k].push(link.name.clone());
            if !self.scan.has_inertial.contains(&link.name) {
                massless.push(link.name.clone());
                continue;
            }
            let elem = format!("link \"{}\" <inertial> <inertia>", link.name);
            let (local, noise) =
                local_inertial(&link.inertial)
                    .without_noise(&self.file, &elem, &|r, c| INERTIA_ATTRS[r][c].to_string());
            self.warnings.extend(noise);
            // Errors name the URDF link; warnings are those of the lumped chain body, which
            // `Model::new_with` reports (a point-mass sensor inside a body is not unusual).
            local.validate(&self.file, &format!("link \"{}\" <inertial>", link.name))?;
            let in_body =
                local.transformed(&self.pose[li].then(&pose_frame(&link.inertial.origin)));
            let body = self.joints[k].body.combined(&in_body);
            if let (false, Some(ji)) = (is_finite(&body), self.locked_by[li]) {
                return Err(self.overflow(context, ji, k));
            }
            self.joints[k].body = body;
        }
        for (k, links) in lumped.into_iter().enumerate() {
            let body = self.joints[k].name.clone();
            self.steps.push(Reduction::Lumped { body, links });
        }
        if !massless.is_empty() {
            self.steps.push(Reduction::Massless { links: massless });
        }
        Ok(())
    }

    /// The error for locked joint `ji` throwing body `k`'s lumped inertia to infinity.
    fn overflow(&self, context: &str, ji: usize, k: usize) -> ModelError {
        let j = &self.tree.robot.joints[ji];
        let reason = UrdfReason::LockedOverflow {
            position: self.spec.locked[&j.name],
            link: j.child.link.clone(),
            body: self.joints[k].name.clone(),
        };
        ModelError::urdf(context, &format!("locked \"{}\"", j.name), reason)
    }

    /// Notes the links that are part of no moving body (inserted before the massless note).
    fn note_left_out(&mut self) {
        let links: Vec<String> = (0..self.owner.len())
            .filter(|&l| !matches!(self.owner[l], Owner::Body(_)))
            .map(|l| self.tree.robot.links[l].name.clone())
            .collect();
        if links.is_empty() {
            return;
        }
        let base = self.spec.base_link.clone();
        let at = match self.steps.last() {
            Some(Reduction::Massless { .. }) => self.steps.len() - 1,
            _ => self.steps.len(),
        };
        self.steps.insert(at, Reduction::LeftOut { base, links });
    }
}

/// The `<inertia>` attribute of each entry of the tensor.
const INERTIA_ATTRS: [[&str; 3]; 3] = [
    ["ixx", "ixy", "ixz"],
    ["ixy", "iyy", "iyz"],
    ["ixz", "iyz", "izz"],
];

/// The drive terms of a URDF joint's `<dynamics damping friction>` (viscous, Coulomb).
fn urdf_drive(j: &urdf_rs::Joint) -> Drive {
    j.dynamics.as_ref().map_or(Drive::NONE, |d| Drive {
        armature: 0.0,
        viscous: d.damping,
        coulomb: d.friction,
    })
}

/// A link's `<inertial>` in its own inertial frame.
fn local_inertial(i: &urdf_rs::Inertial) -> Inertial {
    let t = &i.inertia;
    Inertial {
        mass: i.mass.value,
        com: Vector3::zeros(),
        inertia: Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        ),
    }
}

fn is_finite(b: &Inertial) -> bool {
    b.mass.is_finite() && b.com.iter().chain(b.inertia.iter()).all(|v| v.is_finite())
}
