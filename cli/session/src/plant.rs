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
/// a compiled-in robot through its generated code, a robot file through the JIT; any robot
/// with parameter errors or a payload through the numeric reference. With `--payload-at T` the payload is
/// picked up at T: the plant is the one without it, and the second value is `(T, the plant
/// with it)`.
#[allow(clippy::type_complexity)]
pub fn resolve<const N: usize>(
    robot: &str,
    args: &SimulateSettings,
) -> Result<(Option<PlantBox<N>>, Option<(f64, PlantBox<N>)>, PlantSpec), Error> {
    let base = args.plant_model.as_deref().unwrap_or(robot);
    let pickup = args.payload_at.filter(|_| args.payload != 0.0);
    let carried = if pickup.is_some() { 0.0 } else { args.payload };
    let mut spec = PlantSpec::nominal(base);
    spec.param_error = args.param_error;
    spec.payload = args.payload;
    spec.payload_at = pickup;
    spec.seed = (args.param_error != 0.0).then_some(args.seed);
    let after = match pickup {
        None => None,
        Some(t) => Some((t, numeric_plant::<N>(base, args, args.payload, &mut spec)?)),
    };
    let changed = args.param_error != 0.0 || carried != 0.0;
    if !changed && args.plant_model.is_none() {
        return Ok((None, after, spec));
    }
    if !changed {
        let arm = Erased::<N>::new(crate::controlled_arm(base)?)
            .map_err(|e| usage(format!("--plant-model {base}: {e}")))?;
        return Ok((Some(Box::new(arm)), after, spec));
    }
    let plant = numeric_plant::<N>(base, args, carried, &mut spec)?;
    Ok((Some(plant), after, spec))
}

/// The robot `base` with the parameter errors of `args` and a payload of `payload` kg,
/// through the numeric reference.
fn numeric_plant<const N: usize>(
    base: &str,
    args: &SimulateSettings,
    payload: f64,
    spec: &mut PlantSpec,
) -> Result<PlantBox<N>, Error> {
    let mut model = crate::source::select(base)?.model;
    spec.model = model.name().to_string();
    if args.param_error != 0.0 {
        model = perturbed(&model, args.param_error, args.seed)?;
    }
    if payload != 0.0 {
        model = with_payload(&model, payload)?;
    }
    let numeric =
        NumericRobot::<N>::new(model).map_err(|e| usage(format!("--plant-model {base}: {e}")))?;
    Ok(Box::new(numeric))
}
