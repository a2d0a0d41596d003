//! A structural pre-scan of the URDF XML, before urdf-rs reads it.
//!
//! urdf-rs reports malformed input with bare deserializer messages, silently drops non-numeric
//! entries of vectors, and turns a missing `<inertial>` into zero mass. The scan walks the XML
//! tree itself so that every problem names the file and the element, and records the facts that
//! urdf-rs's data structures lose (which links have an `<inertial>`, which joints a `<limit>`).

use std::collections::{HashMap, HashSet};

use xml::{Element, Xml};

use super::{JOINT_TYPES, MAX_ELEMENTS};
use crate::{ModelError, UrdfReason};

/// What the scan learnt beyond urdf-rs's data.
#[derive(Debug, Default)]
pub(super) struct Scan {
    /// Links that have an `<inertial>` element.
    pub has_inertial: HashSet<String>,
    /// Joints that have a `<limit>` element.
    pub has_limit: HashSet<String>,
    /// Joints that have a `<mimic>` element, with the joint they mimic.
    pub mimic: HashMap<String, String>,
    /// The elements the reduction reads, as the text urdf-rs is handed
    /// ([`super::strip::kinematic_xml`]).
    pub kinematic: String,
}

fn err(file: &str, element: &str, reason: UrdfReason) -> ModelError {
    ModelError::urdf(file, element, reason)
}

/// The children of `e` called `name` in `e`'s own namespace (an extension's `<gz:link>` is not
/// a link).
fn children<'a, 'b>(
    e: &'a Element,
    name: &'b str,
) -> impl Iterator<Item = &'a Element> + use<'a, 'b> {
    e.children.iter().filter_map(move |c| match c {
        Xml::ElementNode(el) if el.name == name && el.ns == e.ns => Some(el),
        _ => None,
    })
}

/// At most one child called `name`.
fn child<'a>(
    file: &str,
    elem: &str,
    e: &'a Element,
    name: &str,
) -> Result<Option<&'a Element>, ModelError> {
    let mut it = children(e, name);
    let first = it.next();
    if it.next().is_some() {
        return Err(err(
            file,
            elem,
            UrdfReason::MoreThanOne {
                tag: name.to_string(),
            },
        ));
    }
    Ok(first)
}

fn number(file: &str, elem: &str, attr: &str, v: &str, finite: bool) -> Result<f64, ModelError> {
    match v.trim().parse::<f64>() {
        Ok(x) if !x.is_nan() && (!finite || x.is_finite()) => Ok(x),
        _ => Err(err(
            file,
            elem,
            UrdfReason::NotANumber {
                attr: attr.to_string(),
                value: v.to_string(),
                finite,
            },
        )),
    }
}

/// An attribute holding three finite numbers, if present.
fn vec3_attr(file: &str, elem: &str, e: &Element, attr: &str) -> Result<(), ModelError> {
    if let Some(v) = e.get_attribute(attr, None) {
        let parts: Vec<&str> = v.split_whitespace().collect();
        if parts.len() != 3 {
            return Err(err(
                file,
                elem,
                UrdfReason::NotThreeNumbers {
                    attr: attr.to_string(),
                    value: v.to_string(),
                    found: parts.len(),
                },
            ));
        }
        for p in parts {
            number(file, elem, attr, p, true)?;
        }
    }
    Ok(())
}

fn required<'a>(file: &str, elem: &str, e: &'a Element, attr: &str) -> Result<&'a str, ModelError> {
    e.get_attribute(attr, None).ok_or_else(|| {
        err(
            file,
            elem,
            UrdfReason::MissingAttribute {
                tag: e.name.clone(),
                attr: attr.to_string(),
            },
        )
    })
}

fn origin(file: &str, elem: &str, e: &Element) -> Result<(), ModelError> {
    if let Some(o) = child(file, elem, e, "origin")? {
        let elem = format!("{elem} <origin>");
        vec3_attr(file, &elem, o, "xyz")?;
        vec3_attr(file, &elem, o, "rpy")?;
    }
    Ok(())
}

/// `major.minor` of `<robot version>`; 1.0 when absent or malformed (as urdfdom and urdf-rs).
fn version(root: &Element) -> (u32, u32) {
    root.get_attribute("version", None)
        .and_then(|v| {
            let (a, b) = v.trim().split_once('.')?;
            Some((a.parse().ok()?, b.parse().ok()?))
        })
        .unwrap_or((1, 0))
}

/// A joint's optional `<dynamics damping friction>`: finite numbers (negative values are
/// refused by the model's drive validation, naming the joint and the key).
fn dynamics(file: &str, elem: &str, joint: &Element) -> Result<(), ModelError> {
    if let Some(d) = child(file, elem, joint, "dynamics")? {
        let del = format!("{elem} <dynamics>");
        for a in ["damping", "friction"] {
            if let Some(v) = d.get_attribute(a, None) {
                number(file, &del, a, v, true)?;
            }
        }
    }
    Ok(())
}

