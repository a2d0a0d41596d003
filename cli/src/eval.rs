//! `symdyn eval`: the session's states-file evaluation, written to standard output.

use std::path::Path;

use symdyn_session::{BackendChoice, Evaluator, check_available, eval_states, parse_only, select};

use crate::CliError;
use crate::stdout::Stdout;

/// `symdyn eval`; `numeric` is `--numeric` (`--backend numeric`), `only` the `--only` list
/// (every field when `None`).
pub fn eval(
    robot: &str,
    states: &Path,
    numeric: bool,
    backend: BackendChoice,
    only: Option<&str>,
) -> Result<(), CliError> {
    let named = only.is_some();
    let only = parse_only(only)?;
    let backend = if numeric {
        BackendChoice::Numeric
    } else {
        backend
    };
    let robot = Evaluator::with_backend(select(robot)?, backend)?;
    if named {
        check_available(&robot, &only)?;
    }
    let mut out = Stdout::new();
    eval_states(&robot, states, &only, &mut out)?;
    out.finish()
}
