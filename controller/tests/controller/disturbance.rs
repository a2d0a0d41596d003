//! A constant unmodelled torque: the steady error the predictor loop leaves (a closed form), and
//! the disturbance estimate removing it.

use symdyn_controller::TorqueOffset;
use symdyn_controller::plant::Adjusted;
use symdyn_controller::{
    ControllerConfig, Gains, InitialInput, QuinticTrajectory, SampledDelay, Scheme, SimConfig,
    simulate_plant,
};
use symdyn_test_support::arms::Pendulum;

/// A pure inertia (no gravity) held at rest at q = 0.3 rad.
fn setup(delay: f64) -> (Pendulum, QuinticTrajectory<1>, ControllerConfig<1>) {
    let arm = Pendulum {
        m: 2.0,
        l: 0.5,
        g: 0.0,
    };
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.3], [0.3]]).unwrap();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(delay, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    cc.initial_input = InitialInput::Hold;
    (arm, traj, cc)
}

#[test]
fn a_constant_torque_leaves_the_predicted_steady_error_and_the_estimate_removes_it() {
    let (d, delay) = (0.4, 0.5);
    let (arm, traj, cc) = setup(delay);
    let plant = Adjusted::with(&arm, TorqueOffset([d]));
    let run = |cc: ControllerConfig<1>| {
        let r = simulate_plant(&arm, &plant, &traj, &SimConfig::new(cc, 40.0)).unwrap();
        r.samples.last().unwrap().e1[0]
    };
    // In steady state the model thinks the holding torque τ = −d accelerates the arm, so the
    // prediction is off by ½aD² and aD: τ (1 + αβD²/2 + (α+β)D) = m l² αβ e₁.
    let (a, b, m) = (3.0, 3.0, 2.0 * 0.25);
    let c = 1.0 + a * b * delay * delay / 2.0 + (a + b) * delay;
    let expected = -c * d / (m * a * b);
    let e = run(cc);
    assert!(
        (e - expected).abs() < 1e-6 * expected.abs().max(1.0),
        "{e} vs {expected}"
    );
    let e = run(cc.with_disturbance_estimate());
    assert!(e.abs() < 1e-6, "steady error with the estimate: {e}");
}

#[test]
fn the_estimate_needs_the_resimulation_predictor() {
    let (arm, traj, mut cc) = setup(0.5);
    cc.predictor = None;
    let cfg = SimConfig::new(cc.with_disturbance_estimate(), 1.0);
    assert!(simulate_plant(&arm, &arm, &traj, &cfg).is_err());
}
