//! The incremental predictor on the robustness cases (an extension beyond the paper): every case
//! run with each fixed-model method twice, once with the full re-simulation and once with
//! [`Scheme::Incremental`] auditing itself against the full re-simulation at every step
//! ([`IncrementalSettings::audit`]). What it reports per cell: the largest gap between the
//! predictions used and the full re-simulation's from the same measurement, how many full
//! re-simulations and Jacobians the monitor needed, and both runs' tracking errors.

use serde::Serialize;
use symdyn_controller::incremental::{IncrementalSettings, IncrementalStats};
use symdyn_controller::{ControlError, Scheme, Summary};
use symdyn_identify::TrajectoryPoint;
use symdyn_runtime::Robot;

use super::{Case, Method, Setup, run_case};

/// The methods whose controller model is fixed (the incremental predictor refuses the
/// disturbance estimates, which change the model every step).
pub const METHODS: [Method; 3] = [Method::Paper, Method::Identified, Method::Exact];

/// One case and method, both predictors.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The case's label.
    pub case: String,
    /// The method.
    pub method: Method,
    /// The run with the full re-simulation every step.
    pub resimulation: Summary,
    /// The run with the incremental predictor (audited).
    pub incremental: Summary,
    /// What the incremental predictor did, its audit included.
    pub stats: IncrementalStats,
}

/// Runs every case of `cases` with every method of `methods` (each one of [`METHODS`]) at
/// `delay` with both predictors; `trajectory` is the identification's excitation.
pub fn compare<R: Robot<7>>(
    setup: &Setup<'_, R>,
    cases: &[Case],
    methods: &[Method],
    delay: f64,
    trajectory: &[TrajectoryPoint],
    settings: IncrementalSettings,
) -> Result<Vec<Comparison>, ControlError> {
    let with = |scheme| Setup {
        nominal: setup.nominal,
        compiled: setup.compiled,
        model: setup.model,
        task: setup.task,
        sigma: setup.sigma,
        excitation_seconds: setup.excitation_seconds,
        scheme,
    };
    let full = with(Scheme::default());
    let audited = IncrementalSettings {
        audit: true,
        ..settings
    };
    let incremental = with(Scheme::Incremental {
        midpoint: true,
        settings: audited,
    });
    let mut out = Vec::new();
    for &case in cases {
        let a = run_case(&full, case, methods, delay, trajectory)?;
        let b = run_case(&incremental, case, methods, delay, trajectory)?;
        for (x, y) in a.cells.into_iter().zip(b.cells) {
            let stats = y.summary.incremental.unwrap_or_default();
            out.push(Comparison {
                case: a.label.clone(),
                method: x.method,
                resimulation: x.summary,
                incremental: y.summary,
                stats,
            });
        }
    }
    Ok(out)
}
