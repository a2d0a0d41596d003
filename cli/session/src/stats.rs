//! `symdyn stats`: what generating a robot gives (op counts per function, graph size, times,
//! base parameters, what a URDF reduction did) and what the JIT makes of the same expansion, as
//! a value whose `Display` is the report the command prints.

use std::fmt;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use symdyn_codegen::emit::EmitOptions;

use crate::{Error, JitRobot, select};

/// The report of `symdyn stats` on one robot.
#[derive(Debug)]
pub struct StatsReport {
    /// Where the robot came from (the robot file, or the compiled-in robot's source).
    pub source: PathBuf,
    /// Whether the robot is compiled into this build.
    pub compiled: bool,
    /// How many joints carry drive terms (armature or friction).
    pub drives: usize,
    /// The generator's figures.
    pub stats: symdyn_codegen::Stats,
    /// The JIT's compile times for the same expansion.
    pub jit: JitReport,
}

/// What the JIT does with a robot's expansion.
#[derive(Debug)]
pub enum JitReport {
    /// Every catalogue function compiled.
    Compiled {
        /// The symbolic expansion that precedes compilation.
        expand: Duration,
        /// Lowering and compiling all functions.
        compile: Duration,
        /// Linking (finalizing) the module.
        link: Duration,
        /// One row per function.
        functions: Vec<JitFunctionRow>,
    },
    /// The JIT cannot run here (for example an unsupported target): why.
    Unavailable(String),
}

/// One JIT-compiled function.
#[derive(Debug)]
pub struct JitFunctionRow {
    /// The catalogue name.
    pub name: &'static str,
    /// Graph operations lowered.
    pub ops: usize,
    /// Parts the function was split into.
    pub parts: usize,
    /// Time to compile it.
    pub compile: Duration,
}

/// Generates `robot` (a compiled-in name or a robot file), compiles its expansion with the JIT,
/// and gathers both sets of figures.
pub fn stats(robot: &str) -> Result<StatsReport, Error> {
    let sel = select(robot)?;
    let opts = EmitOptions {
        source: sel.path.display().to_string(),
        ..EmitOptions::default()
    };
    let g = symdyn_codegen::generate(&sel.model, &opts)?;
    let drives = sel
        .model
        .joints()
        .iter()
        .filter(|j| !j.drive.is_none())
        .count();
    Ok(StatsReport {
        source: sel.path.clone(),
        compiled: sel.compiled.is_some(),
        drives,
        stats: g.stats,
        jit: jit_report(&sel.model),
    })
}

/// The JIT's compile time per function (the expansion compiled to native code at run time, as
/// `eval`, `bench` and Python's `load` do for a robot file).
fn jit_report(model: &symdyn_model::Model) -> JitReport {
    let start = Instant::now();
    let e = symdyn_codegen::dynamics::expand(model);
    let expand = start.elapsed();
    match JitRobot::new(&e, "robot") {
        Ok(jit) => JitReport::Compiled {
            expand,
            compile: jit.compile_time(),
            link: jit.jit().finalize_time(),
            functions: jit
                .functions()
                .map(|(f, j)| JitFunctionRow {
                    name: f.name(),
                    ops: j.ops(),
                    parts: j.parts(),
                    compile: j.compile_time(),
                })
                .collect(),
        },
        Err(err) => JitReport::Unavailable(err.to_string()),
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

impl StatsReport {
    fn fmt_header(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.stats;
        writeln!(f, "robot        {}", s.robot)?;
        writeln!(f, "source       {}", self.source.display())?;
        writeln!(f, "dof          {}", s.dof)?;
        let compiled = if self.compiled { "yes" } else { "no" };
        writeln!(f, "compiled in  {compiled}")?;
        writeln!(f, "graph nodes  {}", s.graph_nodes)?;
        writeln!(f, "expand time  {:.2} ms", ms(s.expand_time))?;
        let emit = ms(s.emit_time);
        writeln!(f, "emit time    {emit:.2} ms (quote → syn → prettyplease)")?;
        writeln!(f, "lines        {}", s.lines)?;
        match &s.singularity {
            None => writeln!(f, "forward dyn  yes")?,
            Some(why) => writeln!(f, "forward dyn  no: {why}")?,
        }
        writeln!(f, "drive terms  {} of {} joints", self.drives, s.dof)?;
        if !s.warnings.is_empty() {
            writeln!(f, "\nwarnings:")?;
            for w in &s.warnings {
                writeln!(f, "  {w}")?;
            }
        }
        Ok(())
    }

    fn fmt_functions(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "\n{:<30} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
            "function", "mul", "add", "div", "neg", "trig", "total"
        )?;
        for func in &self.stats.functions {
            let c = func.ops;
            writeln!(
                f,
                "{:<30} {:>6} {:>6} {:>5} {:>5} {:>5} {:>7}",
                func.name,
                c.mul,
                c.add,
                c.div,
                c.neg,
                c.trig,
                c.total()
            )?;
        }
        Ok(())
    }

    fn fmt_jit(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (expand, compile, link, functions) = match &self.jit {
            JitReport::Unavailable(why) => {
                return writeln!(f, "\nJIT          not available: {why}");
            }
            JitReport::Compiled {
                expand,
                compile,
                link,
                functions,
            } => (expand, compile, link, functions),
        };
        writeln!(
            f,
            "\nJIT compile  {:.1} ms for {} functions (Cranelift; after the {:.1} ms expansion; \
             linking {:.2} ms)",
            ms(*compile),
            functions.len(),
            ms(*expand),
            ms(*link)
        )?;
        let head = ("JIT function", "ops", "parts", "compile ms");
        writeln!(
            f,
            "{:<30} {:>7} {:>5} {:>10}",
            head.0, head.1, head.2, head.3
        )?;
        for row in functions {
            let t = ms(row.compile);
            writeln!(
                f,
                "{:<30} {:>7} {:>5} {t:>10.2}",
                row.name, row.ops, row.parts
            )?;
        }
        Ok(())
    }

    fn fmt_base_and_notes(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let base = &self.stats.base_parameters;
        writeln!(
            f,
            "\nbase parameters: {} of {} (Y_b = columns {:?} of Y; π_b = K π):",
            base.count(),
            base.standard,
            base.columns
        )?;
        for (k, name) in base.names.iter().enumerate() {
            writeln!(f, "  {:>3}  {name}", k + 1)?;
        }
        let steps = &self.stats.provenance.steps;
        if !steps.is_empty() {
            writeln!(f, "\nnotes:")?;
            for n in steps {
                writeln!(f, "  {n}")?;
            }
        }
        Ok(())
    }
}

impl fmt::Display for StatsReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_header(f)?;
        self.fmt_functions(f)?;
        self.fmt_jit(f)?;
        self.fmt_base_and_notes(f)
    }
}
