//! `symdyn sweep`'s margin curves: `margins.csv`, `margin_pickup_bound.csv` and one figure per
//! perturbation (`margin_<family>.svg`), from [`symdyn_experiments::margin_curves`].

use symdyn_experiments::margin_curves::{MarginStudy, Perturbation, TARGET};

use super::ControlCmdError;
use super::output::StagedDir;
use super::plot::{Curve, PALETTE, log_figure};

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// margins.csv (one row per family, delay and law) and margin_pickup_bound.csv.
pub fn tables(dir: &StagedDir, study: &MarginStudy) -> Result<(), ControlCmdError> {
    let path = dir.path("margins.csv");
    let mut text = String::from("perturbation,unit,delay,integral_gain,tolerated,failed_at,runs\n");
    for p in &study.points {
        text += &format!(
            "{},{},{},{},{},{},{}\n",
            p.perturbation.name(),
            p.perturbation.unit(),
            p.delay,
            opt(p.integral_gain),
            opt(p.tolerated),
            opt(p.failed_at),
            p.runs
        );
    }
    std::fs::write(&path, text).map_err(|e| super::output::io(&path, e))?;
    let path = dir.path("margin_pickup_bound.csv");
    let mut text = String::from("delay,fall_per_kg,mass_bound\n");
    for b in &study.pickup_bound {
        text += &format!("{},{},{}\n", b.delay, b.fall_per_kg, opt(b.mass_bound));
    }
    std::fs::write(&path, text).map_err(|e| super::output::io(&path, e))
}

/// margin_<family>.svg: the largest tolerated magnitude against D, the paper's law and
/// integral action (a magnitude not tolerated even at the bracket's low end is drawn at half of
/// it), and for the pick-up the free-fall bound π / f₁(D).
pub fn figures(dir: &StagedDir, study: &MarginStudy) -> Result<(), ControlCmdError> {
    for p in Perturbation::ALL {
        let (lo, hi) = p.range();
        let curve = |label: &str, color, integral: bool| Curve {
            label: label.into(),
            color,
            points: study
                .points
                .iter()
                .filter(|x| x.perturbation == p && x.integral_gain.is_some() == integral)
                .map(|x| (x.delay, x.tolerated.unwrap_or(0.5 * lo)))
                .collect(),
        };
        let mut curves = vec![
            curve("paper torque mode", PALETTE[0], false),
            curve("+ integral action (k_I = margin / 3)", PALETTE[1], true),
        ];
        if p == Perturbation::Pickup {
            curves.push(Curve {
                label: "free-fall bound π / (½ max|M⁻¹ΔG| D² per kg), any causal controller".into(),
                color: PALETTE[3],
                points: study
                    .pickup_bound
                    .iter()
                    .filter_map(|b| b.mass_bound.map(|m| (b.delay, m.min(hi))))
                    .collect(),
            });
        }
        log_figure(
            &dir.path(&format!("margin_{}.svg", p.name())),
            &format!(
                "Largest tolerated {} ({}) vs D: stable, max |e₁| over the last second ≤ {TARGET} rad",
                p.name().replace('_', " "),
                p.unit()
            ),
            "D (s)",
            &format!(
                "largest tolerated {} ({})",
                p.name().replace('_', " "),
                p.unit()
            ),
            (0.5 * lo, hi),
            &curves,
        )?;
    }
    Ok(())
}
