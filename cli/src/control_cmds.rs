//! `symdyn simulate`, `symdyn reproduce`, `symdyn sweep`: the delay experiments of the
//! predictor-based controller (crate `symdyn-controller`), written as CSV, SVG and JSON.
//!
//! Every command validates its arguments and runs all simulations before writing anything; the
//! output directory is staged beside the target and renamed into place when complete.

mod output;
mod plot;

use std::fmt::Write as _;
use std::path::PathBuf;

use symdyn_controller::sim::Noise;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, Sample, Scheme, SimConfig, simulate,
};
use symdyn_experiments::paper::{
    self as experiments, CaseResult, NO_PREDICTOR_GAIN, PREDICTOR_GAIN, Reproduction, TASK_DURATION,
};
use symdyn_experiments::task::baxter_pick_and_place;
use symdyn_generated::Robot;

use output::StagedDir;
use plot::{Curve, PALETTE, Series, joint_panels, log_figure};

/// Six distinct colours for the robustness variants.
const ROBUST_COLORS: [plotters::style::RGBColor; 6] = [
    PALETTE[0],
    PALETTE[1],
    PALETTE[2],
    PALETTE[3],
    PALETTE[4],
    plotters::style::RGBColor(0, 0, 0),
];

/// Why a control command failed.
#[derive(Debug, thiserror::Error)]
pub enum ControlCmdError {
    /// An invalid delay, gain, trajectory or simulation setting.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// A bad argument value or combination.
    #[error("{0}")]
    Usage(String),
    /// The output directory cannot be used.
    #[error("{0}")]
    Output(String),
    /// A file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Drawing a figure failed.
    #[error("plot: {0}")]
    Plot(String),
    /// Serialising the summary failed.
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
}

/// Prediction scheme on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SchemeArg {
    /// Anchored re-simulation from the measured state (default).
    Resim,
    /// The paper's Eq. (9) taken literally (unstable for large D; for comparison).
    Eq9,
}

/// Input over [−D, 0) on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InitialArg {
    /// Gravity-holding torque G(q₀), plant without gravity compensation (default).
    GravityHold,
    /// Zero torque; the plant compensates its own gravity (Baxter's torque mode).
    Zero,
}

impl From<InitialArg> for InitialInput {
    fn from(a: InitialArg) -> Self {
        match a {
            InitialArg::GravityHold => InitialInput::GravityHold,
            InitialArg::Zero => InitialInput::Zero,
        }
    }
}

/// Arguments of `symdyn simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    /// Compiled-in 7-joint robot to control (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Input delay D (s), a whole number of samples of Ts = 0.01 s.
    #[arg(long, allow_negative_numbers = true)]
    pub delay: f64,
    /// Run the plain law κ(E(t)) without a predictor.
    #[arg(long)]
    pub no_predictor: bool,
    /// Prediction scheme.
    #[arg(long, value_enum, default_value = "resim")]
    pub scheme: SchemeArg,
    /// Evaluate κ at the start of each hold interval instead of its middle (re-simulation only).
    #[arg(long)]
    pub no_midpoint: bool,
    /// α: one value for every joint or seven comma-separated values
    /// [default: 3 with a predictor, 30 without].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub alpha: Vec<f64>,
    /// β: one value or seven comma-separated values [default: as α].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub beta: Vec<f64>,
    /// Simulated time (s).
    #[arg(long, default_value_t = TASK_DURATION, allow_negative_numbers = true)]
    pub duration: f64,
    /// Input over [−D, 0).
    #[arg(long, value_enum, default_value = "gravity-hold")]
    pub initial: InitialArg,
    /// Plant masses and inertias relative to the model (model mismatch).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub mass_scale: f64,
    /// The plant's actual delay (s), if not D (delay mismatch; a multiple of 1 ms).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_delay: Option<f64>,
    /// Standard deviation of the angle measurement noise (rad; velocity noise is 10× in rad/s).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Seed of the measurement noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write simulation.csv, summary.json and the figures into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `symdyn reproduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceArgs {
    /// Compiled-in 7-joint robot to control (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Output directory: a CSV and three figures per case, the paper-style overlays and summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Input over [−D, 0).
    #[arg(long, value_enum, default_value = "gravity-hold")]
    pub initial: InitialArg,
}

