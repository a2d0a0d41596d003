//! `symdyn.Robot`: a compiled-in robot, a robot file compiled at run time (the JIT), or the
//! numeric reference of either, with every function taking numpy arrays of one state or a batch.

use std::sync::Arc;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use symdyn_session::{Evaluator, Function};

use crate::call::{call, time_rust};
use crate::errors::{SymdynError, session_error};

/// A robot arm: its dynamics, kinematics, derivatives and regressors on numpy arrays.
///
/// `Robot(name)` opens a compiled-in robot (see `robots()`) or, like the `symdyn` command, a
/// robot file path (the compiled code if it is the very model compiled in, else compiled at
/// run time by the JIT); `load(path)` always compiles the robot file with the JIT (the
/// interpreter where the JIT does not run); `robot.numeric()` is the numeric reference of the
/// same model.
///
/// Every function takes one state (arrays of shape `(n,)`) or a batch (`(k, n)`, every argument
/// with the same k) and returns arrays of the result's shape, or `(k, …)` for a batch. Integer
/// arrays and lists are converted to float64. Errors are `SymdynError` subclasses: `ShapeError`,
/// `DTypeError`, `NonFiniteError` (a NaN or infinite input, or a result that overflowed),
/// `NotAvailableError`.
#[pyclass(module = "symdyn", name = "Robot", frozen)]
pub struct PyRobot {
    data: Arc<Evaluator>,
}

impl PyRobot {
    /// A robot file, compiled at run time (`symdyn.load`; interpreted where the JIT does not
    /// run).
    pub fn load(path: &str) -> PyResult<PyRobot> {
        let model = symdyn_model::load_robot_file(std::path::Path::new(path))
            .map_err(|e| session_error(e.into()))?;
        Ok(PyRobot {
            data: Arc::new(Evaluator::jit(model, path.to_string())),
        })
    }

    /// The evaluator behind the robot (shared).
    pub fn evaluator(&self) -> Arc<Evaluator> {
        Arc::clone(&self.data)
    }

    fn run<'py>(
        &self,
        py: Python<'py>,
        f: Function,
        args: &[&Bound<'py, PyAny>],
    ) -> PyResult<Bound<'py, PyAny>> {
        call(py, &self.data, f, args)
    }
}

#[pymethods]
impl PyRobot {
    /// Opens the compiled-in robot `name`, or the robot file at that path.
    #[new]
    fn new(name: &str) -> PyResult<PyRobot> {
        let sel = symdyn_session::select(name).map_err(session_error)?;
        let data = Evaluator::of(sel, false).map_err(session_error)?;
        Ok(PyRobot {
            data: Arc::new(data),
        })
    }

