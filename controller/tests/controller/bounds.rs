//! Bounded cost and right verdicts: the trajectory check finds violations inside segments of
//! any length at a cost independent of the task's duration, and a stable run that leaves the
//! divergence band during the delay's hold and comes back is not "diverged".

use std::time::Instant;

use symdyn_controller::RunInfo;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, QuinticTrajectory, Sample, SampledDelay, Summary,
};
use symdyn_generated::InverseDynamics;
use symdyn_runtime::JointLimits;
use symdyn_test_support::arms::TwoLinkArm;

const NAMES: &[&str; 2] = &["a", "b"];

fn limits() -> [JointLimits; 2] {
    [JointLimits {
        lower: -1.0,
        upper: 1.0,
        velocity: 2.0,
        effort: 10.0,
    }; 2]
}

#[test]
fn a_jump_in_a_tenth_of_a_millisecond_is_refused() {
    // 0.6 rad in 1e-4 s: a peak speed of about 11 000 rad/s, between the old 1 ms samples.
    let traj = QuinticTrajectory::new(
        vec![0.0, 1e-4, 1.0],
        vec![[0.0, 0.0], [0.6, 0.0], [0.6, 0.0]],
    )
    .unwrap();
    let e = traj.validate(NAMES, &limits()).unwrap_err();
    let ControlError::TrajectoryOutsideLimits { quantity, t, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(*quantity, "velocity");
    assert!(*t > 0.0 && *t < 1e-4, "{t}");
    assert!(e.to_string().contains("joint 1 (a)"), "{e}");
}

#[test]
fn an_overshoot_between_knots_is_found_exactly() {
    // A knot velocity that carries q past its upper limit mid-segment: q(s) peaks above 1.
    let traj = QuinticTrajectory::with_derivatives(
        vec![0.0, 1.0],
        vec![[0.9, 0.0], [0.9, 0.0]],
        vec![[1.9, 0.0], [0.0, 0.0]],
        vec![[0.0, 0.0]; 2],
    )
    .unwrap();
    let e = traj.validate(NAMES, &limits()).unwrap_err();
    assert!(e.to_string().contains("position"), "{e}");
}

#[test]
fn a_waypoint_far_in_the_future_is_checked_at_once() {
    for t_end in [1e6, 1e20] {
        let traj = QuinticTrajectory::new(vec![0.0, t_end], vec![[0.0, 0.0], [0.5, -0.5]]).unwrap();
        let start = Instant::now();
        traj.validate(NAMES, &limits()).unwrap();
        assert!(
            start.elapsed().as_secs_f64() < 0.5,
            "{t_end}: {:?}",
            start.elapsed()
        );
    }
}

fn sample(t: f64, e: f64) -> Sample<2> {
    Sample {
        t,
        q: [0.0; 2],
        qd: [0.0; 2],
        q_des: [e; 2],
        qd_des: [0.0; 2],
        e1: [e, 0.0],
        tau_cmd: [0.0; 2],
        tau: [0.0; 2],
        q_pred: [0.0; 2],
        effort: [0.0; 2],
    }
}

fn summarize(samples: &[Sample<2>]) -> Summary {
    let cc = ControllerConfig::new(
        SampledDelay::new(5.0, 0.01).unwrap(),
        Gains::uniform(1.0, 1.0).unwrap(),
    );
    let end = samples.last().unwrap().t;
    let info = RunInfo {
        controller: &cc,
        limits: TwoLinkArm::STANDARD.limits(),
        plant_delay: 5.0,
        mass_scale: 1.0,
        divergence_threshold: 1.0,
        aborted: false,
        window: [end - 1.0, end],
        open_loop: false,
    };
    Summary::from_samples(samples, &info)
}

#[test]
fn an_excursion_that_recovers_is_not_divergence() {
    // As `simulate --delay 5`: the error grows past 1 rad while the plant holds still, then
    // the loop closes and it decays to nothing.
    let s: Vec<_> = (0..=1300)
        .map(|k| {
            let t = k as f64 * 0.01;
            let e = if t < 5.0 {
                0.25 * t
            } else {
                1.25 * (-(t - 5.0)).exp()
            };
            sample(t, e)
        })
        .collect();
    let sum = summarize(&s);
    assert!(!sum.diverged && !sum.unstable, "{sum:?}");
    assert_eq!(sum.diverged_at, None);
}

#[test]
fn an_error_that_stays_out_is_divergence_from_its_last_excursion() {
    // Out at 2 s, back in at 3 s, out for good at 6 s: diverged at 6 s.
    let s: Vec<_> = (0..=1000)
        .map(|k| {
            let t = k as f64 * 0.01;
            let out = (2.0..3.0).contains(&t) || t >= 6.0;
            sample(t, if out { 1.5 } else { 0.1 })
        })
        .collect();
    let sum = summarize(&s);
    assert!(sum.diverged && sum.unstable);
    assert!(
        (sum.diverged_at.unwrap() - 6.0).abs() < 1e-9,
        "{:?}",
        sum.diverged_at
    );
}
