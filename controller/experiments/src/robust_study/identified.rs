//! The `identified` columns' model: the plant identified from its own torques along an
//! excitation designed on the nominal regressor (the `excite → measure → identify` workflow).

use serde::Serialize;
use symdyn_controller::ControlError;
use symdyn_identify::{Compiled, DriveTerms, Friction, Options, Sample, identify};
use symdyn_identify::{ExciteOptions, TrajectoryPoint, design_excitation};
use symdyn_identify::{ModelTorques, synthesize};
use symdyn_model::Model;
use symdyn_runtime::AnyRobot;

/// The result of identifying one plant.
#[derive(Debug, Clone, Serialize)]
pub struct IdentifiedModel {
    /// The identified viscous coefficients.
    pub viscous: [f64; 7],
    /// The identified Coulomb torques.
    pub coulomb: [f64; 7],
    /// RMS torque residual on the data (N·m).
    pub rms: f64,
    /// `|K π − π_b| / |π_b|` of the physically consistent robot file.
    pub file_residual: f64,
    /// The identified robot file's model (no drive terms: the friction is in the two arrays).
    #[serde(skip)]
    pub model: Option<Model>,
}

/// The excitation trajectory: designed once on the nominal base regressor.
pub fn excitation(
    compiled: &'static dyn AnyRobot,
    seconds: f64,
) -> Result<Vec<TrajectoryPoint>, ControlError> {
    let opts = ExciteOptions::new(seconds);
    design_excitation(&Compiled(compiled), &opts)
        .map(|e| e.trajectory)
        .map_err(|e| ControlError::InvalidConfig(format!("excitation: {e}")))
}

/// Identifies `plant` (its torques along `trajectory` plus noise σ, seeded): base parameters,
/// viscous and Coulomb friction, then the physically consistent robot file.
pub fn identify_plant(
    compiled: &'static dyn AnyRobot,
    plant: &Model,
    trajectory: &[TrajectoryPoint],
    sigma: f64,
    seed: u64,
) -> Result<IdentifiedModel, ControlError> {
    let bad = |what: &str, e: String| ControlError::InvalidConfig(format!("{what}: {e}"));
    let meas = synthesize(&ModelTorques(plant), trajectory, sigma, seed)
        .map_err(|e| bad("measure", e.to_string()))?;
    let samples: Vec<Sample> = meas
        .into_iter()
        .map(|m| Sample {
            q: m.q,
            qd: m.qd,
            qdd: m.qdd,
            tau: m.tau,
        })
        .collect();
    let regressor = Compiled(compiled);
    let options = Options {
        friction: Friction {
            viscous: true,
            coulomb: true,
            armature: false,
        },
        known_drive: vec![DriveTerms::default(); 7],
        ..Options::default()
    };
    let id = identify(&regressor, &samples, &[], &options, &mut |_| {})
        .map_err(|e| bad("identify", e.to_string()))?;
    let pi_b: Vec<f64> = id.base_parameters.iter().map(|p| p.value).collect();
    let source = compiled
        .source_files()
        .first()
        .ok_or_else(|| bad("identify", "no robot file text".into()))?;
    let (file, _) = symdyn_identify::identify_robot_file(
        source.text,
        &regressor,
        &pi_b,
        &id.friction,
        compiled.source(),
        &["synthesized"],
    )
    .map_err(|e| bad("robot file", e.to_string()))?;
    let model = symdyn_model::parse_robot_str("identified", std::path::Path::new("."), &file.text)
        .map_err(|e| bad("identified robot file", e.to_string()))?
        .without_drives();
    let coef = |j: usize, f: fn(&symdyn_identify::JointFriction) -> Option<f64>| {
        id.friction.get(j).and_then(f).unwrap_or(0.0).max(0.0)
    };
    Ok(IdentifiedModel {
        viscous: std::array::from_fn(|j| coef(j, |f| f.viscous.as_ref().map(|c| c.value))),
        coulomb: std::array::from_fn(|j| coef(j, |f| f.coulomb.as_ref().map(|c| c.value))),
        rms: id.rms_train,
        file_residual: file.residual,
        model: Some(model),
    })
}