    /// The numeric reference (recursive Newton–Euler, CRBA; central differences for the
    /// derivatives) on the same model: the independent check of the generated code.
    fn numeric(&self) -> PyRobot {
        PyRobot {
            data: Arc::new(self.data.numeric()),
        }
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.data.name
    }
    /// Degrees of freedom n.
    #[getter]
    fn dof(&self) -> usize {
        self.data.dof
    }
    /// `"compiled"`, `"jit"`, `"interpreted"` or `"numeric"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.data.backend.name()
    }
    /// The robot file it comes from.
    #[getter]
    fn source(&self) -> &str {
        &self.data.source
    }
    /// Whether M is regular (M⁻¹, forward dynamics, kinematics and derivatives exist).
    #[getter]
    fn has_forward_dynamics(&self) -> bool {
        self.data.model.has_forward_dynamics()
    }
    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.data
            .model
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }
    /// Joint limits: a dict of arrays `lower`, `upper` (rad or m), `velocity`, `effort`
    /// (±inf where the robot file gives none).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let j = self.data.model.joints();
        let d = PyDict::new(py);
        let col = |f: fn(&symdyn_model::Limits) -> f64| -> Vec<f64> {
            j.iter().map(|x| f(&x.limits)).collect()
        };
        d.set_item("lower", col(|l| l.lower).into_pyarray(py))?;
        d.set_item("upper", col(|l| l.upper).into_pyarray(py))?;
        d.set_item("velocity", col(|l| l.velocity).into_pyarray(py))?;
        d.set_item("effort", col(|l| l.effort).into_pyarray(py))?;
        Ok(d)
    }
    /// Gravity acceleration in the base frame, shape (3,), m/s².
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let g = self.data.model.gravity();
        vec![g[0], g[1], g[2]].into_pyarray(py).into_any()
    }
    /// π: the robot file's ten standard inertial parameters per body (10n).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.data.parameters.clone().into_pyarray(py).into_any()
    }
    /// π_b = K π: the base parameters (b; empty for the numeric reference).
    #[getter]
    fn base_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.data
            .base_parameters
            .clone()
            .into_pyarray(py)
            .into_any()
    }
    /// Each base parameter written out, e.g. `Izz1 + Iyy2 + 0.0324·m3`.
    #[getter]
    fn base_parameter_names(&self) -> Vec<String> {
        self.data.base_parameter_names.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot('{}', dof={}, {})",
            self.data.name,
            self.data.dof,
            self.kind()
        )
    }

    /// M(q), (n, n).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::MassMatrix, &[q])
    }
    /// C(q, q̇) (Christoffel symbols; Ṁ − 2C is skew-symmetric), (n, n).
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::CoriolisMatrix, &[q, qd])
    }
    /// G(q), (n,).
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::Gravity, &[q])
    }
    /// M⁻¹(q), (n, n).
    fn mass_matrix_inverse<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::MassMatrixInverse, &[q])
    }
    /// C(q, q̇) q̇ + G(q), (n,).
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::Bias, &[q, qd])
    }
    /// Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇), (n,).
    fn friction<'py>(
        &self,
        py: Python<'py>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::Friction, &[qd])
    }
    /// τ = M q̈ + C q̇ + G (armature in M, friction not), (n,).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::InverseDynamics, &[q, qd, qdd])
    }
    /// q̈ = M⁻¹(τ − C q̇ − G − F), (n,); batched on the CPU's lanes where the robot has it.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ForwardDynamics, &[q, qd, tau])
    }
    /// (M, C, G, M⁻¹) in one call with shared subexpressions; batched where the robot has it.
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::Dynamics, &[q, qd])
    }
    /// The tool frame in the base frame, homogeneous (4, 4).
    fn tool_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ToolPose, &[q])
    }
    /// The geometric tool Jacobian, rows vx, vy, vz, ωx, ωy, ωz in base axes, (6, n).
    fn tool_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ToolJacobian, &[q])
    }
    /// (T_tip, J_tip): the tool pose (4, 4) and Jacobian (6, n) in one pass.
    fn tool_pose_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ToolPoseJacobian, &[q])
    }
    /// The pose of each body frame in the base frame, homogeneous (n, 4, 4).
    fn link_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::LinkPoses, &[q])
    }
    /// J̇ q̇ of the tool, (6,).
    fn tool_jacobian_dot_qd<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ToolJacobianDotQd, &[q, qd])
    }
    /// (∂τ/∂q, ∂τ/∂q̇), each (n, n), `[i, j] = ∂τᵢ/∂xⱼ`.
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::InverseDynamicsDerivatives, &[q, qd, qdd])
    }
    /// (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) at (q, q̇, τ), each (n, n).
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::ForwardDynamicsDerivatives, &[q, qd, tau])
    }
    /// The regressor Y(q, q̇, q̈), (n, 10n): τ − armature ⊙ q̈ = Y π.
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::Regressor, &[q, qd, qdd])
    }
    /// The base regressor Y_b(q, q̇, q̈), (n, b): Y π = Y_b π_b.
    fn base_regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run(py, Function::BaseRegressor, &[q, qd, qdd])
    }

    /// ns per state of the method `function` over the given states, timed in Rust (best of
    /// `repeat`; the same code path, no Python): the baseline of the package's overhead.
    /// With `allocate` (the default) each run writes into fresh result buffers, as a Rust
    /// function returning its results does; without, into buffers allocated once.
    #[pyo3(signature = (function, *args, repeat = 5, allocate = true))]
    fn time_rust(
        &self,
        py: Python<'_>,
        function: &str,
        args: Vec<Bound<'_, PyAny>>,
        repeat: usize,
        allocate: bool,
    ) -> PyResult<f64> {
        let f = Function::from_name(function).ok_or_else(|| {
            SymdynError::new_err(format!(
                "unknown function `{function}`; known: {}",
                Function::ALL.map(Function::name).join(", ")
            ))
        })?;
        if args.len() != f.arguments().len() {
            let names: Vec<&str> = f.arguments().iter().map(|a| a.name()).collect();
            return Err(SymdynError::new_err(format!(
                "`{function}` takes {} arguments ({}), got {}",
                names.len(),
                names.join(", "),
                args.len()
            )));
        }
        let refs: Vec<&Bound<'_, PyAny>> = args.iter().collect();
        time_rust(py, &self.data, f, &refs, repeat, allocate)
    }
}
