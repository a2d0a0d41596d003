//! The figures of the control commands (specifications; drawing is in [`super::plot`]).

use symdyn_controller::Sample;
use symdyn_experiments::{CaseResult, Reproduction, SweepStudy};

use super::ControlCmdError;
use super::output::StagedDir;
use super::plot::{Curve, PALETTE, Series, joint_panels, log_figure};
use super::tables::final_err;

/// Six distinct colours for the robustness variants.
const ROBUST_COLORS: [plotters::style::RGBColor; 6] = [
    PALETTE[0],
    PALETTE[1],
    PALETTE[2],
    PALETTE[3],
    PALETTE[4],
    plotters::style::RGBColor(0, 0, 0),
];

/// Where unstable runs are drawn in the error-against-delay figures (rad).
const UNSTABLE_Y: f64 = 10.0;

fn times<const N: usize>(samples: &[Sample<N>]) -> Vec<f64> {
    samples.iter().map(|s| s.t).collect()
}

/// `{prefix}angles.svg`, `{prefix}torques.svg`, `{prefix}errors.svg`: angles against desired,
/// torques and tracking errors of one run.
pub fn run<const N: usize>(
    dir: &StagedDir,
    prefix: &str,
    title: &str,
    names: &[&str; N],
    samples: &[Sample<N>],
) -> Result<(), ControlCmdError> {
    let t = times(samples);
    let series = |label: &str, color, pick: fn(&Sample<N>) -> [f64; N]| Series {
        label: label.into(),
        color,
        t: &t,
        y: samples.iter().map(|s| pick(s).to_vec()).collect(),
    };
    joint_panels(
        &dir.path(&format!("{prefix}angles.svg")),
        &format!("Joint angles: {title}"),
        "q (rad)",
        names,
        &[
            series("q", PALETTE[0], |s| s.q),
            series("q_des", plotters::style::BLACK, |s| s.q_des),
        ],
    )?;
    joint_panels(
        &dir.path(&format!("{prefix}torques.svg")),
        &format!("Joint torques acting on the arm: {title}"),
        "τ (N·m)",
        names,
        &[series("τ(t) = command at t − D", PALETTE[3], |s| s.tau)],
    )?;
    joint_panels(
        &dir.path(&format!("{prefix}errors.svg")),
        &format!("Tracking errors e₁ = q_des − q: {title}"),
        "e₁ (rad)",
        names,
        &[series("e₁", PALETTE[2], |s| s.e1)],
    )
}

/// A figure overlaying several cases (the paper's multi-delay figures).
struct Overlay<'a> {
    file: &'a str,
    title: &'a str,
    ylabel: &'a str,
    /// Also draw q_des of the longest case.
    with_desired: bool,
    pick: fn(&Sample<7>) -> [f64; 7],
}

fn overlay(
    dir: &StagedDir,
    fig: &Overlay<'_>,
    names: &[&str; 7],
    cases: &[&CaseResult<7>],
) -> Result<(), ControlCmdError> {
    let ts: Vec<Vec<f64>> = cases.iter().map(|c| times(&c.samples)).collect();
    let mut series: Vec<Series<'_>> = cases
        .iter()
        .zip(&ts)
        .enumerate()
        .map(|(i, (c, t))| Series {
            label: format!("D = {} s", c.case.delay.seconds()),
            color: PALETTE[i % PALETTE.len()],
            t,
            y: c.samples.iter().map(|s| (fig.pick)(s).to_vec()).collect(),
        })
        .collect();
    let longest = cases
        .iter()
        .enumerate()
        .max_by_key(|(_, c)| c.samples.len());
    if let (true, Some((k, c))) = (fig.with_desired, longest) {
        series.push(Series {
            label: "desired".into(),
            color: plotters::style::BLACK,
            t: &ts[k],
            y: c.samples.iter().map(|s| s.q_des.to_vec()).collect(),
        });
    }
    joint_panels(&dir.path(fig.file), fig.title, fig.ylabel, names, &series)
}

