//! The package's exceptions: one base class, `symdyn.SymdynError` (a `ValueError`), and a
//! subclass per cause, so that callers can catch exactly what they expect. Messages are those of
//! the command line (robot files, unknown robots, non-finite results) or name the argument, the
//! state and the element.

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;

create_exception!(
    symdyn,
    SymdynError,
    PyValueError,
    "Every error symdyn raises: a bad argument, robot file or setting."
);
create_exception!(
    symdyn,
    ShapeError,
    SymdynError,
    "An array argument has the wrong shape (one state `(n,)` or a batch `(k, n)` is expected)."
);
create_exception!(
    symdyn,
    DTypeError,
    SymdynError,
    "An array argument whose elements are not real numbers (float64 is expected; integer \
     arrays and lists of numbers are converted)."
);
create_exception!(
    symdyn,
    NonFiniteError,
    SymdynError,
    "A NaN or infinite input, or a result that overflowed (never returned)."
);
create_exception!(
    symdyn,
    UnknownRobotError,
    SymdynError,
    "A name that is not a compiled-in robot."
);
create_exception!(
    symdyn,
    RobotFileError,
    SymdynError,
    "A robot file (or the URDF it points at) that cannot be read or is invalid."
);
create_exception!(
    symdyn,
    NotAvailableError,
    SymdynError,
    "A function this robot does not have: M⁻¹, forward dynamics, kinematics and derivatives of a \
     robot with a singular mass matrix, or the regressor of the numeric reference."
);
create_exception!(
    symdyn,
    SimulationError,
    SymdynError,
    "Invalid settings of `simulate` (the messages of `symdyn simulate`)."
);

create_exception!(
    symdyn,
    TimingError,
    SymdynError,
    "A `Controller.step` called at a time other than its sample time (early, late, or a time \
     that goes backwards), beyond the controller's tolerance."
);

/// A session library error as the matching exception.
pub fn session_error(e: symdyn_session::Error) -> PyErr {
    use symdyn_session::Error as E;
    let msg = e.to_string();
    match e {
        E::Model(_) | E::Io { .. } | E::Generate(_) => RobotFileError::new_err(msg),
        E::UnknownRobot(_) => UnknownRobotError::new_err(msg),
        _ => SymdynError::new_err(msg),
    }
}
