//! The identified robot file: the source robot file with each link's inertial figures replaced
//! by a physically consistent π, so that the identified arm can be compiled in and controlled.
//!
//! Only DH robot files are written. π is in the model's body frames; a standard-DH file gives
//! each link's figures in DH frame i, which the model re-expresses in the frame just after the
//! joint motion (`symdyn_model`'s `dh_to_joints`: `Tz(d) Tx(a) Rx(α)` for a revolute joint,
//! `Tx(a) Rx(α)` for a prismatic one, nothing in the modified convention), so the figures are
//! mapped back through the inverse of that transform before each `[[link]]`'s `mass`, `com`
//! and `inertia` (about the centre of mass) are replaced. The file is edited, not regenerated (toml_edit): comments, layout, limits
//! and drive terms stay as they were. A URDF-pointer robot file is refused
//! ([`RobotFileError::Urdf`]): its bodies lump several URDF links each and the URDF is not the
//! robot file's to rewrite; identify the DH description of the arm instead.
//!
//! This lives here, not in `symdyn-model` (which reads robot files), to keep toml_edit out of
//! the crate every build script compiles.

use std::fmt::Write as _;

use symdyn_model::{Frame, Inertial};
use toml_edit::{Array, DocumentMut, Item, Value};

use crate::{BaseRegressor, JointFriction};

/// Masses at most this fraction of the heaviest link's are written as massless (centre of mass
/// at the origin, inertia about it kept): a centre of mass `h/m` of a vanishing mass is
/// meaningless and can lie kilometres away. The residual stated in the file includes this.
pub const MASSLESS_FRACTION: f64 = 1e-9;

/// What the identified file says about where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance<'a> {
    /// The source robot file, as the user named it.
    pub source: &'a str,
    /// The data files the base parameters were identified from.
    pub data: &'a [&'a str],
    /// The links (0-based) whose figures had to be adjusted for physical consistency.
    pub adjusted: &'a [usize],
}

/// An identified robot file.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifiedFile {
    /// Its text.
    pub text: String,
    /// Its robot's name (`<name>_identified`).
    pub name: String,
    /// `|K π − π_b| / |π_b|` of the figures written (absolute when π_b = 0).
    pub residual: f64,
}

