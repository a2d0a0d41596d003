//! `symdyn identify`: base parameters (and friction) from measured torques.
//!
//! Parses the arguments, reads the two sample files ([`crate::measured`]), makes the one
//! library call [`symdyn_identify::identify`] and writes the result: `--out` as JSON (staged
//! and renamed into place, after every input has been read, the identification has
//! succeeded and the table is printed, so that a failure writes nothing), a table on standard output and the warnings
//! on standard error.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;

use symdyn_identify::{DataSet, work};
use symdyn_identify::{DriveTerms, Friction, Identification, IdentifyError, Options, identify};

use crate::CliError;
use symdyn_session::measured::read_samples;
use symdyn_session::output::{Inputs, Outputs, stage};
use symdyn_session::select;
use symdyn_session::select_regressor;

/// A friction term to identify with the base parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrictionTerm {
    /// Viscous: a coefficient per joint times q̇.
    Viscous,
    /// Coulomb: a coefficient per joint times sign(q̇).
    Coulomb,
    /// Armature: a reflected rotor inertia per joint times q̈.
    Armature,
}

/// Arguments of `symdyn identify`.
#[derive(Debug, clap::Args)]
pub struct IdentifyArgs {
    /// A compiled-in robot name or a robot file path.
    pub robot: String,
    /// Training samples: the `eval` states schema with a `tau` per state (JSON), or CSV with
    /// the columns q1…qn, qd1…qn, qdd1…qn, tau1…taun (any order; `t` allowed).
    #[arg(long)]
    pub data: PathBuf,
    /// Validation samples, in either format: the RMS torque error of the identified model on
    /// data it was not fitted to.
    #[arg(long)]
    pub validate: PathBuf,
    /// Drive terms to identify too, comma-separated: viscous, coulomb, armature.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub friction: Vec<FrictionTerm>,
    /// Write the identification (JSON) to this file.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write a robot file (DH robot files only) whose figures are physically consistent
    /// and reproduce the identified base parameters; its header states the residual.
    #[arg(long)]
    pub robot_file: Option<PathBuf>,
}

/// `symdyn identify`.
pub fn identify_cmd(args: &IdentifyArgs) -> Result<(), CliError> {
    let sel = select(&args.robot)?;
    // Every input by identity; `--out` and `--robot-file` are neither an input nor each other.
    let mut inputs = Inputs::new();
    inputs
        .add_selected(&sel)
        .add(&args.data)
        .add(&args.validate);
    let mut outputs = Outputs::new(inputs);
    outputs.file(&args.out)?;
    if let Some(rf) = &args.robot_file {
        outputs.file(rf)?;
    }
    let n = sel.model.dof();
    let same = same_file(&args.data, &args.validate);
    let train = read_samples(&args.data, n)?;
    // One file given twice is read once (a pipe could not be read again).
    let validate = if same {
        train.clone()
    } else {
        read_samples(&args.validate, n)?
    };
    let robot = select_regressor(&sel)?;
    let options = Options {
        friction: Friction {
            viscous: args.friction.contains(&FrictionTerm::Viscous),
            coulomb: args.friction.contains(&FrictionTerm::Coulomb),
            armature: args.friction.contains(&FrictionTerm::Armature),
        },
        known_drive: sel
            .model
            .joints()
            .iter()
            .map(|j| DriveTerms {
                armature: j.drive.armature,
                viscous: j.drive.viscous,
                coulomb: j.drive.coulomb,
            })
            .collect(),
        ..Options::default()
    };
    let bar = progress_bar(work(&train, &validate));
    let id = identify(robot.as_ref(), &train, &validate, &options, &mut |k| {
        bar.set_position(k as u64)
    })
    .map_err(|e| identify_error(e, args, &train, &validate))?;
    bar.finish_and_clear();
    let mut json = serde_json::to_string_pretty(&id).map_err(|e| CliError::Output {
        path: args.out.clone(),
        why: e.to_string(),
    })?;
    json.push('\n');
    // The robot file first: it is the step that can refuse (a URDF robot file), and then
    // nothing at all is written.
    let robot_file = match &args.robot_file {
        Some(rf) => {
            let pi_b: Vec<f64> = id.base_parameters.iter().map(|p| p.value).collect();
            let data = [args.data.as_path(), args.validate.as_path()];
            Some(symdyn_session::stage_identified_robot_file(
                &sel,
                robot.as_ref(),
                &pi_b,
                &id.friction,
                &data,
                outputs.inputs(),
                rf,
            )?)
        }
        None => None,
    };
    let staged = stage(&args.out, outputs.inputs(), |w| {
        w.write_all(json.as_bytes())
    })?;
    if same {
        eprintln!(
            "warning: --validate {} is the --data file: the validation RMS is measured on the \
             training samples, not on unseen data",
            args.validate.display()
        );
    }
    for w in &id.warnings {
        eprintln!("warning: {w}");
    }
    // The report first: if standard output fails, the staged files are dropped, not left
    // behind.
    crate::stdout::print(&table(&id))?;
    staged.commit()?;
    eprintln!("wrote {}", args.out.display());
    if let Some((file, note)) = robot_file {
        file.commit()?;
        eprint!("{note}");
    }
    Ok(())
}

