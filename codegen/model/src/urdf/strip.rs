//! The kinematic and inertial subset of a URDF, as the text urdf-rs reads.
//!
//! urdf-rs is stricter than the URDF format about what symdyn never reads: an empty
//! `<texture/>` in a `<material>` or a `<mesh>` without `filename` refuses the whole file with a
//! bare deserializer message, and extension elements (`<gazebo>`, `<transmission>`, a
//! vendor's own) may hold anything. Visual, collision and extension elements must never refuse
//! a URDF, so urdf-rs is handed only the elements the reduction reads, rewritten from the tree
//! the scan has already checked (every error about them names the element).

use xml::{Element, Xml};

/// What urdf-rs is handed of each element, by its parent: a link's inertial figures and a
/// joint's kinematics, limits, drive and mimic.
const KEPT: [(&str, &[&str]); 4] = [
    ("robot", &["link", "joint"]),
    ("link", &["inertial"]),
    ("inertial", &["origin", "mass", "inertia"]),
    (
        "joint",
        &[
            "origin", "parent", "child", "axis", "limit", "dynamics", "mimic",
        ],
    ),
];

/// `root` (a `<robot>`) with only the elements of [`KEPT`], as XML text.
pub(super) fn kinematic_xml(root: &Element) -> String {
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    write(&mut out, root);
    out
}

/// Appends `e` (its attributes outside every namespace and its kept children) to `out`; the
/// namespace itself is dropped, as urdf-rs reads plain names.
fn write(out: &mut String, e: &Element) {
    out.push('<');
    out.push_str(&e.name);
    let mut attrs: Vec<(&str, &str)> = e
        .attributes
        .iter()
        .filter(|((name, ns), _)| ns.is_none() && name != "xmlns")
        .map(|((name, _), value)| (name.as_str(), value.as_str()))
        .collect();
    // Hash-map order is not stable; sorted, the text is the same on every run.
    attrs.sort_unstable();
    for (name, value) in attrs {
        out.push_str(&format!(" {name}=\"{}\"", xml::escape(value)));
    }
    let kept = KEPT
        .iter()
        .find(|(parent, _)| *parent == e.name)
        .map_or(&[][..], |(_, kept)| kept);
    let children: Vec<&Element> = e
        .children
        .iter()
        .filter_map(|c| match c {
            // In the robot's own namespace (none, or a default `xmlns`), not an extension's.
            Xml::ElementNode(c) if c.ns == e.ns && kept.contains(&c.name.as_str()) => Some(c),
            _ => None,
        })
        .collect();
    if children.is_empty() {
        out.push_str("/>");
        return;
    }
    out.push('>');
    for c in children {
        write(out, c);
    }
    out.push_str("</");
    out.push_str(&e.name);
    out.push('>');
}
