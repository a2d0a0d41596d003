//! `--plant-model`, `--param-error`, `--payload`: resolving the plant of a run.

use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::{perturbed, with_payload};
use symdyn_experiments::PlantSpec;
use symdyn_generated::Robot;

use crate::Error;
use crate::erased::Erased;
use crate::simulate::SimulateSettings;

/// The plant of a run when it is not the controller's model.
pub type PlantBox<const N: usize> = Box<dyn Robot<N>>;

fn usage(e: impl std::fmt::Display) -> Error {
    Error::Usage(e.to_string())
}

/// The plant `args` ask for on an `N`-joint arm named `robot`: `None` for the model itself;
/// a compiled-in robot through its generated code; a robot file, or any robot with parameter
/// errors or a payload, through the numeric reference.
pub fn resolve<const N: usize>(
    robot: &str,
    args: &SimulateSettings,
) -> Result<(Option<PlantBox<N>>, PlantSpec), Error> {
    let base = args.plant_model.as_deref().unwrap_or(robot);
    let changed = args.param_error != 0.0 || args.payload != 0.0;
    let mut spec = PlantSpec::nominal(base);
    spec.param_error = args.param_error;
    spec.payload = args.payload;
    spec.seed = (args.param_error != 0.0).then_some(args.seed);
    if !changed && args.plant_model.is_none() {
        return Ok((None, spec));
    }
    if !changed && let Some(any) = symdyn_generated::robot(base) {
        let arm = Erased::<N>::new(any)?;
        return Ok((Some(Box::new(arm)), spec));
    }
    let mut model = crate::source::select(base)?.model;
    spec.model = model.name().to_string();
    if args.param_error != 0.0 {
        model = perturbed(&model, args.param_error, args.seed)?;
    }
    if args.payload != 0.0 {
        model = with_payload(&model, args.payload)?;
    }
    let numeric =
        NumericRobot::<N>::new(model).map_err(|e| usage(format!("--plant-model {base}: {e}")))?;
    Ok((Some(Box::new(numeric)), spec))
}
