//! Least-squares identification of the base parameters (and friction) from measured torques.
//!
//! The unknowns are the robot's b base parameters π_b, then, when asked for, a viscous
//! coefficient per joint (column q̇ᵢ), a Coulomb coefficient per joint (column sign(q̇ᵢ),
//! sign(0) = 0) and an armature per joint (column q̈ᵢ). Each sample contributes n rows of the stacked system `A x = τ`.
//!
//! **Solve.** The stacked `[A | τ]` is never formed: a streaming (tall-skinny) QR folds blocks of
//! rows into its `(p+1) × (p+1)` triangular factor, in parallel over chunks of samples. The
//! columns are scaled to unit norm over the data, and the scaled triangular factor is solved
//! through its SVD: the condition number of the scaled regressor is its singular-value
//! ratio, and the normal equations (which square it) are never used.
//!
//! **Poor excitation.** Above [`Options::condition_warning`] (default 10³) a
//! [`Warning::PoorExcitation`] names the parameters with the largest components along the
//! least excited direction. Well-designed excitation trajectories reach scaled condition
//! numbers of 10–300; at 10³ a relative torque error ε can move the worst combination by up
//! to 10³ ε relative, which at a typical 1 % measurement error is no longer an estimate.
//!
//! **Rank deficiency** (samples all at rest, a joint that never moves): singular values below
//! [`Options::rank_tolerance`] × the largest are treated as zero. The solution is the one
//! closest to the robot file's values (in the scaled coordinates) among the least-squares
//! solutions: the undetermined directions stay at the nominal values (drive terms: 0), so an
//! unknown the data do not see at all keeps its nominal value and unknowns seen only in
//! combination (an armature and the link inertia about the same first axis) share the
//! correction that fits the combination. Every unknown with a component along an undetermined
//! direction is reported `identified: false` with no standard deviation, with a
//! [`Warning::RankDeficient`] naming them: never NaN, never an arbitrary split. The default tolerance 10⁻⁸ keeps
//! every direction that noise-free data determine to better than ~10⁻⁸ relative (the
//! rounding of the torques, ~10⁻¹⁶, amplified by the condition number) and drops the
//! directions that exist only through rounding.
//!
//! **Standard deviations** come from the residual covariance σ̂² (AᵀA)⁻¹ with
//! σ̂² = |r|² / (m − rank), m = samples × joints, evaluated from the SVD (not by inverting
//! AᵀA).

mod layout;
mod lstsq;
mod passes;
mod tsqr;

use std::sync::atomic::AtomicUsize;

use serde::{Deserialize, Serialize};

use crate::BaseRegressor;
use crate::data::{DataError, Sample, validate};
use crate::report::{Coefficient, Identification, JointFriction, Parameter, Residuals, Warning};
use layout::{Layout, Term};
use passes::{accumulate, parallel, residuals};

/// The drive terms to identify with the base parameters, per joint (the columns the issue
/// calls friction columns; the armature is the motor's reflected rotor inertia, outside Y π).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Friction {
    /// A viscous coefficient per joint (torque `f_v q̇`).
    pub viscous: bool,
    /// A Coulomb coefficient per joint (torque `f_c sign(q̇)`).
    pub coulomb: bool,
    /// An armature per joint (torque `I_a q̈`). Where a joint's armature column equals a
    /// base-parameter column (the first joint about a vertical axis: `ZZ1` multiplies q̈₁
    /// alone), the two are reported as not identified (only their sum is).
    pub armature: bool,
}

/// How to identify.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Friction columns.
    pub friction: Friction,
    /// Condition number of the scaled regressor above which the data count as poorly
    /// exciting (see the module documentation).
    pub condition_warning: f64,
    /// Singular values below this fraction of the largest are treated as zero (see the
    /// module documentation).
    pub rank_tolerance: f64,
    /// The robot file's drive terms, one per joint (empty: none). The base regressor covers
    /// the rigid bodies only, so the drive terms that are *not* identified are subtracted from
    /// the measured torques with these values (a robot file's armature is part of the torques
    /// its arm needs); the identified ones start from zero as before.
    pub known_drive: Vec<DriveTerms>,
}

/// A joint's drive terms: armature (times q̈), viscous (times q̇) and Coulomb (times sign q̇).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DriveTerms {
    /// Reflected rotor inertia.
    pub armature: f64,
    /// Viscous friction coefficient.
    pub viscous: f64,
    /// Coulomb friction.
    pub coulomb: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            friction: Friction::default(),
            condition_warning: 1e3,
            rank_tolerance: 1e-8,
            known_drive: Vec::new(),
        }
    }
}

