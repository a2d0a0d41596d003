//! `symdyn measure`: synthetic measurements along a trajectory, the stand-in for running the
//! excitation on the arm. Reads `t,q1..qn,qd1..qn,qdd1..qn` (t optional) and writes the same
//! columns plus `tau1..taun`: the robot's inverse dynamics and joint friction plus Gaussian
//! noise.

use std::io::Write;
use std::path::{Path, PathBuf};

use symdyn_identify::{MAX_SAMPLES, TrajectoryPoint};
use symdyn_identify::{Measurement, ModelTorques, RobotTorques, TorqueModel, synthesize};

use crate::CliError;
use symdyn_session::input::Bounded;
use symdyn_session::output::{Inputs, Outputs, stage};
use symdyn_session::select;
use symdyn_session::states::MAX_STATES_FILE_BYTES;

/// Arguments of `symdyn measure`.
#[derive(clap::Args)]
pub struct MeasureArgs {
    /// A compiled-in robot name or a robot file path: the "true" robot.
    pub robot: String,
    /// Trajectory CSV with columns `q1..qn, qd1..qn, qdd1..qn` and optionally `t`
    /// (as `symdyn excite` writes).
    #[arg(long)]
    pub trajectory: PathBuf,
    /// Standard deviation of the torque noise (N·m, or N for prismatic joints); 0 for exact
    /// torques.
    #[arg(long)]
    pub noise: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The data CSV to write (the trajectory's columns plus `tau1..taun`).
    #[arg(long)]
    pub out: PathBuf,
}

/// `symdyn measure`.
pub fn measure(a: &MeasureArgs) -> Result<(), CliError> {
    let sel = select(&a.robot)?;
    let mut inputs = Inputs::new();
    inputs.add_selected(&sel).add(&a.trajectory);
    let mut outputs = Outputs::new(inputs);
    outputs.file(&a.out)?;
    if !(a.noise.is_finite() && a.noise >= 0.0) {
        return Err(CliError::Usage(format!(
            "--noise {}: must be a finite number ≥ 0",
            a.noise
        )));
    }
    let n = sel.model.dof();
    let (points, has_t) = read_trajectory(&a.trajectory, n)?;
    let model: Box<dyn TorqueModel> = match sel.compiled {
        Some(r) => Box::new(RobotTorques(r)),
        None => Box::new(ModelTorques(&sel.model)),
    };
    let data =
        synthesize(model.as_ref(), &points, a.noise, a.seed).map_err(|e| CliError::States {
            path: a.trajectory.clone(),
            what: e.to_string(),
        })?;
    let staged = stage(&a.out, outputs.inputs(), |w| write_data(w, n, has_t, &data))?;
    // The report first: if standard output fails, the staged file is dropped, not left behind.
    crate::stdout::print(&format!(
        "measure {}: {} samples, torque noise σ = {} (seed {}), wrote {}\n",
        sel.model.name(),
        data.len(),
        a.noise,
        a.seed,
        a.out.display()
    ))?;
    staged.commit()
}

/// The columns of a trajectory file: where `t` is, and where each of q, q̇, q̈ of each joint is.
struct Columns {
    t: Option<usize>,
    /// `[q, qd, qdd][joint]` → column index.
    state: [Vec<usize>; 3],
    names: Vec<String>,
}

fn columns(path: &Path, header: &csv::StringRecord, n: usize) -> Result<Columns, CliError> {
    let bad = |what: String| CliError::States {
        path: path.to_path_buf(),
        what,
    };
    let names: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
    let mut expected = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd"] {
        expected.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    for (c, name) in names.iter().enumerate() {
        if !expected.contains(name) {
            return Err(bad(format!(
                "header, column {}: unknown column `{name}` (expected t, q1..q{n}, qd1..qd{n}, qdd1..qdd{n})",
                c + 1
            )));
        }
        if names[..c].contains(name) {
            return Err(bad(format!("header: column `{name}` appears twice")));
        }
    }
    let find = |name: &str| names.iter().position(|h| h == name);
    let mut state: [Vec<usize>; 3] = Default::default();
    for (k, prefix) in ["q", "qd", "qdd"].iter().enumerate() {
        for i in 1..=n {
            let name = format!("{prefix}{i}");
            let c = find(&name).ok_or_else(|| {
                bad(format!(
                    "header: missing column `{name}` (the robot has {n} joints)"
                ))
            })?;
            state[k].push(c);
        }
    }
    Ok(Columns {
        t: find("t"),
        state,
        names,
    })
}

/// Reads a trajectory CSV; every error names the file, the line and the column.
fn read_trajectory(path: &Path, n: usize) -> Result<(Vec<TrajectoryPoint>, bool), CliError> {
    let bad = |what: String| CliError::States {
        path: path.to_path_buf(),
        what,
    };
    let file = std::fs::File::open(path).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    // Bounded like identify's readers: `/dev/zero` has no newline and would grow one record
    // without end.
    let mut reader =
        csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(std::io::BufReader::new(Bounded::lines(
                file,
                MAX_STATES_FILE_BYTES,
            )));
    let header = reader
        .headers()
        .map_err(|e| bad(format!("header: {e}")))?
        .clone();
    let cols = columns(path, &header, n)?;
    let mut points = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| bad(format!("line {line}: {e}")))?;
        if points.len() >= MAX_SAMPLES {
            return Err(bad(format!("more than {MAX_SAMPLES} samples")));
        }
        let value = |c: usize| -> Result<f64, CliError> {
            let text = record.get(c).unwrap_or("").trim();
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(bad(format!(
                    "line {line}, column `{}`: `{text}` is not finite",
                    cols.names[c]
                ))),
                Err(_) => Err(bad(format!(
                    "line {line}, column `{}`: `{text}` is not a number",
                    cols.names[c]
                ))),
            }
        };
        let get = |k: usize| -> Result<Vec<f64>, CliError> {
            cols.state[k].iter().map(|&c| value(c)).collect()
        };
        let t = match cols.t {
            Some(c) => value(c)?,
            None => row as f64,
        };
        points.push(TrajectoryPoint {
            t,
            q: get(0)?,
            qd: get(1)?,
            qdd: get(2)?,
        });
    }
    if points.is_empty() {
        return Err(bad("no samples (a header and no rows)".into()));
    }
    Ok((points, cols.t.is_some()))
}

fn write_data(
    w: &mut dyn Write,
    n: usize,
    has_t: bool,
    data: &[Measurement],
) -> std::io::Result<()> {
    let mut header: Vec<String> = if has_t { vec!["t".into()] } else { Vec::new() };
    for prefix in ["q", "qd", "qdd", "tau"] {
        header.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    writeln!(w, "{}", header.join(","))?;
    let mut buf = ryu::Buffer::new();
    for m in data {
        let mut first = true;
        let values = has_t
            .then_some(&m.t)
            .into_iter()
            .chain(&m.q)
            .chain(&m.qd)
            .chain(&m.qdd)
            .chain(&m.tau);
        for v in values {
            if !first {
                w.write_all(b",")?;
            }
            first = false;
            w.write_all(buf.format(*v).as_bytes())?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
}
