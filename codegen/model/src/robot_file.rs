//! The TOML robot file: a DH table with inertial figures, or a pointer to a URDF chain.
//!
//! Parsing is strict (unknown keys are errors) and produces a [`Model`] only through
//! [`Model::new`]'s validation.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use toml::Spanned;

use super::dh::{DhConvention, DhLink, dh_to_joints, dh_tool};
use super::error::{Entries, InvalidReason};
use super::urdf::UrdfSpec;
use super::{
    Disk, Drive, Files, Frame, Inertial, InputFile, InputKind, JointKind, Limits, Model,
    ModelError, ModelOptions, Parts, Provenance, Reduction, Warning,
};
use crate::bounds::{self, MAX_ANGLE, MAX_LENGTH};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    name: String,
    /// Documentation for humans: accepted (and type-checked), never read.
    #[serde(default, rename = "description")]
    _description: Option<String>,
    convention: String,
    gravity: Spanned<Vec<f64>>,
    /// Turn warnings into errors.
    #[serde(default)]
    strict: bool,
    /// ε of the smooth Coulomb friction.
    #[serde(default)]
    friction_smoothing: Option<f64>,
    /// Warning kinds that are known and documented for this file ([`crate::WarningCode`]).
    #[serde(default)]
    acknowledge_warnings: Vec<String>,
    /// The tool frame after DH frame n (a flange, a TCP); default none.
    #[serde(default)]
    tool: Option<ToolEntry>,
    #[serde(default)]
    link: Vec<LinkEntry>,
}

/// The `tool` key of a DH robot file: the tool frame in DH frame n, as a URDF `<origin>`
/// (`T = Tr(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`); each key optional, default 0.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ToolEntry {
    #[serde(default)]
    xyz: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    rpy: Option<Spanned<Vec<f64>>>,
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
    // Arrays are read as vectors and their lengths checked afterwards: serde's fixed-size
    // arrays silently ignore extra entries.
    com: Spanned<Vec<f64>>,
    inertia: Spanned<Vec<Vec<f64>>>,
    /// Optional, as is each of its fields: a missing limit is infinite.
    #[serde(default)]
    limits: LimitsEntry,
    #[serde(default)]
    armature: f64,
    #[serde(default)]
    viscous: f64,
    #[serde(default)]
    coulomb: f64,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct LimitsEntry {
    position: Option<Spanned<Vec<f64>>>,
    velocity: Option<f64>,
    effort: Option<f64>,
}

/// Where a fixed-length array sits: file, element and field for errors, and its line.
pub(crate) struct Site<'a> {
    /// The file.
    pub file: &'a str,
    /// The link or section.
    pub element: &'a str,
    /// The field.
    pub field: &'a str,
    /// 1-based line of the value, if known.
    pub line: Option<u32>,
}

/// `values` as an array of exactly `N` entries, or an error naming the site.
pub(crate) fn exactly<const N: usize, T: Copy + Default>(
    site: &Site<'_>,
    what: Entries,
    values: &[T],
) -> Result<[T; N], ModelError> {
    if values.len() != N {
        let reason = InvalidReason::WrongLength {
            expected: N,
            found: values.len(),
            what,
            line: site.line,
        };
        return Err(ModelError::invalid(
            site.file,
            site.element,
            site.field,
            reason,
        ));
    }
    let mut out = [T::default(); N];
    out.copy_from_slice(values);
    Ok(out)
}

/// The 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> Option<u32> {
    u32::try_from(text[..at.min(text.len())].matches('\n').count() + 1).ok()
}

/// Reads and validates a robot file from the disk. Errors name the file.
pub fn load_robot_file(path: &Path) -> Result<Model, ModelError> {
    load_robot_file_from(path, &Disk)
}

