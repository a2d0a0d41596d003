//! `symdyn generate` and `symdyn stats`.

use std::io::Write;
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
    match out {
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(g.code.as_bytes())
                .map_err(|source| CliError::Io {
                    path: "<stdout>".into(),
                    source,
                })
        }
        Some(path) => write_atomically(path, g.code.as_bytes()),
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

/// `symdyn stats`.
pub fn stats(robot: &str) -> Result<(), CliError> {
    let sel = select(robot)?;
    let opts = EmitOptions {
        source: sel.path.display().to_string(),
        ..EmitOptions::default()
    };
    let g = symdyn_codegen::generate(&sel.model, &opts)?;
    let s = &g.stats;
    println!("robot        {}", s.robot);
    println!("source       {}", sel.path.display());
    println!("dof          {}", s.dof);
    println!(
        "compiled in  {}",
        if sel.compiled.is_some() { "yes" } else { "no" }
    );
    println!("graph nodes  {}", s.graph_nodes);
    println!("expand time  {:.2} ms", s.expand_time.as_secs_f64() * 1e3);
    println!(
        "emit time    {:.2} ms (quote → syn → prettyplease)",
        s.emit_time.as_secs_f64() * 1e3
    );
    println!("lines        {}", s.lines);
    println!();
    println!(
        "{:<22} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
        "function", "mul", "add", "div", "neg", "trig", "total"
    );
    for f in &s.functions {
        let o = f.ops;
        println!(
            "{:<22} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
            f.name,
            o.mul,
            o.add,
            o.div,
            o.neg,
            o.trig,
            o.total()
        );
    }
    if !s.provenance.steps.is_empty() {
        println!();
        println!("notes:");
        for n in &s.provenance.steps {
            println!("  {n}");
        }
    }
    Ok(())
}
