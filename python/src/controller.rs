//! `symdyn.Controller`: the delay controller stepped by the caller's own loop (a simulator
//! symdyn does not provide, or a real arm), on the session's [`StepController`]: the same
//! settings, defaults and checks as `simulate`, one `step` per sample.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use symdyn_session::{CommandOut, SimulateSettings, StepController, StepError};

use crate::arrays::{Input, open, shape_text};
use crate::errors::{NonFiniteError, ShapeError, SimulationError, TimingError, UnknownRobotError};
use crate::robot::PyRobot;

/// The delay controller of the paper (a predictor and the feedback-linearizing tracking law)
/// for an arm whose torques arrive D seconds late, stepped by your own loop.
///
/// `Controller(robot="baxter_left", delay=1.0, **settings)`: `robot` is a compiled-in name, a
/// robot file (compiled by the JIT) or a `Robot`; the keyword arguments are those of
/// `simulate` that describe the controller (`trajectory`, `no_predictor`, `scheme`,
/// `no_midpoint`, `incremental_tolerance`, `incremental_refresh`, `alpha`, `beta`, `initial`, `disturbance_estimate`, `disturbance_filter`,
/// `robot_side_loop`, `measurement_delay`) with the same defaults (for Baxter, the paper's task
/// and setting: torque mode, the robot compensating its own gravity), plus `tolerance` (s, how
/// far a step's time may be from its sample time; default Ts/10). With `measurement_delay=S`
/// the controller compensates D + S (`delay` reports it): step it with each measurement's own
/// time stamp. Plant settings (`plant_friction`, `noise`, `packet_loss`, …) are refused: the
/// plant is yours.
///
/// Call `step(t, q, qd)` at t = 0, Ts, 2·Ts, …; it returns the torque to send now, which
/// the robot applies at t + D (over [0, D) it applies `initial_torque`). Errors:
/// `ShapeError`, `NonFiniteError`, `TimingError` (a step early or late by more than the
/// tolerance), `SimulationError` (bad settings).
#[pyclass(module = "symdyn", name = "Controller")]
pub struct PyController {
    inner: StepController,
    out: CommandOut,
    last: Option<CommandOut>,
}

/// The settings a `Controller` takes (the rest of `simulate`'s are the plant's or the run's).
const CONTROLLER_KEYWORDS: [&str; 14] = [
    "trajectory",
    "no_predictor",
    "scheme",
    "no_midpoint",
    "incremental_tolerance",
    "incremental_refresh",
    "alpha",
    "beta",
    "initial",
    "disturbance_estimate",
    "disturbance_filter",
    "robot_side_loop",
    "servo",
    "measurement_delay",
];

fn step_error(e: StepError) -> PyErr {
    let msg = e.to_string();
    match e {
        StepError::Shape { .. } => ShapeError::new_err(msg),
        StepError::NonFinite { .. } => NonFiniteError::new_err(msg),
        StepError::Timing { .. } => TimingError::new_err(msg),
    }
}

fn settings_error(e: symdyn_session::Error) -> PyErr {
    let msg = e.to_string();
    match e {
        symdyn_session::Error::UnknownRobot(_) => UnknownRobotError::new_err(msg),
        _ => SimulationError::new_err(msg),
    }
}

/// One joint vector of `n` values (a 1-D array or a list), opened: a float64 array's own
/// buffer is read in place.
fn joint_vector<'py>(
    obj: &Bound<'py, PyAny>,
    name: &'static str,
    n: usize,
) -> PyResult<Input<'py>> {
    let input = open(obj, name, n)?;
    if input.batch.is_some() {
        return Err(ShapeError::new_err(format!(
            "`{name}` has shape {}: a step takes one state ({n},)",
            shape_text(&input.shape)
        )));
    }
    Ok(input)
}

