//! The fields of `symdyn eval`: the results of catalogue functions, named as the catalogue
//! names them, and the robot's parameters beside its regressors.

use symdyn_generated::Function;

use crate::Error;

/// The catalogue functions whose results are `eval`'s fields, in output order, each with the
/// robot's parameters written after its results (`pi` after `Y`, `pib` after `Yb`). Results of
/// other catalogue functions are not fields (see [`NOT_FIELDS`]).
const FIELD_FUNCTIONS: [(Function, Option<&str>); 9] = [
    (Function::Dynamics, None),
    (Function::Friction, None),
    (Function::InverseDynamics, None),
    (Function::ToolPose, None),
    (Function::ToolJacobian, None),
    (Function::InverseDynamicsDerivatives, None),
    (Function::ForwardDynamicsDerivatives, None),
    (Function::Regressor, Some("pi")),
    (Function::BaseRegressor, Some("pib")),
];

/// Catalogue functions whose results are not `eval` fields, and why: each is a combination or
/// a part of the fields (a test holds this list and [`fields`] to the whole catalogue).
pub const NOT_FIELDS: [(Function, &str); 9] = [
    (Function::MassMatrix, "M is a field (from `dynamics`)"),
    (Function::CoriolisMatrix, "C is a field (from `dynamics`)"),
    (Function::Gravity, "G is a field (from `dynamics`)"),
    (
        Function::MassMatrixInverse,
        "Minv is a field (from `dynamics`)",
    ),
    (Function::Bias, "C q̇ + G, from the fields C and G"),
    (
        Function::ForwardDynamics,
        "the state's own q̈ (the derivatives are taken at τ(q̈))",
    ),
    (Function::ToolPoseJacobian, "T_tip and J_tip are fields"),
    (Function::LinkPoses, "per-link poses: not an eval field"),
    (Function::ToolJacobianDotQd, "J̇ q̇: not an eval field"),
];

/// One field of `eval`'s output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Result `index` of a catalogue function.
    Result(Function, usize),
    /// The robot file's parameters π (after `Y`) or base parameters π_b (after `Yb`).
    Parameters(Function, &'static str),
}

impl Field {
    /// The field's name in the output (the catalogue's result name, or `pi` / `pib`).
    pub fn name(self) -> &'static str {
        match self {
            Field::Result(f, k) => f.outputs()[k].name,
            Field::Parameters(_, name) => name,
        }
    }

    /// The catalogue function that computes it.
    pub fn function(self) -> Function {
        match self {
            Field::Result(f, _) | Field::Parameters(f, _) => f,
        }
    }
}

/// Every field `eval` can write, in output order.
pub fn fields() -> Vec<Field> {
    let mut out = Vec::new();
    for (f, params) in FIELD_FUNCTIONS {
        out.extend((0..f.outputs().len()).map(|k| Field::Result(f, k)));
        out.extend(params.map(|p| Field::Parameters(f, p)));
    }
    out
}

/// The names of every field, in output order.
pub fn field_names() -> Vec<&'static str> {
    fields().into_iter().map(Field::name).collect()
}

/// The fields of `--only a,b,...` (all when `None`), or a usage error naming the known ones.
pub fn parse_only(only: Option<&str>) -> Result<Vec<Field>, Error> {
    let all = fields();
    let Some(list) = only else {
        return Ok(all);
    };
    let known = || field_names().join(", ");
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|f| !f.is_empty()) {
        match all.iter().find(|k| k.name() == name) {
            Some(k) if !out.contains(k) => out.push(*k),
            Some(_) => {}
            None => {
                return Err(Error::Usage(format!(
                    "--only: unknown field `{name}`; known fields: {}",
                    known()
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(Error::Usage(format!(
            "--only needs at least one field: {}",
            known()
        )));
    }
    Ok(out)
}

/// Everything `eval` computed at one state: the values of each field of the output (in the
/// order of the fields asked for; `None` for `Minv` of a singular robot).
pub struct StateResults {
    /// `(field, values, columns)`: `columns` is 0 for a vector.
    pub fields: Vec<(Field, Option<Vec<f64>>, usize)>,
}
