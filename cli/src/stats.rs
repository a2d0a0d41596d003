//! `symdyn generate` and `symdyn stats`.

use std::fmt::Write as _;
use std::path::Path;

use symdyn_codegen::emit::EmitOptions;

use symdyn_session::output::{Inputs, Outputs, stage};

use crate::CliError;

/// Prints (or writes atomically) the generated module for a robot file.
pub fn generate(file: &Path, out: Option<&Path>, runtime: &str) -> Result<(), CliError> {
    let opts = EmitOptions {
        runtime: runtime.to_string(),
        source: source_label(file),
        ..EmitOptions::default()
    };
    let model = symdyn_codegen::model::load_robot_file(file)?;
    // The robot file and the URDF it points at, by identity: `-o` may be neither.
    let mut inputs = Inputs::new();
    inputs.add(file).add_model(&model);
    let mut outputs = Outputs::new(inputs);
    if let Some(path) = out {
        outputs.file(path)?;
    }
    let g = symdyn_codegen::generate_loaded(&model, file, &opts)?;
    // Never silent, and never mixed into the code on standard output.
    for line in notices(&g.stats) {
        eprintln!("symdyn: {line}");
    }
    match out {
        None => crate::stdout::print(&g.code),
        Some(path) => stage(path, outputs.inputs(), |w| w.write_all(g.code.as_bytes()))?.commit(),
    }
}

/// The source path as build.rs records it: relative to the folder holding `robots/`, so that
/// `symdyn generate generated/robots/x.toml` prints exactly what symdyn-generated compiles.
fn source_label(file: &Path) -> String {
    let parent = file.parent().and_then(|p| p.file_name());
    match (parent, file.file_name()) {
        (Some(dir), Some(name)) if dir == "robots" => format!("robots/{}", name.to_string_lossy()),
        _ => file.display().to_string(),
    }
}

/// The warnings and the singularity of a generation run, one line each.
fn notices(s: &symdyn_codegen::Stats) -> Vec<String> {
    let mut out: Vec<String> = s.warnings.iter().map(|w| w.to_string()).collect();
    if let Some(why) = &s.singularity {
        out.push(format!("{}: {why}", s.robot));
    }
    out
}

/// `symdyn stats`.
pub fn stats(robot: &str) -> Result<(), CliError> {
    crate::stdout::print(&symdyn_session::stats(robot)?.to_string())
}

/// `symdyn robots`.
pub fn list_robots() -> Result<(), CliError> {
    let mut o = format!("{:<20} {:>4}  source\n", "robot", "dof");
    for r in symdyn_session::robots() {
        let _ = writeln!(
            o,
            "{:<20} {:>4}  generated/{}",
            r.name(),
            r.dof(),
            r.source()
        );
    }
    crate::stdout::print(&o)
}