/// A progress bar on standard error for runs long enough to want one, and only on a terminal.
fn progress_bar(total: usize) -> indicatif::ProgressBar {
    if total < 20_000 || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message("identify");
    bar
}

/// Whether `a` and `b` name one file (by its canonical path: `x.csv` and `./x.csv` too).
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// The sample holding the number of largest magnitude: `(its index, field, joint, value)`.
fn largest(samples: &[symdyn_identify::Sample]) -> Option<(usize, &'static str, usize, f64)> {
    let mut best: Option<(usize, &'static str, usize, f64)> = None;
    for (i, s) in samples.iter().enumerate() {
        for (field, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("tau", &s.tau)] {
            for (j, &x) in v.iter().enumerate() {
                if best.is_none_or(|b| x.abs() > b.3.abs()) {
                    best = Some((i, field, j, x));
                }
            }
        }
    }
    best
}

/// Errors about a sample name the file it came from; an overflow names the file, sample and
/// column of the largest number in the data (the likely cause).
fn identify_error(
    e: IdentifyError,
    args: &IdentifyArgs,
    train: &[symdyn_identify::Sample],
    validate: &[symdyn_identify::Sample],
) -> CliError {
    let file = |set: DataSet| match set {
        DataSet::Train => &args.data,
        DataSet::Validate => &args.validate,
    };
    match &e {
        IdentifyError::Data { set, source } => CliError::States {
            path: file(*set).clone(),
            what: source.to_string(),
        },
        IdentifyError::RegressorNotFinite { set, index } => CliError::States {
            path: file(*set).clone(),
            what: format!(
                "sample {}: the robot's base regressor is not finite there",
                index + 1
            ),
        },
        IdentifyError::NotFinite => {
            let (t, v) = (largest(train), largest(validate));
            let (set, (i, field, j, x)) = match (t, v) {
                (Some(t), Some(v)) if v.3.abs() > t.3.abs() => (DataSet::Validate, v),
                (Some(t), _) => (DataSet::Train, t),
                (None, Some(v)) => (DataSet::Validate, v),
                (None, None) => return CliError::Identify(e),
            };
            CliError::States {
                path: file(set).clone(),
                what: format!(
                    "the identified parameters are not finite: the data overflow double \
                     precision in the least squares; the largest number is {x:e} in sample {} \
                     (`{field}{}`)",
                    i + 1,
                    j + 1
                ),
            }
        }
        _ => CliError::Identify(e),
    }
}

/// Longest parameter name printed in full in the table.
const NAME_WIDTH: usize = 40;

fn name_cell(name: &str) -> String {
    if name.chars().count() <= NAME_WIDTH {
        return name.to_string();
    }
    let mut s: String = name.chars().take(NAME_WIDTH - 1).collect();
    s.push('…');
    s
}

/// Six significant digits: fixed-point between 10⁻³ and 10⁵, else in e-notation.
fn number(x: Option<f64>) -> String {
    let Some(x) = x else {
        return "-".into();
    };
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.5e}")
    }
}

/// The short table: name, identified value, standard deviation, the robot file's value.
fn table(id: &Identification) -> String {
    let width = id
        .base_parameters
        .iter()
        .map(|p| name_cell(&p.name).chars().count())
        .max()
        .unwrap_or(4)
        .max(9);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<width$}  {:>14}  {:>13}  {:>14}",
        "parameter", "identified", "std dev", "nominal"
    );
    for p in &id.base_parameters {
        let value = if p.identified {
            number(Some(p.value))
        } else {
            "not identified".into()
        };
        let _ = writeln!(
            o,
            "{:<width$}  {:>14}  {:>13}  {:>14}",
            name_cell(&p.name),
            value,
            number(p.std_dev),
            number(Some(p.nominal))
        );
    }
    if !id.friction.is_empty() {
        for f in &id.friction {
            for (label, c) in [("fv", &f.viscous), ("fc", &f.coulomb), ("ia", &f.armature)] {
                let Some(c) = c else { continue };
                let value = if c.identified {
                    number(Some(c.value))
                } else {
                    "not identified".into()
                };
                let _ = writeln!(
                    o,
                    "{:<width$}  {:>14}  {:>13}  {:>14}",
                    format!("{label}{}", f.joint),
                    value,
                    number(c.std_dev),
                    "-"
                );
            }
        }
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "unknowns {}  rank {}  condition number {}",
        id.n_base_parameters,
        id.rank,
        number(id.condition_number)
    );
    let _ = writeln!(
        o,
        "rms train {} N·m ({} samples)  rms validate {} N·m ({} samples)",
        number(Some(id.rms_train)),
        id.samples_train,
        number(id.rms_validate),
        id.samples_validate
    );
    o
}
