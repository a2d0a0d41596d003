//! `symdyn eval`: M, C, G, M⁻¹ and τ on states from a JSON file.

use std::path::Path;

use serde_json::{Map, Value, json};
use symdyn_codegen::dynamics::{Expansion, expand};
use symdyn_model::Model;
use symdyn_model::numeric;

use crate::CliError;
use crate::source::select;

/// One state read from the file.
pub struct State {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
}

/// Reads and checks `{"states": [{"q", "qd", "qdd"}, …]}`; other fields are kept.
pub fn read_states(path: &Path, n: usize) -> Result<(Value, Vec<State>), CliError> {
    let bad = |what: String| CliError::States {
        path: path.to_path_buf(),
        what,
    };
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let doc: Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
    let list = doc
        .get("states")
        .ok_or_else(|| bad("missing field `states`".into()))?
        .as_array()
        .ok_or_else(|| bad("`states` must be a list".into()))?;
    let mut states = Vec::with_capacity(list.len());
    for (i, s) in list.iter().enumerate() {
        let field = |k: &str| -> Result<Vec<f64>, CliError> {
            let v = s
                .get(k)
                .ok_or_else(|| bad(format!("states[{i}]: missing field `{k}`")))?;
            let arr = v
                .as_array()
                .ok_or_else(|| bad(format!("states[{i}].{k}: expected a list of {n} numbers")))?;
            if arr.len() != n {
                return Err(bad(format!(
                    "states[{i}].{k}: expected {n} numbers, found {}",
                    arr.len()
                )));
            }
            arr.iter()
                .enumerate()
                .map(|(j, x)| match x.as_f64() {
                    Some(f) if f.is_finite() => Ok(f),
                    _ => Err(bad(format!(
                        "states[{i}].{k}[{j}]: expected a finite number, found {x}"
                    ))),
                })
                .collect()
        };
        if !s.is_object() {
            return Err(bad(format!(
                "states[{i}]: expected an object with q, qd, qdd"
            )));
        }
        states.push(State {
            q: field("q")?,
            qd: field("qd")?,
            qdd: field("qdd")?,
        });
    }
    Ok((doc, states))
}

/// M, C, G and M⁻¹ (flat, row-major) at one state.
pub struct Evaluated {
    /// Mass matrix.
    pub m: Vec<f64>,
    /// Coriolis matrix.
    pub c: Vec<f64>,
    /// Gravity vector.
    pub g: Vec<f64>,
    /// Inverse mass matrix.
    pub minv: Vec<f64>,
}

/// Which implementation evaluates.
pub enum Evaluator<'a> {
    /// The compiled-in generated code.
    Compiled(&'static dyn symdyn_generated::AnyRobot),
    /// The symbolic expansion, interpreted (robot files that are not compiled in).
    Interpreted(Box<Expansion>),
    /// The numeric reference.
    Numeric(&'a Model, Box<numeric::Workspace>),
}

impl Evaluator<'_> {
    /// Evaluates at `(q, qd)`.
    pub fn eval(&mut self, n: usize, q: &[f64], qd: &[f64]) -> Result<Evaluated, CliError> {
        let mut out = Evaluated {
            m: vec![0.0; n * n],
            c: vec![0.0; n * n],
            g: vec![0.0; n],
            minv: vec![0.0; n * n],
        };
        let fail = |e: String| CliError::Usage(format!("evaluation failed: {e}"));
        match self {
            Evaluator::Compiled(r) => r
                .dynamics_into(q, qd, &mut out.m, &mut out.c, &mut out.g, &mut out.minv)
                .map_err(|e| fail(e.to_string()))?,
            Evaluator::Interpreted(e) => {
                let mut inputs = q.to_vec();
                inputs.extend_from_slice(qd);
                inputs.resize(3 * n, 0.0);
                out.m = e.graph.eval(&e.m, &inputs);
                out.c = e.graph.eval(&e.c, &inputs);
                out.g = e.graph.eval(&e.g, &inputs);
                out.minv = e.graph.eval(&e.minv, &inputs);
            }
            Evaluator::Numeric(model, ws) => {
                let f = |e: numeric::NumericError| fail(e.to_string());
                numeric::mass_matrix(model, ws, q, &mut out.m).map_err(f)?;
                numeric::coriolis_matrix(model, ws, q, qd, &mut out.c).map_err(f)?;
                numeric::gravity(model, ws, q, &mut out.g).map_err(f)?;
                numeric::mass_matrix_inverse(model, ws, q, &mut out.minv).map_err(f)?;
            }
        }
        Ok(out)
    }
}

fn matrix(flat: &[f64], n: usize) -> Value {
    Value::Array(flat.chunks(n).map(|r| json!(r)).collect())
}

/// `symdyn eval`.
pub fn eval(robot: &str, states_path: &Path, use_numeric: bool) -> Result<(), CliError> {
    let sel = select(robot)?;
    let n = sel.model.dof();
    let (mut doc, states) = read_states(states_path, n)?;
    let mut ev = if use_numeric {
        Evaluator::Numeric(&sel.model, Box::new(numeric::Workspace::new(&sel.model)))
    } else if let Some(r) = sel.compiled {
        Evaluator::Compiled(r)
    } else {
        Evaluator::Interpreted(Box::new(expand(&sel.model)))
    };
    let mut results = Vec::with_capacity(states.len());
    for s in &states {
        let e = ev.eval(n, &s.q, &s.qd)?;
        let tau: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| e.m[i * n + j] * s.qdd[j] + e.c[i * n + j] * s.qd[j])
                    .sum::<f64>()
                    + e.g[i]
            })
            .collect();
        results.push((e, tau));
    }
    let list = doc
        .get_mut("states")
        .and_then(Value::as_array_mut)
        .expect("checked by read_states");
    for (s, (e, tau)) in list.iter_mut().zip(results) {
        let obj: &mut Map<String, Value> = s.as_object_mut().expect("checked by read_states");
        obj.insert("M".into(), matrix(&e.m, n));
        obj.insert("C".into(), matrix(&e.c, n));
        obj.insert("G".into(), json!(e.g));
        obj.insert("Minv".into(), matrix(&e.minv, n));
        obj.insert("tau".into(), json!(tau));
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&doc).map_err(|e| CliError::Usage(e.to_string()))?
    );
    Ok(())
}