/// Training or validation data, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DataSet {
    /// The training samples.
    Train,
    /// The validation samples.
    Validate,
}

impl std::fmt::Display for DataSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DataSet::Train => "training data",
            DataSet::Validate => "validation data",
        })
    }
}

/// Why identification failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// No training samples.
    #[error("no training samples")]
    NoTrainingSamples,
    /// A sample has the wrong length or a non-finite number.
    #[error("{set}: {source}")]
    Data {
        /// Which data set.
        set: DataSet,
        /// What is wrong.
        source: DataError,
    },
    /// The robot's regressor is not finite at a sample.
    #[error("{set}: sample {}: the base regressor is not finite there", .index + 1)]
    RegressorNotFinite {
        /// Which data set.
        set: DataSet,
        /// The sample (0-based).
        index: usize,
    },
    /// The robot's π or K do not have the lengths its DOF and base count imply.
    #[error("the robot's {what} has {found} numbers, expected {expected}")]
    RobotShape {
        /// `parameters` or `base map`.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// The robot file's nominal base parameter is not finite.
    #[error("the robot file's base parameter {} (K π) is not finite", .index + 1)]
    NominalNotFinite {
        /// The base parameter (0-based).
        index: usize,
    },
    /// The SVD of the scaled triangular factor did not converge.
    #[error("the singular value decomposition of the regressor did not converge")]
    SvdNotConverged,
    /// The data overflow double precision.
    #[error("the identified parameters are not finite (the data overflow double precision)")]
    NotFinite,
}

/// Regressor evaluations `identify` makes for these data: the progress callback counts up to
/// this (the training samples are evaluated twice: for the fit and for the residuals).
pub fn work(train: &[Sample], validate: &[Sample]) -> usize {
    2 * train.len() + validate.len()
}

/// Identifies the base parameters (and the friction asked for in `options`) of `robot` from
/// `train`, and reports the residuals on `train` and `validate` (which may be empty).
/// `progress` is called from the calling thread with the number of regressor evaluations done
/// so far, out of [`work`].
pub fn identify(
    robot: &dyn BaseRegressor,
    train: &[Sample],
    validate_set: &[Sample],
    options: &Options,
    progress: &mut dyn FnMut(usize),
) -> Result<Identification, IdentifyError> {
    let layout = Layout {
        n: robot.dof(),
        b: robot.base_count(),
        friction: options.friction,
        known: options.known_drive.clone(),
    };
    check_inputs(&layout, train, validate_set)?;
    let nominal = nominal(robot, &layout)?;
    let p = layout.unknowns();

    let done = AtomicUsize::new(0);
    let r = parallel(train, &done, progress, |offset, chunk, tick| {
        accumulate(robot, &layout, offset, chunk, tick)
    })?
    .into_iter()
    .reduce(|mut a, b| {
        a.merge(b);
        a
    })
    .map(tsqr::Tsqr::finish)
    .ok_or(IdentifyError::NoTrainingSamples)?;

    let m = train.len() * layout.n;
    let sol = lstsq::solve(&r, m, &nominal, options.rank_tolerance)?;
    if sol.x.iter().any(|x| !x.is_finite()) {
        return Err(IdentifyError::NotFinite);
    }
    let train_res = residuals(
        robot,
        &layout,
        train,
        &sol.x,
        DataSet::Train,
        &done,
        progress,
    )?;
    let validate_res = (!validate_set.is_empty())
        .then(|| {
            residuals(
                robot,
                &layout,
                validate_set,
                &sol.x,
                DataSet::Validate,
                &done,
                progress,
            )
        })
        .transpose()?;
    let names: Vec<String> = (0..p).map(|k| layout.name(robot, k)).collect();
    let warnings = warnings(&sol, &names, m, options);
    let fit = Fit {
        samples: (train.len(), validate_set.len()),
        train: train_res,
        validate: validate_res,
    };
    Ok(report(&layout, &sol, names, &nominal, fit, warnings))
}

fn check_inputs(layout: &Layout, train: &[Sample], v: &[Sample]) -> Result<(), IdentifyError> {
    if train.is_empty() {
        return Err(IdentifyError::NoTrainingSamples);
    }
    validate(train, layout.n).map_err(|source| IdentifyError::Data {
        set: DataSet::Train,
        source,
    })?;
    validate(v, layout.n).map_err(|source| IdentifyError::Data {
        set: DataSet::Validate,
        source,
    })
}

