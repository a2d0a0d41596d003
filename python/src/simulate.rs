//! `symdyn.simulate(...)`: one closed-loop run of the delay controller, exactly as
//! `symdyn simulate` runs it: its keyword arguments are the fields of the session's
//! [`SimulateSettings`] (the command's flags with `_` for `-`), with the same defaults and checks,
//! returned as numpy arrays and the summary.

use std::path::PathBuf;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use symdyn_session::{
    IntegralGain, SchemeChoice, SimulateSettings, Simulation, friction_from,
    initial_input_from_name, parse_plant_sea, parse_robot_side_loop, push_from,
};

use crate::arrays::to_numpy;
use crate::errors::{SimulationError, SymdynError, UnknownRobotError};

/// Every keyword argument `simulate` takes.
const KEYWORDS: [&str; 40] = [
    "delay",
    "robot",
    "trajectory",
    "no_predictor",
    "scheme",
    "no_midpoint",
    "incremental_tolerance",
    "incremental_refresh",
    "incremental_audit",
    "alpha",
    "beta",
    "duration",
    "initial",
    "plant_model",
    "param_error",
    "payload",
    "payload_at",
    "plant_friction",
    "push",
    "encoder_resolution",
    "plant_sea",
    "torque_sensor_resolution",
    "torque_sensor_noise",
    "open_loop",
    "torque_lag",
    "disturbance_estimate",
    "disturbance_filter",
    "mass_scale",
    "plant_delay",
    "noise",
    "seed",
    "robot_side_loop",
    "servo",
    "network_delay",
    "delay_jitter",
    "packet_loss",
    "measurement_delay",
    "command_rate_limit",
    "integral",
    "out",
];

fn bad(key: &str, what: impl std::fmt::Display) -> PyErr {
    SimulationError::new_err(format!("{key}: {what}"))
}

/// One number (an int or a float; not a bool).
fn number(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(bad(key, "expected a number, got a bool"));
    }
    v.extract::<f64>().map_err(|_| {
        bad(
            key,
            format!(
                "expected a number, got `{}`",
                v.str().map(|s| s.to_string()).unwrap_or_default()
            ),
        )
    })
}

/// A number or a sequence of numbers (one per joint).
fn numbers(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(x) = number(key, v) {
        return Ok(vec![x]);
    }
    let items: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .map_err(|_| bad(key, "expected a number or a sequence of numbers"))?
        .collect::<PyResult<_>>()?;
    items.iter().map(|x| number(key, x)).collect()
}

fn flag(key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    v.extract::<bool>()
        .map_err(|_| bad(key, "expected True or False"))
}

fn text(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    v.extract::<String>()
        .map_err(|_| bad(key, "expected a string"))
}

/// `plant_sea`'s value: a bool, `"baxter"`, `"K,B,KTAU"` or three numbers.
fn plant_sea(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<symdyn_session::SeriesElastic>> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return match flag(key, v)? {
            true => Ok(Some(symdyn_session::SeriesElastic::Baxter)),
            false => Ok(None),
        };
    }
    let spec = match v.extract::<String>() {
        Ok(t) => t,
        Err(_) => numbers(key, v)?
            .iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(","),
    };
    parse_plant_sea(&spec).map(Some).map_err(|e| bad(key, e))
}

/// Sets the field `key` of `s` from the Python value `v` (`None`: the default).
pub(crate) fn set(s: &mut SimulateSettings, key: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
    if v.is_none() || set_controller(s, key, v)? || set_plant(s, key, v)? {
        return Ok(());
    }
    if key == "out" {
        return Err(SimulationError::new_err(
            "simulate() returns the run; write files with the `symdyn simulate --out DIR` command",
        ));
    }
    Err(SimulationError::new_err(format!(
        "unknown keyword argument `{key}`; known: {}",
        KEYWORDS.join(", ")
    )))
}

