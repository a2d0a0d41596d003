//! `symdyn.simulate(...)`: one closed-loop run of the delay controller, exactly as
//! `symdyn simulate` runs it (its flags as keyword arguments, parsed by the command line's own
//! parser), returned as numpy arrays and the summary.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};

use crate::arrays::to_numpy;
use crate::errors::{SimulationError, SymdynError, UnknownRobotError};

/// A keyword argument as `symdyn simulate` flags: `delay=0.5` → `--delay 0.5`,
/// `no_predictor=True` → `--no-predictor` (False: left out), `alpha=[3, 4, …]` →
/// `--alpha 3,4,…`, `None` left out.
fn flags(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    if key == "out" {
        return Err(SimulationError::new_err(
            "simulate() returns the run; write files with the `symdyn simulate --out DIR` command",
        ));
    }
    let flag = format!("--{}", key.replace('_', "-"));
    if value.is_none() {
        return Ok(vec![]);
    }
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(if b.is_true() { vec![flag] } else { vec![] });
    }
    let text = |v: &Bound<'_, PyAny>| -> PyResult<String> {
        if let Ok(f) = v.extract::<f64>() {
            // Rust's shortest round-trip formatting: the number the command line would parse.
            if v.extract::<i64>().is_err() {
                return Ok(format!("{f:?}"));
            }
        }
        Ok(v.str()?.to_string())
    };
    if value.cast::<PyList>().is_ok()
        || value.cast::<PyTuple>().is_ok()
        || value.hasattr("tolist")?
    {
        let items: Vec<Bound<'_, PyAny>> = value.try_iter()?.collect::<PyResult<_>>()?;
        let joined = items
            .iter()
            .map(text)
            .collect::<PyResult<Vec<_>>>()?
            .join(",");
        return Ok(vec![format!("{flag}={joined}")]);
    }
    Ok(vec![format!("{flag}={}", text(value)?)])
}

/// Runs the controller: `simulate(delay=1.0, robot="baxter_left", trajectory=None, …)` with
/// the keyword arguments of `symdyn simulate`'s flags. Returns a dict: `summary` (the
/// figures of merit), `report` (everything `symdyn simulate` prints: robot, plant, delay
/// margin, summary), `joint_names`, and arrays `t` (s,) and `q`, `qd`, `q_des`, `qd_des`, `e1`,
/// `tau_cmd`, `tau`, `q_pred` (s, n), one row per control period.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
pub fn simulate<'py>(
    py: Python<'py>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut argv = Vec::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            argv.extend(flags(&k.extract::<String>()?, &v)?);
        }
    }
    let args = symdyn_cli::parse_simulate_args(argv)
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    let sim = py
        .detach(|| {
            symdyn_cli::simulate(&args).map_err(|e| {
                let unknown = matches!(e, symdyn_cli::CliError::UnknownRobot(_));
                (unknown, e.to_string())
            })
        })
        .map_err(|(unknown, msg)| match unknown {
            true => UnknownRobotError::new_err(msg),
            false => SimulationError::new_err(msg),
        })?;
    let json = py.import("json")?;
    let report = json.call_method1("loads", (sim.report.to_string(),))?;
    let d = PyDict::new(py);
    d.set_item("summary", report.get_item("summary")?)?;
    d.set_item("report", report)?;
    d.set_item("joint_names", sim.joint_names.clone())?;
    let n = sim.joint_names.len();
    let samples = sim.t.len();
    d.set_item("t", sim.t.into_pyarray(py))?;
    for (name, values) in sim.series {
        if values.len() != samples * n {
            return Err(SymdynError::new_err(format!(
                "series `{name}` has the wrong length"
            )));
        }
        d.set_item(name, to_numpy(py, values, Some(samples), &[n])?)?;
    }
    Ok(d)
}
