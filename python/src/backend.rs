//! The three ways a robot is evaluated, behind one per-state call: the compiled-in generated
//! code (`AnyRobot`), the symbolic expansion of a robot file interpreted (no compiler at run
//! time: the same graph `symdyn eval` interprets), and the numeric reference (RNEA, CRBA).

use symdyn_codegen::dynamics::Expansion;
use symdyn_generated::{AnyRobot, CallError};
use symdyn_model::Model;
use symdyn_model::numeric::{self, Workspace};

use crate::quantity::Quantity;

/// Why one state could not be evaluated.
pub enum Failure {
    /// The robot has no such function (singular M, or the numeric reference's regressor).
    NotAvailable(String),
    /// The evaluation itself failed (a factorization, a length).
    Failed(String),
}

impl From<CallError> for Failure {
    fn from(e: CallError) -> Self {
        match e {
            CallError::NoForwardDynamics { .. } => Failure::NotAvailable(e.to_string()),
            CallError::Dimension(_) => Failure::Failed(e.to_string()),
        }
    }
}

impl From<numeric::NumericError> for Failure {
    fn from(e: numeric::NumericError) -> Self {
        Failure::Failed(format!("evaluation failed: {e}"))
    }
}

/// The implementation behind a `Robot`.
pub enum Backend {
    /// Generated code compiled into the package.
    Compiled(&'static dyn AnyRobot),
    /// A robot file's symbolic expansion, interpreted.
    Interpreted(Box<Expansion>),
    /// The numeric reference on the model.
    Numeric,
}

/// One state's arguments, in the order of [`Quantity::arguments`].
pub type Args<'a> = [&'a [f64]];

/// An evaluation context for one call (a state or a batch): the numeric reference's workspace
/// lives here, so that a `Robot` is shared between threads without a lock.
pub struct Evaluation<'a> {
    backend: &'a Backend,
    model: &'a Model,
    /// The robot's name, for `CallError::NoForwardDynamics`.
    name: &'static str,
    workspace: Option<Workspace>,
}

impl<'a> Evaluation<'a> {
    /// A context for `backend` on `model`.
    pub fn new(backend: &'a Backend, model: &'a Model, name: &'static str) -> Self {
        let workspace = matches!(backend, Backend::Numeric).then(|| Workspace::new(model));
        Evaluation {
            backend,
            model,
            name,
            workspace,
        }
    }

    /// Evaluates `q` at one state into `out` (one slice per result of [`Quantity::results`]).
    pub fn eval(
        &mut self,
        q: Quantity,
        args: &Args,
        out: &mut [&mut [f64]],
    ) -> Result<(), Failure> {
        let singular = match self.backend {
            Backend::Compiled(_) => false,
            _ => !self.model.has_forward_dynamics(),
        };
        if singular && q.needs_forward_dynamics() {
            return Err(CallError::NoForwardDynamics { robot: self.name }.into());
        }
        match self.backend {
            Backend::Compiled(r) => compiled(*r, q, args, out).map_err(Failure::from),
            Backend::Interpreted(e) => interpreted(e, q, args, out),
            Backend::Numeric => {
                let ws = self
                    .workspace
                    .get_or_insert_with(|| Workspace::new(self.model));
                reference(self.model, ws, q, args, out)
            }
        }
    }
}

fn compiled(
    r: &dyn AnyRobot,
    q: Quantity,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), CallError> {
    match (q, out) {
        (Quantity::MassMatrix, [m]) => r.mass_matrix_into(a[0], m),
        (Quantity::CoriolisMatrix, [c]) => r.coriolis_matrix_into(a[0], a[1], c),
        (Quantity::Gravity, [g]) => r.gravity_into(a[0], g),
        (Quantity::MassMatrixInverse, [m]) => r.mass_matrix_inverse_into(a[0], m),
        (Quantity::Bias, [b]) => r.bias_into(a[0], a[1], b),
        (Quantity::Friction, [f]) => r.friction_into(a[0], f),
        (Quantity::InverseDynamics, [t]) => r.inverse_dynamics_into(a[0], a[1], a[2], t),
        (Quantity::ForwardDynamics, [x]) => r.forward_dynamics_into(a[0], a[1], a[2], x),
        (Quantity::Dynamics, [m, c, g, mi]) => r.dynamics_into(a[0], a[1], m, c, g, mi),
        (Quantity::ToolPose, [p]) => r.tool_pose_into(a[0], p),
        (Quantity::ToolJacobian, [j]) => r.tool_jacobian_into(a[0], j),
        (Quantity::ToolJacobianDotQd, [o]) => r.tool_jacobian_dot_qd_into(a[0], a[1], o),
        (Quantity::InverseDynamicsDerivatives, [x, y]) => {
            r.inverse_dynamics_derivatives_into(a[0], a[1], a[2], x, y)
        }
        (Quantity::ForwardDynamicsDerivatives, [x, y, z]) => {
            r.forward_dynamics_derivatives_into(a[0], a[1], a[2], x, y, z)
        }
        (Quantity::Regressor, [y]) => r.regressor_into(a[0], a[1], a[2], y),
        (Quantity::BaseRegressor, [y]) => r.base_regressor_into(a[0], a[1], a[2], y),
        // The caller allocates exactly `Quantity::results`; anything else is a length error.
        (_, out) => Err(CallError::Dimension(symdyn_generated::DimensionError {
            argument: "out",
            expected: q.results(r.dof(), 0).len(),
            found: out.len(),
        })),
    }
}

