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
    if json {
        let list: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                if let Some(isa) = r.instruction_set {
                    serde_json::json!({"name": r.name, "generated_ns": r.generated_ns, "numeric_ns": r.numeric_ns, "instruction_set": isa})
                } else if r.extra.is_empty() {
                    serde_json::json!({"name": r.name, "generated_ns": r.generated_ns, "numeric_ns": r.numeric_ns})
                } else {
                    let mut o = serde_json::Map::new();
                    o.insert("name".into(), r.name.clone().into());
                    for (k, v) in &r.extra {
                        o.insert((*k).into(), (*v).into());
                    }
                    serde_json::Value::Object(o)
                }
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
        "{:<30} {:>12} {:>12} {:>9}",
        "function", "generated", "numeric", "speed-up"
    );
    for r in rows {
        // Rows without a numeric counterpart (the latency percentiles) show none, not NaN.
        let (numeric, ratio) = if r.numeric_ns.is_finite() {
            (
                format!("{:.1}", r.numeric_ns),
                format!("{:.1}x", r.numeric_ns / r.generated_ns),
            )
        } else {
            ("-".to_string(), "-".to_string())
        };
        let name = match r.instruction_set {
            Some(isa) => format!("{} ({isa})", r.name),
            None => r.name.clone(),
        };
        let _ = writeln!(
            o,
            "{:<30} {:>12.1} {:>12} {:>9}",
            name, r.generated_ns, numeric, ratio
        );
    }
    crate::stdout::print(&o)
}
