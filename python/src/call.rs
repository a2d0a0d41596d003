//! One method call on a robot: read the arguments, evaluate every state (the GIL released for
//! batches), check every result finite, return numpy arrays.

use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{self, Arg, Input};
use crate::errors::{NonFiniteError, NotAvailableError, SymdynError};
use symdyn_session::{Evaluation, Evaluator, Failure, Function};

/// Results of a call, one flat buffer per result, and the first state that failed.
struct Outputs {
    buffers: Vec<Vec<f64>>,
}

/// Why a call failed, before it becomes a Python exception (built with the GIL held).
enum CallFailure {
    NotAvailable(String),
    Failed(String),
    NonFinite(String),
}

impl CallFailure {
    fn into_py(self) -> PyErr {
        match self {
            CallFailure::NotAvailable(m) => NotAvailableError::new_err(m),
            CallFailure::Failed(m) => SymdynError::new_err(m),
            CallFailure::NonFinite(m) => NonFiniteError::new_err(m),
        }
    }
}

/// The prefix naming the state of a batch in a message.
fn at_state(batch: Option<usize>, i: usize) -> String {
    match batch {
        Some(_) => format!("state {i}: "),
        None => String::new(),
    }
}

/// Evaluates `f` at each of the states of `args` into fresh buffers, each result checked.
fn evaluate(
    robot: &Evaluator,
    f: Function,
    args: &[Arg],
    batch: Option<usize>,
) -> Result<Outputs, CallFailure> {
    let states = batch.unwrap_or(1);
    let sizes = sizes(robot, f);
    let mut buffers: Vec<Vec<f64>> = sizes.iter().map(|s| vec![0.0; s * states]).collect();
    evaluate_into(robot, f, args, batch, &mut buffers, true)?;
    Ok(Outputs { buffers })
}

/// `(name, shape)` of each result of `f` per state (the names are those of `symdyn eval`'s
/// fields), from the catalogue.
fn results(robot: &Evaluator, f: Function) -> Vec<(&'static str, Vec<usize>)> {
    f.outputs()
        .iter()
        .map(|o| {
            let dims = o.shape.dims(robot.counts());
            (o.name, dims.as_slice().to_vec())
        })
        .collect()
}

/// Values per state of each result of `f`.
fn sizes(robot: &Evaluator, f: Function) -> Vec<usize> {
    robot.output_lengths(f).collect()
}

/// Evaluates `f` at each state of `args` into `buffers` (one per result, sized for the
/// states), through the batched entry points where the robot has them; with `check`, every
/// result is checked finite.
fn evaluate_into(
    robot: &Evaluator,
    f: Function,
    args: &[Arg],
    batch: Option<usize>,
    buffers: &mut [Vec<f64>],
    check: bool,
) -> Result<(), CallFailure> {
    let n = robot.dof;
    let states = batch.unwrap_or(1);
    let results = results(robot, f);
    let sizes = sizes(robot, f);
    if batch.is_some() && crate::batched::try_batched(robot, f, args, buffers) {
        if check {
            check_all(&results, &sizes, buffers, states, batch)?;
        }
        return Ok(());
    }
    let mut ev = Evaluation::new(robot);
    for i in 0..states {
        // Stack arrays, not a Vec per state: at most three arguments and four results.
        let mut state: [&[f64]; 3] = [&[]; 3];
        for (slot, a) in state.iter_mut().zip(args) {
            *slot = &a.values[i * n..(i + 1) * n];
        }
        let mut outs: [&mut [f64]; 4] = Default::default();
        for (slot, (b, s)) in outs.iter_mut().zip(buffers.iter_mut().zip(&sizes)) {
            *slot = &mut b[i * s..(i + 1) * s];
        }
        let outs = &mut outs[..sizes.len()];
        ev.eval(f, &state[..args.len()], outs)
            .map_err(|f| match f {
                Failure::NotAvailable(m) => CallFailure::NotAvailable(m),
                Failure::Failed(m) => CallFailure::Failed(format!("{}{m}", at_state(batch, i))),
            })?;
        if check {
            check_state(&results, outs, batch, i)?;
        }
    }
    Ok(())
}

/// Whether every value is finite: branch-free over the exponent bits, so that LLVM vectorizes
/// it (the check runs on every result of every state).
fn all_finite(v: &[f64]) -> bool {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    v.iter().fold(true, |ok, x| ok & (x.to_bits() & EXP != EXP))
}

