//! The `symdyn` Python package's extension module, `symdyn._symdyn`: the compiled-in robots
//! (generated code, batched where generated so), any robot file through the interpreted
//! symbolic expansion, the numeric reference, the delay controller's `simulate`, and the controller itself
//! (`Controller`) stepped by the caller's loop.
//!
//! A thin layer over `symdyn-session`: robot resolution and the one evaluator keyed by the
//! runtime's function catalogue (compiled, interpreted, numeric), the batched entry points of
//! `symdyn-generated`, and `simulate` on the session's typed settings, exactly as
//! `symdyn simulate` runs it. What this crate adds is numpy in and out,
//! one state or a batch per call, the GIL released for batches, and Python exceptions for every
//! bad input (no panic crosses into the interpreter: inputs are checked before any call, and a
//! non-finite result is an error, never returned).

mod arrays;
mod batched;
mod call;
mod controller;
mod errors;
mod robot;
mod simulate;

use pyo3::prelude::*;

use crate::robot::PyRobot;

/// The compiled-in robots' names (`symdyn robots`).
#[pyfunction]
fn robots() -> Vec<&'static str> {
    symdyn_generated::ROBOTS.iter().map(|r| r.name()).collect()
}

/// Opens a robot file (a DH table or a URDF pointer, TOML) through the same symbolic expansion
/// the generated code is emitted from, compiled to native code at run time by the JIT
/// (Cranelift): no compiler needed, the same expressions and the same math as the generated
/// code. Where the JIT does not run, the expansion is interpreted (sin and cos from the
/// platform's libm), slower.
#[pyfunction]
fn load(path: std::path::PathBuf) -> PyResult<PyRobot> {
    PyRobot::load(&path.display().to_string())
}

/// The instruction set the batched entry points use (`sse2`, `avx2`, `avx512`; `SYMDYN_ISA`).
#[pyfunction]
fn instruction_set() -> &'static str {
    symdyn_generated::batch::instruction_set().name()
}

#[pymodule]
fn _symdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyRobot>()?;
    m.add_class::<controller::PyController>()?;
    m.add_function(wrap_pyfunction!(robots, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(instruction_set, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    use errors::*;
    m.add("SymdynError", py.get_type::<SymdynError>())?;
    m.add("ShapeError", py.get_type::<ShapeError>())?;
    m.add("DTypeError", py.get_type::<DTypeError>())?;
    m.add("NonFiniteError", py.get_type::<NonFiniteError>())?;
    m.add("UnknownRobotError", py.get_type::<UnknownRobotError>())?;
    m.add("RobotFileError", py.get_type::<RobotFileError>())?;
    m.add("NotAvailableError", py.get_type::<NotAvailableError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("TimingError", py.get_type::<TimingError>())?;
    Ok(())
}
