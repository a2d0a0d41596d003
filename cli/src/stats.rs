//! `symdyn generate` and `symdyn stats`.

use std::fmt::Write as _;
use std::path::Path;

use symdyn_codegen::emit::EmitOptions;

use crate::CliError;
use crate::source::select;

/// Prints (or writes atomically) the generated module for a robot file.
pub fn generate(file: &Path, out: Option<&Path>, runtime: &str) -> Result<(), CliError> {
    let opts = EmitOptions {
        runtime: runtime.to_string(),
        source: source_label(file),
        ..EmitOptions::default()
    };
    let g = symdyn_codegen::generate_file(file, &opts)?;
    // Never silent, and never mixed into the code on standard output.
    for line in notices(&g.stats) {
        eprintln!("symdyn: {line}");
    }
    match out {
        None => crate::stdout::print(&g.code),
        Some(path) => {
            check_output_path(path, &[file])?;
            write_atomically(path, g.code.as_bytes())
        }
    }
}

/// Refuses an output path that would destroy something: an input of the command (the robot
/// file; `generate` reads nothing else of the user's that could be named), or an existing
/// path that is not a regular file (a directory, symlink, FIFO or device node would be
/// replaced by the rename, not written through).
pub fn check_output_path(path: &Path, inputs: &[&Path]) -> Result<(), CliError> {
    let refuse = |why: &str| CliError::Output {
        path: path.to_path_buf(),
        why: why.to_string(),
    };
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(source) => {
            return Err(CliError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        Ok(m) if m.is_dir() => return Err(refuse("is a directory; give a file name")),
        Ok(m) if m.file_type().is_symlink() => {
            return Err(refuse(
                "is a symbolic link; give the path of a regular file",
            ));
        }
        Ok(m) if !m.is_file() => {
            return Err(refuse(
                "is not a regular file (a FIFO, socket or device); symdyn writes only regular files",
            ));
        }
        Ok(_) => {}
    }
    let target = std::fs::canonicalize(path).ok();
    for input in inputs {
        if target.is_some() && std::fs::canonicalize(input).ok() == target {
            return Err(refuse(
                "is an input of this command; refusing to overwrite it",
            ));
        }
    }
    Ok(())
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

/// Writes to a temporary file beside `path`, then renames it into place.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let io = |source| CliError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(
        ".{}.tmp",
        path.file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default()
    ));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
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
