//! The controller on the generated Baxter arm (debug-mode friendly: short runs).

use symdyn_controller::{ControllerConfig, Gains, SimConfig, Trajectory, simulate};
use symdyn_experiments::baxter_pick_and_place;
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

#[test]
fn baxter_task_fits_the_generated_limits() {
    let r = BaxterLeft;
    let traj = baxter_pick_and_place(r.joint_names(), r.limits()).unwrap();
    assert_eq!(traj.end_time(), 6.0);
    // Limits as in generated/robots/baxter_left.toml.
    assert_eq!(r.limits()[1].lower, -2.147);
    assert_eq!(r.limits()[3].upper, 2.618);
    assert_eq!(r.limits()[4].effort, 15.0);
}

#[test]
fn baxter_resimulation_predicts_the_plant_state_d_ahead() {
    let r = BaxterLeft;
    let traj = baxter_pick_and_place(r.joint_names(), r.limits()).unwrap();
    let mut cc = ControllerConfig::new(
        symdyn_controller::SampledDelay::new(0.2, symdyn_experiments::PAPER_TS).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.predictor = Some(symdyn_controller::Scheme::Resimulation {
        substeps: 10, // the plant's 1 ms RK4 step
        midpoint: false,
    });
    let res = simulate(&r, &traj, &SimConfig::new(cc, 1.5)).unwrap();
    let n = 20;
    let mut worst = 0.0_f64;
    for k in 0..res.samples.len() - n {
        for i in 0..7 {
            worst = worst.max((res.samples[k].q_pred[i] - res.samples[k + n].q[i]).abs());
        }
    }
    assert!(worst < 1e-10, "prediction error {worst} rad");
    // The arm is moving (the task runs and the controller acts from t = D).
    let last = res.samples.last().unwrap();
    assert!((last.q[1] - traj.sample(0.0).q[1]).abs() > 0.1);
}

/// `symdyn simulate --delay 0.1 --mass-scale 1e-5` through the library: a plant 10⁵ times lighter
/// than the model is driven far off by the model-sized torques, so the run is unstable, stops
/// early, and no figure of merit is NaN.
#[test]
fn a_far_too_light_plant_is_reported_unstable() {
    let mut settings = symdyn_experiments::RunSettings::paper(0.1).unwrap();
    settings.mass_scale = 1e-5;
    let run = symdyn_experiments::simulate(&BaxterLeft, &settings).unwrap();
    let s = &run.summary;
    assert!(s.unstable && s.diverged && s.aborted, "{s:?}");
    assert!(s.diverged_at.is_some_and(|t| t < 6.0), "{s:?}");
    assert!(s.rms_err.is_finite());
    assert!(s.peak_torque.iter().all(|x| x.is_finite()));
    assert!(s.duration < 6.0);
    assert_eq!(s.max_err_window, None);
    let json = serde_json::to_value(&run).unwrap();
    assert!(!json.to_string().contains("NaN"));
}
