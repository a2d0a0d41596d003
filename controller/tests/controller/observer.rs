//! The prediction-error observer against closed forms on a 1-DOF double integrator (a pure
//! inertia) with input delay, in torque mode: a constant torque disturbance is removed, and the
//! estimate's loop `e^{−sD}/(s T_f)` is stable exactly above `T_f = 2D/π`.

use symdyn_controller::TorqueOffset;
use symdyn_controller::observer::{critical_filter, filter_for_delay};
use symdyn_controller::plant::Adjusted;
use symdyn_controller::{
    ControllerConfig, Gains, InitialInput, QuinticTrajectory, SampledDelay, Scheme, SimConfig,
    simulate_plant,
};
use symdyn_test_support::arms::Pendulum;

const ARM: Pendulum = Pendulum {
    m: 2.0,
    l: 0.5,
    g: 0.0,
};

fn config(delay: f64, filter: Option<f64>) -> ControllerConfig<1> {
    let mut cc = ControllerConfig::new(
        SampledDelay::new(delay, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    cc.initial_input = InitialInput::Zero;
    cc.prediction_observer = filter;
    cc
}

/// max |e₁| over `[t0, t1]` of a run held at q = 0.3 rad against a constant torque `d`, and
/// whether it diverged.
fn run(delay: f64, filter: Option<f64>, d: f64, duration: f64, window: [f64; 2]) -> (f64, bool) {
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.3], [0.3]]).unwrap();
    let plant = Adjusted::with(&ARM, TorqueOffset([d]));
    let mut cfg = SimConfig::new(config(delay, filter), duration);
    cfg.window = Some(window);
    let r = simulate_plant(&ARM, &plant, &traj, &cfg).unwrap();
    (
        r.summary.max_err_window.unwrap_or(f64::INFINITY),
        r.summary.diverged,
    )
}

#[test]
fn a_constant_torque_is_removed_at_d_one_second() {
    let (d, delay) = (0.4, 1.0);
    // Without the observer: the closed-form steady error of the anchored predictor,
    // τ (1 + αβD²/2 + (α+β)D) = m l² αβ e₁ (see tests/disturbance.rs).
    let (a, b, m) = (3.0, 3.0, 0.5);
    let expected = (1.0 + a * b * delay * delay / 2.0 + (a + b) * delay) * d / (m * a * b);
    let (e, _) = run(delay, None, d, 40.0, [39.0, 40.0]);
    assert!((e - expected).abs() < 1e-6, "{e} vs {expected}");
    let (e, diverged) = run(delay, Some(filter_for_delay(delay)), d, 40.0, [39.0, 40.0]);
    assert!(!diverged && e < 1e-6, "steady error with the observer: {e}");
}

#[test]
fn the_estimate_loop_is_stable_exactly_above_the_computed_filter() {
    let (d, delay) = (0.4, 0.5);
    let tc = critical_filter(delay);
    // 15 % either side of T_f = 2D/π: decaying below 1e-4 rad by 120 s above it, growing
    // (an e-stop at π rad, or a larger error late than early) below it.
    let (late, diverged) = run(delay, Some(1.15 * tc), d, 120.0, [119.0, 120.0]);
    assert!(!diverged && late < 1e-4, "T_f = 1.15 T_c: {late} rad");
    let (early, _) = run(delay, Some(0.85 * tc), d, 60.0, [10.0, 20.0]);
    let (late, diverged) = run(delay, Some(0.85 * tc), d, 60.0, [50.0, 60.0]);
    assert!(
        diverged || late > 10.0 * early,
        "T_f = 0.85 T_c: {early} rad early, {late} rad late"
    );
}

#[test]
fn the_observer_refuses_the_joint_servo_and_the_one_step_estimate() {
    let mut cc = config(0.5, Some(1.0));
    cc.disturbance_filter = Some(0.5);
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.3], [0.3]]).unwrap();
    assert!(symdyn_controller::Controller::new(&ARM, &traj, cc, &[0.3]).is_err());
    let mut cc = config(0.5, Some(0.0));
    assert!(symdyn_controller::Controller::new(&ARM, &traj, cc, &[0.3]).is_err());
    cc.prediction_observer = Some(1.0);
    cc.predictor = None;
    assert!(symdyn_controller::Controller::new(&ARM, &traj, cc, &[0.3]).is_err());
}