/// Why no identified robot file was written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotFileError {
    /// The robot file points at a URDF.
    #[error(
        "{file}: points at a URDF; an identified robot file is written for DH robot files only \
         (the URDF's bodies lump several links each): identify the arm's DH robot file instead"
    )]
    Urdf {
        /// The robot file.
        file: String,
    },
    /// The source text is not TOML.
    #[error("{file}: {message}")]
    Syntax {
        /// The robot file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// The file's `[[link]]` tables do not match the robot's joints or the parameters.
    #[error("{file}: {found} [[link]] tables, {parameters} parameters for {dof} joints")]
    Links {
        /// The robot file.
        file: String,
        /// `[[link]]` tables found.
        found: usize,
        /// Parameters given.
        parameters: usize,
        /// The robot's joints.
        dof: usize,
    },
    /// A key the edit needs is missing or has the wrong type.
    #[error("{file}: {element}: `{key}` is missing or not {expected}")]
    Key {
        /// The robot file.
        file: String,
        /// `robot` or `link N`.
        element: String,
        /// The key.
        key: &'static str,
        /// What it should be.
        expected: &'static str,
    },
    /// A parameter is not finite.
    #[error("parameter {} is not finite ({value:?})", .index + 1)]
    NotFinite {
        /// Its index into π.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// The whole step from identified base parameters to the robot file: a physically consistent π
/// by [`physical_parameters`](crate::physical::physical_parameters), then
/// [`identified_robot_file`] (the links it adjusted are named in the header). `source`, `data`:
/// the names the header gives for the robot file and the data files; `drives`: the drive
/// terms identified with the base parameters (written too, see [`identified_robot_file`]).
pub fn identify_robot_file(
    source_text: &str,
    robot: &dyn BaseRegressor,
    pi_b: &[f64],
    drives: &[JointFriction],
    source: &str,
    data: &[&str],
) -> Result<(IdentifiedFile, crate::physical::PhysicalFit), IdentifiedFileError> {
    let fit = crate::physical::physical_parameters(robot, pi_b)?;
    let adjusted: Vec<usize> = (0..fit.links.len())
        .filter(|&i| fit.links[i].adjusted)
        .collect();
    let provenance = Provenance {
        source,
        data,
        adjusted: &adjusted,
    };
    let file = identified_robot_file(source_text, robot, &fit.pi, pi_b, drives, &provenance)?;
    Ok((file, fit))
}

/// Why [`identify_robot_file`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifiedFileError {
    /// The base parameters were refused.
    #[error(transparent)]
    Physical(#[from] crate::physical::PhysicalError),
    /// The robot file could not be written.
    #[error(transparent)]
    RobotFile(#[from] RobotFileError),
}

/// Renders the robot file `source_text` with the links' inertial figures from `pi` (10 n,
/// consistent, from [`physical_parameters`](crate::physical::physical_parameters)), the name
/// `<name>_identified`, and a header stating the provenance and the residual against `pi_b`.
/// Each identified drive term of `drives` (viscous, Coulomb, armature: those the data
/// determine) replaces the link's key of that name, so that the file reproduces the torques
/// the identification fitted; a negative value (noise on a term near zero) is written as 0,
/// the least a robot file accepts, and the header names the terms written.
pub fn identified_robot_file(
    source_text: &str,
    robot: &dyn BaseRegressor,
    pi: &[f64],
    pi_b: &[f64],
    drives: &[JointFriction],
    provenance: &Provenance<'_>,
) -> Result<IdentifiedFile, RobotFileError> {
    let file = provenance.source.to_string();
    let mut doc: DocumentMut =
        source_text
            .parse()
            .map_err(|e: toml_edit::TomlError| RobotFileError::Syntax {
                file: file.clone(),
                message: e.to_string(),
            })?;
    if doc.contains_key("urdf") {
        return Err(RobotFileError::Urdf { file });
    }
    if let Some(index) = pi.iter().position(|v| !v.is_finite()) {
        return Err(RobotFileError::NotFinite {
            index,
            value: pi[index],
        });
    }
    let frames = link_frames(&doc, &file, robot.dof(), pi.len())?;
    let bodies = bodies(pi);
    let in_file: Vec<Inertial> = bodies
        .iter()
        .zip(&frames)
        .map(|(b, post)| to_file_frame(b, post))
        .collect();
    let name = rename(&mut doc, &file)?;
    set_links(&mut doc, &file, &in_file)?;
    let drive_terms = set_drives(&mut doc, drives);
    // What the model will read back: the file's figures re-expressed as the reader does.
    let written: Vec<f64> = in_file
        .iter()
        .zip(&frames)
        .flat_map(|(b, post)| b.transformed(post).standard_parameters())
        .collect();
    let residual = residual(robot, &written, pi_b);
    let text = format!(
        "{}{}",
        header(provenance, residual, &name, &drive_terms),
        doc
    );
    Ok(IdentifiedFile {
        text,
        name,
        residual,
    })
}

/// The bodies of π, vanishing masses made massless (see [`MASSLESS_FRACTION`]).
fn bodies(pi: &[f64]) -> Vec<Inertial> {
    let heaviest = pi.chunks(10).map(|p| p[0]).fold(0.0, f64::max);
    pi.chunks(10)
        .map(|p| {
            let mut p: [f64; 10] = p.try_into().unwrap_or([0.0; 10]);
            if p[0] <= MASSLESS_FRACTION * heaviest {
                p[..4].fill(0.0);
            }
            Inertial::from_standard_parameters(&p)
        })
        .collect()
}

fn residual(robot: &dyn BaseRegressor, pi: &[f64], pi_b: &[f64]) -> f64 {
    let k = robot.base_map();
    let p = pi.len();
    let (mut d, mut t) = (0.0, 0.0);
    for (r, target) in pi_b.iter().enumerate() {
        let row = &k[r * p..(r + 1) * p];
        let v: f64 = row.iter().zip(pi).map(|(a, b)| a * b).sum();
        d += (v - target).powi(2);
        t += target * target;
    }
    if t > 0.0 { (d / t).sqrt() } else { d.sqrt() }
}

fn header(p: &Provenance<'_>, residual: f64, name: &str, drive_terms: &[String]) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "# {name}: identified by `symdyn identify` from {}.",
        p.data.join(", ")
    );
    let _ = writeln!(
        h,
        "# The mass, com and inertia of every [[link]] are a physically consistent fit of the"
    );
    let _ = writeln!(
        h,
        "# identified base parameters; everything else is {}'s.",
        p.source
    );
    let _ = writeln!(
        h,
        "# Residual of these figures, |K pi - pi_b| / |pi_b|: {residual:.3e}."
    );
    let adjusted = if p.adjusted.is_empty() {
        "none".to_string()
    } else {
        let links: Vec<String> = p.adjusted.iter().map(|i| (i + 1).to_string()).collect();
        links.join(", ")
    };
    let _ = writeln!(h, "# Links adjusted for physical consistency: {adjusted}.");
    if !drive_terms.is_empty() {
        let _ = writeln!(
            h,
            "# Identified drive terms written (a negative one as 0): {}.",
            drive_terms.join(", ")
        );
    }
    h.push_str("#\n");
    h
}

/// Renames the robot to `<name>_identified`; returns the new name.
fn rename(doc: &mut DocumentMut, file: &str) -> Result<String, RobotFileError> {
    let key_error = || RobotFileError::Key {
        file: file.to_string(),
        element: "robot".into(),
        key: "name",
        expected: "a string",
    };
    let value = doc
        .get_mut("name")
        .and_then(Item::as_value_mut)
        .ok_or_else(key_error)?;
    let name = format!("{}_identified", value.as_str().ok_or_else(key_error)?);
    replace_value(value, Value::from(name.as_str()));
    if let Some(d) = doc.get_mut("description").and_then(Item::as_value_mut)
        && let Some(text) = d.as_str()
    {
        let new = format!("{text}, identified");
        replace_value(d, Value::from(new));
    }
    Ok(name)
}

/// A body in the model's frame as the robot file states it: in DH frame i (`post` maps DH frame
/// i into the model's body frame). A massless body's centre of mass is written at the origin.
fn to_file_frame(body: &Inertial, post: &Frame) -> Inertial {
    let mut b = body.transformed(&post.inverse());
    b.inertia = 0.5 * (b.inertia + b.inertia.transpose());
    if b.mass == 0.0 {
        b.com = nalgebra::Vector3::zeros();
    }
    b
}

/// Per link, the transform from DH frame i to the model's body frame (see the module
/// documentation); checks that the links match the robot and the parameters.
fn link_frames(
    doc: &DocumentMut,
    file: &str,
    dof: usize,
    parameters: usize,
) -> Result<Vec<Frame>, RobotFileError> {
    let links = doc.get("link").and_then(Item::as_array_of_tables);
    let found = links.map_or(0, |l| l.len());
    let links = match links {
        Some(l) if found == dof && parameters == 10 * dof => l,
        _ => {
            return Err(RobotFileError::Links {
                file: file.to_string(),
                found,
                parameters,
                dof,
            });
        }
    };
    let standard = match doc.get("convention").and_then(Item::as_str) {
        Some("standard") => true,
        Some("modified") => false,
        _ => {
            return Err(RobotFileError::Key {
                file: file.to_string(),
                element: "robot".into(),
                key: "convention",
                expected: "\"standard\" or \"modified\"",
            });
        }
    };
    links
        .iter()
        .enumerate()
        .map(|(i, t)| {
            if !standard {
                return Ok(Frame::identity());
            }
            let key = |key, expected| RobotFileError::Key {
                file: file.to_string(),
                element: format!("link {}", i + 1),
                key,
                expected,
            };
            let number = |k: &'static str| {
                let item = t.get(k);
                item.and_then(Item::as_float)
                    .or_else(|| item.and_then(Item::as_integer).map(|v| v as f64))
                    .ok_or_else(|| key(k, "a number"))
            };
            let (a, d, alpha) = (number("a")?, number("d")?, number("alpha")?);
            let tail = Frame::translation(a, 0.0, 0.0).then(&Frame::rot_x(alpha));
            match t.get("type").and_then(Item::as_str) {
                Some("revolute") => Ok(Frame::translation(0.0, 0.0, d).then(&tail).snapped()),
                Some("prismatic") => Ok(tail.snapped()),
                _ => Err(key("type", "\"revolute\" or \"prismatic\"")),
            }
        })
        .collect()
}

fn set_links(doc: &mut DocumentMut, file: &str, bodies: &[Inertial]) -> Result<(), RobotFileError> {
    let Some(links) = doc.get_mut("link").and_then(Item::as_array_of_tables_mut) else {
        return Ok(());
    };
    for (i, (table, body)) in links.iter_mut().zip(bodies).enumerate() {
        let key = |key, expected| RobotFileError::Key {
            file: file.to_string(),
            element: format!("link {}", i + 1),
            key,
            expected,
        };
        let mass = table
            .get_mut("mass")
            .and_then(Item::as_value_mut)
            .ok_or_else(|| key("mass", "a number"))?;
        replace_value(mass, Value::from(body.mass));
        let com = table
            .get_mut("com")
            .and_then(Item::as_array_mut)
            .filter(|a| a.len() == 3)
            .ok_or_else(|| key("com", "an array of 3 numbers"))?;
        for (r, v) in body.com.iter().enumerate() {
            com.replace(r, *v);
        }
        let inertia = table
            .get_mut("inertia")
            .and_then(Item::as_array_mut)
            .ok_or_else(|| key("inertia", "3 rows of 3 numbers"))?;
        set_rows(inertia, body).ok_or_else(|| key("inertia", "3 rows of 3 numbers"))?;
    }
    Ok(())
}

/// Writes the identified drive terms of `drives` into their links' `viscous`, `coulomb` and
/// `armature` keys (added where missing); returns their names (`fv1`, `fc2`, `ia3`, …).
fn set_drives(doc: &mut DocumentMut, drives: &[JointFriction]) -> Vec<String> {
    let mut written = Vec::new();
    let Some(links) = doc.get_mut("link").and_then(Item::as_array_of_tables_mut) else {
        return written;
    };
    for d in drives {
        let Some(table) = d.joint.checked_sub(1).and_then(|i| links.get_mut(i)) else {
            continue;
        };
        for (key, label, c) in [
            ("viscous", "fv", &d.viscous),
            ("coulomb", "fc", &d.coulomb),
            ("armature", "ia", &d.armature),
        ] {
            let Some(c) = c.as_ref().filter(|c| c.identified && c.value.is_finite()) else {
                continue;
            };
            let value = Value::from(c.value.max(0.0));
            match table.get_mut(key).and_then(Item::as_value_mut) {
                Some(slot) => replace_value(slot, value),
                None => {
                    table.insert(key, Item::Value(value));
                }
            }
            written.push(format!("{label}{}", d.joint));
        }
    }
    written
}

/// Writes the inertia about the centre of mass into the existing rows, keeping their layout.
fn set_rows(rows: &mut Array, body: &Inertial) -> Option<()> {
    if rows.len() != 3 {
        return None;
    }
    for r in 0..3 {
        let row = rows.get_mut(r)?.as_array_mut().filter(|a| a.len() == 3)?;
        for c in 0..3 {
            row.replace(c, body.inertia[(r, c)]);
        }
    }
    Some(())
}

/// Replaces a value, keeping the whitespace and comments around it.
fn replace_value(slot: &mut Value, mut new: Value) {
    *new.decor_mut() = slot.decor().clone();
    *slot = new;
}
