//! The TOML robot file: a DH table with inertial figures, or a pointer to a URDF chain.
//!
//! Parsing is strict (unknown keys are errors) and produces a [`Model`] only through
//! [`Model::new`]'s validation.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use super::dh::{DhConvention, DhLink, dh_to_joints};
use super::{Inertial, JointKind, Limits, Model, ModelError, Provenance};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    name: String,
    #[serde(default)]
    #[allow(dead_code)] // documentation for humans; kept so that the key is accepted
    description: Option<String>,
    convention: String,
    gravity: [f64; 3],
    #[serde(default)]
    link: Vec<LinkEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkEntry {
    joint: String,
    #[serde(rename = "type")]
    kind: String,
    a: f64,
    d: f64,
    alpha: f64,
    theta_offset: f64,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
    limits: LimitsEntry,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsEntry {
    position: [f64; 2],
    velocity: f64,
    effort: f64,
}

/// A robot file that takes its chain from a URDF (`urdf = "…"`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrdfSpec {
    /// Robot name (a Rust identifier).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Path of the URDF, relative to the robot file.
    pub urdf: String,
    /// First link of the chain (fixed to the base).
    pub base_link: String,
    /// Last link of the chain.
    pub tip_link: String,
    /// Gravity in the base link's frame; default (0, 0, −9.81).
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// Positions at which joints outside the chain (gripper fingers, ...) are locked; default 0.
    #[serde(default)]
    pub locked: BTreeMap<String, f64>,
}

/// Reads and validates a robot file. Errors name the file.
pub fn load_robot_file(path: &Path) -> Result<Model, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    let mut model = parse_robot_str(&path.display().to_string(), dir, &text)?;
    model.provenance.source = Some(path.to_path_buf());
    Ok(model)
}

/// Parses robot-file text. `context` names the file in errors; `dir` resolves relative paths
/// (the URDF of a URDF robot file).
pub fn parse_robot_str(context: &str, dir: &Path, text: &str) -> Result<Model, ModelError> {
    let syntax = |e: toml::de::Error| ModelError::Syntax {
        file: context.to_string(),
        message: e.to_string(),
    };
    let table: toml::Table = toml::from_str(text).map_err(syntax)?;
    if table.contains_key("urdf") {
        let spec: UrdfSpec = toml::from_str(text).map_err(syntax)?;
        return super::urdf::load_chain(context, dir, &spec);
    }
    let file: DhFile = toml::from_str(text).map_err(|e| {
        // Name the link the error sits in, so that "missing field `mass`" says where.
        let message = match e.span().and_then(|span| link_at(text, &table, span.start)) {
            Some(link) => format!("{link}: {e}"),
            None => e.to_string(),
        };
        ModelError::Syntax {
            file: context.to_string(),
            message,
        }
    })?;
    let convention = match file.convention.as_str() {
        "standard" => DhConvention::Standard,
        "modified" => DhConvention::Modified,
        other => {
            return Err(ModelError::invalid(
                context,
                "robot",
                "convention",
                &format!("unknown DH convention `{other}`; expected \"standard\" or \"modified\""),
            ));
        }
    };
    let mut links = Vec::with_capacity(file.link.len());
    for (i, l) in file.link.iter().enumerate() {
        let elem = format!("link {} ({})", i + 1, l.joint);
        let kind = match l.kind.as_str() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "type",
                    &format!(
                        "unsupported joint type `{other}`; expected \"revolute\" or \"prismatic\""
                    ),
                ));
            }
        };
        for (field, v) in [
            ("a", l.a),
            ("d", l.d),
            ("alpha", l.alpha),
            ("theta_offset", l.theta_offset),
        ] {
            if !v.is_finite() {
                return Err(ModelError::invalid(context, &elem, field, "must be finite"));
            }
        }
        for (field, v) in [
            ("limits.position[0]", l.limits.position[0]),
            ("limits.position[1]", l.limits.position[1]),
            ("limits.velocity", l.limits.velocity),
            ("limits.effort", l.limits.effort),
        ] {
            if v.is_nan() {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    field,
                    "must be a number",
                ));
            }
        }
        let inertia = Matrix3::from_fn(|r, c| l.inertia[r][c]);
        let body = Inertial {
            mass: l.mass,
            com: Vector3::from(l.com),
            inertia,
        };
        // Validate in the DH frame the user wrote, so errors refer to the numbers in the file.
        body.validate(context, &elem)?;
        links.push(DhLink {
            joint: l.joint.clone(),
            kind,
            a: l.a,
            d: l.d,
            alpha: l.alpha,
            theta_offset: l.theta_offset,
            body,
            limits: Limits {
                lower: l.limits.position[0],
                upper: l.limits.position[1],
                velocity: l.limits.velocity,
                effort: l.limits.effort,
            },
        });
    }
    let joints = dh_to_joints(convention, &links);
    let kind = match convention {
        DhConvention::Standard => "standard",
        DhConvention::Modified => "modified",
    };
    let provenance = Provenance {
        source: None,
        notes: vec![format!("{kind} DH table, {} links", links.len())],
    };
    Model::new(
        context,
        &file.name,
        Vector3::from(file.gravity),
        joints,
        provenance,
    )
}

/// The `[[link]]` table containing byte offset `at`, as "link N (joint)".
fn link_at(text: &str, table: &toml::Table, at: usize) -> Option<String> {
    let mut index = None;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if offset > at {
            break;
        }
        if line.trim_start().starts_with("[[link]]") {
            index = Some(index.map_or(0, |i| i + 1));
        } else if line.trim_start().starts_with('[') && !line.trim_start().starts_with("[[link]]") {
            // Another table ends the link list (a `[links.x]` sub-table would start with "[link.").
            if !line.trim_start().starts_with("[link.") {
                index = None;
            }
        }
        offset += line.len();
    }
    let i = index?;
    let joint = table
        .get("link")
        .and_then(|l| l.as_array())
        .and_then(|l| l.get(i))
        .and_then(|l| l.get("joint"))
        .and_then(|j| j.as_str());
    Some(match joint {
        Some(j) => format!("link {} ({j})", i + 1),
        None => format!("link {}", i + 1),
    })
}
