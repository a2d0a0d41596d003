//! `symdyn generate` and `symdyn stats`.

use std::fmt::Write as _;
use std::path::Path;

use symdyn_codegen::emit::EmitOptions;

use symdyn_session::output::{Inputs, Outputs, stage};
use symdyn_session::select;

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
    let sel = select(robot)?;
    let opts = EmitOptions {
        source: sel.path.display().to_string(),
        ..EmitOptions::default()
    };
    let g = symdyn_codegen::generate(&sel.model, &opts)?;
    let s = &g.stats;
    let mut o = String::new();
    let _ = writeln!(o, "robot        {}", s.robot);
    let _ = writeln!(o, "source       {}", sel.path.display());
    let _ = writeln!(o, "dof          {}", s.dof);
    let _ = writeln!(
        o,
        "compiled in  {}",
        if sel.compiled.is_some() { "yes" } else { "no" }
    );
    let _ = writeln!(o, "graph nodes  {}", s.graph_nodes);
    let _ = writeln!(
        o,
        "expand time  {:.2} ms",
        s.expand_time.as_secs_f64() * 1e3
    );
    let _ = writeln!(
        o,
        "emit time    {:.2} ms (quote → syn → prettyplease)",
        s.emit_time.as_secs_f64() * 1e3
    );
    let _ = writeln!(o, "lines        {}", s.lines);
    let fd = match &s.singularity {
        None => "yes".to_string(),
        Some(why) => format!("no: {why}"),
    };
    let _ = writeln!(o, "forward dyn  {fd}");
    let drives = sel
        .model
        .joints()
        .iter()
        .filter(|j| !j.drive.is_none())
        .count();
    let _ = writeln!(o, "drive terms  {drives} of {} joints", s.dof);
    if !s.warnings.is_empty() {
        o.push('\n');
        let _ = writeln!(o, "warnings:");
        for w in &s.warnings {
            let _ = writeln!(o, "  {w}");
        }
    }
    o.push('\n');
    let _ = writeln!(
        o,
        "{:<30} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
        "function", "mul", "add", "div", "neg", "trig", "total"
    );
    for f in &s.functions {
        let c = f.ops;
        let _ = writeln!(
            o,
            "{:<30} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
            f.name,
            c.mul,
            c.add,
            c.div,
            c.neg,
            c.trig,
            c.total()
        );
    }
    jit_stats(&sel.model, &mut o);
    let base = &s.base_parameters;
    o.push('\n');
    let _ = writeln!(
        o,
        "base parameters: {} of {} (Y_b = columns {:?} of Y; π_b = K π):",
        base.count(),
        base.standard,
        base.columns
    );
    for (k, name) in base.names.iter().enumerate() {
        let _ = writeln!(o, "  {:>3}  {name}", k + 1);
    }
    if !s.provenance.steps.is_empty() {
        o.push('\n');
        let _ = writeln!(o, "notes:");
        for n in &s.provenance.steps {
            let _ = writeln!(o, "  {n}");
        }
    }
    crate::stdout::print(&o)
}

/// The JIT's compile time per function (the expansion compiled to native code at run time,
/// as `eval`, `bench` and Python's `load` do for a robot file), appended to `o`.
fn jit_stats(model: &symdyn_model::Model, o: &mut String) {
    let start = std::time::Instant::now();
    let e = symdyn_codegen::dynamics::expand(model);
    let expand = start.elapsed();
    o.push('\n');
    let jit = match symdyn_session::JitRobot::new(&e, "robot") {
        Ok(j) => j,
        Err(err) => {
            let _ = writeln!(o, "JIT          not available: {err}");
            return;
        }
    };
    let _ = writeln!(
        o,
        "JIT compile  {:.1} ms for {} functions (Cranelift; after the {:.1} ms expansion; \
         linking {:.2} ms)",
        jit.compile_time().as_secs_f64() * 1e3,
        jit.jit().len(),
        expand.as_secs_f64() * 1e3,
        jit.jit().finalize_time().as_secs_f64() * 1e3
    );
    let _ = writeln!(
        o,
        "{:<30} {:>7} {:>5} {:>10}",
        "JIT function", "ops", "parts", "compile ms"
    );
    for (f, j) in jit.functions() {
        let _ = writeln!(
            o,
            "{:<30} {:>7} {:>5} {:>10.2}",
            f.name(),
            j.ops(),
            j.parts(),
            j.compile_time().as_secs_f64() * 1e3
        );
    }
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