/// The overlays of the paper's Figs. 4–7 and, if D = 0.8 s is among the cases, Figs. 8/9.
pub fn paper(
    dir: &StagedDir,
    names: &[&str; 7],
    rep: &Reproduction,
) -> Result<(), ControlCmdError> {
    let (nopred, pred) = (rep.no_predictor_cases(), rep.predictor_cases());
    let fig = |file, title, ylabel, with_desired, pick| Overlay {
        file,
        title,
        ylabel,
        with_desired,
        pick,
    };
    let figs = [
        (
            fig(
                "fig4_angles_no_predictor.svg",
                "Fig. 4: joint angles without a predictor (α = β = 30)",
                "q (rad)",
                true,
                |s| s.q,
            ),
            &nopred,
        ),
        (
            fig(
                "fig5_torques_no_predictor.svg",
                "Fig. 5: joint torques without a predictor",
                "τ (N·m)",
                false,
                |s| s.tau,
            ),
            &nopred,
        ),
        (
            fig(
                "fig6_angles_predictor.svg",
                "Fig. 6: joint angles with the predictor (α = β = 3)",
                "q (rad)",
                true,
                |s| s.q,
            ),
            &pred,
        ),
        (
            fig(
                "fig7_torques_predictor.svg",
                "Fig. 7: joint torques with the predictor",
                "τ (N·m)",
                false,
                |s| s.tau,
            ),
            &pred,
        ),
    ];
    for (f, cases) in &figs {
        overlay(dir, f, names, cases)?;
    }
    if let Some(c) = pred
        .iter()
        .find(|c| (c.case.delay.seconds() - 0.8).abs() < 1e-9)
    {
        let f = fig(
            "fig9_errors_predictor_d0.8.svg",
            "Figs. 8/9: simulated tracking errors with the predictor, D = 0.8 s",
            "e₁ (rad)",
            false,
            |s| s.e1,
        );
        overlay(dir, &f, names, &[*c])?;
    }
    Ok(())
}

/// A final-error-against-delay curve; unstable runs are drawn at [`UNSTABLE_Y`].
fn error_curve<'a, I>(label: &str, color: plotters::style::RGBColor, points: I) -> Curve
where
    I: Iterator<Item = (f64, &'a symdyn_controller::Summary)>,
{
    Curve {
        label: label.into(),
        color,
        points: points
            .map(|(d, s)| (d, if s.unstable { UNSTABLE_Y } else { final_err(s) }))
            .collect(),
    }
}

/// sweep.svg, the two robustness figures and schemes.svg.
pub fn sweep(dir: &StagedDir, study: &SweepStudy) -> Result<(), ControlCmdError> {
    let margin = study.delay_margin_without_predictor;
    let ylabel = "max |e₁| over the last second (rad)";
    let sw = &study.sweep;
    log_figure(
        &dir.path("sweep.svg"),
        &format!(
            "Final tracking error vs delay (α = β = {}; margin without predictor {margin:.3} s; unstable runs drawn at 10 rad)",
            study.gain
        ),
        "D (s)",
        ylabel,
        (1e-7, 10.0),
        &[
            error_curve(
                "without predictor",
                PALETTE[3],
                sw.iter().map(|p| (p.delay, &p.without)),
            ),
            error_curve(
                "with predictor (re-simulation)",
                PALETTE[0],
                sw.iter().map(|p| (p.delay, &p.with)),
            ),
            error_curve(
                "Smith-style linearized predictor",
                PALETTE[2],
                sw.iter().map(|p| (p.delay, &p.linear)),
            ),
        ],
    )?;
    robustness(dir, study)?;
    let sc = &study.schemes;
    log_figure(
        &dir.path("schemes.svg"),
        "Prediction schemes: final tracking error vs delay (unstable runs drawn at 10 rad)",
        "D (s)",
        ylabel,
        (1e-7, 10.0),
        &[
            error_curve(
                "anchored re-simulation",
                PALETTE[0],
                sc.iter().map(|c| (c.delay, &c.resim)),
            ),
            error_curve(
                "Eq. (9) literal",
                PALETTE[1],
                sc.iter().map(|c| (c.delay, &c.eq9)),
            ),
        ],
    )
}

/// robustness_gravity_hold.svg and robustness_zero_compensated.svg: max |e₁| over time.
fn robustness(dir: &StagedDir, study: &SweepStudy) -> Result<(), ControlCmdError> {
    for (mode, file, what) in [
        (
            "gravity-hold",
            "robustness_gravity_hold.svg",
            "gravity-hold history",
        ),
        (
            "zero+compensation",
            "robustness_zero_compensated.svg",
            "zero torque, plant compensates gravity",
        ),
    ] {
        let runs = study.robustness.iter().filter(|p| p.initial_input == mode);
        let curves: Vec<Curve> = runs
            .enumerate()
            .map(|(k, p)| Curve {
                label: format!(
                    "{}{}",
                    p.label,
                    if p.summary.unstable {
                        " (unstable)"
                    } else {
                        ""
                    }
                ),
                color: ROBUST_COLORS[k % ROBUST_COLORS.len()],
                points: p.error_curve.clone(),
            })
            .collect();
        log_figure(
            &dir.path(file),
            &format!(
                "Robustness at D = {} s (α = β = {}; {what}): max |e₁| over the joints",
                study.robust_delay, study.gain
            ),
            "t (s)",
            "max_j |e₁,j| (rad)",
            (1e-6, 10.0),
            &curves,
        )?;
    }
    Ok(())
}