/// The robot file's values of the unknowns: `K π`, then 0 for the drive terms (the base
/// regressor carries none).
fn nominal(robot: &dyn BaseRegressor, layout: &Layout) -> Result<Vec<f64>, IdentifyError> {
    let (b, full) = (layout.b, 10 * layout.n);
    let pi = robot.parameters();
    let k = robot.base_map();
    if pi.len() != full {
        return Err(IdentifyError::RobotShape {
            what: "parameters",
            expected: full,
            found: pi.len(),
        });
    }
    if k.len() != b * full {
        return Err(IdentifyError::RobotShape {
            what: "base map",
            expected: b * full,
            found: k.len(),
        });
    }
    let mut x = vec![0.0; layout.unknowns()];
    for (i, xi) in x.iter_mut().take(b).enumerate() {
        *xi = k[i * full..(i + 1) * full]
            .iter()
            .zip(pi)
            .map(|(a, p)| a * p)
            .sum();
        if !xi.is_finite() {
            return Err(IdentifyError::NominalNotFinite { index: i });
        }
    }
    Ok(x)
}

/// Components along the least excited direction at least this large (in the scaled
/// coordinates, the direction a unit vector) name a parameter as worst determined.
const WORST_COMPONENT: f64 = 0.25;

fn warnings(sol: &lstsq::Solution, names: &[String], m: usize, options: &Options) -> Vec<Warning> {
    let p = names.len();
    let mut out = Vec::new();
    if sol.rank < p {
        out.push(Warning::RankDeficient {
            rank: sol.rank,
            unknowns: p,
            not_identified: (0..p)
                .filter(|&k| !sol.identified[k])
                .map(|k| names[k].clone())
                .collect(),
        });
    }
    if let Some(c) = sol
        .condition_determined
        .filter(|&c| c > options.condition_warning)
    {
        let mut by_size: Vec<usize> = (0..sol.least_excited.len()).collect();
        by_size.sort_by(|&a, &b| {
            sol.least_excited[b]
                .abs()
                .total_cmp(&sol.least_excited[a].abs())
        });
        let worst = by_size
            .iter()
            .enumerate()
            .take_while(|&(i, &k)| i == 0 || sol.least_excited[k].abs() >= WORST_COMPONENT)
            .take(5)
            .map(|(_, &k)| names[k].clone())
            .collect();
        out.push(Warning::PoorExcitation {
            condition_number: c,
            threshold: options.condition_warning,
            worst,
        });
    }
    if m <= sol.rank {
        out.push(Warning::NoResidualDegreesOfFreedom {
            equations: m,
            rank: sol.rank,
        });
    }
    out
}

/// The sample counts and residuals of both data sets.
struct Fit {
    samples: (usize, usize),
    train: Residuals,
    validate: Option<Residuals>,
}

fn report(
    layout: &Layout,
    sol: &lstsq::Solution,
    names: Vec<String>,
    nominal: &[f64],
    fit: Fit,
    warnings: Vec<Warning>,
) -> Identification {
    let Fit {
        samples: (samples_train, samples_validate),
        train,
        validate,
    } = fit;
    let coefficient = |c: Option<usize>| {
        c.map(|k| Coefficient {
            value: sol.x[k],
            std_dev: sol.std_dev[k],
            identified: sol.identified[k],
        })
    };
    let friction = if layout.unknowns() > layout.b {
        (0..layout.n)
            .map(|j| JointFriction {
                joint: j + 1,
                viscous: coefficient(layout.column(Term::Viscous, j)),
                coulomb: coefficient(layout.column(Term::Coulomb, j)),
                armature: coefficient(layout.column(Term::Armature, j)),
            })
            .collect()
    } else {
        Vec::new()
    };
    Identification {
        samples_train,
        samples_validate,
        n_base_parameters: layout.unknowns(),
        rank: sol.rank,
        condition_number: sol.condition,
        condition_number_determined: sol.condition_determined,
        sigma: sol.sigma,
        base_parameters: names
            .into_iter()
            .take(layout.b)
            .enumerate()
            .map(|(k, name)| Parameter {
                name,
                value: sol.x[k],
                std_dev: sol.std_dev[k],
                nominal: nominal[k],
                identified: sol.identified[k],
            })
            .collect(),
        friction,
        rms_train: train.rms,
        rms_validate: validate.as_ref().map(|v| v.rms),
        train,
        validate,
        warnings,
    }
}
