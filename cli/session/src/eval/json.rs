//! The JSON document `symdyn eval` writes: the states file's own fields in file order, each
//! state on a line of its own with its fields followed by the results asked for.

use std::io::Write;

use serde_json::{Map, Value};

use super::fields::StateResults;
use crate::Error;
use crate::states::Item;

/// Writes the document: each top-level field and each state on a line of its own.
pub struct JsonLines<'w> {
    out: &'w mut dyn Write,
    fields: usize,
    states: usize,
}

impl<'w> JsonLines<'w> {
    /// A document written to `out`.
    pub fn new(out: &'w mut dyn Write) -> Self {
        JsonLines {
            out,
            fields: 0,
            states: 0,
        }
    }

    /// The writer (for [`write_state`]).
    pub fn out(&mut self) -> &mut dyn Write {
        self.out
    }

    /// A write error of the output.
    pub fn io(e: std::io::Error) -> Error {
        Error::Io {
            path: "<stdout>".into(),
            source: e,
        }
    }

    fn key(&mut self, k: &str) -> Result<(), Error> {
        let sep = if self.fields == 0 { "{\n" } else { ",\n" };
        self.fields += 1;
        write!(self.out, "{sep}  {}: ", Value::String(k.into())).map_err(Self::io)
    }

    /// Starts the next state's line (the state itself is written by [`write_state`]).
    pub fn state_separator(&mut self) -> Result<(), Error> {
        let sep = if self.states == 0 {
            "\n    "
        } else {
            ",\n    "
        };
        self.states += 1;
        self.out.write_all(sep.as_bytes()).map_err(Self::io)
    }

    /// Writes an item of the states file other than a state.
    pub fn item(&mut self, item: &Item) -> Result<(), Error> {
        match item {
            Item::Field(k, v) => {
                self.key(k)?;
                serde_json::to_writer(&mut *self.out, v).map_err(|e| Self::io(e.into()))
            }
            Item::StatesStart => {
                self.key("states")?;
                self.out.write_all(b"[").map_err(Self::io)
            }
            // Written by `write_state` after `state_separator`.
            Item::State(..) => Ok(()),
            Item::StatesEnd => self.out.write_all(b"\n  ]").map_err(Self::io),
        }
    }

    /// Closes the document.
    pub fn finish(&mut self) -> Result<(), Error> {
        let open = if self.fields == 0 { "{" } else { "" };
        writeln!(self.out, "{open}\n}}").map_err(Self::io)
    }
}

/// A list of numbers, formatted by `ryu` exactly as serde_json formats them (results were
/// checked finite; `null` otherwise).
fn numbers(buf: &mut Vec<u8>, v: &[f64]) {
    buf.push(b'[');
    let mut r = ryu::Buffer::new();
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            buf.push(b',');
        }
        if x.is_finite() {
            buf.extend_from_slice(r.format_finite(*x).as_bytes());
        } else {
            buf.extend_from_slice(b"null");
        }
    }
    buf.push(b']');
}

/// A row-major matrix of `cols` columns as a list of rows.
fn matrix(buf: &mut Vec<u8>, flat: &[f64], cols: usize) {
    buf.push(b'[');
    for (i, row) in flat.chunks(cols.max(1)).enumerate() {
        if i > 0 {
            buf.push(b',');
        }
        numbers(buf, row);
    }
    buf.push(b']');
}

/// Writes one state's JSON object to `out`: its own fields (less those `names` recomputes),
/// then the results, straight from the numbers (no `serde_json::Value` per entry: `eval` of a
/// million states spends its time here).
pub fn write_state(
    out: &mut dyn Write,
    obj: &Map<String, Value>,
    names: &[&str],
    r: &StateResults,
) -> std::io::Result<()> {
    // The state is formatted into one buffer and written at once.
    let mut buf: Vec<u8> = Vec::with_capacity(4096);
    let mut first = true;
    let mut key = |buf: &mut Vec<u8>, k: &str| -> std::io::Result<()> {
        if !first {
            buf.push(b',');
        }
        first = false;
        serde_json::to_writer(&mut *buf, k).map_err(std::io::Error::from)?;
        buf.push(b':');
        Ok(())
    };
    buf.push(b'{');
    for (k, v) in obj.iter().filter(|(k, _)| !names.contains(&k.as_str())) {
        key(&mut buf, k)?;
        serde_json::to_writer(&mut buf, v).map_err(std::io::Error::from)?;
    }
    for (field, values, cols) in &r.fields {
        key(&mut buf, field.name())?;
        match values {
            // A structurally singular robot has no M⁻¹.
            None => buf.extend_from_slice(b"null"),
            Some(v) if *cols == 0 => numbers(&mut buf, v),
            Some(v) => matrix(&mut buf, v, *cols),
        }
    }
    buf.push(b'}');
    out.write_all(&buf)
}
