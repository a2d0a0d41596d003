//! The prediction scheme of a run: the choice on the command line and the controller's
//! [`Scheme`] with its settings.

use symdyn_controller::Scheme;
use symdyn_controller::incremental::IncrementalSettings;

use super::SimulateSettings;
use crate::Error;

/// The prediction scheme of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SchemeChoice {
    /// Anchored re-simulation from the measured state (default).
    #[default]
    Resim,
    /// The paper's Eq. (9) taken literally (unstable for large D; for comparison).
    Eq9,
    /// Smith-predictor-style: the model linearized at the measured state (a baseline).
    Linear,
    /// The re-simulation kept up to date by its sensitivity to the measurement's mismatch,
    /// with an error monitor ([`symdyn_controller::incremental`]; an extension beyond the
    /// paper).
    Incremental,
}

impl SchemeChoice {
    /// The choice of a name: `resim`, `incremental`, `eq9` or `linear`.
    pub fn from_name(name: &str) -> Option<SchemeChoice> {
        match name {
            "resim" => Some(SchemeChoice::Resim),
            "incremental" => Some(SchemeChoice::Incremental),
            "eq9" => Some(SchemeChoice::Eq9),
            "linear" => Some(SchemeChoice::Linear),
            _ => None,
        }
    }
}

/// The predictor of `s` (`None` with `--no-predictor`); the incremental predictor's flags are
/// refused with any other scheme.
pub(super) fn predictor(s: &SimulateSettings) -> Result<Option<Scheme>, Error> {
    let predictor = match (s.no_predictor, s.scheme) {
        (true, _) => None,
        (false, SchemeChoice::Resim) => Some(Scheme::Resimulation {
            substeps: 1,
            midpoint: !s.no_midpoint,
        }),
        (false, SchemeChoice::Eq9) => Some(Scheme::Eq9),
        (false, SchemeChoice::Linear) => Some(Scheme::Linear),
        (false, SchemeChoice::Incremental) => Some(Scheme::Incremental {
            midpoint: !s.no_midpoint,
            settings: incremental_settings(s)?,
        }),
    };
    let incremental_flags =
        s.incremental_tolerance.is_some() || s.incremental_refresh.is_some() || s.incremental_audit;
    if incremental_flags && !matches!(predictor, Some(Scheme::Incremental { .. })) {
        return Err(Error::Usage(
            "--incremental-tolerance, --incremental-refresh and --incremental-audit need \
             --scheme incremental"
                .into(),
        ));
    }
    Ok(predictor)
}

/// The incremental predictor's settings from the flags (defaults for those not given).
fn incremental_settings(s: &SimulateSettings) -> Result<IncrementalSettings, Error> {
    let d = IncrementalSettings::default();
    let settings = IncrementalSettings {
        tolerance: s.incremental_tolerance.unwrap_or(d.tolerance),
        refresh_every: s.incremental_refresh.unwrap_or(d.refresh_every),
        audit: s.incremental_audit,
    };
    settings.validate().map_err(|_| {
        Error::Usage(format!(
            "--incremental-tolerance {} must be a number > 0 (rad) and --incremental-refresh {} \
             at least 1 (steps)",
            settings.tolerance, settings.refresh_every
        ))
    })?;
    Ok(settings)
}
