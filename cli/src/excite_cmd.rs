//! `symdyn excite`: designs an excitation trajectory (step one of identification) and writes it
//! as CSV, `t,q1..qn,qd1..qn,qdd1..qn`.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use symdyn_identify::{
    DEFAULT_HARMONICS, DEFAULT_RATE, ExciteOptions, JointRange, TrajectoryPoint, design_excitation,
};

use crate::CliError;
use symdyn_session::output::{Inputs, Outputs, stage};
use symdyn_session::select;

/// Arguments of `symdyn excite`.
#[derive(clap::Args)]
pub struct ExciteArgs {
    /// A compiled-in robot name or a robot file path.
    pub robot: String,
    /// Duration of the trajectory in seconds (one period of its Fourier series).
    #[arg(long)]
    pub duration: f64,
    /// The trajectory CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Harmonics of the Fourier series per joint.
    #[arg(long, default_value_t = DEFAULT_HARMONICS)]
    pub harmonics: usize,
    /// Seed of the search's random starts.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Sampling rate of the written trajectory (Hz).
    #[arg(long, default_value_t = DEFAULT_RATE)]
    pub rate: f64,
    /// Condition-number evaluations the search may spend.
    #[arg(long, default_value_t = 2000)]
    pub evaluations: usize,
    /// Safety margin: fraction of each position range (each end) and speed limit kept free.
    #[arg(long, default_value_t = 0.05)]
    pub margin: f64,
    /// Largest joint acceleration (rad/s², or m/s²), for every joint; default: none.
    #[arg(long)]
    pub max_acceleration: Option<f64>,
}

/// `symdyn excite`.
pub fn excite(a: &ExciteArgs) -> Result<(), CliError> {
    let sel = select(&a.robot)?;
    let mut inputs = Inputs::new();
    inputs.add_selected(&sel);
    let mut outputs = Outputs::new(inputs);
    outputs.file(&a.out)?;
    let robot = symdyn_session::select_regressor(&sel)?;
    let mut o = ExciteOptions::new(a.duration);
    o.harmonics = a.harmonics;
    o.seed = a.seed;
    o.rate = a.rate;
    o.evaluations = a.evaluations;
    o.margin = a.margin;
    o.acceleration_limit = a.max_acceleration;
    let start = Instant::now();
    let e = design_excitation(robot.as_ref(), &o)
        .map_err(|e| CliError::Usage(format!("excite: {e}")))?;
    let seconds = start.elapsed().as_secs_f64();
    let n = robot.dof();
    let staged = stage(&a.out, outputs.inputs(), |w| {
        write_trajectory(w, n, &e.trajectory)
    })?;
    let text = format!(
        "excite {}: {n} joints, {} base parameters, {} harmonics, period {} s\n\
         condition number {:.4} (best random start {:.4}), {} evaluations in {seconds:.2} s\n\
         wrote {} samples at {} Hz to {}\n{}",
        sel.model.name(),
        robot.base_count(),
        a.harmonics,
        e.series.period(),
        e.condition,
        e.initial_condition,
        e.evaluations,
        e.trajectory.len(),
        a.rate,
        a.out.display(),
        defaults_note(&e.ranges, &o),
    );
    // The report first: if standard output fails, the staged file is dropped, not left behind.
    crate::stdout::print(&text)?;
    staged.commit()
}

/// Which joints had no limit and what was used instead.
fn defaults_note(ranges: &[JointRange], o: &ExciteOptions) -> String {
    let joints = |f: fn(&JointRange) -> bool| -> String {
        let v: Vec<String> = (0..ranges.len())
            .filter(|&i| f(&ranges[i]))
            .map(|i| (i + 1).to_string())
            .collect();
        v.join(", ")
    };
    let mut s = String::new();
    let position = joints(|r| r.default_position);
    if !position.is_empty() {
        s += &format!(
            "no position limit on joints {position}: ±{:.4} rad (or m) about zero used\n",
            o.default_range
        );
    }
    let velocity = joints(|r| r.default_velocity);
    if !velocity.is_empty() {
        s += &format!(
            "no velocity limit on joints {velocity}: {} rad/s (or m/s) used\n",
            o.default_velocity
        );
    }
    s
}

fn write_trajectory(
    w: &mut dyn Write,
    n: usize,
    points: &[TrajectoryPoint],
) -> std::io::Result<()> {
    let mut header = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd"] {
        header.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    writeln!(w, "{}", header.join(","))?;
    let mut buf = ryu::Buffer::new();
    for p in points {
        w.write_all(buf.format(p.t).as_bytes())?;
        for v in p.q.iter().chain(&p.qd).chain(&p.qdd) {
            w.write_all(b",")?;
            w.write_all(buf.format(*v).as_bytes())?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
}