/// Arguments of `symdyn sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Compiled-in 7-joint robot to control (see `symdyn robots`).
    #[arg(long, default_value = "baxter_left")]
    pub robot: String,
    /// Output directory: sweep.csv/svg, robustness.csv, schemes.csv/svg, summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Largest delay of the sweep (s); the grid is 0…0.1 s by 0.01 s, then by 0.05 s.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub max_delay: f64,
    /// Simulated time per run (s); the final error is the max over the last second.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// α = β of every run (with and without predictor).
    #[arg(long, default_value_t = PREDICTOR_GAIN, allow_negative_numbers = true)]
    pub gain: f64,
    /// Delay of the robustness runs (s).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub robust_delay: f64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

fn gains_from(alpha: &[f64], beta: &[f64], default: f64) -> Result<Gains<7>, ControlCmdError> {
    fn expand(v: &[f64], fallback: [f64; 7], name: &str) -> Result<[f64; 7], ControlCmdError> {
        match v.len() {
            0 => Ok(fallback),
            1 => Ok([v[0]; 7]),
            7 => Ok(v.try_into().expect("seven values")),
            n => Err(ControlCmdError::Usage(format!(
                "--{name} takes one value or seven comma-separated values, got {n}"
            ))),
        }
    }
    let a = expand(alpha, [default; 7], "alpha")?;
    let b = expand(beta, a, "beta")?;
    Ok(Gains::new(a, b)?)
}

fn check_duration(d: f64) -> Result<(), ControlCmdError> {
    if d.is_finite() && d > 0.0 && d <= 600.0 {
        Ok(())
    } else {
        Err(ControlCmdError::Usage(format!(
            "--duration {d} must be a positive number of seconds, at most 600"
        )))
    }
}

/// CSV of a run: time, then per joint q, q̇, q_des, e₁, τ (acting), τ (commanded), predicted q.
fn samples_csv(names: &[&str; 7], samples: &[Sample<7>]) -> String {
    let mut s = String::from("t");
    for col in ["q", "qd", "q_des", "e1", "tau", "tau_cmd", "q_pred"] {
        for n in names {
            let _ = write!(s, ",{col}_{n}");
        }
    }
    s.push('\n');
    for x in samples {
        let _ = write!(s, "{:.4}", x.t);
        for arr in [x.q, x.qd, x.q_des, x.e1, x.tau, x.tau_cmd, x.q_pred] {
            for v in arr {
                let _ = write!(s, ",{v:.9e}");
            }
        }
        s.push('\n');
    }
    s
}

fn times(samples: &[Sample<7>]) -> Vec<f64> {
    samples.iter().map(|s| s.t).collect()
}

/// Angles vs desired, torques and tracking errors of one run.
fn run_figures(
    dir: &StagedDir,
    prefix: &str,
    title: &str,
    names: &[&str; 7],
    samples: &[Sample<7>],
) -> Result<(), ControlCmdError> {
    let t = times(samples);
    joint_panels(
        &dir.path(&format!("{prefix}angles.svg")),
        &format!("Joint angles: {title}"),
        "q (rad)",
        names,
        &[
            Series {
                label: "q".into(),
                color: PALETTE[0],
                t: &t,
                y: samples.iter().map(|s| s.q).collect(),
            },
            Series {
                label: "q_des".into(),
                color: plotters::style::BLACK,
                t: &t,
                y: samples.iter().map(|s| s.q_des).collect(),
            },
        ],
    )?;
    joint_panels(
        &dir.path(&format!("{prefix}torques.svg")),
        &format!("Joint torques acting on the arm: {title}"),
        "τ (N·m)",
        names,
        &[Series {
            label: "τ(t) = command at t − D".into(),
            color: PALETTE[3],
            t: &t,
            y: samples.iter().map(|s| s.tau).collect(),
        }],
    )?;
    joint_panels(
        &dir.path(&format!("{prefix}errors.svg")),
        &format!("Tracking errors e₁ = q_des − q: {title}"),
        "e₁ (rad)",
        names,
        &[Series {
            label: "e₁".into(),
            color: PALETTE[2],
            t: &t,
            y: samples.iter().map(|s| s.e1).collect(),
        }],
    )
}

