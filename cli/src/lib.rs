//! `symdyn`: generate, inspect, evaluate and benchmark robot dynamics; run the delay experiments.
//!
//! The command is a thin shell over the library crates: each command parses its arguments,
//! makes one library call and writes the result. This library holds the commands; `main.rs`
//! only calls [`run`]. [`states`] (the streaming states-file reader) and [`measured`] (the
//! readers of measured samples) are public for the fuzz targets; [`source`] (robot names and
//! files), [`eval`] (the three evaluators), [`simulate`] and [`parse_simulate_args`] for the
//! Python package, which calls the same code as the commands.

mod bench;
mod control_cmds;
mod erased;
mod error;
pub mod eval;
pub mod eval_derived;
pub mod eval_regressor;
mod excite_cmd;
pub mod identified_file;
mod identify_cmd;
mod measure_cmd;
pub mod measured;
pub mod regressor;
pub mod source;
pub mod states;
mod stats;
mod stdout;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use control_cmds::{SimulateArgs, Simulation};
pub use error::CliError;

/// Benchmark rows beyond the dynamics functions: the batched rows of a robot generated with
/// batches (`bench::batch_rows`), the controller's `control_step` (D = 1 s,
/// N = 100, RK4) for the Baxter arm, and `control_step_latency` (median, 99.9th percentile and
/// worst case of 100 000 single steps, next to the 10 ms period), in torque mode and, as
/// `control_step_latency_servo`, in the default mode with the joint servo.
fn extra_bench_rows(robot: &str, budget: std::time::Duration) -> Result<Vec<bench::Row>, CliError> {
    use symdyn_generated::baxter_left::BaxterLeft;
    let sel = source::select(robot)?;
    if sel.model.name() != "baxter_left" {
        return Ok(bench::batch_rows(sel.model.name(), budget));
    }
    // One step is ~0.2 ms: enough iterations for the budget, at least 20.
    let iters = ((budget.as_secs_f64() / 4e-4) as usize).max(20);
    let (generated_ns, numeric_ns) = control_cmds::control_step_ns(&BaxterLeft, &sel.model, iters)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let traj = symdyn_experiments::baxter_pick_and_place(
        symdyn_generated::Robot::joint_names(&BaxterLeft),
        symdyn_generated::Robot::limits(&BaxterLeft),
    )
    .map_err(|e| CliError::Usage(e.to_string()))?;
    let l = symdyn_experiments::bench::control_step_latency(&BaxterLeft, &traj, 100_000);
    let servo = Some(symdyn_controller::ServoSettings::default());
    let ls =
        symdyn_experiments::bench::control_step_latency_with(&BaxterLeft, &traj, 100_000, servo);
    // The same with the articulated-body forward dynamics, back to back.
    let aba_ns = symdyn_experiments::bench::bench_baxter_control_step_ns(&bench::BaxterAba, iters);
    let aba = symdyn_experiments::bench::control_step_latency(&bench::BaxterAba, &traj, 100_000);
    let mut rows = bench::batch_rows("baxter_left", budget);
    rows.extend([
        bench::Row {
            name: "control_step".into(),
            generated_ns,
            numeric_ns,
            extra: Vec::new(),
            instruction_set: None,
        },
        latency_row("control_step_latency", &l),
        latency_row("control_step_latency_servo", &ls),
        bench::Row {
            name: "control_step_aba".into(),
            generated_ns: aba_ns,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
        },
        latency_row("control_step_latency_aba", &aba),
    ]);
    Ok(rows)
}

/// A bench row of control-step latency percentiles (no numeric counterpart).
fn latency_row(name: &str, l: &symdyn_experiments::bench::Latency) -> bench::Row {
    bench::Row {
        name: name.into(),
        generated_ns: l.p50_ns,
        numeric_ns: f64::NAN,
        extra: vec![
            ("p50_ns", l.p50_ns),
            ("p999_ns", l.p999_ns),
            ("max_ns", l.max_ns),
            ("period_ns", l.period_ns),
        ],
        instruction_set: None,
    }
}

/// Exact symbolic dynamics for serial arms, and predictor-based control through input delay.
#[derive(Parser)]
#[command(name = "symdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the compiled-in robots: name, DOF, source file.
    Robots,
    /// Print the generated Rust for a robot file (exactly what build.rs emits).
    Generate {
        /// Robot file (TOML, DH table or URDF pointer).
        file: PathBuf,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Path of the runtime crate in the generated code (`::symdyn_runtime`, as build.rs
        /// emits; another path if your crate re-exports the runtime).
        #[arg(long, default_value = "::symdyn_runtime")]
        runtime: String,
    },
    /// Operation counts per function, graph size and generation time.
    Stats {
        /// A compiled-in robot name or a robot file path.
        robot: String,
    },
    /// Evaluate M, C, G, M⁻¹, τ, the tool pose and Jacobian and the dynamics derivatives on
    /// states read from a JSON file.
    Eval {
        /// A compiled-in robot name or a robot file path.
        robot: String,
        /// JSON file `{"states": [{"q": [...], "qd": [...], "qdd": [...]}, ...]}`.
        #[arg(long)]
        states: PathBuf,
        /// Use the numeric reference (recursive Newton–Euler) instead of the generated code.
        #[arg(long)]
        numeric: bool,
        /// Write only these comma-separated fields: M, C, G, Minv, F, tau, T_tip, J_tip, dtau_dq,
        /// dtau_dqd, dqdd_dq, dqdd_dqd, dqdd_dtau, Y, pi, Yb, pib (default: all).
        #[arg(long)]
        only: Option<String>,
    },
    /// Time each generated function against the numeric reference, in the same run.
    Bench {
        /// A compiled-in robot name.
        robot: String,
        /// Print a JSON list of {"name", "generated_ns", "numeric_ns"}.
        #[arg(long)]
        json: bool,
        /// Approximate time spent per measurement, in milliseconds.
        #[arg(long, default_value_t = 300)]
        millis: u64,
    },
    /// One closed-loop run of a delayed arm (any compiled-in 6- or 7-joint robot, any task).
    Simulate(control_cmds::SimulateArgs),
    /// The paper's experiments: CSV, SVG figures and summary.json per case.
    Reproduce(control_cmds::ReproduceArgs),
    /// Tracking error against delay, robustness to mismatch, and the two predictor schemes.
    Sweep(control_cmds::SweepArgs),
    /// The robustness table: plant perturbations against torque modes and the joint servo.
    Robustness(control_cmds::RobustnessArgs),
    /// Identify the base parameters (and friction) from measured torques: least squares on
    /// the base regressor, with standard deviations, condition number and validation RMS.
    Identify(identify_cmd::IdentifyArgs),
    /// Design an excitation trajectory for identification (a Fourier series within the joint
    /// limits minimizing the base regressor's condition number) and write it as CSV.
    Excite(excite_cmd::ExciteArgs),
    /// Synthetic torque measurements along a trajectory CSV: the robot's inverse dynamics and
    /// friction plus Gaussian noise.
    Measure(measure_cmd::MeasureArgs),
}