/// The results of state `i`, each checked finite (the message of `symdyn eval`).
fn check_state(
    results: &[(&'static str, Vec<usize>)],
    outs: &[&mut [f64]],
    batch: Option<usize>,
    i: usize,
) -> Result<(), CallFailure> {
    if outs.iter().all(|o| all_finite(o)) {
        return Ok(());
    }
    symdyn_session::check_finite(results.iter().zip(outs).map(|((k, _), v)| (*k, &**v)))
        .map_err(|m| CallFailure::NonFinite(format!("{}{m}", at_state(batch, i))))
}

/// Every state's results checked finite (after a batched entry point); the first state with a
/// non-finite value is named.
fn check_all(
    results: &[(&'static str, Vec<usize>)],
    sizes: &[usize],
    buffers: &[Vec<f64>],
    states: usize,
    batch: Option<usize>,
) -> Result<(), CallFailure> {
    if buffers.iter().all(|b| all_finite(b)) {
        return Ok(());
    }
    for i in 0..states {
        let state = buffers
            .iter()
            .zip(sizes)
            .map(|(b, s)| &b[i * s..(i + 1) * s]);
        symdyn_session::check_finite(results.iter().map(|(k, _)| *k).zip(state))
            .map_err(|m| CallFailure::NonFinite(format!("{}{m}", at_state(batch, i))))?;
    }
    Ok(())
}

/// Reads the arguments of `f` from `objs` (in the order of [`Function::arguments`]).
pub fn open_args<'py>(
    robot: &Evaluator,
    f: Function,
    objs: &[&Bound<'py, PyAny>],
) -> PyResult<Vec<Input<'py>>> {
    f.arguments()
        .iter()
        .zip(objs)
        .map(|(arg, obj)| arrays::open(obj, arg.name(), robot.dof))
        .collect()
}

/// The values of every opened argument, checked finite.
fn values<'a>(robot: &Evaluator, inputs: &'a [Input<'_>]) -> PyResult<Vec<Arg<'a>>> {
    inputs.iter().map(|i| i.values(robot.dof)).collect()
}

/// Calls `f` on `robot` with the Python arguments `objs`: one array, or a tuple of arrays for
/// several results.
pub fn call<'py>(
    py: Python<'py>,
    robot: &Evaluator,
    f: Function,
    objs: &[&Bound<'py, PyAny>],
) -> PyResult<Bound<'py, PyAny>> {
    let inputs = open_args(robot, f, objs)?;
    let batch = arrays::common_batch(&inputs)?;
    let args = values(robot, &inputs)?;
    let out = match batch {
        // One state: the GIL is kept (releasing it costs more than the call).
        None => evaluate(robot, f, &args, batch),
        Some(_) => py.detach(|| evaluate(robot, f, &args, batch)),
    }
    .map_err(CallFailure::into_py)?;
    let results = results(robot, f);
    let arrays: Vec<Bound<'py, PyAny>> = out
        .buffers
        .into_iter()
        .zip(&results)
        .map(|(v, (_, shape))| arrays::to_numpy(py, v, batch, shape))
        .collect::<PyResult<_>>()?;
    if arrays.len() == 1 {
        Ok(arrays.into_iter().next().expect("one result"))
    } else {
        Ok(PyTuple::new(py, arrays)?.into_any())
    }
}

/// ns per state of `f` over the states of `objs`, timed in Rust: the best of `repeat` runs of
/// the evaluation `call` makes (the same generated or batched functions) with no checks and no
/// Python, into fresh result buffers each run (`allocate`, as a Rust function returning its
/// results does) or into buffers allocated once: the figures the package's overhead is measured
/// against.
pub fn time_rust(
    py: Python<'_>,
    robot: &Evaluator,
    f: Function,
    objs: &[&Bound<'_, PyAny>],
    repeat: usize,
    allocate: bool,
) -> PyResult<f64> {
    let inputs = open_args(robot, f, objs)?;
    let batch = arrays::common_batch(&inputs)?;
    let args = values(robot, &inputs)?;
    let states = batch.unwrap_or(1);
    let best = py.detach(|| -> Result<f64, CallFailure> {
        let fresh = || -> Vec<Vec<f64>> {
            sizes(robot, f)
                .iter()
                .map(|s| vec![0.0; s * states])
                .collect()
        };
        let mut buffers = fresh();
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let start = std::time::Instant::now();
            if allocate {
                buffers = fresh();
            }
            evaluate_into(robot, f, &args, batch, &mut buffers, false)?;
            std::hint::black_box(&mut buffers);
            best = best.min(start.elapsed().as_secs_f64() * 1e9 / states as f64);
        }
        Ok(best)
    });
    best.map_err(CallFailure::into_py)
}
