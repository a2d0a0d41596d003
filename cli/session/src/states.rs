//! Streaming reader of states files: `{"states": [{"q": [...], "qd": [...], "qdd": [...]}, ...]}`.
//!
//! The file is parsed state by state from a buffered reader, so memory does not grow with the
//! number of states, and input that is not JSON (`/dev/zero`, a binary file) fails at its first
//! byte. Fields other than `states` (at the top level and inside each state) are handed to the
//! caller unchanged, in file order.

use std::fmt;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

use crate::Error;
use crate::input::Bounded;

/// The largest states file `eval` reads (16 GiB): far beyond any real use, small enough that a
/// runaway input (a device, a pipe that never ends) is stopped with a clear error.
pub const MAX_STATES_FILE_BYTES: u64 = 16 << 30;

/// One state read from the file.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
}

/// What the reader found, in file order.
pub enum Item {
    /// A top-level field other than `states`.
    Field(String, Value),
    /// The `states` list begins.
    StatesStart,
    /// State `index`: the checked state and its JSON object (all of its fields).
    State(usize, State, Map<String, Value>),
    /// The `states` list ended.
    StatesEnd,
}

/// Reads `path` as a states file for an `n`-joint robot, calling `visit` for each item in order.
/// Stops at the first error: a malformed file (naming the state index and field) or an error
/// returned by `visit`.
pub fn stream_states(
    path: &Path,
    n: usize,
    visit: &mut dyn FnMut(Item) -> Result<(), Error>,
) -> Result<(), Error> {
    stream_states_from(crate::input::open(path)?, path, n, visit)
}

/// As [`stream_states`], from `reader` (the file `path` already opened, or its bytes: a pipe
/// can be read only once). At most [`MAX_STATES_FILE_BYTES`] are read.
pub fn stream_states_from(
    reader: impl Read,
    path: &Path,
    n: usize,
    visit: &mut dyn FnMut(Item) -> Result<(), Error>,
) -> Result<(), Error> {
    let reader = BufReader::with_capacity(1 << 16, Bounded::new(reader, MAX_STATES_FILE_BYTES));
    let mut de = serde_json::Deserializer::from_reader(reader);
    let mut ctx = Ctx {
        path: path.to_path_buf(),
        n,
        visit,
        failure: None,
        saw_states: false,
    };
    let parsed = de::Deserializer::deserialize_map(&mut de, TopLevel(&mut ctx));
    let parsed = parsed.and_then(|()| de.end());
    if let Some(e) = ctx.failure.take() {
        return Err(e);
    }
    parsed.map_err(|e| {
        let what = if e.is_io() {
            // The byte cap (or a read error): its own message, not "not valid JSON".
            e.to_string()
        } else {
            format!("not valid JSON for a states file: {e}")
        };
        ctx.bad(what)
    })?;
    if !ctx.saw_states {
        return Err(ctx.bad("missing field `states`".into()));
    }
    Ok(())
}

/// Reader state shared by the visitors. A failure of the caller's `visit` (or of a state's
/// checks) is stored here and reported instead of serde's generic message.
struct Ctx<'a> {
    path: PathBuf,
    n: usize,
    visit: &'a mut dyn FnMut(Item) -> Result<(), Error>,
    failure: Option<Error>,
    saw_states: bool,
}

impl Ctx<'_> {
    fn bad(&self, what: String) -> Error {
        Error::States {
            path: self.path.clone(),
            what,
        }
    }

    /// Runs `f`; on error keeps it and returns a placeholder serde error that aborts parsing.
    fn emit<E: de::Error>(&mut self, r: Result<(), Error>) -> Result<(), E> {
        r.map_err(|e| {
            self.failure = Some(e);
            E::custom("aborted")
        })
    }

    fn check_state(&self, i: usize, v: Value) -> Result<(State, Map<String, Value>), Error> {
        let Value::Object(obj) = v else {
            return Err(self.bad(format!("states[{i}]: expected an object with q, qd, qdd")));
        };
        let field = |k: &str| -> Result<Vec<f64>, Error> {
            let v = obj
                .get(k)
                .ok_or_else(|| self.bad(format!("states[{i}]: missing field `{k}`")))?;
            let arr = v.as_array().ok_or_else(|| {
                self.bad(format!(
                    "states[{i}].{k}: expected a list of {} numbers",
                    self.n
                ))
            })?;
            if arr.len() != self.n {
                return Err(self.bad(format!(
                    "states[{i}].{k}: expected {} numbers, found {}",
                    self.n,
                    arr.len()
                )));
            }
            arr.iter()
                .enumerate()
                .map(|(j, x)| match x.as_f64() {
                    Some(f) if f.is_finite() => Ok(f),
                    _ => Err(self.bad(format!(
                        "states[{i}].{k}[{j}]: expected a finite number, found {x}"
                    ))),
                })
                .collect()
        };
        let state = State {
            q: field("q")?,
            qd: field("qd")?,
            qdd: field("qdd")?,
        };
        Ok((state, obj))
    }
}

struct TopLevel<'c, 'a>(&'c mut Ctx<'a>);

