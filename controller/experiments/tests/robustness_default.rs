//! The default mode (the robot holds its pose until the first command arrives and compensates
//! gravity with the nominal model) against plants that are not the model.

use std::path::Path;

use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::perturbed;
use symdyn_experiments::{PlantSpec, RunSettings, baxter_pick_and_place, simulate_task};
use symdyn_generated::Robot;
use symdyn_generated::baxter_left::BaxterLeft;

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

#[test]
fn five_percent_delay_mismatch_at_one_second_stays_stable() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    for plant_delay in [0.95, 1.05] {
        let mut s = RunSettings::paper(1.0).unwrap();
        s.plant_delay = Some(plant_delay);
        let spec = PlantSpec::nominal("baxter_left");
        let run = simulate_task(&BaxterLeft, &BaxterLeft, spec, &traj, &s).unwrap();
        assert!(!run.summary.unstable, "{plant_delay}: {:?}", run.summary);
        assert!(run.summary.max_err_window.unwrap() < 0.1);
    }
}

/// Ten per cent errors in every link's mass, centre of mass and inertia leave a gravity residual
/// of the order of 10 % of the arm's gravity, a toppling stiffness the low-gain loop
/// (α = β = 3) only survives with the disturbance estimate; at D = 1 s no mode survives it (see
/// the README's robustness table), so this holds at a short delay.
#[test]
fn ten_percent_parameter_error_is_survived_with_the_disturbance_estimate() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let model = baxter_model();
    for seed in [1, 2, 3] {
        let plant = NumericRobot::<7>::new(perturbed(&model, 0.1, seed).unwrap()).unwrap();
        let mut s = RunSettings::paper(0.05).unwrap();
        s.disturbance_estimate = Some(symdyn_controller::disturbance::DEFAULT_FILTER);
        let run = simulate_task(&BaxterLeft, &plant, PlantSpec::nominal("p"), &traj, &s).unwrap();
        assert!(!run.summary.unstable, "seed {seed}: {:?}", run.summary);
    }
}

#[test]
fn perturbed_inertias_stay_physical() {
    let model = baxter_model();
    for seed in 0..20 {
        // Model::new re-validates: positive semi-definite inertias, triangle inequality.
        let p = perturbed(&model, 0.3, seed).unwrap();
        for (a, b) in model.joints().iter().zip(p.joints()) {
            let r = b.body.mass / a.body.mass;
            assert!((0.7..=1.3).contains(&r), "mass ratio {r}");
        }
    }
}
