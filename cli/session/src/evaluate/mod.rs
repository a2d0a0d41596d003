//! One evaluator over the four ways a robot is evaluated, keyed by the runtime's catalogue of
//! functions ([`Function`]): the compiled-in generated code ([`AnyRobot`]), the symbolic
//! expansion of a robot file compiled to native code at run time (the JIT, [`JitRobot`]: the
//! very graph the code is emitted from, no compiler needed) or interpreted (the fallback where
//! the JIT does not run), and the numeric reference (RNEA, CRBA; independent of the expansion).
//!
//! `symdyn eval`, the Python package and the fuzz targets all call [`Evaluation::eval`].

mod compiled;
mod interpreted;
mod jit;
mod numeric;

use std::sync::Arc;

use symdyn_codegen::dynamics::{Expansion, expand};
use symdyn_generated::{AnyRobot, CallError, Counts, Function};
use symdyn_jit::JitRobot;
use symdyn_model::Model;
use symdyn_model::numeric::{NumericError, Workspace};

use crate::Error;
use crate::source::Selected;

/// Why one state could not be evaluated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Failure {
    /// The robot has no such function (a singular M, or the numeric reference's regressor).
    #[error("{0}")]
    NotAvailable(String),
    /// The evaluation itself failed (a factorization, a length).
    #[error("{0}")]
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

impl From<NumericError> for Failure {
    fn from(e: NumericError) -> Self {
        Failure::Failed(format!("evaluation failed: {e}"))
    }
}

impl From<symdyn_codegen::dynamics::InputLengthError> for Failure {
    fn from(e: symdyn_codegen::dynamics::InputLengthError) -> Self {
        Failure::Failed(e.to_string())
    }
}

/// The implementation behind a robot.
pub enum Backend {
    /// Generated code compiled into this binary.
    Compiled(&'static dyn AnyRobot),
    /// A robot file's symbolic expansion, interpreted.
    Interpreted(Box<Expansion>),
    /// A robot file's symbolic expansion, compiled to native code at run time.
    Jit(Box<JitRobot>),
    /// The numeric reference on the model.
    Numeric,
}

impl Backend {
    /// The backend's name, as reports print it.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Compiled(_) => "compiled",
            Backend::Interpreted(_) => "interpreted",
            Backend::Jit(_) => "jit",
            Backend::Numeric => "numeric",
        }
    }
}

/// Which backend evaluates a selected robot ([`Evaluator::with_backend`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackendChoice {
    /// The compiled code of a compiled-in robot, else the JIT.
    Auto,
    /// The compiled-in generated code (an error for a robot that is not compiled in).
    Compiled,
    /// The expansion compiled at run time (the interpreter where the JIT does not run).
    Jit,
    /// The expansion interpreted.
    Interpret,
    /// The numeric reference.
    Numeric,
}

impl BackendChoice {
    /// The choices by name, as `--backend` takes them.
    pub const NAMES: [(&'static str, BackendChoice); 5] = [
        ("auto", BackendChoice::Auto),
        ("compiled", BackendChoice::Compiled),
        ("jit", BackendChoice::Jit),
        ("interpret", BackendChoice::Interpret),
        ("numeric", BackendChoice::Numeric),
    ];

    /// The choice named `name` ([`BackendChoice::NAMES`]).
    pub fn from_name(name: &str) -> Option<BackendChoice> {
        BackendChoice::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, c)| c)
    }
}

/// One state's arguments, in the order of [`Function::arguments`].
pub type Args<'a> = [&'a [f64]];

/// A robot ready to evaluate: its backend, its validated model and the figures every backend
/// reports the same way (parameters, base parameters). Read-only, shared between threads.
pub struct Evaluator {
    /// How it is evaluated.
    pub backend: Backend,
    /// The validated model (a compiled-in robot's rebuilt from its embedded files).
    pub model: Arc<Model>,
    /// The robot's name, kept for the life of the process (`CallError` wants `&'static str`;
    /// one short string per robot opened).
    pub name: &'static str,
    /// Degrees of freedom.
    pub dof: usize,
    /// Number of base parameters (0 for the numeric reference, which has no regressor).
    pub base_count: usize,
    /// π of the robot file.
    pub parameters: Vec<f64>,
    /// π_b of the robot file (empty for the numeric reference).
    pub base_parameters: Vec<f64>,
    /// Each base parameter written out (empty for the numeric reference).
    pub base_parameter_names: Vec<String>,
    /// The robot file.
    pub source: String,
}