impl<'de> Visitor<'de> for TopLevel<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object with a `states` list")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let ctx = self.0;
        while let Some(key) = map.next_key::<String>()? {
            if key == "states" {
                if ctx.saw_states {
                    return Err(de::Error::custom("duplicate field `states`"));
                }
                ctx.saw_states = true;
                let r = (ctx.visit)(Item::StatesStart);
                ctx.emit(r)?;
                map.next_value_seed(StatesSeed(&mut *ctx))?;
                let r = (ctx.visit)(Item::StatesEnd);
                ctx.emit(r)?;
            } else {
                let v: Value = map.next_value()?;
                let r = (ctx.visit)(Item::Field(key, v));
                ctx.emit(r)?;
            }
        }
        Ok(())
    }
}

struct StatesSeed<'c, 'a>(&'c mut Ctx<'a>);

impl<'de> DeserializeSeed<'de> for StatesSeed<'_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for StatesSeed<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("`states` to be a list of states")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let ctx = self.0;
        let mut i = 0;
        while let Some(v) = seq.next_element_seed(StateSeed {
            index: i,
            duplicate: &mut ctx.failure,
            path: &ctx.path,
        })? {
            let r = ctx
                .check_state(i, v)
                .and_then(|(s, obj)| (ctx.visit)(Item::State(i, s, obj)));
            ctx.emit(r)?;
            i += 1;
        }
        Ok(())
    }
}

/// One element of `states`: its JSON object, refusing a key given twice (serde_json's `Map`
/// would keep the last silently, so `"q"` twice would evaluate a state the user did not mean).
/// Anything but an object is read as `null` (refused by the state's check).
struct StateSeed<'c> {
    index: usize,
    duplicate: &'c mut Option<Error>,
    path: &'c Path,
}

impl<'de> DeserializeSeed<'de> for StateSeed<'_> {
    type Value = Value;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for StateSeed<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a state object")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut obj = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if obj.contains_key(&key) {
                *self.duplicate = Some(Error::States {
                    path: self.path.to_path_buf(),
                    what: format!("states[{}]: field `{key}` appears twice", self.index),
                });
                return Err(de::Error::custom("aborted"));
            }
            let v: Value = map.next_value()?;
            obj.insert(key, v);
        }
        Ok(Value::Object(obj))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        while seq.next_element::<de::IgnoredAny>()?.is_some() {}
        Ok(Value::Null)
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use symdyn_test_support::Rng;

    /// A random decimal of exactly 17 significant digits, `d.dddddddddddddddde±XX`, with an
    /// exponent over most of f64's normal range.
    fn seventeen_digits(rng: &mut Rng) -> String {
        let mantissa = 10_000_000_000_000_000 + rng.next_u64() % 90_000_000_000_000_000;
        let digits = mantissa.to_string();
        let exp = (rng.next_u64() % 601) as i64 - 300;
        let sign = if rng.next_u64() & 1 == 0 { "" } else { "-" };
        format!("{sign}{}.{}e{exp}", &digits[..1], &digits[1..])
    }

    /// Every number of a states file (and of a measured-samples file, read by the same
    /// reader) is the correctly rounded f64 of its text: Rust's `str::parse` is correctly
    /// rounded, so it is the independent reference. Without serde_json's `float_roundtrip`,
    /// about 12 % of these came back one ulp off.
    #[test]
    fn seventeen_digit_numbers_are_read_exactly() {
        const STATES: usize = 2000;
        let mut rng = Rng::new(0x1717);
        let n = 3;
        let texts: Vec<[String; 4]> = (0..STATES)
            .map(|_| std::array::from_fn(|_| seventeen_digits(&mut rng)))
            .collect();
        let row = |t: &String| format!("[{t}, {t}, {t}]");
        let body: Vec<String> = texts
            .iter()
            .map(|[q, qd, qdd, tau]| {
                let (q, qd, qdd, tau) = (row(q), row(qd), row(qdd), row(tau));
                format!(r#"{{"q": {q}, "qd": {qd}, "qdd": {qdd}, "tau": {tau}}}"#)
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("states.json");
        std::fs::write(&path, format!(r#"{{"states": [{}]}}"#, body.join(",\n"))).unwrap();
        let exact = |t: &String| t.parse::<f64>().unwrap().to_bits();

        let mut read = Vec::new();
        stream_states(&path, n, &mut |item| {
            if let Item::State(_, s, _) = item {
                read.push(s);
            }
            Ok(())
        })
        .unwrap();
        assert_eq!(read.len(), STATES);
        let samples = crate::measured::read_samples(&path, n).unwrap();
        for (i, (s, [q, qd, qdd, tau])) in read.iter().zip(&texts).enumerate() {
            for (field, got, text) in [("q", &s.q, q), ("qd", &s.qd, qd), ("qdd", &s.qdd, qdd)] {
                for v in got {
                    assert_eq!(v.to_bits(), exact(text), "states[{i}].{field}: {text}");
                }
            }
            for v in &samples[i].tau {
                assert_eq!(v.to_bits(), exact(tau), "measured states[{i}].tau: {tau}");
            }
        }
    }
}