impl PyController {
    fn settings(
        robot: &Bound<'_, PyAny>,
        delay: f64,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<(SimulateSettings, Option<f64>)> {
        let mut s = SimulateSettings::new(delay);
        if !robot.is_instance_of::<PyRobot>() {
            s.robot = robot
                .extract::<std::path::PathBuf>()
                .map_err(|_| SimulationError::new_err("robot: expected a name, a path or a Robot"))?
                .display()
                .to_string();
        }
        let mut tolerance = None;
        for (k, v) in kwargs.into_iter().flat_map(|kw| kw.iter()) {
            let key = k.extract::<String>()?;
            if key == "tolerance" {
                tolerance = Some(v.extract::<f64>().map_err(|_| {
                    SimulationError::new_err("tolerance: expected a number of seconds")
                })?);
            } else if CONTROLLER_KEYWORDS.contains(&key.as_str()) {
                crate::simulate::set(&mut s, &key, &v)?;
            } else {
                return Err(SimulationError::new_err(format!(
                    "Controller() has no setting `{key}` (the plant is yours; settings: {}, \
                     tolerance)",
                    CONTROLLER_KEYWORDS.join(", ")
                )));
            }
        }
        Ok((s, tolerance))
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (robot = None, delay = 1.0, **kwargs))]
    fn new(
        py: Python<'_>,
        robot: Option<&Bound<'_, PyAny>>,
        delay: f64,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyController> {
        let default = pyo3::types::PyString::new(py, "baxter_left").into_any();
        let robot = robot.unwrap_or(&default);
        let (settings, tolerance) = PyController::settings(robot, delay, kwargs)?;
        let evaluator = robot.cast::<PyRobot>().ok().map(|r| r.get().evaluator());
        let mut inner = py
            .detach(|| match evaluator {
                Some(ev) => StepController::with_evaluator(ev, &settings),
                None => StepController::new(&settings),
            })
            .map_err(settings_error)?;
        if let Some(t) = tolerance {
            if !(t.is_finite() && t >= 0.0 && t < inner.ts / 2.0) {
                return Err(SimulationError::new_err(format!(
                    "tolerance {t} s must be ≥ 0 and below half the sampling period ({} s)",
                    inner.ts / 2.0
                )));
            }
            inner.tolerance = t;
        }
        let n = inner.dof();
        Ok(PyController {
            inner,
            out: CommandOut::new(n),
            last: None,
        })
    }

    /// One control step at time `t` (s; the next sample time, `steps · ts`) with the measured
    /// joint angles `q` and speeds `qd` (shape `(n,)`): returns the torque to send now
    /// (`(n,)`, N·m), applied by the robot at t + D. `effort`, if given, is the torque the
    /// robot reports as having acted beyond its own gravity compensation (read only by the
    /// disturbance estimate).
    #[pyo3(signature = (t, q, qd, effort = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        effort: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let (q, qd) = (joint_vector(q, "q", n)?, joint_vector(qd, "qd", n)?);
        let effort = effort.map(|e| joint_vector(e, "effort", n)).transpose()?;
        let (q, qd) = (q.values(n)?, qd.values(n)?);
        let effort = effort.as_ref().map(|e| e.values(n)).transpose()?;
        self.inner
            .command(
                t,
                &q.values,
                &qd.values,
                effort.as_ref().map(|e| &e.values[..]),
                &mut self.out,
            )
            .map_err(step_error)?;
        if self.inner.robot_side_loop {
            self.last = Some(self.out.clone());
        }
        Ok(self.out.tau.clone().into_pyarray(py).into_any())
    }

    /// Starts over: the initial input history, no disturbance estimate, the next step at t = 0.
    fn reset(&mut self) {
        self.inner.reset();
        self.last = None;
    }

    /// `(q, qd)`: the state the last step predicted for t + D (the measured state without a
    /// predictor; the task's initial pose before the first step).
    #[getter]
    fn prediction<'py>(&self, py: Python<'py>) -> (Bound<'py, PyAny>, Bound<'py, PyAny>) {
        let n = self.inner.dof();
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        self.inner.prediction(&mut q, &mut qd);
        (
            q.into_pyarray(py).into_any(),
            qd.into_pyarray(py).into_any(),
        )
    }

    /// With a robot-side loop (`robot_side_loop=...`), the set-point segment of the last
    /// command: `(q_start, qd_start, q_end, qd_end)`, tracked by the robot's loop over the
    /// period the command acts; `None` in torque mode or before the first step.
    #[getter]
    fn setpoint<'py>(&self, py: Python<'py>) -> Option<[Bound<'py, PyAny>; 4]> {
        let c = self.last.as_ref()?;
        let a = |v: &Vec<f64>| v.clone().into_pyarray(py).into_any();
        Some([a(&c.start.0), a(&c.start.1), a(&c.end.0), a(&c.end.1)])
    }

    /// The torque the robot applies over [0, D), before the first command arrives.
    #[getter]
    fn initial_torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.inner
            .initial_torque
            .clone()
            .into_pyarray(py)
            .into_any()
    }

    /// The sampling period Ts (s).
    #[getter]
    fn ts(&self) -> f64 {
        self.inner.ts
    }

    /// The delay D the controller compensates (s).
    #[getter]
    fn delay(&self) -> f64 {
        self.inner.delay
    }

    /// Joint count n.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// The arm's name.
    #[getter]
    fn robot(&self) -> &str {
        &self.inner.robot
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joint_names.clone()
    }

    /// Whether the robot is to compensate its own gravity (the commands exclude G(q)): true in
    /// the paper's torque mode and with a robot-side loop, false with `initial="gravity-hold"`.
    #[getter]
    fn robot_compensates_gravity(&self) -> bool {
        self.inner.robot_compensates_gravity
    }

    /// Steps taken since construction or `reset()`.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps()
    }

    /// How far a step's time may be from its sample time (s).
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.tolerance
    }

    /// Benchmark aid: ns per step of `count` steps taken in Rust alone (no Python in the loop)
    /// at the state `(q, qd)` from a reset, so that `bench.py` can give the Python call's
    /// overhead in the same run. Resets the controller afterwards.
    fn time_rust_steps(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        count: usize,
    ) -> PyResult<f64> {
        let n = self.inner.dof();
        let (q, qd) = (joint_vector(q, "q", n)?, joint_vector(qd, "qd", n)?);
        let (q, qd) = (
            q.values(n)?.values.into_owned(),
            qd.values(n)?.values.into_owned(),
        );
        self.inner.reset();
        let (inner, out) = (&mut self.inner, &mut self.out);
        let elapsed = py.detach(|| {
            let start = std::time::Instant::now();
            for k in 0..count {
                let t = k as f64 * inner.ts;
                inner.command(t, &q, &qd, None, out)?;
            }
            Ok::<_, StepError>(start.elapsed())
        });
        self.inner.reset();
        self.last = None;
        let elapsed = elapsed.map_err(step_error)?;
        Ok(elapsed.as_nanos() as f64 / count.max(1) as f64)
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller({:?}, delay={}, ts={}, dof={})",
            self.inner.robot,
            self.inner.delay,
            self.inner.ts,
            self.inner.dof()
        )
    }
}
