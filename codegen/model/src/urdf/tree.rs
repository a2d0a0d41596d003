//! The URDF's links and joints as an indexed tree, and the chain through it.

use std::collections::HashMap;

use crate::{ModelError, UrdfReason};

use super::UrdfSpec;

/// Links and joints by name, and the parent/child structure between them.
pub(super) struct Tree<'a> {
    /// The URDF.
    pub robot: &'a urdf_rs::Robot,
    /// Link index by name.
    pub link_idx: HashMap<&'a str, usize>,
    /// Joint index by name.
    pub joint_idx: HashMap<&'a str, usize>,
    /// The joint whose child each link is, if any.
    pub parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is.
    pub child_joints: Vec<Vec<usize>>,
}

impl<'a> Tree<'a> {
    /// Indexes `robot`, checking that it is a tree; `file` names the URDF in errors.
    pub fn new(file: &str, robot: &'a urdf_rs::Robot) -> Result<Tree<'a>, ModelError> {
        let nl = robot.links.len();
        let link_idx: HashMap<&str, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let joint_idx = robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        let mut tree = Tree {
            robot,
            link_idx,
            joint_idx,
            parent_joint: vec![None; nl],
            child_joints: vec![Vec::new(); nl],
        };
        for ji in 0..robot.joints.len() {
            tree.connect(file, ji)?;
        }
        tree.check_acyclic(file)?;
        Ok(tree)
    }

    /// Records joint `ji` as the parent of its child link and a child of its parent link.
    fn connect(&mut self, file: &str, ji: usize) -> Result<(), ModelError> {
        let j = &self.robot.joints[ji];
        let elem = format!("joint \"{}\"", j.name);
        let find = |role: &'static str, name: &str| {
            self.link_idx.get(name).copied().ok_or_else(|| {
                let link = name.to_string();
                ModelError::urdf(file, &elem, UrdfReason::DanglingJoint { role, link })
            })
        };
        let p = find("parent", &j.parent.link)?;
        let c = find("child", &j.child.link)?;
        if p == c {
            return Err(ModelError::urdf(file, &elem, UrdfReason::SelfLoop));
        }
        if let Some(other) = self.parent_joint[c] {
            let reason = UrdfReason::TwoParents {
                first: self.robot.joints[other].name.clone(),
                second: j.name.clone(),
            };
            let elem = format!("link \"{}\"", j.child.link);
            return Err(ModelError::urdf(file, &elem, reason));
        }
        self.parent_joint[c] = Some(ji);
        self.child_joints[p].push(ji);
        Ok(())
    }

    /// Every link reaches a root by walking up. Each walk stops at a link already known to
    /// reach a root, so the check is linear in the number of links.
    fn check_acyclic(&self, file: &str) -> Result<(), ModelError> {
        let nl = self.robot.links.len();
        let mut reaches_root = vec![false; nl];
        let mut walk = Vec::new();
        for start in 0..nl {
            let mut l = start;
            walk.clear();
            while !reaches_root[l] {
                walk.push(l);
                match self.parent_link(l) {
                    Some(p) if walk.len() <= nl => l = p,
                    Some(_) => {
                        let elem = format!("link \"{}\"", self.robot.links[start].name);
                        return Err(ModelError::urdf(file, &elem, UrdfReason::Cycle));
                    }
                    None => break,
                }
            }
            for &w in &walk {
                reaches_root[w] = true;
            }
        }
        Ok(())
    }

    /// The parent link of link `l`.
    pub fn parent_link(&self, l: usize) -> Option<usize> {
        self.parent_joint[l].map(|j| self.parent_of(j))
    }

    /// The parent link of joint `j`.
    pub fn parent_of(&self, j: usize) -> usize {
        self.link_idx[self.robot.joints[j].parent.link.as_str()]
    }

    /// The child link of joint `j`.
    pub fn child_of(&self, j: usize) -> usize {
        self.link_idx[self.robot.joints[j].child.link.as_str()]
    }

    /// The link a robot-file key (`base_link`, `tip_link`) names; `context` is the robot file.
    fn link_named(
        &self,
        context: &str,
        urdf: &str,
        key: &str,
        name: &str,
    ) -> Result<usize, ModelError> {
        self.link_idx.get(name).copied().ok_or_else(|| {
            let reason = UrdfReason::NoSuchLink {
                urdf: urdf.to_string(),
                link: name.to_string(),
            };
            ModelError::urdf(context, &format!("{key} \"{name}\""), reason)
        })
    }

    /// The base link and the joints from it to the tip, base first.
    pub fn chain(
        &self,
        context: &str,
        file: &str,
        spec: &UrdfSpec,
    ) -> Result<(usize, Vec<usize>), ModelError> {
        let base = self.link_named(context, file, "base_link", &spec.base_link)?;
        let tip = self.link_named(context, file, "tip_link", &spec.tip_link)?;
        let mut path = Vec::new();
        let mut l = tip;
        while l != base {
            let Some(j) = self.parent_joint[l] else {
                let reason = UrdfReason::UnreachableTip {
                    base: spec.base_link.clone(),
                    urdf: file.to_string(),
                    root: self.robot.links[l].name.clone(),
                };
                let elem = format!("tip_link \"{}\"", spec.tip_link);
                return Err(ModelError::urdf(context, &elem, reason));
            };
            path.push(j);
            l = self.parent_of(j);
        }
        path.reverse();
        Ok((base, path))
    }
}