/// Reads and validates a robot file, and the URDF it points at, from `files`.
pub fn load_robot_file_from(path: &Path, files: &dyn Files) -> Result<Model, ModelError> {
    let text = files.read(path)?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    let mut model = parse_robot_str_from(&path.display().to_string(), dir, &text, files)?;
    let input = InputFile {
        path: path.to_path_buf(),
        kind: InputKind::RobotFile,
    };
    model.provenance.inputs.insert(0, input);
    Ok(model)
}

/// Parses robot-file text. `context` names the file in errors; `dir` resolves relative paths
/// (the URDF of a URDF robot file, read from the disk).
pub fn parse_robot_str(context: &str, dir: &Path, text: &str) -> Result<Model, ModelError> {
    parse_robot_str_from(context, dir, text, &Disk)
}

/// [`parse_robot_str`], reading the files the robot file points at from `files`.
pub fn parse_robot_str_from(
    context: &str,
    dir: &Path,
    text: &str,
    files: &dyn Files,
) -> Result<Model, ModelError> {
    let syntax = |e: toml::de::Error| ModelError::Syntax {
        file: context.to_string(),
        message: e.to_string(),
    };
    let table: toml::Table = toml::from_str(text).map_err(syntax)?;
    if table.contains_key("urdf") {
        let spec: UrdfSpec = toml::from_str(text).map_err(syntax)?;
        return spec.load(context, dir, files);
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
            let reason = InvalidReason::UnknownConvention {
                found: other.to_string(),
            };
            return Err(ModelError::invalid(context, "robot", "convention", reason));
        }
    };
    let mut noise = Vec::new();
    let mut links = Vec::with_capacity(file.link.len());
    for (i, l) in file.link.iter().enumerate() {
        let (link, warnings) = dh_link(context, text, &format!("link {} ({})", i + 1, l.joint), l)?;
        links.push(link);
        noise.extend(warnings);
    }
    let gravity_site = Site {
        file: context,
        element: "robot",
        field: "gravity",
        line: line_of(text, file.gravity.span().start),
    };
    let gravity = exactly::<3, f64>(&gravity_site, Entries::Values, file.gravity.get_ref())?;
    let joints = dh_to_joints(convention, &links);
    let provenance = Provenance {
        inputs: Vec::new(),
        steps: vec![Reduction::DhTable {
            convention,
            links: links.len(),
        }],
    };
    // The tool frame of a DH table is DH frame n (for the standard convention, the last
    // row's Tz(d) Tx(a) Rx(α) after the last body frame), moved by the `tool` key if any.
    let tool = dh_tool(convention, &links).then(&tool_key(context, text, file.tool.as_ref())?);
    let options = ModelOptions {
        strict: file.strict,
        friction_smoothing: file
            .friction_smoothing
            .unwrap_or(crate::DEFAULT_FRICTION_SMOOTHING),
        acknowledge: crate::WarningCodes::parse(context, &file.acknowledge_warnings)?,
    };
    let parts = Parts {
        name: &file.name,
        gravity: Vector3::from(gravity),
        joints,
        provenance,
    };
    Model::assemble(context, parts, &options, noise)?.with_tool(context, tool)
}

/// The `tool` key's transform from DH frame n (identity without the key); `xyz` within
/// [`MAX_LENGTH`], `rpy` within [`MAX_ANGLE`], three finite numbers each.
fn tool_key(context: &str, text: &str, tool: Option<&ToolEntry>) -> Result<Frame, ModelError> {
    let Some(tool) = tool else {
        return Ok(Frame::identity());
    };
    let read = |field: &str, v: &Option<Spanned<Vec<f64>>>, max: f64| {
        let Some(v) = v else {
            return Ok([0.0; 3]);
        };
        let site = Site {
            file: context,
            element: "tool",
            field,
            line: line_of(text, v.span().start),
        };
        let a = exactly::<3, f64>(&site, Entries::Values, v.get_ref())?;
        for (k, x) in a.iter().enumerate() {
            bounds::check(context, "tool", &format!("{field}[{k}]"), *x, max)?;
        }
        Ok::<_, ModelError>(a)
    };
    let xyz = read("xyz", &tool.xyz, MAX_LENGTH)?;
    let rpy = read("rpy", &tool.rpy, MAX_ANGLE)?;
    Ok(Frame::from_rpy_xyz(rpy, xyz))
}

