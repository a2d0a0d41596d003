//! The control step makes no heap allocation after construction (the counting global allocator
//! of symdyn-test-support, counting per thread).

use symdyn_controller::{Controller, ControllerConfig, Gains, QuinticTrajectory, Scheme};
use symdyn_test_support::allocations;
use symdyn_test_support::arms::TwoLinkArm;

// The counting allocator is the global allocator of the whole test binary (main.rs).
#[test]
fn the_counter_sees_allocations() {
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 8]))) > 0);
}

#[test]
fn control_step_does_not_allocate() {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap();
    for scheme in [
        None,
        Some(Scheme::Resimulation {
            substeps: 1,
            midpoint: false,
        }),
        Some(Scheme::Resimulation {
            substeps: 4,
            midpoint: true,
        }),
        Some(Scheme::Eq9),
        Some(Scheme::Incremental {
            midpoint: true,
            settings: symdyn_controller::incremental::IncrementalSettings::default(),
        }),
    ] {
        let mut cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(5.0, 5.0).unwrap(),
        );
        cc.predictor = scheme;
        let mut c = Controller::new(&arm, &traj, cc, &[0.0, 0.5]).unwrap();
        let mut sum = 0.0;
        let n = allocations(|| {
            for k in 0..300 {
                let t = k as f64 * 0.01;
                let tau = c.step(t, &[0.01 * t, 0.5], &[0.01, 0.0]);
                sum += tau[0];
            }
        });
        std::hint::black_box(sum);
        assert_eq!(n, 0, "{scheme:?}: {n} allocations in 300 steps");
    }
}

#[test]
fn baxter_control_step_does_not_allocate() {
    use symdyn_generated::InverseDynamics;
    let robot = symdyn_generated::baxter_left::BaxterLeft;
    // Two poses well inside Baxter's limits; the paper's task lives in symdyn-experiments.
    let traj = QuinticTrajectory::new(
        vec![0.0, 3.0],
        vec![
            [0.5, 0.1, -0.2, 1.3, 0.1, 1.0, -0.3],
            [0.0, -0.7, 0.0, 1.4, 0.7, 0.8, 0.2],
        ],
    )
    .unwrap();
    traj.validate(robot.joint_names(), robot.limits()).unwrap();
    let q0 = symdyn_controller::Trajectory::sample(&traj, 0.0).q;
    let cases = [
        (None, false, false),
        (Some(Scheme::default()), false, false),
        (Some(Scheme::Eq9), false, false),
        // The incremental predictor: its first step takes every Jacobian, the next ones update.
        (
            Some(Scheme::Incremental {
                midpoint: true,
                settings: symdyn_controller::incremental::IncrementalSettings::default(),
            }),
            false,
            false,
        ),
        (Some(Scheme::default()), true, false),
        // The joint servo (set-point commands, the servo modelled in the predictor), with and
        // without the estimate.
        (Some(Scheme::default()), false, true),
        (Some(Scheme::default()), true, true),
    ];
    for (scheme, estimate, servo) in cases {
        let mut cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        cc.predictor = scheme;
        if estimate {
            cc.initial_input = symdyn_controller::InitialInput::Hold;
            cc = cc.with_disturbance_estimate();
        }
        if servo {
            cc.initial_input = symdyn_controller::InitialInput::Hold;
            cc.robot_side_loop = Some(symdyn_controller::RobotSideLoop::mhat());
        }
        let mut c = Controller::new(&robot, &traj, cc, &q0).unwrap();
        let effort = [0.1; 7];
        let n = allocations(|| {
            for k in 0..20 {
                let t = k as f64 * 0.01;
                std::hint::black_box(c.command_with_effort(t, &q0, &[0.0; 7], Some(&effort)));
            }
        });
        assert_eq!(
            n, 0,
            "{scheme:?}, estimate {estimate}, servo {servo}: {n} allocations in 20 steps"
        );
    }
}

#[test]
fn baxter_robust_modes_do_not_allocate() {
    use symdyn_controller::plant::Adjusted;
    use symdyn_controller::robust::{COULOMB_SMOOTHING, FirmwareGravity, JointFriction};
    use symdyn_generated::InverseDynamics;
    let robot = symdyn_generated::baxter_left::BaxterLeft;
    let traj = QuinticTrajectory::new(
        vec![0.0, 3.0],
        vec![
            [0.5, 0.1, -0.2, 1.3, 0.1, 1.0, -0.3],
            [0.0, -0.7, 0.0, 1.4, 0.7, 0.8, 0.2],
        ],
    )
    .unwrap();
    traj.validate(robot.joint_names(), robot.limits()).unwrap();
    let q0 = symdyn_controller::Trajectory::sample(&traj, 0.0).q;
    // The identified-model column: friction in the model, gravity compensated by the firmware's
    // (here the same) model; with and without the prediction-error observer, which starts
    // updating after one delay (100 steps).
    let friction = JointFriction {
        viscous: [0.1; 7],
        coulomb: [0.1; 7],
        smoothing: COULOMB_SMOOTHING,
    };
    let with_f = Adjusted::with(&robot, friction);
    let model = Adjusted::with(&with_f, FirmwareGravity { firmware: &robot });
    let compensated = symdyn_controller::plant::GravityCompensated::new(&model, true);
    for observer in [None, Some(1.9)] {
        let mut cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        cc.initial_input = symdyn_controller::InitialInput::Zero;
        cc.prediction_observer = observer;
        let mut c = Controller::new(&compensated, &traj, cc, &q0).unwrap();
        let n = allocations(|| {
            for k in 0..150 {
                let t = k as f64 * 0.01;
                std::hint::black_box(c.step(t, &q0, &[0.0; 7]));
            }
        });
        assert_eq!(n, 0, "observer {observer:?}: {n} allocations in 150 steps");
        if observer.is_some() {
            // The window has filled and the estimate moved (the arm "stays" at q0 while the
            // model predicts motion).
            assert!(c.disturbance_estimate().iter().any(|x| *x != 0.0));
        }
    }
}
