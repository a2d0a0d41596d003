//! What the control commands print on standard output.

use std::fmt::Write as _;

use symdyn_experiments::{Reproduction, SweepStudy};

fn opt(x: Option<f64>, p: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.p$}"))
}

/// The table of the paper's cases and the margin line, as printed.
pub fn reproduction(rep: &Reproduction) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<14} {:>6} {:>10} {:>9} {:>8} {:>10} {:>10} {:>9}",
        "case", "D (s)", "predictor", "unstable", "div. at", "err≥4s", "rms err", "settle"
    );
    for c in &rep.cases {
        let s = &c.summary;
        let _ = writeln!(
            o,
            "{:<14} {:>6.2} {:>10} {:>9} {:>8} {:>10} {:>10.2e} {:>9}",
            c.case.name,
            s.delay,
            s.scheme.as_deref().unwrap_or("none"),
            s.unstable,
            opt(s.diverged_at, 2),
            s.max_err_window.map_or("-".into(), |v| format!("{v:.2e}")),
            s.rms_err,
            opt(s.settle_time, 2),
        );
    }
    let m = &rep.margin;
    let _ = writeln!(
        o,
        "delay margin at α = β = {}: {:.4} s (linearized; {:.4} s after the ZOH's Ts/2); simulated: stable up to {} s, unstable from {} s",
        m.gain,
        m.delay_margin,
        m.delay_margin_minus_half_ts,
        opt(m.simulated_last_stable, 2),
        opt(m.simulated_onset, 2),
    );
    let _ = writeln!(
        o,
        "with the arm's gravity stiffness (eigenvalues of M⁻¹∂G/∂q over the task: {:.1} … {:.1} 1/s²): margin {:.4} s",
        m.gravity_stiffness[0], m.gravity_stiffness[1], m.delay_margin_with_gravity,
    );
    o
}

/// The margin against the simulated onsets, and one line per robustness run, as printed.
pub fn sweep(study: &SweepStudy) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "α = β = {}: linearized delay margin without predictor {:.4} s; simulated onset without predictor {}, with predictor {}, with the linearized (Smith-style) predictor {}",
        study.gain,
        study.delay_margin_without_predictor,
        study
            .simulated_onset_without_predictor
            .map_or("none".into(), |d| format!("{d} s")),
        study
            .simulated_onset_with_predictor
            .map_or("none up to the sweep's end".into(), |d| format!("{d} s")),
        study
            .simulated_onset_linear
            .map_or("none up to the sweep's end".into(), |d| format!("{d} s")),
    );
    for r in &study.robustness {
        let s = &r.summary;
        let verdict = match (s.unstable, s.max_err_window) {
            (false, Some(e)) => format!(
                "stable, max err over {}–{} s {e:.2e} rad",
                s.window[0], s.window[1]
            ),
            (false, None) => "stable".to_string(),
            (true, _) => "unstable".to_string(),
        };
        let _ = writeln!(
            o,
            "robustness {:>18} {:<10}: {verdict}",
            r.initial_input, r.label
        );
    }
    o
}
