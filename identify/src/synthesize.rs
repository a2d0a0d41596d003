//! Synthetic measurements: the torques a "true" robot needs along a trajectory, plus seeded
//! Gaussian noise of known σ. A stand-in for measuring a real arm, so that the identification
//! workflow can be run, and checked, end to end (a noise-free data set must give back the true
//! π_b; a noisy one a validation RMS near σ).

use serde::Serialize;
use symdyn_runtime::AnyRobot;

use crate::excite::TrajectoryPoint;
use crate::rng::Rng;

/// The torques of the robot that is "measured".
pub trait TorqueModel {
    /// Degrees of freedom n.
    fn dof(&self) -> usize;
    /// The joint torques at one state into `tau` (all slices of length n).
    fn torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
}

/// A compiled-in robot as the measured one: rigid-body inverse dynamics (armature included)
/// plus its joint friction `viscous ⊙ q̇ + coulomb ⊙ sign(q̇)`.
pub struct RobotTorques<'a>(pub &'a dyn AnyRobot);

impl TorqueModel for RobotTorques<'_> {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let n = self.0.dof();
        let mut f = vec![0.0; n];
        // The lengths are the robot's (checked by `synthesize`), so neither call can fail; a
        // failure would leave NaN, which `synthesize` reports.
        if self.0.inverse_dynamics_into(q, qd, qdd, tau).is_err()
            || self.0.friction_into(qd, &mut f).is_err()
        {
            tau.fill(f64::NAN);
            return;
        }
        for (t, fi) in tau.iter_mut().zip(&f) {
            *t += fi;
        }
    }
}

/// A robot description as the measured robot, through the numeric reference (recursive
/// Newton–Euler, armature included, plus the joints' friction): for robot files that are not
/// compiled in.
pub struct ModelTorques<'a>(pub &'a symdyn_model::Model);

impl TorqueModel for ModelTorques<'_> {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        use symdyn_model::numeric;
        let mut ws = numeric::Workspace::new(self.0);
        let mut f = vec![0.0; self.0.dof()];
        if numeric::rnea(self.0, &mut ws, q, qd, qdd, tau).is_err()
            || numeric::friction(self.0, qd, &mut f).is_err()
        {
            tau.fill(f64::NAN);
            return;
        }
        for (t, fi) in tau.iter_mut().zip(&f) {
            *t += fi;
        }
    }
}

/// Any function `(q, q̇, q̈, τ)` of a given number of joints as the measured robot.
pub struct FnTorques<F>(pub usize, pub F);

impl<F: Fn(&[f64], &[f64], &[f64], &mut [f64])> TorqueModel for FnTorques<F> {
    fn dof(&self) -> usize {
        self.0
    }
    fn torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        (self.1)(q, qd, qdd, tau)
    }
}

/// One synthetic measurement: the state and the noisy torques.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measurement {
    /// Time (s).
    pub t: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Measured torques: the model's plus noise.
    pub tau: Vec<f64>,
}

/// Why no measurements were synthesized.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SynthesizeError {
    /// σ is negative, NaN or infinite.
    #[error("noise σ = {0}: must be a finite number ≥ 0")]
    Sigma(f64),
    /// A trajectory point has a state of the wrong length.
    #[error("sample {}: {field} has {found} values, the robot has {expected} joints", .row + 1)]
    Length {
        /// The sample (0-based).
        row: usize,
        /// `q`, `qd` or `qdd`.
        field: &'static str,
        /// Values given.
        found: usize,
        /// Joints.
        expected: usize,
    },
    /// A trajectory point has a non-finite time or state value.
    #[error("sample {}: {field} is not finite ({value:?})", .row + 1)]
    NotFinite {
        /// The sample (0-based).
        row: usize,
        /// The field, e.g. `qd[2]`.
        field: String,
        /// Its value.
        value: f64,
    },
    /// The model gave a non-finite torque.
    #[error("sample {}: the torque of joint {} is not finite ({value:?})", .row + 1, .joint + 1)]
    Torque {
        /// The sample (0-based).
        row: usize,
        /// The joint (0-based).
        joint: usize,
        /// Its value.
        value: f64,
    },
    /// The torque plus its noise overflowed: σ is so large that a draw of the noise is not a
    /// finite number (`--noise 1e308`).
    #[error(
        "sample {}: the torque of joint {} plus noise of σ = {sigma:e} is not finite ({value:?}); \
         use a smaller σ",
        .row + 1, .joint + 1
    )]
    NoiseOverflow {
        /// The sample (0-based).
        row: usize,
        /// The joint (0-based).
        joint: usize,
        /// The noise's standard deviation.
        sigma: f64,
        /// The noisy torque.
        value: f64,
    },
}

/// The torques of `model` along `trajectory` with independent Gaussian noise of standard
/// deviation `sigma` (N·m or N) on every joint and sample, seeded by `seed`. σ = 0 gives the
/// model's torques exactly.
pub fn synthesize(
    model: &dyn TorqueModel,
    trajectory: &[TrajectoryPoint],
    sigma: f64,
    seed: u64,
) -> Result<Vec<Measurement>, SynthesizeError> {
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(SynthesizeError::Sigma(sigma));
    }
    let n = model.dof();
    let mut rng = Rng::new(seed);
    trajectory
        .iter()
        .enumerate()
        .map(|(row, p)| {
            check_point(row, p, n)?;
            let mut tau = vec![0.0; n];
            model.torque_into(&p.q, &p.qd, &p.qdd, &mut tau);
            for (joint, t) in tau.iter_mut().enumerate() {
                if !t.is_finite() {
                    return Err(SynthesizeError::Torque {
                        row,
                        joint,
                        value: *t,
                    });
                }
                *t += sigma * rng.normal();
                if !t.is_finite() {
                    return Err(SynthesizeError::NoiseOverflow {
                        row,
                        joint,
                        sigma,
                        value: *t,
                    });
                }
            }
            Ok(Measurement {
                t: p.t,
                q: p.q.clone(),
                qd: p.qd.clone(),
                qdd: p.qdd.clone(),
                tau,
            })
        })
        .collect()
}

fn check_point(row: usize, p: &TrajectoryPoint, n: usize) -> Result<(), SynthesizeError> {
    if !p.t.is_finite() {
        return Err(SynthesizeError::NotFinite {
            row,
            field: "t".into(),
            value: p.t,
        });
    }
    for (field, v) in [("q", &p.q), ("qd", &p.qd), ("qdd", &p.qdd)] {
        if v.len() != n {
            return Err(SynthesizeError::Length {
                row,
                field,
                found: v.len(),
                expected: n,
            });
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(SynthesizeError::NotFinite {
                row,
                field: format!("{field}{}", i + 1),
                value: v[i],
            });
        }
    }
    Ok(())
}