fn print_json(v: &serde_json::Value) -> Result<(), ControlCmdError> {
    println!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}

/// `symdyn simulate`: one delayed closed-loop run of the Baxter task on `robot`; prints the
/// summary as JSON, and with `--out` writes simulation.csv, summary.json and three figures.
pub fn simulate_cmd<R: Robot<7>>(robot: &R, args: &SimulateArgs) -> Result<(), ControlCmdError> {
    let default_gain = if args.no_predictor {
        NO_PREDICTOR_GAIN
    } else {
        PREDICTOR_GAIN
    };
    let gains = gains_from(&args.alpha, &args.beta, default_gain)?;
    check_duration(args.duration)?;
    if !(args.noise.is_finite() && args.noise >= 0.0) {
        return Err(ControlCmdError::Usage(format!(
            "--noise {} must be a non-negative number",
            args.noise
        )));
    }
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    let mut cc = ControllerConfig::new(args.delay, gains);
    cc.initial_input = args.initial.into();
    cc.predictor = if args.no_predictor {
        None
    } else {
        Some(match args.scheme {
            SchemeArg::Resim => Scheme::Resimulation {
                substeps: 1,
                midpoint: !args.no_midpoint,
            },
            SchemeArg::Eq9 => Scheme::Eq9,
        })
    };
    let mut cfg = SimConfig::new(cc, args.duration);
    cfg.mass_scale = args.mass_scale;
    cfg.plant_delay = args.plant_delay;
    if args.noise > 0.0 {
        cfg.noise = Some(Noise {
            q_std: args.noise,
            qd_std: 10.0 * args.noise,
            seed: args.seed,
        });
    }
    // Validates everything (delay grid, gains, plant settings) before any output exists.
    let r = simulate(robot, &traj, &cfg)?;
    let summary = serde_json::json!({
        "robot": robot.name(),
        "ts": cc.ts,
        "delay_margin_without_predictor": symdyn_controller::margin::min_delay_margin(&gains),
        "summary": r.summary,
    });
    if let Some(out) = &args.out {
        let dir = StagedDir::new(out)?;
        let names = robot.joint_names();
        dir.write("simulation.csv", samples_csv(names, &r.samples))?;
        dir.write("summary.json", serde_json::to_string_pretty(&summary)?)?;
        let title = format!(
            "D = {} s, {}",
            args.delay,
            r.summary.scheme.as_deref().unwrap_or("no predictor")
        );
        run_figures(&dir, "", &title, names, &r.samples)?;
        let path = dir.commit()?;
        eprintln!("wrote {}", path.display());
    }
    print_json(&summary)
}

/// A figure overlaying several cases (the paper's multi-delay figures).
struct Overlay<'a> {
    /// File name.
    file: &'a str,
    /// Title.
    title: &'a str,
    /// y-axis label.
    ylabel: &'a str,
    /// Also draw q_des of the longest case.
    with_desired: bool,
}

fn overlay_figure(
    dir: &StagedDir,
    fig: &Overlay<'_>,
    names: &[&str; 7],
    cases: &[&CaseResult<7>],
    pick: impl Fn(&Sample<7>) -> [f64; 7],
) -> Result<(), ControlCmdError> {
    let ts: Vec<Vec<f64>> = cases.iter().map(|c| times(&c.samples)).collect();
    let mut series: Vec<Series<'_>> = cases
        .iter()
        .zip(&ts)
        .enumerate()
        .map(|(i, (c, t))| Series {
            label: format!("D = {} s", c.case.delay),
            color: PALETTE[i % PALETTE.len()],
            t,
            y: c.samples.iter().map(&pick).collect(),
        })
        .collect();
    if let (true, Some((k, c))) = (
        fig.with_desired,
        cases
            .iter()
            .enumerate()
            .max_by_key(|(_, c)| c.samples.len()),
    ) {
        series.push(Series {
            label: "desired".into(),
            color: plotters::style::BLACK,
            t: &ts[k],
            y: c.samples.iter().map(|s| s.q_des).collect(),
        });
    }
    joint_panels(&dir.path(fig.file), fig.title, fig.ylabel, names, &series)
}

