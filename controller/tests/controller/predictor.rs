//! With the exact model the re-simulation predictor's P(t) is the plant's state at t + D.

use symdyn_controller::{
    ControllerConfig, Gains, QuinticTrajectory, Scheme, SimConfig, Trajectory, simulate,
};
use symdyn_test_support::arms::TwoLinkArm;

fn run(substeps: usize) -> f64 {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap();
    let mut cc = ControllerConfig::new(
        symdyn_controller::SampledDelay::new(0.3, 0.01).unwrap(),
        Gains::uniform(4.0, 6.0).unwrap(),
    );
    cc.predictor = Some(Scheme::Resimulation {
        substeps,
        midpoint: false,
    });
    let mut cfg = SimConfig::new(cc, 3.0);
    let d0 = traj.sample(0.0).q;
    cfg.q0 = Some([d0[0] + 0.1, d0[1] - 0.2]); // start off the trajectory so the arm swings
    let r = simulate(&arm, &traj, &cfg).unwrap();
    assert!(!r.summary.diverged);
    let n = 30; // D / Ts
    let mut worst = 0.0_f64;
    for k in 0..r.samples.len() - n {
        let pred = r.samples[k].q_pred;
        let actual = r.samples[k + n].q;
        for i in 0..2 {
            worst = worst.max((pred[i] - actual[i]).abs());
        }
    }
    worst
}

#[test]
fn resimulation_matches_plant_when_integrating_like_the_plant() {
    // Same step (1 ms) and the same torques as the plant: equal up to rounding.
    let worst = run(10);
    assert!(worst < 1e-12, "prediction error {worst} rad");
}

#[test]
fn resimulation_at_ts_matches_plant_to_rk4_accuracy() {
    // RK4 at 10 ms over 0.3 s on this arm: global error below 1e-6 rad (measured ≈ 1.3e-7).
    let worst = run(1);
    eprintln!("RK4 at Ts: worst prediction error {worst:e} rad");
    assert!(worst < 1e-6, "prediction error {worst} rad");
    assert!(worst > 0.0);
}
