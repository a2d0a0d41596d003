//! Resolving a robot argument: a compiled-in robot name or a robot file.

use std::path::{Path, PathBuf};

use symdyn_generated::AnyRobot;
use symdyn_model::{Embedded, Model, load_robot_file, load_robot_file_from};

use crate::Error;

/// The model a compiled-in robot was generated from, rebuilt from the files embedded in its
/// generated code: the same model whatever robot files exist (or not) where `symdyn` runs.
pub fn compiled_model(robot: &dyn AnyRobot) -> Result<Model, Error> {
    let files: Vec<(&str, &str)> = robot
        .source_files()
        .iter()
        .map(|f| (f.path, f.text))
        .collect();
    Ok(load_robot_file_from(
        Path::new(robot.source()),
        &Embedded(&files),
    )?)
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
pub fn select(arg: &str) -> Result<Selected, Error> {
    if let Some(r) = symdyn_generated::robot(arg) {
        return Ok(Selected {
            compiled: Some(r),
            model: compiled_model(r)?,
            path: PathBuf::from("generated").join(r.source()),
        });
    }
    let path = PathBuf::from(arg);
    if path.is_file() {
        let model = load_robot_file(&path)?;
        // A file whose robot is compiled in uses the compiled code only if it is the very
        // model that was compiled (same name and the same figures): an edited copy, or the
        // robot file edited after the build, is interpreted instead.
        let compiled = symdyn_generated::robot(model.name())
            .filter(|r| compiled_model(*r).is_ok_and(|m| same_model(&m, &model)));
        return Ok(Selected {
            compiled,
            model,
            path,
        });
    }
    Err(Error::UnknownRobot(arg.to_string()))
}

/// Whether two models have the same chain, figures and gravity (their provenance may differ:
/// the files were read from different places).
fn same_model(a: &Model, b: &Model) -> bool {
    a.name() == b.name() && a.gravity() == b.gravity() && a.joints() == b.joints()
}

/// The compiled-in robots (`symdyn robots`).
pub fn robots() -> &'static [&'static dyn AnyRobot] {
    symdyn_generated::ROBOTS
}
