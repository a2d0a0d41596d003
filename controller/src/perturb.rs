//! A plant that is not the model, built on a [`Model`] (evaluate it through
//! [`NumericRobot`](crate::numeric::NumericRobot)): independent, physically valid errors in every
//! link's inertial parameters, and an unmodelled payload.

use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};
use symdyn_model::{Inertial, Model};

use crate::ControlError;
use crate::rng::Rng;

/// Scale of the centre-of-mass error of a link whose centre of mass is at its frame origin (m).
const COM_FLOOR: f64 = 0.01;

fn symmetric(rng: &mut Rng) -> f64 {
    2.0 * rng.uniform() - 1.0
}

fn check_frac(name: &str, v: f64, max: f64) -> Result<(), ControlError> {
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(())
    } else {
        Err(ControlError::InvalidConfig(format!(
            "{name} {v} must be between 0 and {max}"
        )))
    }
}

/// One link's inertial parameters with relative error up to `frac`: mass × (1 + δ), each
/// centre-of-mass coordinate moved by up to `frac` of the centre's distance from the frame origin
/// (at least `COM_FLOOR`), principal moments × (1 + δᵢ) and principal axes rotated by up to
/// `frac` rad; the moments are then clamped to the triangle inequality.
pub fn perturb_inertial(body: &Inertial, frac: f64, rng: &mut Rng) -> Inertial {
    let mass = body.mass * (1.0 + frac * symmetric(rng));
    let scale = body.com.norm().max(COM_FLOOR);
    let com = body.com + Vector3::from_fn(|_, _| frac * scale * symmetric(rng));
    let eig = SymmetricEigen::new(body.inertia);
    let mut moments = eig.eigenvalues.map(|l| l.max(0.0));
    for i in 0..3 {
        moments[i] *= 1.0 + frac * symmetric(rng);
    }
    for i in 0..3 {
        let others = moments[(i + 1) % 3] + moments[(i + 2) % 3];
        moments[i] = moments[i].min(others);
    }
    let axis = Vector3::from_fn(|_, _| symmetric(rng));
    let axis = Unit::try_new(axis, 1e-9).unwrap_or(Vector3::z_axis());
    let rot = Rotation3::from_axis_angle(&axis, frac * symmetric(rng)).into_inner();
    let axes = rot * eig.eigenvectors;
    let inertia = axes * Matrix3::from_diagonal(&moments) * axes.transpose();
    Inertial {
        mass,
        com,
        inertia: 0.5 * (inertia + inertia.transpose()),
    }
}

/// `model` with every link's inertial parameters perturbed independently by up to `frac`
/// (0 ≤ frac ≤ 0.5) with the PRNG seeded by `seed` ([`perturb_inertial`]); the result is
/// re-validated.
pub fn perturbed(model: &Model, frac: f64, seed: u64) -> Result<Model, ControlError> {
    check_frac("parameter error", frac, 0.5)?;
    let mut rng = Rng::new(seed);
    let mut joints = model.joints().to_vec();
    for j in &mut joints {
        j.body = perturb_inertial(&j.body, frac, &mut rng);
    }
    rebuild(model, joints)
}

/// `model` carrying a point mass of `kg` kilograms at the last link's frame origin
/// (0 ≤ kg ≤ 100).
pub fn with_payload(model: &Model, kg: f64) -> Result<Model, ControlError> {
    check_frac("payload (kg)", kg, 100.0)?;
    let mut joints = model.joints().to_vec();
    let last = joints.last_mut().expect("a model has joints");
    let point = Inertial {
        mass: kg,
        com: Vector3::zeros(),
        inertia: Matrix3::zeros(),
    };
    last.body = last.body.combined(&point);
    rebuild(model, joints)
}

fn rebuild(model: &Model, joints: Vec<symdyn_model::Joint>) -> Result<Model, ControlError> {
    // The joints of a chain with mimic joints are its independent ones only: rebuilt from
    // them, the plant would be another robot.
    if model.coupling().is_some() {
        return Err(ControlError::InvalidConfig(format!(
            "perturbed model: {} has mimic joints; perturbed plants of coupled chains are not \
             supported",
            model.name()
        )));
    }
    Model::new(
        model.name(),
        model.name(),
        model.gravity(),
        joints,
        model.provenance().clone(),
    )
    .map_err(|e| ControlError::InvalidConfig(format!("perturbed model: {e}")))
}
