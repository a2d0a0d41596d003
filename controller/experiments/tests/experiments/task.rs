//! The paper's task is inside Baxter's limits, smooth, and held at its ends; a tighter limit
//! is an error naming the joint.

#![allow(clippy::needless_range_loop)]
#![allow(clippy::approx_constant)] // joint limits copied from the robot file

use symdyn_controller::{ControlError, QuinticTrajectory, Trajectory};
use symdyn_experiments::{BAXTER_TASK_TIMES, BAXTER_TASK_WAYPOINTS, baxter_pick_and_place};
use symdyn_runtime::JointLimits;

/// The limits of `generated/robots/baxter_left.toml`, copied by hand.
const BAXTER: [JointLimits; 7] = {
    const fn l(lower: f64, upper: f64, velocity: f64, effort: f64) -> JointLimits {
        JointLimits {
            lower,
            upper,
            velocity,
            effort,
        }
    }
    [
        l(-1.70167993878, 1.70167993878, 1.5, 50.0),
        l(-2.147, 1.047, 1.5, 50.0),
        l(-3.05417993878, 3.05417993878, 1.5, 50.0),
        l(-0.05, 2.618, 1.5, 50.0),
        l(-3.059, 3.059, 4.0, 15.0),
        l(-1.57079632679, 2.094, 4.0, 15.0),
        l(-3.059, 3.059, 4.0, 15.0),
    ]
};
static NAMES: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

#[test]
fn baxter_task_is_inside_limits_smooth_and_held() {
    let traj = baxter_pick_and_place(&NAMES, &BAXTER).unwrap();
    assert_eq!(traj.end_time(), 6.0);
    // Held at the final pose after 6 s (the law looks D ahead) and at the first before 0.
    let end = traj.sample(7.3);
    assert_eq!(end.q, BAXTER_TASK_WAYPOINTS[4]);
    assert_eq!(end.qd, [0.0; 7]);
    assert_eq!(traj.sample(-1.0).q, BAXTER_TASK_WAYPOINTS[0]);
    // Passes through the waypoints.
    for (t, p) in BAXTER_TASK_TIMES.iter().zip(BAXTER_TASK_WAYPOINTS.iter()) {
        let s = traj.sample(*t);
        for j in 0..7 {
            assert!((s.q[j] - p[j]).abs() < 1e-12);
        }
    }
    // Continuity of q, q̇, q̈ across each knot, and derivatives consistent (central differences).
    let eps = 1e-7;
    for &t in &BAXTER_TASK_TIMES {
        let (a, b) = (traj.sample(t - eps), traj.sample(t + eps));
        for j in 0..7 {
            assert!((a.q[j] - b.q[j]).abs() < 1e-6);
            assert!((a.qd[j] - b.qd[j]).abs() < 1e-5);
            assert!((a.qdd[j] - b.qdd[j]).abs() < 1e-4);
        }
    }
    let h = 1e-5;
    for k in 1..600 {
        let t = k as f64 * 0.01 + 0.003;
        let (m, s, p) = (traj.sample(t - h), traj.sample(t), traj.sample(t + h));
        for j in 0..7 {
            assert!(((p.q[j] - m.q[j]) / (2.0 * h) - s.qd[j]).abs() < 1e-6);
            assert!(((p.qd[j] - m.qd[j]) / (2.0 * h) - s.qdd[j]).abs() < 1e-5);
            assert!(s.qdd[j].abs() < 10.0);
        }
    }
}

#[test]
fn trajectory_outside_limits_is_an_error() {
    let mut tight = BAXTER;
    tight[3].upper = 1.4; // e1 reaches 1.6 at t = 1.5 s
    let e = baxter_pick_and_place(&NAMES, &tight).unwrap_err();
    assert!(
        matches!(
            e,
            ControlError::TrajectoryOutsideLimits {
                joint: 3,
                quantity: "position",
                ..
            }
        ),
        "{e}"
    );
    assert!(QuinticTrajectory::new(vec![0.0, 0.0], vec![[0.0], [1.0]]).is_err());
    assert!(QuinticTrajectory::<1>::new(vec![0.0], vec![[0.0]]).is_err());
}
