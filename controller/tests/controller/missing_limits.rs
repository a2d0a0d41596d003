//! A robot file may leave limits out (they are infinite); the controller refuses to saturate a
//! robot that has no effort limit, naming the robot, the joint and the limit.

use symdyn_controller::{
    ControlError, Controller, ControllerConfig, Gains, QuinticTrajectory, SampledDelay,
};
use symdyn_generated::{InverseDynamics, JointLimits, Robot};
use symdyn_test_support::arms::TwoLinkArm;

/// The standard two-link arm with no effort limit on its elbow.
#[derive(Debug)]
struct NoElbowEffort(TwoLinkArm);

static LIMITS: [JointLimits; 2] = [
    JointLimits {
        lower: -3.0,
        upper: 3.0,
        velocity: 5.0,
        effort: 100.0,
    },
    JointLimits {
        lower: -3.0,
        upper: 3.0,
        velocity: 5.0,
        effort: f64::INFINITY,
    },
];

impl InverseDynamics<2> for NoElbowEffort {
    fn name(&self) -> &'static str {
        "no_elbow_effort"
    }
    fn joint_names(&self) -> &'static [&'static str; 2] {
        self.0.joint_names()
    }
    fn limits(&self) -> &'static [JointLimits; 2] {
        &LIMITS
    }
    fn mass_matrix(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        self.0.gravity(q)
    }
}

impl Robot<2> for NoElbowEffort {
    fn mass_matrix_inverse(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.mass_matrix_inverse(q)
    }
}

#[test]
fn saturation_without_an_effort_limit_is_refused_naming_the_joint() {
    let arm = NoElbowEffort(TwoLinkArm::STANDARD);
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0, 0.0], [0.5, 0.5]]).unwrap();
    let delay = SampledDelay::new(0.1, 0.01).unwrap();
    let mut cc = ControllerConfig::new(delay, Gains::uniform(1.0, 1.0).unwrap());
    let e = Controller::new(&arm, &traj, cc, &[0.0, 0.0]).unwrap_err();
    let ControlError::InvalidConfig(msg) = e else {
        panic!("{e}")
    };
    assert!(
        msg.contains("no_elbow_effort") && msg.contains(arm.0.joint_names()[1]),
        "{msg}"
    );
    assert!(msg.contains("limits.effort"), "{msg}");
    // Without saturation no effort limit is needed.
    cc.saturate = false;
    assert!(Controller::new(&arm, &traj, cc, &[0.0, 0.0]).is_ok());
    assert_eq!(
        JointLimits::missing(&LIMITS[1]).collect::<Vec<_>>(),
        ["effort"]
    );
}