impl Evaluator {
    /// A compiled-in robot's generated code.
    pub fn compiled(r: &'static dyn AnyRobot) -> Result<Evaluator, Error> {
        let model = crate::source::compiled_model(r)?;
        let p = r.inertial_parameters();
        Ok(Evaluator {
            backend: Backend::Compiled(r),
            model: Arc::new(model),
            name: r.name(),
            dof: r.dof(),
            base_count: p.base_count(),
            parameters: p.standard.to_vec(),
            base_parameters: p.base.to_vec(),
            base_parameter_names: p.base_names.iter().map(|s| s.to_string()).collect(),
            source: format!("generated/{}", r.source()),
        })
    }

    /// `model`'s symbolic expansion, interpreted (`source` is its robot file, for reports).
    pub fn interpreted(model: Model, source: String) -> Evaluator {
        let e = expand(&model);
        Evaluator::of_expansion(model, source, e, |e, _| Backend::Interpreted(Box::new(e)))
    }

    /// `model`'s symbolic expansion compiled to native code (`source` is its robot file, for
    /// reports); interpreted instead where the JIT cannot compile it (a machine Cranelift does
    /// not support).
    pub fn jit(model: Model, source: String) -> Evaluator {
        let e = expand(&model);
        Evaluator::of_expansion(model, source, e, |e, name| match JitRobot::new(&e, name) {
            Ok(j) => Backend::Jit(Box::new(j)),
            Err(_) => Backend::Interpreted(Box::new(e)),
        })
    }

    /// An evaluator of `model` from its expansion `e`, the backend made by `backend` (from the
    /// expansion and the robot's name).
    fn of_expansion(
        model: Model,
        source: String,
        e: Expansion,
        backend: impl FnOnce(Expansion, &'static str) -> Backend,
    ) -> Evaluator {
        let parameters = model.standard_parameters();
        let name = symdyn_model::interned::interned_str(model.name());
        let (base_count, base_parameters, base_parameter_names) = (
            e.base.count(),
            e.base.reduce(&parameters),
            e.base.names.clone(),
        );
        Evaluator {
            name,
            dof: model.dof(),
            base_count,
            base_parameters,
            base_parameter_names,
            parameters,
            backend: backend(e, name),
            model: Arc::new(model),
            source,
        }
    }

    /// A selected robot: its compiled code if it has one, else its expansion compiled by the
    /// JIT (interpreted where the JIT does not run); with `numeric`, the numeric reference of
    /// its model.
    pub fn of(sel: Selected, numeric: bool) -> Result<Evaluator, Error> {
        Evaluator::with_backend(
            sel,
            if numeric {
                BackendChoice::Numeric
            } else {
                BackendChoice::Auto
            },
        )
    }

    /// A selected robot through the backend `choice` ([`BackendChoice`]).
    pub fn with_backend(sel: Selected, choice: BackendChoice) -> Result<Evaluator, Error> {
        let source = sel.path.display().to_string();
        Ok(match (choice, sel.compiled) {
            (BackendChoice::Auto | BackendChoice::Compiled, Some(r)) => Evaluator::compiled(r)?,
            (BackendChoice::Compiled, None) => {
                return Err(Error::Usage(format!(
                    "`{source}` is not compiled in (see `symdyn robots`); use `--backend jit`"
                )));
            }
            (BackendChoice::Auto | BackendChoice::Jit, _) => Evaluator::jit(sel.model, source),
            (BackendChoice::Interpret, _) => Evaluator::interpreted(sel.model, source),
            (BackendChoice::Numeric, Some(r)) => Evaluator::compiled(r)?.numeric(),
            (BackendChoice::Numeric, None) => Evaluator::numeric_of(Arc::new(sel.model), source),
        })
    }

    fn numeric_of(model: Arc<Model>, source: String) -> Evaluator {
        Evaluator {
            backend: Backend::Numeric,
            name: symdyn_model::interned::interned_str(model.name()),
            dof: model.dof(),
            base_count: 0,
            parameters: model.standard_parameters(),
            base_parameters: Vec::new(),
            base_parameter_names: Vec::new(),
            model,
            source,
        }
    }

    /// The numeric reference of the same model.
    pub fn numeric(&self) -> Evaluator {
        Evaluator {
            backend: Backend::Numeric,
            model: Arc::clone(&self.model),
            name: self.name,
            dof: self.dof,
            base_count: 0,
            parameters: self.parameters.clone(),
            base_parameters: Vec::new(),
            base_parameter_names: Vec::new(),
            source: self.source.clone(),
        }
    }

    /// Whether the robot has `f` (a singular M has no M⁻¹, forward dynamics, kinematics or
    /// derivatives; the numeric reference has no regressor).
    pub fn has(&self, f: Function) -> bool {
        let regressor = matches!(f, Function::Regressor | Function::BaseRegressor);
        (self.model.has_forward_dynamics() || !f.needs_forward_dynamics())
            && !(regressor && matches!(self.backend, Backend::Numeric))
    }

    /// What the shapes of the robot's results depend on.
    pub fn counts(&self) -> Counts {
        Counts {
            joints: self.dof,
            // π has ten parameters per chain body, mimic joints' bodies included.
            bodies: self.parameters.len() / 10,
            base_parameters: self.base_count,
        }
    }

    /// The number of values of each result of `f` per state ([`Function::outputs`]).
    pub fn output_lengths(&self, f: Function) -> impl Iterator<Item = usize> + use<> {
        let c = self.counts();
        f.outputs().iter().map(move |o| o.shape.dims(c).len())
    }

    /// A context for a call of one or many states.
    pub fn evaluation(&self) -> Evaluation<'_> {
        Evaluation::new(self)
    }
}