/// [`set`] for the keys of the controller and the run (true if `key` is one).
fn set_controller(s: &mut SimulateSettings, key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match key {
        "delay" => s.delay = number(key, v)?,
        "robot" => s.robot = text(key, v)?,
        "trajectory" => {
            s.trajectory = Some(
                v.extract::<PathBuf>()
                    .map_err(|_| bad(key, "expected a path"))?,
            )
        }
        "no_predictor" => s.no_predictor = flag(key, v)?,
        "scheme" => {
            let name = text(key, v)?;
            s.scheme = SchemeChoice::from_name(&name).ok_or_else(|| {
                bad(
                    key,
                    format!("`{name}`: one of resim, incremental, eq9, linear"),
                )
            })?;
        }
        "no_midpoint" => s.no_midpoint = flag(key, v)?,
        "incremental_tolerance" => s.incremental_tolerance = Some(number(key, v)?),
        "incremental_refresh" => {
            s.incremental_refresh = Some(
                v.extract::<usize>()
                    .map_err(|_| bad(key, "expected a positive integer"))?,
            )
        }
        "incremental_audit" => s.incremental_audit = flag(key, v)?,
        "alpha" => s.alpha = numbers(key, v)?,
        "beta" => s.beta = numbers(key, v)?,
        "duration" => s.duration = number(key, v)?,
        "initial" => {
            let name = text(key, v)?;
            s.initial =
                Some(initial_input_from_name(&name).ok_or_else(|| {
                    bad(key, format!("`{name}`: one of gravity-hold, zero, hold"))
                })?);
        }
        "open_loop" => s.open_loop = flag(key, v)?,
        "torque_lag" => s.torque_lag = Some(number(key, v)?),
        "disturbance_estimate" => s.disturbance_estimate = flag(key, v)?,
        "disturbance_filter" => s.disturbance_filter = number(key, v)?,
        "measurement_delay" => s.measurement_delay = number(key, v)?,
        // `integral="auto"` or a gain k_I (1/s³).
        "integral" => {
            let text = match v.extract::<String>() {
                Ok(t) => t,
                Err(_) => format!("{:?}", number(key, v)?),
            };
            s.integral = Some(IntegralGain::parse(&text).map_err(|e| bad(key, e))?);
        }
        // `servo`: the old name of `robot_side_loop` (a bare number is `mhat:OMEGA`).
        "robot_side_loop" | "servo" => {
            let text = match v.extract::<String>() {
                Ok(t) => t,
                Err(_) => format!("{:?}", number(key, v)?),
            };
            s.robot_side_loop = parse_robot_side_loop(&text).map_err(|e| bad(key, e))?;
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// [`set`] for the keys of the plant and the link to it (true if `key` is one).
fn set_plant(s: &mut SimulateSettings, key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match key {
        "plant_model" => s.plant_model = Some(text(key, v)?),
        "param_error" => s.param_error = number(key, v)?,
        "payload" => s.payload = number(key, v)?,
        "payload_at" => s.payload_at = Some(number(key, v)?),
        "plant_friction" => {
            s.plant_friction = Some(friction_from(&numbers(key, v)?).map_err(|e| bad(key, e))?)
        }
        "push" => s.push = Some(push_from(&numbers(key, v)?).map_err(|e| bad(key, e))?),
        "encoder_resolution" => s.encoder_resolution = Some(number(key, v)?),
        // `plant_sea=True` or `"baxter"`: Baxter's actuators; `[K, B, KTAU]` (or the string
        // `"K,B,KTAU"`): the same on every joint; `False`: none.
        "plant_sea" => s.plant_sea = plant_sea(key, v)?,
        "torque_sensor_resolution" => s.torque_sensor_resolution = Some(number(key, v)?),
        "torque_sensor_noise" => s.torque_sensor_noise = number(key, v)?,
        "mass_scale" => s.mass_scale = number(key, v)?,
        "plant_delay" => s.plant_delay = Some(number(key, v)?),
        "noise" => s.noise = number(key, v)?,
        "network_delay" => s.network_delay = number(key, v)?,
        "delay_jitter" => s.delay_jitter = number(key, v)?,
        "packet_loss" => s.packet_loss = number(key, v)?,
        "command_rate_limit" => s.command_rate_limit = Some(number(key, v)?),
        "seed" => {
            s.seed = v
                .extract::<u64>()
                .map_err(|_| bad(key, "expected a non-negative integer"))?
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// A JSON value as the Python object `json.loads` would give.
fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_python(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_python(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Runs the controller: `simulate(delay=1.0, robot="baxter_left", trajectory=None, …)` with
/// the keyword arguments of `symdyn simulate`'s flags. Returns a dict: `summary` (the
/// figures of merit), `report` (everything `symdyn simulate` prints: robot, plant, delay
/// margin, summary), `joint_names`, and arrays `t` (s,) and `q`, `qd`, `q_des`, `qd_des`, `e1`,
/// `tau_cmd`, `tau`, `q_pred`, `effort` (s, n), one row per control period.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
pub fn simulate<'py>(
    py: Python<'py>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut settings = SimulateSettings::new(f64::NAN);
    let mut delay_given = false;
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let key = k.extract::<String>()?;
            delay_given |= key == "delay" && !v.is_none();
            set(&mut settings, &key, &v)?;
        }
    }
    if !delay_given {
        return Err(SimulationError::new_err(
            "the delay is required: simulate(delay=D) with D in seconds",
        ));
    }
    let sim: Simulation = py
        .detach(|| {
            symdyn_session::simulate(&settings).map_err(|e| {
                let unknown = matches!(e, symdyn_session::Error::UnknownRobot(_));
                (unknown, e.to_string())
            })
        })
        .map_err(|(unknown, msg)| match unknown {
            true => UnknownRobotError::new_err(msg),
            false => SimulationError::new_err(msg),
        })?;
    let report = to_python(py, &sim.report)?;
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
        d.set_item(name, to_python_array(py, values, samples, n)?)?;
    }
    Ok(d)
}

fn to_python_array<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    samples: usize,
    n: usize,
) -> PyResult<Bound<'py, PyAny>> {
    to_numpy(py, values, Some(samples), &[n])
}
