//! `symdyn eval`: every field of the catalogue on the states of a JSON file: M, C, G, M⁻¹,
//! friction F and τ, the tool pose and Jacobian, the dynamics derivatives and the regressors.
//!
//! A robot whose mass matrix is structurally singular has no M⁻¹: `"Minv"` is `null` and M is
//! not required to be positive definite; its kinematics and derivatives are left out (the
//! generator emits them only for a regular M). The numeric reference has no regressor: its
//! output leaves the identification fields out.
//!
//! States are streamed (memory does not grow with their number) in two passes: the first reads,
//! evaluates and checks every state and writes nothing, so that a bad state or a result that is
//! not finite is an error before any output; the second writes. The file is opened once: a
//! regular file is read again from its start through the same handle; a pipe or device, which
//! can be read only once, is held in memory (at most [`MAX_PIPED_STATES_BYTES`]).

use std::io::{Read, Seek, Write};
use std::path::Path;

use symdyn_generated::{Function, Shape};
use symdyn_model::numeric;

mod fields;
mod json;

pub use fields::{Field, NOT_FIELDS, StateResults, field_names, fields, parse_only};
use json::{JsonLines, write_state};

use crate::Error;
use crate::evaluate::{Evaluation, Evaluator, Failure};
use crate::input::Bounded;
use crate::states::{Item, State, stream_states_from};

/// The largest states input `eval` holds in memory (1 GiB): a pipe or device, which cannot be
/// read twice. A regular file is streamed, up to [`crate::states::MAX_STATES_FILE_BYTES`].
pub const MAX_PIPED_STATES_BYTES: u64 = 1 << 30;

/// M, C, G, M⁻¹ (None for a singular robot), F and τ = M q̈ + C q̇ + G at one state: always
/// computed and checked, whatever the fields asked for.
struct Core {
    m: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    minv: Option<Vec<f64>>,
    f: Vec<f64>,
    tau: Vec<f64>,
}

fn failed(f: Failure) -> Error {
    match f {
        Failure::NotAvailable(m) => Error::Usage(m),
        Failure::Failed(m) if m.starts_with("evaluation failed") => Error::Usage(m),
        Failure::Failed(m) => Error::Usage(format!("evaluation failed: {m}")),
    }
}

/// M, C and G one function each (a singular robot, or a factorization that failed).
fn mass_coriolis_gravity(ev: &mut Evaluation, s: &State, core: &mut Core) -> Result<(), Failure> {
    ev.eval(Function::MassMatrix, &[&s.q], &mut [&mut core.m])?;
    ev.eval(Function::CoriolisMatrix, &[&s.q, &s.qd], &mut [&mut core.c])?;
    ev.eval(Function::Gravity, &[&s.q], &mut [&mut core.g])
}

fn core(ev: &mut Evaluation, robot: &Evaluator, s: &State) -> Result<Core, Error> {
    let n = robot.dof;
    let mut c = Core {
        m: vec![0.0; n * n],
        c: vec![0.0; n * n],
        g: vec![0.0; n],
        minv: None,
        f: vec![0.0; n],
        tau: vec![0.0; n],
    };
    if robot.model.has_forward_dynamics() {
        let mut minv = vec![0.0; n * n];
        let together = ev.eval(
            Function::Dynamics,
            &[&s.q, &s.qd],
            &mut [&mut c.m, &mut c.c, &mut c.g, &mut minv],
        );
        // A factorization failure is reported by the checks on M (not finite, or not positive
        // definite), which name the cause; here it only leaves M⁻¹ undefined.
        if together.is_err() {
            mass_coriolis_gravity(ev, s, &mut c).map_err(failed)?;
            minv.fill(f64::NAN);
        }
        c.minv = Some(minv);
    } else {
        mass_coriolis_gravity(ev, s, &mut c).map_err(failed)?;
    }
    ev.eval(Function::Friction, &[&s.qd], &mut [&mut c.f])
        .map_err(failed)?;
    for i in 0..n {
        c.tau[i] = (0..n)
            .map(|j| c.m[i * n + j] * s.qdd[j] + c.c[i * n + j] * s.qd[j])
            .sum::<f64>()
            + c.g[i];
    }
    Ok(c)
}