/// An evaluation context for one call (a state or a batch): the numeric reference's workspace
/// lives here, so that an [`Evaluator`] is shared between threads without a lock.
pub struct Evaluation<'a> {
    robot: &'a Evaluator,
    workspace: Option<Workspace>,
}

impl<'a> Evaluation<'a> {
    /// A context for `robot`.
    pub fn new(robot: &'a Evaluator) -> Self {
        let workspace =
            matches!(robot.backend, Backend::Numeric).then(|| Workspace::new(&robot.model));
        Evaluation { robot, workspace }
    }

    /// Evaluates `f` at one state into `out` (one slice per result of [`Function::outputs`],
    /// each of its length, see [`Evaluator::output_lengths`]).
    pub fn eval(
        &mut self,
        f: Function,
        args: &Args,
        out: &mut [&mut [f64]],
    ) -> Result<(), Failure> {
        let r = self.robot;
        let n = r.dof;
        if args.len() != f.arguments().len() || args.iter().any(|a| a.len() != n) {
            return Err(Failure::Failed(format!(
                "`{}` takes {} joint vectors of length {n}",
                f.name(),
                f.arguments().len()
            )));
        }
        let singular = match r.backend {
            Backend::Compiled(_) => false,
            _ => !r.model.has_forward_dynamics(),
        };
        if singular && f.needs_forward_dynamics() {
            return Err(CallError::NoForwardDynamics { robot: r.name }.into());
        }
        match &r.backend {
            Backend::Compiled(c) => compiled::eval(*c, f, args, out).map_err(Failure::from),
            Backend::Interpreted(e) => interpreted::eval(e, f, args, out),
            Backend::Jit(j) => jit::eval(j, f, args, out),
            Backend::Numeric => {
                let ws = self
                    .workspace
                    .get_or_insert_with(|| Workspace::new(&r.model));
                numeric::eval(&r.model, ws, f, args, out)
            }
        }
    }
}

impl Evaluation<'_> {
    /// Evaluates `f` at every state of a batch, where the backend has a batched path (the
    /// JIT's lane functions, [`JitRobot::eval_batch`]): `args` in the order of
    /// [`Function::arguments`], each the states' vectors one after the other, `out` one slice
    /// per result, each the states' results one after the other. Each state's results are
    /// [`Evaluation::eval`]'s bit for bit. `None` where the backend has no batched path or the
    /// robot lacks `f` (the caller evaluates state by state, which names the error).
    pub fn eval_batch(
        &mut self,
        f: Function,
        args: &Args,
        out: &mut [&mut [f64]],
    ) -> Option<Result<(), Failure>> {
        let r = self.robot;
        match &r.backend {
            Backend::Jit(j) if r.has(f) => Some(jit::eval_batch(j, f, args, out)),
            _ => None,
        }
    }
}

/// The error of an output list that does not match [`Function::outputs`].
fn wrong_outputs(f: Function) -> Failure {
    Failure::Failed(format!("`{}`: wrong outputs", f.name()))
}
