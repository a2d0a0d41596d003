//! `symdyn eval`: M, C, G, M⁻¹, friction F and τ on states from a JSON file, and the tool pose,
//! tool Jacobian and dynamics derivatives of [`crate::eval_derived`].
//!
//! A robot whose mass matrix is structurally singular has no M⁻¹: `"Minv"` is `null` and M is
//! not required to be positive definite.
//!
//! States are streamed (memory does not grow with their number) in two passes: the first reads,
//! evaluates and checks every state and writes nothing, so that a bad state or a result that is
//! not finite is an error before any output; the second writes.

use std::io::Write;
use std::path::Path;

use serde_json::Value;
use symdyn_codegen::dynamics::{Expansion, expand};
use symdyn_model::Model;
use symdyn_model::numeric;

use crate::CliError;
use crate::eval_derived::{DERIVED_FROM, Derived, FIELDS, parse_only};
use crate::eval_regressor::REGRESSOR_FROM;
use crate::source::select;
use crate::states::{Item, State, stream_states};
use crate::stdout::Stdout;

/// M, C, G and M⁻¹ (flat, row-major) at one state.
pub struct Evaluated {
    /// Mass matrix.
    pub m: Vec<f64>,
    /// Coriolis matrix.
    pub c: Vec<f64>,
    /// Gravity vector.
    pub g: Vec<f64>,
    /// Inverse mass matrix; `None` for a singular robot.
    pub minv: Option<Vec<f64>>,
    /// Joint friction F(q̇).
    pub f: Vec<f64>,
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
            minv: None,
            f: vec![0.0; n],
        };
        let mut minv = vec![0.0; n * n];
        let fail = |e: String| CliError::Usage(format!("evaluation failed: {e}"));
        match self {
            Evaluator::Compiled(r) => {
                let f = |e: symdyn_generated::CallError| fail(e.to_string());
                if r.has_forward_dynamics() {
                    r.dynamics_into(q, qd, &mut out.m, &mut out.c, &mut out.g, &mut minv)
                        .map_err(f)?;
                    out.minv = Some(minv);
                } else {
                    r.mass_coriolis_gravity_into(q, qd, &mut out.m, &mut out.c, &mut out.g)
                        .map_err(f)?;
                }
                r.friction_into(qd, &mut out.f).map_err(f)?;
            }
            Evaluator::Interpreted(e) => {
                let mut inputs = q.to_vec();
                inputs.extend_from_slice(qd);
                inputs.resize(3 * n, 0.0);
                out.m = e.graph.eval(&e.m, &inputs);
                out.c = e.graph.eval(&e.c, &inputs);
                out.g = e.graph.eval(&e.g, &inputs);
                out.f = e.graph.eval(&e.friction, &inputs);
                // Empty for a singular model (no M⁻¹ expanded).
                out.minv = Some(e.graph.eval(&e.minv, &inputs)).filter(|m| !m.is_empty());
            }
            Evaluator::Numeric(model, ws) => {
                let f = |e: numeric::NumericError| fail(e.to_string());
                numeric::mass_matrix(model, ws, q, &mut out.m).map_err(f)?;
                numeric::coriolis_matrix(model, ws, q, qd, &mut out.c).map_err(f)?;
                numeric::gravity(model, ws, q, &mut out.g).map_err(f)?;
                numeric::friction(model, qd, &mut out.f).map_err(f)?;
                // A factorization failure is reported by the checks on M (not finite, or not
                // positive definite), which name the cause; here it only leaves M⁻¹ undefined.
                if model.has_forward_dynamics() {
                    if numeric::mass_matrix_inverse(model, ws, q, &mut minv).is_err() {
                        minv.fill(f64::NAN);
                    }
                    out.minv = Some(minv);
                }
            }
        }
        Ok(out)
    }
}

/// τ = M q̈ + C q̇ + G.
fn inverse_dynamics(e: &Evaluated, s: &State, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| e.m[i * n + j] * s.qdd[j] + e.c[i * n + j] * s.qd[j])
                .sum::<f64>()
                + e.g[i]
        })
        .collect()
}

/// Whether the symmetric `n × n` matrix `m` (row-major) is positive definite: its Cholesky
/// factorization (the numeric reference's) succeeds.
fn positive_definite(m: &[f64], n: usize) -> bool {
    numeric::cholesky_in_place(&mut m.to_vec(), n).is_ok()
}

/// Why a state's results are not a valid answer, naming the quantity: a non-finite entry, or an
/// M that is not positive definite (a validated model's M is, wherever it is finite).
fn check_results(e: &Evaluated, tau: &[f64], n: usize) -> Result<(), String> {
    let overflow = |name: &str, v: &[f64]| match v.iter().position(|x| !x.is_finite()) {
        Some(k) => Err(format!(
            "{name}[{k}] is not finite: the state or the robot's figures are so large that the \
             result overflows"
        )),
        None => Ok(()),
    };
    overflow("M", &e.m)?;
    // A singular robot's M is only semi-definite (it has no M⁻¹ to check either).
    if e.minv.is_some() && !positive_definite(&e.m, n) {
        return Err(
            "M is not positive definite at this state (the model degenerates here, or \
                    its figures are too large for double precision)"
                .into(),
        );
    }
    overflow("C", &e.c)?;
    overflow("G", &e.g)?;
    if let Some(minv) = &e.minv {
        overflow("Minv", minv)?;
    }
    overflow("F", &e.f)?;
    overflow("tau", tau)
}