/// Whether the symmetric `n × n` matrix `m` (row-major) is positive definite: its Cholesky
/// factorization (the numeric reference's) succeeds.
fn positive_definite(m: &[f64], n: usize) -> bool {
    numeric::cholesky_in_place(&mut m.to_vec(), n).is_ok()
}

/// Why a state's core results are not a valid answer, naming the quantity: a non-finite entry,
/// or an M that is not positive definite (a validated model's M is, wherever it is finite).
fn check_core(c: &Core, n: usize) -> Result<(), String> {
    check_finite([("M", &c.m[..])])?;
    // A singular robot's M is only semi-definite (it has no M⁻¹ to check either).
    if c.minv.is_some() && !positive_definite(&c.m, n) {
        return Err(
            "M is not positive definite at this state (the model degenerates here, or \
                    its figures are too large for double precision)"
                .into(),
        );
    }
    check_finite([("C", &c.c[..]), ("G", &c.g)])?;
    if let Some(minv) = &c.minv {
        check_finite([("Minv", &minv[..])])?;
    }
    check_finite([("F", &c.f[..]), ("tau", &c.tau)])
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

/// The columns of a field's rows in the output (0: a vector).
fn columns(robot: &Evaluator, field: Field) -> usize {
    let Field::Result(f, k) = field else {
        return 0;
    };
    let c = robot.counts();
    let (n, b) = (c.joints, c.base_parameters);
    match f.outputs()[k].shape {
        Shape::Joints | Shape::Spatial => 0,
        Shape::Pose => 4,
        Shape::JointMatrix | Shape::Jacobian => n,
        Shape::LinkPoses => 16,
        Shape::Regressor => 10 * c.bodies,
        Shape::BaseRegressor => b,
    }
}

/// Refuses fields of `only` that `robot` cannot give (for `--only`, where the user named
/// them: writing nothing for them and exiting 0 would look like success). Without `--only`
/// the fields a robot lacks are left out, as documented.
pub fn check_available(robot: &Evaluator, only: &[Field]) -> Result<(), Error> {
    let missing = only
        .iter()
        .find(|f| !(f.function() == Function::Dynamics || robot.has(f.function())));
    match missing {
        None => Ok(()),
        Some(f) => Err(Error::FieldUnavailable {
            field: f.name(),
            why: if matches!(f.function(), Function::Regressor | Function::BaseRegressor) {
                "the numeric reference computes no regressor (use the default backend)"
            } else {
                "the robot's mass matrix is singular, so it has no forward dynamics, \
                 kinematics or derivatives"
            },
        }),
    }
}

/// The fields `robot` writes of those asked for: a singular robot has no kinematics or
/// derivatives, the numeric reference no regressor.
fn available(robot: &Evaluator, only: &[Field]) -> Vec<Field> {
    only.iter()
        .copied()
        .filter(|f| f.function() == Function::Dynamics || robot.has(f.function()))
        .collect()
}

/// The arguments of `f` at state `s`; the forward-dynamics derivatives are taken at `tau`,
/// the state's inverse dynamics plus its friction, so that their q̈ is the state's.
fn arguments<'a>(f: Function, s: &'a State, tau: &'a [f64]) -> Vec<&'a [f64]> {
    use symdyn_generated::Argument;
    f.arguments()
        .iter()
        .map(|a| match a {
            Argument::Q => &s.q[..],
            Argument::Qd => &s.qd[..],
            Argument::Qdd => &s.qdd[..],
            Argument::Tau => tau,
        })
        .collect()
}

/// Evaluates and checks one state: the core results, then every other function of `only`.
fn evaluate_state(
    ev: &mut Evaluation,
    robot: &Evaluator,
    s: &State,
    only: &[Field],
) -> Result<Result<StateResults, String>, Error> {
    let c = core(ev, robot, s)?;
    if let Err(why) = check_core(&c, robot.dof) {
        return Ok(Err(why));
    }
    let mut computed: Vec<(Function, Vec<Vec<f64>>)> = Vec::new();
    let mut fields = Vec::with_capacity(only.len());
    for &field in only {
        let f = field.function();
        let values = match (f, field) {
            (Function::Dynamics, Field::Result(_, k)) => {
                [Some(&c.m), Some(&c.c), Some(&c.g), c.minv.as_ref()][k].cloned()
            }
            (Function::Friction, _) => Some(c.f.clone()),
            (Function::InverseDynamics, _) => Some(c.tau.clone()),
            (_, Field::Parameters(_, "pi")) => Some(robot.parameters.clone()),
            (_, Field::Parameters(..)) => Some(robot.base_parameters.clone()),
            (_, Field::Result(_, k)) => {
                if !computed.iter().any(|(g, _)| *g == f) {
                    let mut outs: Vec<Vec<f64>> =
                        robot.output_lengths(f).map(|l| vec![0.0; l]).collect();
                    let mut slices: Vec<&mut [f64]> = outs.iter_mut().map(|v| &mut v[..]).collect();
                    // τ + F: the torque under which the forward dynamics (friction
                    // included) give back the state's own q̈.
                    let driving: Vec<f64> = c.tau.iter().zip(&c.f).map(|(t, f)| t + f).collect();
                    let args = arguments(f, s, &driving);
                    ev.eval(f, &args, &mut slices).map_err(failed)?;
                    let names = f.outputs().iter().map(|o| o.name);
                    if let Err(why) = check_finite(names.zip(outs.iter().map(|v| &v[..]))) {
                        return Ok(Err(why));
                    }
                    computed.push((f, outs));
                }
                let (_, outs) = computed
                    .iter()
                    .find(|(g, _)| *g == f)
                    .expect("computed above");
                Some(outs[k].clone())
            }
        };
        fields.push((field, values, columns(robot, field)));
    }
    Ok(Ok(StateResults { fields }))
}

/// One pass over the states file: evaluates and checks every state; writes the fields `only`
/// when `out` is given.
fn pass(
    robot: &Evaluator,
    path: &Path,
    input: impl Read,
    only: &[Field],
    out: Option<&mut dyn Write>,
) -> Result<(), Error> {
    let mut ev = robot.evaluation();
    let mut sink = std::io::sink();
    let writing = out.is_some();
    let mut w = JsonLines::new(out.unwrap_or(&mut sink));
    let names: Vec<&str> = only.iter().map(|f| f.name()).collect();
    stream_states_from(input, path, robot.dof, &mut |item| {
        let Item::State(i, s, obj) = &item else {
            return w.item(&item);
        };
        let results = evaluate_state(&mut ev, robot, s, only)?.map_err(|what| Error::States {
            path: path.to_path_buf(),
            what: format!("states[{i}]: {what}"),
        })?;
        if writing {
            w.state_separator()?;
            write_state(w.out(), obj, &names, &results).map_err(JsonLines::io)?;
        }
        Ok(())
    })?;
    w.finish()
}

/// `symdyn eval`: evaluates the fields `only` (see [`parse_only`]) of `robot` at every state of
/// the file `states`, then writes the states with their fields to `out` as JSON. Nothing is
/// written if any state is malformed or any result is not finite.
pub fn eval_states(
    robot: &Evaluator,
    states: &Path,
    only: &[Field],
    out: &mut dyn Write,
) -> Result<(), Error> {
    let only = available(robot, only);
    let io = |source| Error::Io {
        path: states.to_path_buf(),
        source,
    };
    let mut file = crate::input::open(states)?;
    if file.metadata().is_ok_and(|m| m.is_file()) {
        pass(robot, states, &mut file, &only, None)?;
        file.rewind().map_err(io)?;
        return pass(robot, states, &mut file, &only, Some(out));
    }
    // A pipe or device: the first pass keeps what it reads (so `/dev/zero` still fails at its
    // first byte, not after filling the buffer), the second reads the copy.
    let mut tee = Tee {
        inner: Bounded::new(file, MAX_PIPED_STATES_BYTES),
        copy: Vec::new(),
    };
    pass(robot, states, &mut tee, &only, None).map_err(|e| match e {
        Error::States { path, what } if what.contains("larger than the limit") => Error::States {
            path,
            what: format!("{what} for a pipe or device (write it to a file to stream more)"),
        },
        e => e,
    })?;
    pass(robot, states, &tee.copy[..], &only, Some(out))
}

/// A reader that keeps a copy of everything read through it.
struct Tee<R> {
    inner: R,
    copy: Vec<u8>,
}

impl<R: Read> Read for Tee<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.copy.extend_from_slice(&buf[..n]);
        Ok(n)
    }
}
