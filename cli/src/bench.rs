//! `symdyn bench`: the session's timings, printed as a table or JSON.

use std::fmt::Write as _;

use symdyn_session::bench::Bench;

use crate::CliError;

/// `symdyn bench`.
pub fn bench(robot: &str, json: bool, millis: u64) -> Result<(), CliError> {
    print_rows(&symdyn_session::bench::bench(robot, millis)?, json)
}

/// Prints the rows as JSON or as a table.
fn print_rows(b: &Bench, json: bool) -> Result<(), CliError> {
    let rows = &b.rows;
    // The JIT's and the interpreter's timings, where measured.
    let backends = |o: &mut serde_json::Map<String, serde_json::Value>,
                    r: &symdyn_session::bench::Row| {
        for (k, v) in [("jit_ns", r.jit_ns), ("interpreted_ns", r.interpreted_ns)] {
            if v.is_finite() {
                o.insert(k.into(), v.into());
            }
        }
    };
    if json {
        let list: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                let mut o = serde_json::Map::new();
                o.insert("name".into(), r.name.clone().into());
                if r.extra.is_empty() {
                    o.insert("generated_ns".into(), r.generated_ns.into());
                    o.insert("numeric_ns".into(), r.numeric_ns.into());
                    backends(&mut o, r);
                    if let Some(isa) = r.instruction_set {
                        o.insert("instruction_set".into(), isa.into());
                    }
                } else {
                    for (k, v) in &r.extra {
                        o.insert((*k).into(), (*v).into());
                    }
                }
                serde_json::Value::Object(o)
            })
            .collect();
        let text =
            serde_json::to_string_pretty(&list).map_err(|e| CliError::Usage(e.to_string()))?;
        return crate::stdout::print(&(text + "\n"));
    }
    let mut o = format!(
        "robot {} ({} joints), ns per call, best of 5 rounds, {} random states\n",
        b.robot, b.dof, b.states
    );
    let _ = writeln!(
        o,
        "{:<30} {:>12} {:>12} {:>12} {:>12} {:>9}",
        "function", "generated", b.jit_backend, "interpreted", "numeric", "speed-up"
    );
    // A missing figure (no numeric counterpart, a robot not compiled in) shows as `-`.
    let cell = |v: f64| {
        if v.is_finite() {
            format!("{v:.1}")
        } else {
            "-".to_string()
        }
    };
    for r in rows {
        // The speed-up of the fastest measured code over the numeric reference.
        let fastest = if r.generated_ns.is_finite() {
            r.generated_ns
        } else {
            r.jit_ns
        };
        let ratio = if r.numeric_ns.is_finite() && fastest.is_finite() {
            format!("{:.1}x", r.numeric_ns / fastest)
        } else {
            "-".to_string()
        };
        let name = match r.instruction_set {
            Some(isa) => format!("{} ({isa})", r.name),
            None => r.name.clone(),
        };
        let _ = writeln!(
            o,
            "{:<30} {:>12} {:>12} {:>12} {:>12} {:>9}",
            name,
            cell(r.generated_ns),
            cell(r.jit_ns),
            cell(r.interpreted_ns),
            cell(r.numeric_ns),
            ratio
        );
    }
    crate::stdout::print(&o)
}
