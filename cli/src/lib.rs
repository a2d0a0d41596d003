//! `symdyn`: generate, inspect, evaluate and benchmark robot dynamics; run the delay experiments.
//!
//! The command is a thin shell over `symdyn-session`: each command parses its arguments,
//! makes one session call and writes the result (standard output, CSV, SVG figures, a staged
//! output folder). This library holds the commands; `main.rs` only calls [`run`].
//! [`parse_simulate_args`] is public so that a test can hold the command's defaults to the
//! session's [`symdyn_session::SimulateSettings::new`].

mod bench;
mod control_cmds;
mod eval;
mod excite_cmd;
mod identify_cmd;
mod measure_cmd;
mod stats;
mod stdout;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use control_cmds::SimulateArgs;
/// The error of every command (the session library's).
pub use symdyn_session::Error as CliError;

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
    match e {
        control_cmds::ControlCmdError::Session(e) => e,
        e => CliError::Usage(e.to_string()),
    }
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
        Command::Robots => stats::list_robots(),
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
        Command::Simulate(a) => control_cmds::simulate_cmd(&a).map_err(control_error),
        Command::Reproduce(a) => {
            symdyn_session::with_arm!(&a.robot, |r| control_cmds::reproduce_cmd(r, &a))
                .map_err(control_error)
        }
        Command::Sweep(a) => {
            symdyn_session::with_arm!(&a.robot, |r| control_cmds::sweep_cmd(r, &a))
                .map_err(control_error)
        }
        Command::Robustness(a) => {
            symdyn_session::with_any_arm!(&a.robot, |r| control_cmds::robustness_cmd(r, &a))
                .map_err(control_error)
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
