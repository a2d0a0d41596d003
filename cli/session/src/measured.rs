//! Readers of measured samples for `symdyn identify`: the `eval` states schema with a `tau`
//! per state (JSON), or CSV with a header naming the columns `q1…qn, qd1…qn, qdd1…qn,
//! tau1…taun` in any order (and optionally `t`: checked to be a number, otherwise unused).
//!
//! Every error names the file, the state index or CSV row (and its line), and the field.

use std::io::Read;
use std::path::Path;

use serde_json::{Map, Value};
use symdyn_identify::Field;
use symdyn_identify::Sample;

use crate::Error;
use crate::input::Bounded;
use crate::states::{Item, MAX_STATES_FILE_BYTES, stream_states_from};

/// The two formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `{"states": [{"q", "qd", "qdd", "tau"}, …]}`.
    Json,
    /// A header row, then one sample per row.
    Csv,
}

/// The most samples one file may hold (10⁷, as `symdyn_identify::MAX_SAMPLES`):
/// checked before each sample is stored, so that memory stays bounded whatever the input.
pub const MAX_SAMPLES: usize = symdyn_identify::MAX_SAMPLES;

/// Reads the samples of an `n`-joint arm from `path` (JSON or CSV: by the extension, else by
/// the first character, `{` for JSON). At least one sample is required, at most
/// [`MAX_SAMPLES`]. The file is opened and read once, so a pipe works (`--data /dev/stdin`).
pub fn read_samples(path: &Path, n: usize) -> Result<Vec<Sample>, Error> {
    read_samples_capped(path, n, MAX_SAMPLES)
}

/// [`read_samples`] with a cap of `cap` samples (the tests use a small one).
fn read_samples_capped(path: &Path, n: usize, cap: usize) -> Result<Vec<Sample>, Error> {
    let bad = |what: String| Error::States {
        path: path.to_path_buf(),
        what,
    };
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let (head, reader) = crate::input::peek(crate::input::open(path)?, 4096).map_err(io)?;
    let format = detect(path, &head)?;
    let samples = match format {
        Format::Json => read_json(reader, path, n, cap)?,
        Format::Csv => read_csv(reader, path, n, cap)?,
    };
    if samples.is_empty() {
        return Err(bad(match format {
            Format::Json => "`states` is empty: no samples".into(),
            Format::Csv => "no data rows after the header: no samples".into(),
        }));
    }
    Ok(samples)
}

/// Picks the format from the extension or the file's first bytes `head`; an empty file is an
/// error here.
fn detect(path: &Path, head: &[u8]) -> Result<Format, Error> {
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

/// The error for one sample more than `cap`.
fn too_many(path: &Path, cap: usize) -> Error {
    Error::States {
        path: path.to_path_buf(),
        what: format!("more than {cap} samples (the limit of one file)"),
    }
}

fn read_json(reader: impl Read, path: &Path, n: usize, cap: usize) -> Result<Vec<Sample>, Error> {
    let mut out = Vec::new();
    stream_states_from(reader, path, n, &mut |item| {
        if let Item::State(i, s, obj) = item {
            if out.len() >= cap {
                return Err(too_many(path, cap));
            }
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
    /// Time: checked, otherwise unused.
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

fn read_csv(reader: impl Read, path: &Path, n: usize, cap: usize) -> Result<Vec<Sample>, Error> {
    let bad = |what: String| Error::States {
        path: path.to_path_buf(),
        what,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(Bounded::lines(
            reader,
            MAX_STATES_FILE_BYTES,
        )));
    let header = reader
        .headers()
        .map_err(|e| bad(format!("header: {e}")))?
        .clone();
    let columns = csv_columns(&header, n).map_err(bad)?;
    let mut out = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("row {}: {e}", row + 1)))?;
        if out.len() >= cap {
            return Err(too_many(path, cap));
        }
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
            // Every column is checked, `t` too: a time that is not a number is a sign of a
            // file that is not what it seems, even though identification does not use it.
            let x = text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                bad(format!(
                    "row {} (line {line}), column `{name}`: expected a finite number, found `{text}`",
                    row + 1
                ))
            })?;
            let Column::Value(field, j) = *col else {
                continue;
            };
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactly the cap passes, one more is refused before it is stored, in both formats.
    #[test]
    fn the_sample_cap_is_exact() {
        let dir = symdyn_test_support::Scratch::new("cap");
        let csv = |rows: usize| {
            let mut s = "q1,qd1,qdd1,tau1\n".to_string();
            s += &"0,0,0,0\n".repeat(rows);
            s
        };
        let json = |rows: usize| {
            let state = r#"{"q":[0],"qd":[0],"qdd":[0],"tau":[0]}"#;
            format!("{{\"states\": [{}]}}", vec![state; rows].join(","))
        };
        for (ext, text) in [("csv", &csv as &dyn Fn(usize) -> String), ("json", &json)] {
            let p = dir.join(format!("s.{ext}"));
            std::fs::write(&p, text(3)).unwrap();
            assert_eq!(read_samples_capped(&p, 1, 3).unwrap().len(), 3);
            std::fs::write(&p, text(4)).unwrap();
            let e = read_samples_capped(&p, 1, 3).unwrap_err();
            assert!(e.to_string().contains("more than 3 samples"), "{e}");
        }
    }
}
