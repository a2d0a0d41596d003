//! The keys of a robot file that takes its chain from a URDF.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::Entries;
use crate::robot_file::{Site, exactly};
use crate::{Drive, Model, ModelError, ModelOptions};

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
    /// Gravity in the base link's frame (3 values); default (0, 0, −9.81).
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
    /// Positions at which joints outside the chain (gripper fingers, ...) are locked; default 0.
    #[serde(default)]
    pub locked: BTreeMap<String, f64>,
    /// Turn warnings into errors.
    #[serde(default)]
    pub strict: bool,
    /// ε of the smooth Coulomb friction (rad/s or m/s); default
    /// [`crate::DEFAULT_FRICTION_SMOOTHING`].
    #[serde(default)]
    pub friction_smoothing: Option<f64>,
    /// Warning kinds that are known and documented for this robot ([`crate::WarningCode`]
    /// names, e.g. `"triangle_inequality"`): not reported, not refused by `strict`.
    #[serde(default)]
    pub acknowledge_warnings: Vec<String>,
    /// Drive terms per chain joint, overriding (key by key) or adding to the URDF's
    /// `<dynamics damping friction>`.
    #[serde(default)]
    pub drives: BTreeMap<String, DriveEntry>,
}

/// One `drives` entry: each key optional, a given key replaces the URDF's value.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveEntry {
    /// Reflected rotor inertia (kg·m² or kg).
    pub armature: Option<f64>,
    /// Viscous friction (N·m·s/rad or N·s/m); replaces `<dynamics damping>`.
    pub viscous: Option<f64>,
    /// Coulomb friction (N·m or N); replaces `<dynamics friction>`.
    pub coulomb: Option<f64>,
}

impl DriveEntry {
    /// `base` with the keys this entry gives replaced.
    pub fn apply(&self, base: Drive) -> Drive {
        Drive {
            armature: self.armature.unwrap_or(base.armature),
            viscous: self.viscous.unwrap_or(base.viscous),
            coulomb: self.coulomb.unwrap_or(base.coulomb),
        }
    }
}

impl UrdfSpec {
    /// Extracts the chain from the URDF this spec points at (see [`super::load_chain`]).
    pub fn load(
        &self,
        context: &str,
        dir: &Path,
        files: &dyn crate::Files,
    ) -> Result<Model, ModelError> {
        super::load_chain(context, dir, self, files)
    }

    /// The model options these keys select; `context` names the robot file in errors.
    pub(super) fn options(&self, context: &str) -> Result<ModelOptions, ModelError> {
        Ok(ModelOptions {
            strict: self.strict,
            friction_smoothing: self
                .friction_smoothing
                .unwrap_or(crate::DEFAULT_FRICTION_SMOOTHING),
            acknowledge: crate::WarningCodes::parse(context, &self.acknowledge_warnings)?,
        })
    }

    /// Gravity in the base link's frame; `context` names the robot file in errors.
    pub(super) fn gravity(&self, context: &str) -> Result<[f64; 3], ModelError> {
        let Some(g) = &self.gravity else {
            return Ok([0.0, 0.0, -9.81]);
        };
        let site = Site {
            file: context,
            element: "robot",
            field: "gravity",
            line: None,
        };
        exactly::<3, f64>(&site, Entries::Values, g)
    }
}
