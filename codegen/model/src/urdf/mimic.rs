//! Mimic joints in the chain: each `<mimic joint="J" multiplier="m" offset="o"/>` of a moving
//! chain joint makes that joint follow `J` (`q = m · q_J + o`), so the robot's coordinates are
//! the independent joints ([`Coupling`]). `J` must be an independent moving joint of the same
//! chain, and `m` finite and non-zero; anything else is an error naming the URDF and the joint.

use std::collections::HashMap;

use super::UrdfSpec;
use crate::{Coordinate, Coupling, Mimic, Model, ModelError, Reduction, UrdfReason};

/// The chain `chain` (every moving joint a coordinate) in the coordinates of its independent
/// joints, if any of its joints has a `<mimic>` in `robot` (the URDF at `file`); else `chain`.
pub(super) fn couple(
    file: &str,
    spec: &UrdfSpec,
    robot: &urdf_rs::Robot,
    mut chain: Model,
) -> Result<Model, ModelError> {
    let urdf: HashMap<&str, &urdf_rs::Joint> =
        robot.joints.iter().map(|j| (j.name.as_str(), j)).collect();
    let mimic_of = |name: &str| urdf.get(name).and_then(|j| j.mimic.as_ref());
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    if names.iter().all(|n| mimic_of(n).is_none()) {
        return Ok(chain);
    }
    let independent: Vec<usize> = (0..names.len())
        .filter(|&k| mimic_of(names[k]).is_none())
        .collect();
    let coordinate = |k: usize| independent.iter().position(|&i| i == k);
    let mut rows = Vec::with_capacity(names.len());
    let mut mimics = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let Some(m) = mimic_of(name) else {
            let source = coordinate(k).expect("an independent joint has a coordinate");
            rows.push(Coordinate {
                source,
                multiplier: 1.0,
                offset: 0.0,
            });
            continue;
        };
        let fail = |reason| {
            Err(ModelError::urdf(
                file,
                &format!("joint \"{name}\" <mimic>"),
                reason,
            ))
        };
        let target = m.joint.as_str();
        if let Some(its) = mimic_of(target) {
            let (target, its_target) = (target.to_string(), its.joint.clone());
            return fail(UrdfReason::MimicOfMimic { target, its_target });
        }
        if !urdf.contains_key(target) {
            let (urdf, target) = (file.to_string(), target.to_string());
            return fail(UrdfReason::MimicOfMissing { urdf, target });
        }
        let Some(source) = names.iter().position(|n| *n == target).and_then(coordinate) else {
            return fail(UrdfReason::MimicOffChain {
                target: target.to_string(),
                chain: format!("{} -> {}", spec.base_link, spec.tip_link),
            });
        };
        let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
        // The scan refuses non-finite attributes; a multiplier of 0 is a fixed joint in disguise.
        if multiplier == 0.0 {
            return fail(UrdfReason::MimicZeroMultiplier);
        }
        rows.push(Coordinate {
            source,
            multiplier,
            offset,
        });
        mimics.push(Mimic {
            joint: name.to_string(),
            mimicked: target.to_string(),
            multiplier,
            offset,
        });
    }
    for m in &mimics {
        chain.provenance.steps.push(Reduction::Mimic {
            joint: m.joint.clone(),
            mimicked: m.mimicked.clone(),
            multiplier: m.multiplier,
            offset: m.offset,
        });
    }
    Ok(Model::coupled(
        chain,
        Coupling::new(rows, independent),
        mimics,
    ))
}
