//! The robot-side loop mode (the robot holds its pose until the first command arrives,
//! compensates gravity with the nominal model and executes the commands with its undelayed
//! inertia-shaped joint loop; the default until issue 22) against plants that are not the model.

use std::path::Path;

use symdyn_controller::RobotSideLoop;
use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::perturbed;
use symdyn_experiments::{PlantSpec, RunSettings, baxter_pick_and_place, simulate_task};
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

/// D = 1 s with the robot-side loop.
fn looped() -> RunSettings<7> {
    RunSettings::paper(1.0)
        .unwrap()
        .with_robot_side_loop(Some(RobotSideLoop::mhat()))
}

#[test]
fn five_percent_delay_mismatch_at_one_second_stays_stable() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    for plant_delay in [0.95, 1.05] {
        let mut s = looped();
        s.plant_delay = Some(plant_delay);
        let spec = PlantSpec::nominal("baxter_left");
        let run = simulate_task(&BaxterLeft, &BaxterLeft, spec, &traj, &s).unwrap();
        assert!(!run.summary.unstable, "{plant_delay}: {:?}", run.summary);
        // The arm runs 50 ms early or late along the task: ≈ q̇ · 0.05 s (measured 2.6e-2).
        assert!(run.summary.max_err_window.unwrap() < 0.05);
    }
}

/// Ten per cent errors in every link's mass, centre of mass and inertia leave a gravity residual
/// of the order of 10 % of the arm's gravity, a toppling pole that no loop delayed by 1 s holds
/// (every torque mode is unstable, the robustness table of docs/src/guide/controller.md); the robot-side loop
/// holds it locally (the paper's torque mode: see `honest.rs`). Measured max |e₁| over the last second: 1.3e-2, 1.8e-2, 9.9e-3 rad (seeds
/// 1–3; the bound is ~1/ω² of the residual, 0.2 rad at ω = 5).
#[test]
fn ten_percent_parameter_error_at_one_second_stays_stable_with_the_robot_side_loop() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let model = baxter_model();
    for seed in [1, 2, 3] {
        let plant = NumericRobot::<7>::new(perturbed(&model, 0.1, seed).unwrap()).unwrap();
        let s = looped();
        let run = simulate_task(&BaxterLeft, &plant, PlantSpec::nominal("p"), &traj, &s).unwrap();
        assert!(!run.summary.unstable, "seed {seed}: {:?}", run.summary);
        let e = run.summary.max_err_window.unwrap();
        assert!(e < 0.03, "seed {seed}: max |e1| over the last second {e}");
        // Without the servo (torque mode, the robot holding its pose until D) the same plant
        // is lost: the test can tell the modes apart.
        let torque = s.with_robot_side_loop(None);
        let run = simulate_task(&BaxterLeft, &plant, PlantSpec::nominal("p"), &traj, &torque);
        assert!(run.unwrap().summary.unstable, "seed {seed} in torque mode");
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
