//! `symdyn eval`: the session's states-file evaluation, written to standard output.

use std::path::Path;

use symdyn_session::{Evaluator, eval_states, parse_only, select};

use crate::CliError;
use crate::stdout::Stdout;

/// `symdyn eval`; `only` is the `--only` list (every field when `None`).
pub fn eval(robot: &str, states: &Path, numeric: bool, only: Option<&str>) -> Result<(), CliError> {
    let only = parse_only(only)?;
    let robot = Evaluator::of(select(robot)?, numeric)?;
    let mut out = Stdout::new();
    eval_states(&robot, states, &only, &mut out)?;
    out.finish()
}
