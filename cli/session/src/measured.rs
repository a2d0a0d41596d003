//! Readers of measured samples for `symdyn identify`: the `eval` states schema with a `tau`
//! per state (JSON), or CSV with a header naming the columns `q1…qn, qd1…qn, qdd1…qn,
//! tau1…taun` in any order (and optionally `t`, ignored).
//!
//! Every error names the file, the state index or CSV row (and its line), and the field.

use std::io::Read;
use std::path::Path;

use serde_json::{Map, Value};
use symdyn_identify::Field;
use symdyn_identify::Sample;

use crate::Error;
use crate::states::{Item, MAX_STATES_FILE_BYTES, stream_states};

/// The two formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `{"states": [{"q", "qd", "qdd", "tau"}, …]}`.
    Json,
    /// A header row, then one sample per row.
    Csv,
}

/// Reads the samples of an `n`-joint arm from `path` (JSON or CSV: by the extension, else by
/// the first character, `{` for JSON). At least one sample is required.
pub fn read_samples(path: &Path, n: usize) -> Result<Vec<Sample>, Error> {
    let bad = |what: String| Error::States {
        path: path.to_path_buf(),
        what,
    };
    let format = detect(path)?;
    let samples = match format {
        Format::Json => read_json(path, n)?,
        Format::Csv => read_csv(path, n)?,
    };
    if samples.is_empty() {
        return Err(bad(match format {
            Format::Json => "`states` is empty: no samples".into(),
            Format::Csv => "no data rows after the header: no samples".into(),
        }));
    }
    Ok(samples)
}

/// Picks the format; an empty file is an error here.
fn detect(path: &Path) -> Result<Format, Error> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut head = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(4096)
        .read_to_end(&mut head)
        .map_err(io)?;
    let first = head.iter().find(|b| !b.is_ascii_whitespace());
    let Some(&first) = first else {
        return Err(Error::States {
            path: path.to_path_buf(),
            what: "empty file: no samples".into(),
        });
    };
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    Ok(match ext.as_deref() {
        Some("csv") => Format::Csv,
        Some("json") => Format::Json,
        _ if first == b'{' => Format::Json,
        _ => Format::Csv,
    })
}

fn read_json(path: &Path, n: usize) -> Result<Vec<Sample>, Error> {
    let mut out = Vec::new();
    stream_states(path, n, &mut |item| {
        if let Item::State(i, s, obj) = item {
            let tau = tau_of(path, n, i, &obj)?;
            out.push(Sample {
                q: s.q,
                qd: s.qd,
                qdd: s.qdd,
                tau,
            });
        }
        Ok(())
    })?;
    Ok(out)
}

/// The `tau` of state `i`, checked like the reader checks `q`, `qd`, `qdd`.
fn tau_of(path: &Path, n: usize, i: usize, obj: &Map<String, Value>) -> Result<Vec<f64>, Error> {
    let bad = |what: String| Error::States {
        path: path.to_path_buf(),
        what,
    };
    let v = obj.get("tau").ok_or_else(|| {
        bad(format!(
            "states[{i}]: missing field `tau` (the measured torques)"
        ))
    })?;
    let arr = v
        .as_array()
        .ok_or_else(|| bad(format!("states[{i}].tau: expected a list of {n} numbers")))?;
    if arr.len() != n {
        return Err(bad(format!(
            "states[{i}].tau: expected {n} numbers, found {}",
            arr.len()
        )));
    }
    arr.iter()
        .enumerate()
        .map(|(j, x)| match x.as_f64() {
            Some(f) if f.is_finite() => Ok(f),
            _ => Err(bad(format!(
                "states[{i}].tau[{j}]: expected a finite number, found {x}"
            ))),
        })
        .collect()
}

/// What a CSV column holds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Column {
    /// `field` of joint `joint` (0-based).
    Value(Field, usize),
    /// Time, ignored.
    Time,
}

/// `q3` → (q, 2); `t` → time; anything else (including `q0` or `q8` on a 7-joint arm) → None.
fn parse_column(name: &str, n: usize) -> Option<Column> {
    let name = name.trim();
    if name == "t" {
        return Some(Column::Time);
    }
    let split = name.find(|c: char| c.is_ascii_digit())?;
    let (field, joint) = name.split_at(split);
    let field = Field::ALL.into_iter().find(|f| f.name() == field)?;
    let joint: usize = joint.parse().ok()?;
    (1..=n)
        .contains(&joint)
        .then_some(Column::Value(field, joint - 1))
}

fn read_csv(path: &Path, n: usize) -> Result<Vec<Sample>, Error> {
    let bad = |what: String| Error::States {
        path: path.to_path_buf(),
        what,
    };
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(file.take(MAX_STATES_FILE_BYTES)));
    let header = reader
        .headers()
        .map_err(|e| bad(format!("header: {e}")))?
        .clone();
    let columns = csv_columns(&header, n).map_err(bad)?;
    let mut out = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("row {}: {e}", row + 1)))?;
        let line = record.position().map_or(row + 2, |p| p.line() as usize);
        if record.len() != columns.len() {
            return Err(bad(format!(
                "row {} (line {line}): {} values, expected {} (one per header column)",
                row + 1,
                record.len(),
                columns.len()
            )));
        }
        let mut s = Sample {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
        };
        for ((text, col), name) in record.iter().zip(&columns).zip(header.iter()) {
            let Column::Value(field, j) = *col else {
                continue;
            };
            let x = text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                bad(format!(
                    "row {} (line {line}), column `{name}`: expected a finite number, found `{text}`",
                    row + 1
                ))
            })?;
            let slot = match field {
                Field::Q => &mut s.q,
                Field::Qd => &mut s.qd,
                Field::Qdd => &mut s.qdd,
                Field::Tau => &mut s.tau,
            };
            slot[j] = x;
        }
        out.push(s);
    }
    Ok(out)
}

/// The meaning of each header column; every `q1…tau{n}` exactly once, `t` at most once.
fn csv_columns(header: &csv::StringRecord, n: usize) -> Result<Vec<Column>, String> {
    let mut columns = Vec::with_capacity(header.len());
    for name in header.iter() {
        let col = parse_column(name, n).ok_or_else(|| {
            format!(
                "header: unknown column `{name}` (expected q1…q{n}, qd1…qd{n}, qdd1…qdd{n}, tau1…tau{n} and optionally t)"
            )
        })?;
        if columns.contains(&col) {
            return Err(format!("header: column `{name}` appears twice"));
        }
        columns.push(col);
    }
    for field in Field::ALL {
        for j in 0..n {
            if !columns.contains(&Column::Value(field, j)) {
                return Err(format!("header: missing column `{field}{}`", j + 1));
            }
        }
    }
    Ok(columns)
}