fn control_error(e: control_cmds::ControlCmdError) -> CliError {
    CliError::Usage(e.to_string())
}

/// Runs a controller command on the named compiled-in arm of 6 or 7 joints: Baxter through its
/// own generated type (the fast path), any other arm through the registry, at its DOF.
macro_rules! with_any_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &symdyn_generated::baxter_left::BaxterLeft;
            $body.map_err(control_error)
        } else {
            match symdyn_generated::robot(name) {
                None => Err(CliError::UnknownRobot(name.to_string())),
                Some(any) => match any.dof() {
                    6 => erased::Erased::<6>::new(any).and_then(|arm| {
                        let $r = &arm;
                        $body.map_err(control_error)
                    }),
                    7 => erased::Erased::<7>::new(any).and_then(|arm| {
                        let $r = &arm;
                        $body.map_err(control_error)
                    }),
                    n => Err(CliError::Usage(format!(
                        "robot `{name}` has {n} joints; the controller commands drive 6- and 7-joint arms"
                    ))),
                },
            }
        }
    }};
}

/// Runs a controller command on the named 7-joint robot: Baxter through its own generated type
/// (the fast path), any other compiled-in arm through the registry.
macro_rules! with_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &symdyn_generated::baxter_left::BaxterLeft;
            $body.map_err(control_error)
        } else {
            match symdyn_generated::robot(name) {
                None => Err(CliError::UnknownRobot(name.to_string())),
                Some(any) => match erased::Erased::<7>::new(any) {
                    Err(e) => Err(e),
                    Ok(arm) => {
                        let $r = &arm;
                        $body.map_err(control_error)
                    }
                },
            }
        }
    }};
}

/// Parses the flags of `symdyn simulate` (without the command name), exactly as the command
/// line does: the same defaults, checks and messages.
pub fn parse_simulate_args<I: IntoIterator<Item = String>>(
    flags: I,
) -> Result<SimulateArgs, CliError> {
    let argv = ["symdyn".to_string(), "simulate".to_string()]
        .into_iter()
        .chain(flags);
    match Cli::try_parse_from(argv) {
        Ok(Cli {
            command: Command::Simulate(a),
        }) => Ok(a),
        Ok(_) => Err(CliError::Usage("not a simulate command".into())),
        Err(e) => Err(CliError::Usage(
            e.render().to_string().trim_end().to_string(),
        )),
    }
}

/// One `symdyn simulate` run of the arm `args.robot` (a compiled-in 6- or 7-joint robot), as
/// the command runs it, returned instead of printed or written.
pub fn simulate(args: &SimulateArgs) -> Result<Simulation, CliError> {
    with_any_arm!(&args.robot, |r| control_cmds::simulate_columns(r, args))
}

/// Runs the command line of this process: parses the arguments, runs the command, prints an
/// error (exit status 2) if it fails.
pub fn run() -> ExitCode {
    // Like other Unix tools, end quietly when the reader of standard output goes away
    // (`symdyn eval … | head`), instead of panicking on a broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread is spawned.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Robots => source::list_robots(),
        Command::Generate { file, out, runtime } => {
            stats::generate(&file, out.as_deref(), &runtime)
        }
        Command::Stats { robot } => stats::stats(&robot),
        Command::Eval {
            robot,
            states,
            numeric,
            only,
        } => eval::eval(&robot, &states, numeric, only.as_deref()),
        Command::Bench {
            robot,
            json,
            millis,
        } => bench::bench(&robot, json, millis),
        Command::Simulate(a) => with_any_arm!(&a.robot, |r| control_cmds::simulate_cmd(r, &a)),
        Command::Reproduce(a) => with_arm!(&a.robot, |r| control_cmds::reproduce_cmd(r, &a)),
        Command::Sweep(a) => with_arm!(&a.robot, |r| control_cmds::sweep_cmd(r, &a)),
        Command::Robustness(a) => {
            with_any_arm!(&a.robot, |r| control_cmds::robustness_cmd(r, &a))
        }
        Command::Identify(a) => identify_cmd::identify_cmd(&a),
        Command::Excite(a) => excite_cmd::excite(&a),
        Command::Measure(a) => measure_cmd::measure(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
