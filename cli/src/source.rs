//! Resolving a robot argument: a compiled-in robot name or a robot file.

use std::path::{Path, PathBuf};

use symdyn_generated::AnyRobot;
use symdyn_model::{Model, load_robot_file};

use crate::CliError;

/// Where a compiled-in robot's file lives: symdyn-generated's manifest folder + its source.
pub fn compiled_source_path(robot: &dyn AnyRobot) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated")
        .join(robot.source())
}

/// A robot selected on the command line.
pub struct Selected {
    /// The compiled-in robot, if the argument names one.
    pub compiled: Option<&'static dyn AnyRobot>,
    /// The validated model.
    pub model: Model,
    /// The robot file.
    pub path: PathBuf,
}

/// Resolves `arg` as a compiled-in robot name first, then as a robot file path.
pub fn select(arg: &str) -> Result<Selected, CliError> {
    if let Some(r) = symdyn_generated::robot(arg) {
        let path = compiled_source_path(r);
        let model = load_robot_file(&path)?;
        return Ok(Selected {
            compiled: Some(r),
            model,
            path,
        });
    }
    let path = PathBuf::from(arg);
    if path.is_file() {
        let model = load_robot_file(&path)?;
        // A file whose robot is compiled in (same name, same DOF) uses the compiled code.
        let compiled = symdyn_generated::robot(model.name()).filter(|r| {
            r.dof() == model.dof()
                && std::fs::canonicalize(compiled_source_path(*r)).ok()
                    == std::fs::canonicalize(&path).ok()
        });
        return Ok(Selected {
            compiled,
            model,
            path,
        });
    }
    Err(CliError::UnknownRobot(arg.to_string()))
}

/// `symdyn robots`.
pub fn list_robots() -> Result<(), CliError> {
    let mut o = format!("{:<20} {:>4}  source\n", "robot", "dof");
    for r in symdyn_generated::ROBOTS {
        o.push_str(&format!(
            "{:<20} {:>4}  generated/{}\n",
            r.name(),
            r.dof(),
            r.source()
        ));
    }
    crate::stdout::print(&o)
}