/// Checks the XML structure of a URDF; `file` names it in errors.
pub(super) fn scan(file: &str, text: &str) -> Result<Scan, ModelError> {
    let root = parse_root(file, text)?;
    let v12 = version(&root) >= (1, 2);
    let mut out = Scan::default();
    let mut links = HashSet::new();
    for (k, link) in children(&root, "link").enumerate() {
        let name = required(file, &format!("link #{}", k + 1), link, "name")?;
        let elem = format!("link \"{name}\"");
        if !links.insert(name.to_string()) {
            return Err(err(file, &elem, UrdfReason::DuplicateLink));
        }
        if let Some(inertial) = child(file, &elem, link, "inertial")? {
            check_inertial(file, &format!("{elem} <inertial>"), inertial)?;
            out.has_inertial.insert(name.to_string());
        }
    }
    let mut joints = HashSet::new();
    for (k, joint) in children(&root, "joint").enumerate() {
        let name = required(file, &format!("joint #{}", k + 1), joint, "name")?;
        let elem = format!("joint \"{name}\"");
        if !joints.insert(name.to_string()) {
            return Err(err(file, &elem, UrdfReason::DuplicateJoint));
        }
        check_joint(file, &elem, joint)?;
        if let Some(limit) = child(file, &elem, joint, "limit")? {
            check_limit(file, &format!("{elem} <limit>"), limit, v12)?;
            out.has_limit.insert(name.to_string());
        }
        dynamics(file, &elem, joint)?;
        if let Some(m) = child(file, &elem, joint, "mimic")? {
            let target = check_mimic(file, &format!("{elem} <mimic>"), m)?;
            out.mimic.insert(name.to_string(), target.to_string());
        }
    }
    out.kinematic = super::strip::kinematic_xml(&root);
    Ok(out)
}

/// The `<robot>` root of well-formed, expanded (no xacro) XML of bounded depth and size.
fn parse_root(file: &str, text: &str) -> Result<Element, ModelError> {
    super::lex::check(file, text)?;
    let root: Element = text.parse().map_err(|e: xml::BuilderError| {
        let message = e.to_string();
        err(file, "XML", UrdfReason::NotWellFormedXml { message })
    })?;
    if root.name != "robot" {
        return Err(err(
            file,
            &format!("<{}>", root.name),
            UrdfReason::RootNotRobot,
        ));
    }
    for tag in ["link", "joint"] {
        let count = children(&root, tag).count();
        if count > MAX_ELEMENTS {
            let reason = UrdfReason::TooMany {
                tag,
                count,
                max: MAX_ELEMENTS,
            };
            return Err(err(file, "robot", reason));
        }
    }
    Ok(root)
}

/// A link's `<inertial>` (named `elem` in errors): its origin, one `<mass value>` and one
/// `<inertia>` with all six finite moments.
fn check_inertial(file: &str, elem: &str, inertial: &Element) -> Result<(), ModelError> {
    origin(file, elem, inertial)?;
    let mass = child(file, elem, inertial, "mass")?
        .ok_or_else(|| err(file, elem, UrdfReason::MissingElement { tag: "mass" }))?;
    let mel = format!("{elem} <mass>");
    number(
        file,
        &mel,
        "value",
        required(file, &mel, mass, "value")?,
        true,
    )?;
    let inertia = child(file, elem, inertial, "inertia")?
        .ok_or_else(|| err(file, elem, UrdfReason::MissingElement { tag: "inertia" }))?;
    let iel = format!("{elem} <inertia>");
    for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
        number(file, &iel, a, required(file, &iel, inertia, a)?, true)?;
    }
    Ok(())
}

/// A joint's type, `<parent>` and `<child>` links, origin and optional `<axis xyz>`.
fn check_joint(file: &str, elem: &str, joint: &Element) -> Result<(), ModelError> {
    let ty = required(file, elem, joint, "type")?;
    if !JOINT_TYPES.contains(&ty) {
        return Err(err(
            file,
            elem,
            UrdfReason::UnknownJointType {
                found: ty.to_string(),
            },
        ));
    }
    for tag in ["parent", "child"] {
        let e = child(file, elem, joint, tag)?
            .ok_or_else(|| err(file, elem, UrdfReason::MissingElement { tag }))?;
        required(file, &format!("{elem} <{tag}>"), e, "link")?;
    }
    origin(file, elem, joint)?;
    if let Some(axis) = child(file, elem, joint, "axis")? {
        let ael = format!("{elem} <axis>");
        required(file, &ael, axis, "xyz")?;
        vec3_attr(file, &ael, axis, "xyz")?;
    }
    Ok(())
}

/// A joint's `<limit>` (named `elem`): numbers where given; `velocity` required before URDF
/// 1.2 (`v12` false).
fn check_limit(file: &str, elem: &str, limit: &Element, v12: bool) -> Result<(), ModelError> {
    for a in ["lower", "upper", "effort", "velocity"] {
        if let Some(v) = limit.get_attribute(a, None) {
            number(file, elem, a, v, false)?;
        } else if a == "velocity" && !v12 {
            return Err(err(
                file,
                elem,
                UrdfReason::MissingAttribute {
                    tag: "limit".into(),
                    attr: "velocity".into(),
                },
            ));
        }
    }
    Ok(())
}

/// A joint's `<mimic>` (named `elem`): the joint it mimics, finite multiplier and offset.
fn check_mimic<'a>(file: &str, elem: &str, m: &'a Element) -> Result<&'a str, ModelError> {
    let target = required(file, elem, m, "joint")?;
    for a in ["multiplier", "offset"] {
        if let Some(v) = m.get_attribute(a, None) {
            number(file, elem, a, v, true)?;
        }
    }
    Ok(target)
}