/// `symdyn reproduce`: the paper's seven cases on `robot`; per case a CSV and three figures,
/// the overlays of Figs. 4–8 (and 9: simulated errors at 0.8 s), and summary.json with the
/// computed delay margin next to the simulated onset of instability. Prints a table.
pub fn reproduce_cmd<R: Robot<7>>(robot: &R, args: &ReproduceArgs) -> Result<(), ControlCmdError> {
    let rep: Reproduction = experiments::reproduce(robot, args.initial.into())?;
    let names = robot.joint_names();
    let dir = StagedDir::new(&args.out)?;
    for c in &rep.cases {
        dir.write(
            &format!("{}.csv", c.case.name),
            samples_csv(names, &c.samples),
        )?;
        let title = format!(
            "D = {} s, {}",
            c.case.delay,
            c.summary.scheme.as_deref().unwrap_or("no predictor")
        );
        run_figures(
            &dir,
            &format!("{}_", c.case.name),
            &title,
            names,
            &c.samples,
        )?;
    }
    let nopred: Vec<&CaseResult<7>> = rep
        .cases
        .iter()
        .filter(|c| c.case.predictor.is_none() && c.case.delay > 0.0)
        .collect();
    let pred: Vec<&CaseResult<7>> = rep
        .cases
        .iter()
        .filter(|c| c.case.predictor.is_some())
        .collect();
    overlay_figure(
        &dir,
        &Overlay {
            file: "fig4_angles_no_predictor.svg",
            title: "Fig. 4: joint angles without a predictor (α = β = 30)",
            ylabel: "q (rad)",
            with_desired: true,
        },
        names,
        &nopred,
        |s| s.q,
    )?;
    overlay_figure(
        &dir,
        &Overlay {
            file: "fig5_torques_no_predictor.svg",
            title: "Fig. 5: joint torques without a predictor",
            ylabel: "τ (N·m)",
            with_desired: false,
        },
        names,
        &nopred,
        |s| s.tau,
    )?;
    overlay_figure(
        &dir,
        &Overlay {
            file: "fig6_angles_predictor.svg",
            title: "Fig. 6: joint angles with the predictor (α = β = 3)",
            ylabel: "q (rad)",
            with_desired: true,
        },
        names,
        &pred,
        |s| s.q,
    )?;
    overlay_figure(
        &dir,
        &Overlay {
            file: "fig7_torques_predictor.svg",
            title: "Fig. 7: joint torques with the predictor",
            ylabel: "τ (N·m)",
            with_desired: false,
        },
        names,
        &pred,
        |s| s.tau,
    )?;
    if let Some(c) = pred.iter().find(|c| (c.case.delay - 0.8).abs() < 1e-9) {
        overlay_figure(
            &dir,
            &Overlay {
                file: "fig9_errors_predictor_d0.8.svg",
                title: "Figs. 8/9: simulated tracking errors with the predictor, D = 0.8 s",
                ylabel: "e₁ (rad)",
                with_desired: false,
            },
            names,
            &[*c],
            |s| s.e1,
        )?;
    }
    let summary = serde_json::json!({
        "robot": robot.name(),
        "ts": symdyn_controller::BAXTER_TS,
        "initial_input": format!("{:?}", args.initial),
        "margin": rep.margin,
        "cases": rep.cases.iter().map(|c| serde_json::json!({
            "name": c.case.name,
            "gains_reason": c.case.gains_reason,
            "delay_margin_without_predictor": c.delay_margin,
            "summary": c.summary,
        })).collect::<Vec<_>>(),
    });
    dir.write("summary.json", serde_json::to_string_pretty(&summary)?)?;
    let path = dir.commit()?;
    println!(
        "{:<14} {:>6} {:>10} {:>9} {:>8} {:>10} {:>10} {:>9}",
        "case", "D (s)", "predictor", "unstable", "div. at", "err≥4s", "rms err", "settle"
    );
    let opt = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |v| format!("{v:.p$}"));
    for c in &rep.cases {
        let s = &c.summary;
        println!(
            "{:<14} {:>6.2} {:>10} {:>9} {:>8} {:>10} {:>10.2e} {:>9}",
            c.case.name,
            s.delay,
            s.scheme.as_deref().unwrap_or("none"),
            s.unstable,
            opt(s.diverged_at, 2),
            s.max_err_after_4s
                .map_or("-".into(), |v| format!("{v:.2e}")),
            s.rms_err,
            opt(s.settle_time, 2),
        );
    }
    let m = &rep.margin;
    println!(
        "delay margin at α = β = {}: {:.4} s (linearized; {:.4} s after the ZOH's Ts/2); simulated: stable up to {} s, unstable from {} s",
        m.gain,
        m.delay_margin,
        m.delay_margin_minus_half_ts,
        opt(m.simulated_last_stable, 2),
        opt(m.simulated_onset, 2),
    );
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// `symdyn sweep`: final tracking error against delay (0 … `--max-delay`) with and without the
/// predictor, the robustness runs (±10 % mass, ±5 % delay, noise; both initial-input modes) and
/// the two prediction schemes compared. Shows a progress bar.
pub fn sweep_cmd<R: Robot<7>>(robot: &R, args: &SweepArgs) -> Result<(), ControlCmdError> {
    check_duration(args.duration)?;
    if !(args.max_delay.is_finite() && args.max_delay >= 0.0 && args.max_delay <= 10.0) {
        return Err(ControlCmdError::Usage(format!(
            "--max-delay {} must be between 0 and 10 s",
            args.max_delay
        )));
    }
    symdyn_controller::delay::delay_samples(args.robust_delay, symdyn_controller::BAXTER_TS)?;
    let gains = Gains::uniform(args.gain, args.gain)?;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    // Validate the output location before the long runs.
    let dir = StagedDir::new(&args.out)?;
    let delays: Vec<f64> = experiments::default_sweep_delays()
        .into_iter()
        .filter(|&d| d <= args.max_delay + 1e-9)
        .collect();
    let scheme_delays: Vec<f64> = [0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0]
        .into_iter()
        .filter(|&d| d <= args.max_delay + 1e-9)
        .collect();
    let total = delays.len() + 2 + scheme_delays.len();
    let bar = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(total as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message("sweep");
    let sweep = experiments::sweep(robot, &traj, &delays, gains, args.duration, &mut |_, _| {
        bar.inc(1)
    })?;
    bar.set_message("robustness");
    let mut robust = Vec::new();
    let mut robust_curves: Vec<(String, Vec<Curve>)> = Vec::new();
    for (init, file) in [
        (InitialInput::GravityHold, "robustness_gravity_hold.svg"),
        (InitialInput::Zero, "robustness_zero_compensated.svg"),
    ] {
        let runs = experiments::robustness_runs(
            robot,
            &traj,
            args.robust_delay,
            gains,
            TASK_DURATION,
            init,
        )?;
        let curves = runs
            .iter()
            .enumerate()
            .map(|(k, (p, samples))| Curve {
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
                points: samples
                    .iter()
                    .map(|s| (s.t, s.e1.iter().fold(0.0_f64, |m, e| m.max(e.abs()))))
                    .collect(),
            })
            .collect();
        robust_curves.push((file.to_string(), curves));
        robust.extend(runs.into_iter().map(|(p, _)| p));
        bar.inc(1);
    }
    bar.set_message("schemes");
    let mut schemes = Vec::new();
    for &d in &scheme_delays {
        schemes.extend(experiments::compare_schemes(
            robot,
            &traj,
            &[d],
            gains,
            args.duration,
        )?);
        bar.inc(1);
    }
    bar.finish_and_clear();

    let fe = |s: &symdyn_controller::Summary| s.final_err.unwrap_or(f64::INFINITY);
    let mut csv = String::from(
        "delay,without_final_err,without_unstable,without_diverged_at,with_final_err,with_unstable,with_diverged_at\n",
    );
    for p in &sweep {
        let _ = writeln!(
            csv,
            "{},{:e},{},{},{:e},{},{}",
            p.delay,
            fe(&p.without),
            p.without.unstable,
            p.without
                .diverged_at
                .map_or(String::new(), |v| v.to_string()),
            fe(&p.with),
            p.with.unstable,
            p.with.diverged_at.map_or(String::new(), |v| v.to_string()),
        );
    }
    dir.write("sweep.csv", csv)?;
    let margin = symdyn_controller::margin::min_delay_margin(&gains);
    log_figure(
        &dir.path("sweep.svg"),
        &format!(
            "Final tracking error vs delay (α = β = {}; margin without predictor {margin:.3} s; unstable runs drawn at 10 rad)",
            args.gain
        ),
        "D (s)",
        "max |e₁| over the last second (rad)",
        (1e-7, 10.0),
        &[
            Curve {
                label: "without predictor".into(),
                color: PALETTE[3],
                points: sweep
                    .iter()
                    .map(|p| {
                        (
                            p.delay,
                            if p.without.unstable {
                                10.0
                            } else {
                                fe(&p.without)
                            },
                        )
                    })
                    .collect(),
            },
            Curve {
                label: "with predictor (re-simulation)".into(),
                color: PALETTE[0],
                points: sweep
                    .iter()
                    .map(|p| (p.delay, if p.with.unstable { 10.0 } else { fe(&p.with) }))
                    .collect(),
            },
        ],
    )?;
    let mut rcsv = String::from(
        "initial_input,label,mass_scale,plant_delay,unstable,diverged_at,max_err_after_4s,rms_err,settle_time\n",
    );
    for r in &robust {
        let s = &r.summary;
        let _ = writeln!(
            rcsv,
            "{},{},{},{},{},{},{},{:e},{}",
            r.initial_input,
            r.label,
            r.mass_scale,
            r.plant_delay,
            s.unstable,
            s.diverged_at.map_or(String::new(), |v| v.to_string()),
            s.max_err_after_4s
                .map_or(String::new(), |v| format!("{v:e}")),
            s.rms_err,
            s.settle_time.map_or(String::new(), |v| v.to_string()),
        );
    }
    dir.write("robustness.csv", rcsv)?;
    let mut scsv = String::from(
        "delay,resim_final_err,resim_unstable,resim_prediction_rms,eq9_final_err,eq9_unstable,eq9_diverged_at,eq9_prediction_rms\n",
    );
    for c in &schemes {
        let _ = writeln!(
            scsv,
            "{},{:e},{},{:e},{:e},{},{},{}",
            c.delay,
            fe(&c.resim),
            c.resim.unstable,
            c.resim_prediction_rms,
            fe(&c.eq9),
            c.eq9.unstable,
            c.eq9.diverged_at.map_or(String::new(), |v| v.to_string()),
            c.eq9_prediction_rms
                .map_or(String::new(), |v| format!("{v:e}")),
        );
    }
    for (file, curves) in &robust_curves {
        let mode = if file.contains("gravity") {
            "gravity-hold history"
        } else {
            "zero torque, plant compensates gravity"
        };
        log_figure(
            &dir.path(file),
            &format!(
                "Robustness at D = {} s (α = β = {}; {mode}): max |e₁| over the joints",
                args.robust_delay, args.gain
            ),
            "t (s)",
            "max_j |e₁,j| (rad)",
            (1e-6, 10.0),
            curves,
        )?;
    }
    dir.write("schemes.csv", scsv)?;
    log_figure(
        &dir.path("schemes.svg"),
        "Prediction schemes: final tracking error vs delay (unstable runs drawn at 10 rad)",
        "D (s)",
        "max |e₁| over the last second (rad)",
        (1e-7, 10.0),
        &[
            Curve {
                label: "anchored re-simulation".into(),
                color: PALETTE[0],
                points: schemes
                    .iter()
                    .map(|c| (c.delay, if c.resim.unstable { 10.0 } else { fe(&c.resim) }))
                    .collect(),
            },
            Curve {
                label: "Eq. (9) literal".into(),
                color: PALETTE[1],
                points: schemes
                    .iter()
                    .map(|c| (c.delay, if c.eq9.unstable { 10.0 } else { fe(&c.eq9) }))
                    .collect(),
            },
        ],
    )?;
    let without_onset = sweep.iter().find(|p| p.without.unstable).map(|p| p.delay);
    let with_onset = sweep.iter().find(|p| p.with.unstable).map(|p| p.delay);
    let summary = serde_json::json!({
        "robot": robot.name(),
        "gain": args.gain,
        "delay_margin_without_predictor": margin,
        "simulated_onset_without_predictor": without_onset,
        "simulated_onset_with_predictor": with_onset,
        "sweep": sweep,
        "robustness": robust,
        "schemes": schemes,
    });
    dir.write("summary.json", serde_json::to_string_pretty(&summary)?)?;
    let path = dir.commit()?;
    println!(
        "α = β = {}: linearized delay margin without predictor {margin:.4} s; simulated onset without predictor {}, with predictor {}",
        args.gain,
        without_onset.map_or("none".into(), |d| format!("{d} s")),
        with_onset.map_or("none up to the sweep's end".into(), |d| format!("{d} s")),
    );
    for r in &robust {
        println!(
            "robustness {:>18} {:<10}: {}",
            r.initial_input,
            r.label,
            if r.summary.unstable {
                "unstable".to_string()
            } else {
                format!(
                    "stable, max err after 4 s {:.2e} rad",
                    r.summary.max_err_after_4s.unwrap_or(f64::NAN)
                )
            }
        );
    }
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// The `control_step` entry of `symdyn bench`: mean time of one control step (D = 1 s, N = 100,
/// RK4 at Ts) in ns, with the generated `robot` and with the numeric reference on `model`
/// (the same robot's [`Model`](symdyn_model::Model)), as `(generated_ns, numeric_ns)`.
#[allow(dead_code)] // until `symdyn bench` reports a `control_step` entry
pub fn control_step_ns<R: Robot<7>>(
    robot: &R,
    model: &symdyn_model::Model,
    iters: usize,
) -> Result<(f64, f64), ControlCmdError> {
    let numeric = symdyn_controller::numeric::NumericRobot::<7>::new(model.clone())?;
    let generated = symdyn_experiments::bench::bench_baxter_control_step_ns(robot, iters);
    let numeric = symdyn_experiments::bench::bench_baxter_control_step_ns(&numeric, iters);
    Ok((generated, numeric))
}

#[cfg(test)]
mod tests {
    use super::*;
    use symdyn_generated::baxter_left::BaxterLeft;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("symdyn-ctl-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn args(delay: f64, out: PathBuf) -> SimulateArgs {
        SimulateArgs {
            robot: "baxter_left".into(),
            delay,
            no_predictor: true,
            scheme: SchemeArg::Resim,
            no_midpoint: false,
            alpha: vec![],
            beta: vec![],
            duration: 0.05,
            initial: InitialArg::GravityHold,
            mass_scale: 1.0,
            plant_delay: None,
            noise: 0.0,
            seed: 1,
            out: Some(out),
        }
    }

    #[test]
    fn bad_input_is_an_error_and_writes_nothing() {
        let d = scratch("bad");
        let out = d.join("run");
        for delay in [-0.1, f64::NAN, 0.015] {
            assert!(simulate_cmd(&BaxterLeft, &args(delay, out.clone())).is_err());
        }
        let mut a = args(0.01, out.clone());
        a.alpha = vec![-1.0];
        assert!(matches!(
            simulate_cmd(&BaxterLeft, &a),
            Err(ControlCmdError::Control(ControlError::InvalidGain { .. }))
        ));
        a.alpha = vec![1.0, 2.0];
        assert!(matches!(
            simulate_cmd(&BaxterLeft, &a),
            Err(ControlCmdError::Usage(_))
        ));
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn output_is_staged_and_replaces_only_own_directories() {
        let d = scratch("out");
        let out = d.join("run");
        simulate_cmd(&BaxterLeft, &args(0.01, out.clone())).unwrap();
        for f in [
            "simulation.csv",
            "summary.json",
            "angles.svg",
            "torques.svg",
            "errors.svg",
        ] {
            assert!(out.join(f).is_file(), "{f}");
        }
        // Rerun replaces it; no staging directories remain.
        simulate_cmd(&BaxterLeft, &args(0.0, out.clone())).unwrap();
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        // A foreign non-empty directory is refused and left alone.
        let foreign = d.join("mine");
        std::fs::create_dir(&foreign).unwrap();
        std::fs::write(foreign.join("notes.txt"), "keep").unwrap();
        assert!(matches!(
            simulate_cmd(&BaxterLeft, &args(0.0, foreign.clone())),
            Err(ControlCmdError::Output(_))
        ));
        assert_eq!(
            std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
            "keep"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}
