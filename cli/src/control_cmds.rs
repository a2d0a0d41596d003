//! `symdyn simulate`, `symdyn reproduce`, `symdyn sweep`: the delay experiments of the
//! predictor-based controller. The experiments themselves are library functions of
//! `symdyn-experiments`; each command parses its arguments ([`args`]), calls one of them and
//! writes the result: CSV ([`tables`]), SVG ([`figures`], drawn by [`plot`]) and JSON, into an
//! output directory staged beside the target and moved into place when complete, after the
//! report has been printed ([`output`]).
//!
//! Every command validates its arguments before writing anything.

mod args;
mod figures;
mod margins;
mod output;
mod plot;
mod report;
mod tables;

use std::path::PathBuf;

use symdyn_controller::ControlError;
use symdyn_generated::Robot;

#[cfg(test)]
use args::{InitialArg, SchemeArg};
pub use args::{ReproduceArgs, RobustnessArgs, SimulateArgs, SweepArgs};
use output::StagedDir;

/// Why a control command failed.
#[derive(Debug, thiserror::Error)]
pub enum ControlCmdError {
    /// An invalid delay, gain, trajectory or simulation setting.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// A session call failed (robot resolution, settings, the run).
    #[error(transparent)]
    Session(#[from] symdyn_session::Error),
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

fn print_json(v: &impl serde::Serialize) -> Result<(), ControlCmdError> {
    let text = serde_json::to_string_pretty(v)? + "\n";
    crate::stdout::print(&text).map_err(|e| ControlCmdError::Output(e.to_string()))
}

/// The title of a run's figures: its delay and scheme.
fn run_title(summary: &symdyn_controller::Summary) -> String {
    let scheme = summary.scheme.as_deref().unwrap_or("no predictor");
    format!("D = {} s, {scheme}", summary.delay)
}

/// `symdyn simulate`: one delayed closed-loop run of a task on the `N`-joint `robot`, against
/// the plant the arguments describe; prints the summary as JSON, and with `--out` writes
/// simulation.csv, summary.json and three figures.
pub fn simulate_cmd(args: &SimulateArgs) -> Result<(), ControlCmdError> {
    let settings = args.settings()?;
    symdyn_session::with_any_arm!(&settings.robot, |r| write_run(r, args, &settings))
}

/// Runs the simulation of `settings` on `robot`, writes its output folder (with `--out`) and
/// prints the run.
fn write_run<const N: usize, R: Robot<N>>(
    robot: &R,
    args: &SimulateArgs,
    settings: &symdyn_session::SimulateSettings,
) -> Result<(), ControlCmdError> {
    // The folder is checked before the run, against every file the run reads.
    let dir = match &args.out {
        Some(out) => Some(StagedDir::new(out, &settings.inputs())?),
        None => None,
    };
    let run = symdyn_session::simulate_run(robot, settings)?;
    if let Some(dir) = dir {
        let names = robot.joint_names();
        tables::samples(&dir.path("simulation.csv"), names, &run.samples)?;
        dir.write_json("summary.json", &run)?;
        figures::run(&dir, "", &run_title(&run.summary), names, &run.samples)?;
        // The report first: if standard output fails, the staged folder is dropped and no
        // output is left behind.
        print_json(&run)?;
        output::report(&dir.commit()?);
        return Ok(());
    }
    print_json(&run)
}

/// `symdyn robustness`: every plant perturbation (another robot, parameter errors, masses,
/// payloads carried or picked up, friction, a push, delay, torque lag, noise) against every way
/// of running the robot (the paper's torque mode and its open-loop ablation, torque-mode
/// variants, the robot-side loop closed and open loop), printed as the Markdown
/// table of docs/src/guide/controller.md (or JSON).
pub fn robustness_cmd<const N: usize, R: Robot<N>>(
    robot: &R,
    args: &RobustnessArgs,
) -> Result<(), ControlCmdError> {
    use symdyn_experiments::model_error::{
        MODES, Plants, default_rows, markdown, model_error_study,
    };
    let (base, servo) = args.settings::<N>()?;
    let task = symdyn_session::task(robot, args.trajectory.as_deref())?;
    let usage = |e: String| ControlCmdError::Usage(e);
    // The argument, not `robot.name()`: a robot file's name is not a path to it.
    let nominal = symdyn_session::select(&args.robot)?.model;
    let mut boxes = Vec::new();
    for name in &args.other_plant {
        let model = symdyn_session::select(name)?.model;
        let numeric = symdyn_controller::numeric::NumericRobot::<N>::new(model)
            .map_err(|e| usage(format!("--other-plant {name}: {e}")))?;
        boxes.push((name.clone(), numeric));
    }
    let others: Vec<(String, &dyn Robot<N>)> = boxes
        .iter()
        .map(|(n, r)| (n.clone(), r as &dyn Robot<N>))
        .collect();
    let plants = Plants {
        nominal: &nominal,
        others: &others,
        robot_side_loop: servo,
    };
    let rows = default_rows(others.len());
    let study = model_error_study(robot, &plants, &task, &base, &rows, &MODES)?;
    if args.json {
        print_json(&study)
    } else {
        crate::stdout::print(&markdown(&study)).map_err(|e| ControlCmdError::Output(e.to_string()))
    }
}

/// The margin curves of `sweep` ([`symdyn_experiments::margin_curves`]) at `settings`' delays,
/// on the task of the sweep.
fn margin_study<R: Robot<7> + Sync>(
    robot: &R,
    args: &SweepArgs,
    settings: &symdyn_experiments::margin_curves::MarginSettings,
) -> Result<symdyn_experiments::margin_curves::MarginStudy, ControlCmdError> {
    use symdyn_experiments::margin_curves::margin_curves;
    let model = symdyn_session::select(&args.robot)?.model;
    let task = symdyn_experiments::baxter_pick_and_place(robot.joint_names(), robot.limits())?;
    Ok(margin_curves(robot, &model, &task, settings)?)
}

/// `symdyn reproduce`: the paper's seven cases on `robot`; per case a CSV and three figures,
/// the overlays of Figs. 4–8 (and 9: simulated errors at 0.8 s), and summary.json with the
/// computed delay margin next to the simulated onset of instability. Prints a table.
pub fn reproduce_cmd<R: Robot<7>>(robot: &R, args: &ReproduceArgs) -> Result<(), ControlCmdError> {
    let dir = StagedDir::new(&args.out, &output::robot_inputs(&args.robot))?;
    let rep = symdyn_experiments::reproduce(robot, args.initial.into())?;
    let names = robot.joint_names();
    for c in &rep.cases {
        let name = &c.case.name;
        tables::samples(&dir.path(&format!("{name}.csv")), names, &c.samples)?;
        let title = run_title(&c.summary);
        figures::run(&dir, &format!("{name}_"), &title, names, &c.samples)?;
    }
    figures::paper(&dir, names, &rep)?;
    dir.write_json("summary.json", &rep)?;
    crate::stdout::print(&report::reproduction(&rep))
        .map_err(|e| ControlCmdError::Output(e.to_string()))?;
    output::report(&dir.commit()?);
    Ok(())
}

/// `symdyn sweep`: final tracking error against delay (0 … `--max-delay`) with and without the
/// predictor, the robustness runs (±10 % mass, ±5 % delay, noise; both initial-input modes),
/// the two prediction schemes compared, and the margin curves (the largest tolerated plant error
/// against D in torque mode, with and without integral action). Shows a progress bar.
pub fn sweep_cmd<R: Robot<7> + Sync>(robot: &R, args: &SweepArgs) -> Result<(), ControlCmdError> {
    let settings = args.settings()?;
    // The margin curves' delays: every `--margin-delay-step` up to 1 s and `--max-delay`.
    let margin_settings = symdyn_experiments::margin_curves::MarginSettings::with_delay_step(
        args.margin_delay_step,
        settings.max_delay.min(1.0),
    )?;
    // Validate the output location before the long runs; a signal removes the partial output.
    output::install_signal_cleanup();
    let dir = StagedDir::new(&args.out, &output::robot_inputs(&args.robot))?;
    let bar = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message("sweep");
    let study = symdyn_experiments::sweep(robot, &settings, &mut |p| {
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
        bar.set_message(p.stage);
    })?;
    bar.set_message("margins");
    let margins = margin_study(robot, args, &margin_settings)?;
    bar.finish_and_clear();
    margins::tables(&dir, &margins)?;
    margins::figures(&dir, &margins)?;
    tables::sweep(&dir.path("sweep.csv"), &study.sweep)?;
    tables::robustness(&dir.path("robustness.csv"), &study.robustness)?;
    tables::schemes(&dir.path("schemes.csv"), &study.schemes)?;
    figures::sweep(&dir, &study)?;
    #[derive(serde::Serialize)]
    struct Summary<'a> {
        #[serde(flatten)]
        study: &'a symdyn_experiments::SweepStudy,
        margins: &'a symdyn_experiments::margin_curves::MarginStudy,
    }
    let summary = Summary {
        study: &study,
        margins: &margins,
    };
    dir.write_json("summary.json", &summary)?;
    crate::stdout::print(&report::sweep(&study))
        .map_err(|e| ControlCmdError::Output(e.to_string()))?;
    output::report(&dir.commit()?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> symdyn_test_support::Scratch {
        symdyn_test_support::Scratch::new(&format!("ctl-{name}"))
    }

    fn args(delay: f64, out: PathBuf) -> SimulateArgs {
        SimulateArgs {
            robot: "baxter_left".into(),
            trajectory: None,
            plant_model: None,
            param_error: 0.0,
            payload: 0.0,
            payload_at: None,
            plant_friction: vec![],
            push: vec![],
            encoder_resolution: None,
            plant_sea: None,
            torque_sensor_resolution: None,
            torque_sensor_noise: 0.0,
            open_loop: false,
            torque_lag: None,
            disturbance_estimate: false,
            disturbance_filter: 0.5,
            integral: None,
            delay,
            no_predictor: true,
            scheme: SchemeArg::Resim,
            no_midpoint: false,
            incremental_tolerance: None,
            incremental_refresh: None,
            incremental_audit: false,
            alpha: vec![],
            beta: vec![],
            duration: 0.05,
            initial: Some(InitialArg::GravityHold),
            mass_scale: 1.0,
            plant_delay: None,
            noise: 0.0,
            seed: 1,
            robot_side_loop: args::LoopArg(None),
            network_delay: 0.0,
            delay_jitter: 0.0,
            packet_loss: 0.0,
            measurement_delay: 0.0,
            command_rate_limit: None,
            out: Some(out),
        }
    }

    #[test]
    fn bad_input_is_an_error_and_writes_nothing() {
        let d = scratch("bad");
        let out = d.join("run");
        for delay in [-0.1, f64::NAN, 0.015] {
            assert!(simulate_cmd(&args(delay, out.clone())).is_err());
        }
        let mut a = args(0.01, out.clone());
        a.alpha = vec![-1.0];
        assert!(matches!(
            simulate_cmd(&a),
            Err(ControlCmdError::Session(symdyn_session::Error::Control(e)))
                if matches!(*e, ControlError::InvalidGain { .. })
        ));
        a.alpha = vec![1.0, 2.0];
        assert!(matches!(
            simulate_cmd(&a),
            Err(ControlCmdError::Session(symdyn_session::Error::Usage(_)))
        ));
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
    }

    #[test]
    fn output_is_staged_and_replaces_only_own_directories() {
        let d = scratch("out");
        let out = d.join("run");
        simulate_cmd(&args(0.01, out.clone())).unwrap();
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
        simulate_cmd(&args(0.0, out.clone())).unwrap();
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        // A foreign non-empty directory is refused and left alone.
        let foreign = d.join("mine");
        std::fs::create_dir(&foreign).unwrap();
        std::fs::write(foreign.join("notes.txt"), "keep").unwrap();
        assert!(matches!(
            simulate_cmd(&args(0.0, foreign.clone())),
            Err(ControlCmdError::Session(
                symdyn_session::Error::ForeignEntry { .. }
            ))
        ));
        assert_eq!(
            std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
            "keep"
        );
    }
}
