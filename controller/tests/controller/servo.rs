//! The joint servo's pieces against closed forms: the set-point curve, the settings' checks,
//! the configurations it refuses, and on a two-link arm the servo run against the torque run.

use symdyn_controller::{Command, MAX_OMEGA_STEP, Servo};
use symdyn_controller::{
    Controller, ControllerConfig, Gains, InitialInput, QuinticTrajectory, RobotSideLoop,
    SampledDelay, Scheme, ServoSettings, SimConfig, simulate,
};
use symdyn_runtime::InverseDynamics;
use symdyn_test_support::arms::TwoLinkArm;

/// A cubic Hermite curve reproduces any cubic exactly: positions and velocities of
/// `p(s) = a + b s + c s² + d s³` at the segment's ends give back p and p' inside it.
#[test]
fn the_set_point_curve_reproduces_a_cubic() {
    let ts = 0.01;
    let (a, b, c, d) = ([0.3, -1.0], [0.5, 2.0], [-4.0, 7.0], [300.0, -90.0]);
    let p = |s: f64| -> [f64; 2] {
        std::array::from_fn(|i| a[i] + b[i] * s + c[i] * s * s + d[i] * s * s * s)
    };
    let v = |s: f64| -> [f64; 2] {
        std::array::from_fn(|i| b[i] + 2.0 * c[i] * s + 3.0 * d[i] * s * s)
    };
    let cmd = Command {
        tau: [0.0; 2],
        start: (p(0.0), v(0.0)),
        end: (p(ts), v(ts)),
    };
    for k in 0..=10 {
        let theta = k as f64 / 10.0;
        let (q, qd) = cmd.reference(theta, ts);
        for i in 0..2 {
            assert!((q[i] - p(theta * ts)[i]).abs() < 1e-14, "q at {theta}");
            assert!((qd[i] - v(theta * ts)[i]).abs() < 1e-11, "qd at {theta}");
        }
    }
}

/// The firmware's law, `τ_ff + M̂(q)(ω²(q_ref − q) + 2ζω(q̇_ref − q̇))`, computed by hand for a
/// hold command on the two-link arm (unclamped: the firmware clamps the total torque).
#[test]
fn the_servo_torque_is_the_inertia_shaped_pd_law() {
    let arm = TwoLinkArm::STANDARD;
    let s = ServoSettings {
        omega: 20.0,
        damping: 0.7,
    };
    let servo = Servo::mhat(&s);
    let (q, qd) = ([0.1, 0.4], [0.2, -0.3]);
    let cmd = Command::hold(&[0.15, 0.35]);
    let v = [400.0 * 0.05 + 28.0 * -0.2, 400.0 * -0.05 + 28.0 * 0.3];
    let m = arm.mass_matrix(&q);
    let tau = servo.torque(&arm, &cmd, 0.5, 0.01, &q, &qd);
    for i in 0..2 {
        let want = m[i][0] * v[0] + m[i][1] * v[1];
        assert!((tau[i] - want).abs() < 1e-12, "{i}: {} vs {want}", tau[i]);
    }
}

#[test]
fn bad_settings_and_configurations_are_refused() {
    for w in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        assert!(ServoSettings::new(w).is_err(), "{w}");
    }
    let s = ServoSettings::new(100.0).unwrap();
    assert!(s.check_rate(MAX_OMEGA_STEP / 100.0).is_ok());
    assert!(ServoSettings::new(101.0).unwrap().check_rate(1e-3).is_err());
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap();
    let base = || {
        let mut cc = ControllerConfig::new(
            SampledDelay::new(0.2, 0.01).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        cc.initial_input = InitialInput::Hold;
        cc.robot_side_loop = Some(RobotSideLoop::mhat());
        cc
    };
    assert!(Controller::new(&arm, &traj, base(), &[0.0, 0.5]).is_ok());
    for bad in [
        ControllerConfig {
            predictor: Some(Scheme::Eq9),
            ..base()
        },
        ControllerConfig {
            predictor: Some(Scheme::Linear),
            ..base()
        },
        ControllerConfig {
            predictor: None,
            ..base()
        },
        ControllerConfig {
            initial_input: InitialInput::GravityHold,
            ..base()
        },
        ControllerConfig {
            robot_side_loop: Some(RobotSideLoop::Mhat(ServoSettings {
                omega: 20.0,
                damping: -1.0,
            })),
            ..base()
        },
    ] {
        assert!(
            Controller::new(&arm, &traj, bad, &[0.0, 0.5]).is_err(),
            "{bad:?}"
        );
    }
    // Too fast for the plant's 1 kHz: refused by the simulator before it runs.
    let mut cc = base();
    cc.robot_side_loop = Some(RobotSideLoop::Mhat(ServoSettings::new(150.0).unwrap()));
    assert!(simulate(&arm, &traj, &SimConfig::new(cc, 1.0)).is_err());
}

/// On the two-link arm with an exact model, the servo run and the torque run agree (the servo
/// term is nominally zero), and with the plant's masses 20 % off the servo keeps the error far
/// below torque mode's.
#[test]
fn on_an_exact_model_the_servo_changes_nothing_and_it_stiffens_a_mismatched_one() {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(0.5, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.initial_input = InitialInput::Hold;
    let torque = SimConfig::new(cc, 4.0);
    cc.robot_side_loop = Some(RobotSideLoop::mhat());
    let servo = SimConfig::new(cc, 4.0);
    let a = simulate(&arm, &traj, &servo).unwrap();
    let b = simulate(&arm, &traj, &torque).unwrap();
    let dq = a
        .samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(x, y)| (0..2).map(move |i| (x.q[i] - y.q[i]).abs()))
        .fold(0.0, f64::max);
    // Measured 5.2e-6 rad on a 1 rad move (sample-and-hold and Hermite residuals).
    assert!(dq < 2e-5, "max |Δq| {dq}");
    let (mut ms, mut mt) = (servo, torque);
    ms.mass_scale = 1.2;
    mt.mass_scale = 1.2;
    let es = simulate(&arm, &traj, &ms)
        .unwrap()
        .summary
        .max_err_window
        .unwrap();
    let et = simulate(&arm, &traj, &mt)
        .unwrap()
        .summary
        .max_err_window
        .unwrap();
    assert!(es < 0.1 * et, "servo {es} vs torque {et}");
}