/// The graph's variables for one state: q, q̇, τ, q̈ (see `Expansion`); arguments not taken
/// by `q` stay zero.
fn graph_inputs(n: usize, q: Quantity, a: &Args) -> Vec<f64> {
    let mut inputs = vec![0.0; 4 * n];
    for (name, v) in q.arguments().iter().zip(a) {
        let block = match *name {
            "q" => 0,
            "qd" => 1,
            "tau" => 2,
            _ => 3,
        };
        inputs[block * n..(block + 1) * n].copy_from_slice(v);
    }
    inputs
}

fn interpreted(
    e: &Expansion,
    q: Quantity,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    let n = e.n;
    let inputs = graph_inputs(n, q, a);
    let (k, d) = (&e.kinematics, &e.derivatives);
    let roots: Vec<symdyn_codegen::expr::Id> = match q {
        Quantity::MassMatrix => e.m.clone(),
        Quantity::CoriolisMatrix => e.c.clone(),
        Quantity::Gravity => e.g.clone(),
        Quantity::MassMatrixInverse => e.minv.clone(),
        Quantity::Bias => e.bias.clone(),
        Quantity::Friction => e.friction.clone(),
        Quantity::InverseDynamics => d.inverse_dynamics.clone(),
        Quantity::ForwardDynamics => e.qdd.clone(),
        Quantity::Dynamics => [&e.m[..], &e.c, &e.g, &e.minv].concat(),
        Quantity::ToolPose => k.tool_pose.clone(),
        Quantity::ToolJacobian => k.tool_jacobian.clone(),
        Quantity::ToolJacobianDotQd => k.tool_jacobian_dot_qd.clone(),
        Quantity::InverseDynamicsDerivatives => [&d.dtau_dq[..], &d.dtau_dqd].concat(),
        Quantity::Regressor | Quantity::BaseRegressor => e.regressor.clone(),
        Quantity::ForwardDynamicsDerivatives => {
            // `symdyn eval`'s own path: the graph's ∂τ/∂x and LDLᵀ factors, then the solves.
            let mut x = symdyn_cli::eval_derived::Derived::zeros(n);
            let zeros = vec![0.0; n];
            symdyn_cli::eval_derived::interpreted(e, a[0], a[1], &zeros, a[2], &mut x);
            for (o, v) in out.iter_mut().zip([&x.dqdd_dq, &x.dqdd_dqd, &x.dqdd_dtau]) {
                o.copy_from_slice(v);
            }
            return Ok(());
        }
    };
    let values = e.graph.eval(&roots, &inputs);
    if q == Quantity::BaseRegressor {
        // Y_b is the base columns of Y, row by row.
        let cols = &e.base.columns;
        for (j, row) in values.chunks_exact(10 * n).enumerate() {
            for (c, &col) in cols.iter().enumerate() {
                out[0][j * cols.len() + c] = row[col];
            }
        }
        return Ok(());
    }
    let mut at = 0;
    for o in out.iter_mut() {
        o.copy_from_slice(&values[at..at + o.len()]);
        at += o.len();
    }
    Ok(())
}

fn reference(
    m: &Model,
    ws: &mut Workspace,
    q: Quantity,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    match (q, out) {
        (Quantity::MassMatrix, [o]) => numeric::mass_matrix(m, ws, a[0], o)?,
        (Quantity::CoriolisMatrix, [o]) => numeric::coriolis_matrix(m, ws, a[0], a[1], o)?,
        (Quantity::Gravity, [o]) => numeric::gravity(m, ws, a[0], o)?,
        (Quantity::MassMatrixInverse, [o]) => numeric::mass_matrix_inverse(m, ws, a[0], o)?,
        (Quantity::Bias, [o]) => numeric::bias(m, ws, a[0], a[1], o)?,
        (Quantity::Friction, [o]) => numeric::friction(m, a[0], o)?,
        (Quantity::InverseDynamics, [o]) => numeric::rnea(m, ws, a[0], a[1], a[2], o)?,
        (Quantity::ForwardDynamics, [o]) => numeric::forward_dynamics(m, ws, a[0], a[1], a[2], o)?,
        (Quantity::Dynamics, [mm, c, g, mi]) => {
            numeric::mass_matrix(m, ws, a[0], mm)?;
            numeric::coriolis_matrix(m, ws, a[0], a[1], c)?;
            numeric::gravity(m, ws, a[0], g)?;
            numeric::mass_matrix_inverse(m, ws, a[0], mi)?;
        }
        (Quantity::ToolPose, [o]) => {
            let pose = numeric::tool_pose(m, ws, a[0])?;
            o.fill(0.0);
            for r in 0..3 {
                for c in 0..3 {
                    o[r * 4 + c] = pose.rotation[(r, c)];
                }
                o[r * 4 + 3] = pose.translation[r];
            }
            o[15] = 1.0;
        }
        (Quantity::ToolJacobian, [o]) => numeric::tool_jacobian(m, ws, a[0], o)?,
        (Quantity::ToolJacobianDotQd, [o]) => numeric::tool_jacobian_dot_qd(m, ws, a[0], a[1], o)?,
        (Quantity::InverseDynamicsDerivatives, [x, y]) => {
            numeric::inverse_dynamics_derivatives(m, ws, a[0], a[1], a[2], x, y)?
        }
        (Quantity::ForwardDynamicsDerivatives, [x, y, z]) => {
            numeric::forward_dynamics_derivatives(m, ws, a[0], a[1], a[2], x, y, z)?
        }
        (Quantity::Regressor | Quantity::BaseRegressor, _) => {
            return Err(Failure::NotAvailable(format!(
                "`{}`: the numeric reference has no regressor (use the generated or \
                 interpreted robot)",
                q.name()
            )));
        }
        (_, _) => return Err(Failure::Failed(format!("`{}`: wrong outputs", q.name()))),
    }
    Ok(())
}