/// One `[[link]]` entry, checked, as a DH row, and the warnings for inertia entries read as 0
/// (below [`crate::bounds::INERTIA_NOISE_FLOOR`]); `elem` names it in errors.
fn dh_link(
    context: &str,
    text: &str,
    elem: &str,
    l: &LinkEntry,
) -> Result<(DhLink, Vec<Warning>), ModelError> {
    let bad = |field: &str, reason| Err(ModelError::invalid(context, elem, field, reason));
    let kind = match l.kind.as_str() {
        "revolute" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        other => {
            let found = other.to_string();
            return bad("type", InvalidReason::UnsupportedJointType { found });
        }
    };
    let site = |field, span: std::ops::Range<usize>| Site {
        file: context,
        element: elem,
        field,
        line: line_of(text, span.start),
    };
    let com = exactly::<3, f64>(&site("com", l.com.span()), Entries::Values, l.com.get_ref())?;
    let position = match &l.limits.position {
        Some(p) => exactly::<2, f64>(
            &site("limits.position", p.span()),
            Entries::Values,
            p.get_ref(),
        )?,
        None => [f64::NEG_INFINITY, f64::INFINITY],
    };
    let velocity = l.limits.velocity.unwrap_or(f64::INFINITY);
    let effort = l.limits.effort.unwrap_or(f64::INFINITY);
    let inertia = inertia_rows(&site("inertia", l.inertia.span()), l.inertia.get_ref())?;
    for (field, v, max) in [
        ("a", l.a, MAX_LENGTH),
        ("d", l.d, MAX_LENGTH),
        ("alpha", l.alpha, MAX_ANGLE),
        ("theta_offset", l.theta_offset, MAX_ANGLE),
    ] {
        bounds::check(context, elem, field, v, max)?;
    }
    for (field, v) in [
        ("limits.position[0]", position[0]),
        ("limits.position[1]", position[1]),
        ("limits.velocity", velocity),
        ("limits.effort", effort),
    ] {
        if v.is_nan() {
            return bad(field, InvalidReason::NotANumber);
        }
    }
    let (body, noise) = Inertial {
        mass: l.mass,
        com: Vector3::from(com),
        inertia,
    }
    .without_noise(context, elem, &|r, c| format!("inertia[{r}][{c}]"));
    // Validate in the DH frame the user wrote, so errors refer to the numbers in the file.
    // (Its warnings are collected once, by `Model::new_with`.)
    body.validate(context, elem)?;
    let drive = Drive {
        armature: l.armature,
        viscous: l.viscous,
        coulomb: l.coulomb,
    };
    drive.validate(context, elem, "")?;
    let link = DhLink {
        joint: l.joint.clone(),
        kind,
        a: l.a,
        d: l.d,
        alpha: l.alpha,
        theta_offset: l.theta_offset,
        body,
        limits: Limits {
            lower: position[0],
            upper: position[1],
            velocity,
            effort,
        },
        drive,
    };
    Ok((link, noise))
}

/// A 3×3 inertia given as rows, each checked for length.
fn inertia_rows(site: &Site<'_>, rows: &[Vec<f64>]) -> Result<Matrix3<f64>, ModelError> {
    let rows = exactly::<3, usize>(site, Entries::Rows, &(0..rows.len()).collect::<Vec<_>>())
        .map(|idx| idx.map(|i| &rows[i]))?;
    let mut m = Matrix3::zeros();
    for (r, row) in rows.iter().enumerate() {
        let field = format!("{}[{r}]", site.field);
        let row_site = Site {
            field: &field,
            ..*site
        };
        let row = exactly::<3, f64>(&row_site, Entries::Values, row)?;
        for (c, v) in row.into_iter().enumerate() {
            m[(r, c)] = v;
        }
    }
    Ok(m)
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
