//! The CSV files of the control commands, written through the `csv` crate.

use std::path::Path;

use symdyn_controller::{Sample, Summary};
use symdyn_experiments::{RobustnessPoint, SchemeComparison, SweepPoint};

use super::ControlCmdError;
use super::output::io;

fn csv_err(path: &Path, e: csv::Error) -> ControlCmdError {
    match e.into_kind() {
        csv::ErrorKind::Io(source) => io(path, source),
        other => ControlCmdError::Output(format!("{}: {other:?}", path.display())),
    }
}

/// Writes `header` and `rows` to `path`.
fn write_csv<I, R>(path: &Path, header: &[String], rows: I) -> Result<(), ControlCmdError>
where
    I: IntoIterator<Item = R>,
    R: IntoIterator<Item = String>,
{
    let mut w = csv::Writer::from_path(path).map_err(|e| csv_err(path, e))?;
    w.write_record(header).map_err(|e| csv_err(path, e))?;
    for row in rows {
        w.write_record(row).map_err(|e| csv_err(path, e))?;
    }
    w.flush().map_err(|e| io(path, e))
}

fn header(cols: &[&str]) -> Vec<String> {
    cols.iter().map(|c| c.to_string()).collect()
}

/// An optional number, empty when absent.
fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// An optional number in exponent notation, empty when absent.
fn opt_e(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:e}"))
}

/// The final error, infinite when the run stopped early.
pub fn final_err(s: &Summary) -> f64 {
    s.final_err.unwrap_or(f64::INFINITY)
}

/// A run: time, then per joint q, q̇, q_des, e₁, τ (acting), τ (commanded), predicted q, and the
/// effort the robot reported.
pub fn samples<const N: usize>(
    path: &Path,
    names: &[&str; N],
    samples: &[Sample<N>],
) -> Result<(), ControlCmdError> {
    let cols = [
        "q", "qd", "q_des", "e1", "tau", "tau_cmd", "q_pred", "effort",
    ];
    let mut head = vec!["t".to_string()];
    head.extend(
        cols.iter()
            .flat_map(|c| names.iter().map(move |n| format!("{c}_{n}"))),
    );
    let rows = samples.iter().map(|x| {
        let values = [
            x.q, x.qd, x.q_des, x.e1, x.tau, x.tau_cmd, x.q_pred, x.effort,
        ];
        std::iter::once(format!("{:.4}", x.t))
            .chain(values.into_iter().flatten().map(|v| format!("{v:.9e}")))
            .collect::<Vec<_>>()
    });
    write_csv(path, &head, rows)
}

/// sweep.csv: the final error with and without the predictor per delay.
pub fn sweep(path: &Path, points: &[SweepPoint]) -> Result<(), ControlCmdError> {
    let head = header(&[
        "delay",
        "without_final_err",
        "without_unstable",
        "without_diverged_at",
        "with_final_err",
        "with_unstable",
        "with_diverged_at",
        "linear_final_err",
        "linear_unstable",
        "linear_diverged_at",
    ]);
    let rows = points.iter().map(|p| {
        vec![
            p.delay.to_string(),
            format!("{:e}", final_err(&p.without)),
            p.without.unstable.to_string(),
            opt(p.without.diverged_at),
            format!("{:e}", final_err(&p.with)),
            p.with.unstable.to_string(),
            opt(p.with.diverged_at),
            format!("{:e}", final_err(&p.linear)),
            p.linear.unstable.to_string(),
            opt(p.linear.diverged_at),
        ]
    });
    write_csv(path, &head, rows)
}

/// robustness.csv: one row per robustness run.
pub fn robustness(path: &Path, points: &[RobustnessPoint]) -> Result<(), ControlCmdError> {
    let head = header(&[
        "initial_input",
        "label",
        "mass_scale",
        "plant_delay",
        "unstable",
        "diverged_at",
        "window_start",
        "window_end",
        "max_err_window",
        "rms_err",
        "settle_time",
    ]);
    let rows = points.iter().map(|r| {
        let s = &r.summary;
        vec![
            r.initial_input.clone(),
            r.label.clone(),
            r.mass_scale.to_string(),
            r.plant_delay.to_string(),
            s.unstable.to_string(),
            opt(s.diverged_at),
            s.window[0].to_string(),
            s.window[1].to_string(),
            opt_e(s.max_err_window),
            format!("{:e}", s.rms_err),
            opt(s.settle_time),
        ]
    });
    write_csv(path, &head, rows)
}

/// schemes.csv: both prediction schemes per delay.
pub fn schemes(path: &Path, rows: &[SchemeComparison]) -> Result<(), ControlCmdError> {
    let head = header(&[
        "delay",
        "resim_final_err",
        "resim_unstable",
        "resim_prediction_rms",
        "eq9_final_err",
        "eq9_unstable",
        "eq9_diverged_at",
        "eq9_prediction_rms",
    ]);
    let rows = rows.iter().map(|c| {
        vec![
            c.delay.to_string(),
            format!("{:e}", final_err(&c.resim)),
            c.resim.unstable.to_string(),
            opt_e(c.resim_prediction_rms),
            format!("{:e}", final_err(&c.eq9)),
            c.eq9.unstable.to_string(),
            opt(c.eq9.diverged_at),
            opt_e(c.eq9_prediction_rms),
        ]
    });
    write_csv(path, &head, rows)
}
