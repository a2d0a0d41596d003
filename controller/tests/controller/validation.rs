//! Bad settings are errors, and the trajectories are smooth and inside the limits.

#![allow(clippy::needless_range_loop, clippy::approx_constant)]

use symdyn_controller::{
    ControlError, Controller, ControllerConfig, Gains, QuinticTrajectory, SampledDelay, Scheme,
};
use symdyn_test_support::arms::TwoLinkArm;

fn controller_err(delay: f64) -> ControlError {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0, 0.0], [1.0, 1.0]]).unwrap();
    let delay = match SampledDelay::new(delay, 0.01) {
        Ok(d) => d,
        Err(e) => return e,
    };
    let cc = ControllerConfig::new(delay, Gains::uniform(1.0, 1.0).unwrap());
    Controller::new(&arm, &traj, cc, &[0.0, 0.0]).unwrap_err()
}

#[test]
fn bad_delays_are_errors() {
    assert!(matches!(
        controller_err(-0.1),
        ControlError::InvalidDelay(_)
    ));
    assert!(matches!(
        controller_err(f64::NAN),
        ControlError::InvalidDelay(_)
    ));
    assert!(matches!(
        controller_err(f64::INFINITY),
        ControlError::InvalidDelay(_)
    ));
    let e = controller_err(0.015);
    assert!(matches!(e, ControlError::DelayNotMultiple { .. }));
    assert!(e.to_string().contains("whole number of samples"), "{e}");
}

#[test]
fn good_delays_are_accepted() {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0, 0.0], [1.0, 1.0]]).unwrap();
    for (d, n) in [(0.0, 0), (0.01, 1), (0.8, 80), (0.9, 90), (1.0, 100)] {
        for scheme in [None, Some(Scheme::Eq9), Some(Scheme::default())] {
            let mut cc = ControllerConfig::new(
                SampledDelay::new(d, 0.01).unwrap(),
                Gains::uniform(1.0, 1.0).unwrap(),
            );
            cc.predictor = scheme;
            let c = Controller::new(&arm, &traj, cc, &[0.0, 0.0]).unwrap();
            assert_eq!(c.delay_samples(), n);
        }
    }
}

#[test]
fn gains_must_be_positive_definite() {
    assert!(matches!(
        Gains::new([1.0, -1.0], [1.0, 1.0]),
        Err(ControlError::InvalidGain {
            name: "alpha",
            joint: 1,
            ..
        })
    ));
    assert!(Gains::new([1.0, 1.0], [0.0, 1.0]).is_err());
    assert!(Gains::new([1.0, 1.0], [1.0, f64::NAN]).is_err());
    assert!(Gains::<2>::uniform(f64::INFINITY, 1.0).is_err());
    assert!(Gains::<2>::uniform(0.5, 2.0).is_ok());
}

/// A run whose cost would be unbounded is refused before it starts: a sampling period of a
/// nanosecond (10⁸ samples in 0.1 s), or a long run with a long delay.
#[test]
fn runs_of_unbounded_cost_are_refused() {
    use symdyn_controller::{SimConfig, simulate};
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0, 0.0], [0.5, 0.5]]).unwrap();
    let run = |delay: f64, ts: f64, duration: f64| {
        let cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(delay, ts).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        simulate(&arm, &traj, &SimConfig::new(cc, duration))
    };
    let e = run(0.0, 1e-9, 0.1).unwrap_err().to_string();
    assert!(e.contains("sampling period"), "{e}");
    let e = run(10.0, 1e-3, 20_000.0).unwrap_err().to_string();
    assert!(
        e.contains("prediction steps") && e.contains("at most"),
        "{e}"
    );
    assert!(run(0.1, 0.01, 0.5).is_ok());
}