/// Writes the document: each top-level field and each state on a line of its own.
struct JsonLines<'w> {
    out: &'w mut dyn Write,
    fields: usize,
    states: usize,
}

impl JsonLines<'_> {
    fn io(e: std::io::Error) -> CliError {
        CliError::Io {
            path: "<stdout>".into(),
            source: e,
        }
    }
    fn key(&mut self, k: &str) -> Result<(), CliError> {
        let sep = if self.fields == 0 { "{\n" } else { ",\n" };
        self.fields += 1;
        write!(self.out, "{sep}  {}: ", Value::String(k.into())).map_err(Self::io)
    }
    /// Starts the next state's line (the state itself is written by `write_state`).
    fn state_separator(&mut self) -> Result<(), CliError> {
        let sep = if self.states == 0 {
            "\n    "
        } else {
            ",\n    "
        };
        self.states += 1;
        self.out.write_all(sep.as_bytes()).map_err(Self::io)
    }
    fn item(&mut self, item: &Item) -> Result<(), CliError> {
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
    fn finish(&mut self) -> Result<(), CliError> {
        let open = if self.fields == 0 { "{" } else { "" };
        writeln!(self.out, "{open}\n}}").map_err(Self::io)
    }
}

/// Non-finite kinematics or derivative results, naming the quantity.
fn check_derived(d: &Derived) -> Result<(), String> {
    check_finite(d.fields())
}

/// The first non-finite value of `fields`, naming the quantity (the message of `eval` and of
/// the Python package).
pub fn check_finite<'a>(
    fields: impl IntoIterator<Item = (&'static str, &'a [f64])>,
) -> Result<(), String> {
    for (name, v) in fields {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "{name}[{k}] is not finite: the state or the robot's figures are so large that \
                 the result overflows"
            ));
        }
    }
    Ok(())
}

/// One pass over the states file: evaluates and checks every state; writes the fields `only`
/// when `out` is given.
fn pass(
    ev: &mut Evaluator,
    model: &Model,
    path: &Path,
    n: usize,
    only: &[&str],
    out: Option<&mut dyn Write>,
) -> Result<(), CliError> {
    // Kinematics, derivatives and regressors cost more than M, C, G: only when asked for.
    let derived = only
        .iter()
        .any(|f| FIELDS[DERIVED_FROM..REGRESSOR_FROM].contains(f));
    let regressors = only.iter().any(|f| FIELDS[REGRESSOR_FROM..].contains(f));
    let mut sink = std::io::sink();
    let writing = out.is_some();
    let mut w = JsonLines {
        out: out.unwrap_or(&mut sink),
        fields: 0,
        states: 0,
    };
    stream_states(path, n, &mut |item| {
        let Item::State(i, s, obj) = &item else {
            return w.item(&item);
        };
        let e = ev.eval(n, &s.q, &s.qd)?;
        let tau = inverse_dynamics(&e, s, n);
        let state_error = |what: String| CliError::States {
            path: path.to_path_buf(),
            what: format!("states[{i}]: {what}"),
        };
        check_results(&e, &tau, n).map_err(state_error)?;
        let d = if derived {
            let d = ev.eval_derived(n, &s.q, &s.qd, &s.qdd, &tau)?;
            check_derived(&d).map_err(state_error)?;
            Some(d)
        } else {
            None
        };
        let reg = if regressors {
            let r = ev.eval_regressor(model, &s.q, &s.qd, &s.qdd)?;
            if let Some(r) = &r {
                check_finite(r.fields(n).map(|(k, v, _)| (k, v))).map_err(state_error)?;
            }
            r
        } else {
            None
        };
        if writing {
            w.state_separator()?;
            let results = crate::eval_derived::StateResults {
                evaluated: &e,
                tau: &tau,
                derived: d.as_ref(),
                regressors: reg.as_ref(),
            };
            crate::eval_derived::write_state(w.out, obj, only, &results, n)
                .map_err(JsonLines::io)?;
        }
        Ok(())
    })?;
    w.finish()
}

/// `symdyn eval`; `only` is the `--only` list (every field when `None`).
pub fn eval(
    robot: &str,
    states_path: &Path,
    use_numeric: bool,
    only: Option<&str>,
) -> Result<(), CliError> {
    let mut only = parse_only(only)?;
    let sel = select(robot)?;
    // Kinematics and derivatives are generated for robots with forward dynamics only (the
    // forward-dynamics derivatives need a regular M): a singular robot's output leaves them out.
    if !sel.model.has_forward_dynamics() {
        only.retain(|f| !FIELDS[DERIVED_FROM..REGRESSOR_FROM].contains(f));
    }
    let n = sel.model.dof();
    let mut ev = if use_numeric {
        Evaluator::Numeric(&sel.model, Box::new(numeric::Workspace::new(&sel.model)))
    } else if let Some(r) = sel.compiled {
        Evaluator::Compiled(r)
    } else {
        Evaluator::Interpreted(Box::new(expand(&sel.model)))
    };
    pass(&mut ev, &sel.model, states_path, n, &only, None)?;
    let mut out = Stdout::new();
    pass(&mut ev, &sel.model, states_path, n, &only, Some(&mut out))?;
    out.finish()
}
