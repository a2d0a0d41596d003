//! The joint servo on Baxter: nominally zero with an exact model (the run equals torque mode's),
//! and against a payload the closed-form steady error, which the disturbance estimate removes.

use std::path::Path;

use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::with_payload;
use symdyn_controller::{RobotSideLoop, ServoSettings};
use symdyn_experiments::{PlantSpec, RunSettings, baxter_pick_and_place, simulate_task};
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_generated::{InverseDynamics, Robot};

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

/// With an exact model the arm moves along the set-points, so the servo adds (almost) nothing:
/// the run equals the torque-mode run (the second algorithm: no servo, no set-points). What
/// remains is the firmware's 1 kHz sample-and-hold against the predictor's continuous model of
/// it and the Hermite set-point's O(Ts⁴) error (measured: 3.5e-6 rad on q, 2.2e-4 N·m on the
/// feedforward torque, against 0.35 rad and 11 N·m of motion).
#[test]
fn with_an_exact_model_the_servo_run_equals_the_torque_mode_run() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let servo = RunSettings::paper(1.0)
        .unwrap()
        .with_robot_side_loop(Some(RobotSideLoop::mhat()));
    // Torque mode with the same initial input (the robot holding its pose until D).
    let mut torque = servo;
    torque.robot_side_loop = None;
    let spec = || PlantSpec::nominal("baxter_left");
    let a = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &servo).unwrap();
    let b = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &torque).unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    let (mut dq, mut dtau) = (0.0_f64, 0.0_f64);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for i in 0..7 {
            dq = dq.max((x.q[i] - y.q[i]).abs());
            dtau = dtau.max((x.tau_cmd[i] - y.tau_cmd[i]).abs());
        }
    }
    assert!(dq < 1e-5, "max |Δq| = {dq}");
    assert!(dtau < 1e-2, "max |Δτ| = {dtau}");
    let (ea, eb) = (
        a.summary.max_err_window.unwrap(),
        b.summary.max_err_window.unwrap(),
    );
    assert!((ea - eb).abs() < 0.05 * eb, "{ea} vs {eb}");
}

/// At rest the servo holds an unmodelled payload with the error that balances it:
/// `ω² M̂(q*) e₁ = G_plant(q*) − Ĝ(q*)` (the prediction converges to the desired pose, so the
/// set-point is q_des and the feedforward zero). The test computes the right-hand side from the
/// plant's and the model's gravity and compares (measured: 4.2e-3 rad, agreeing to 1e-6
/// relative); the disturbance estimate then removes it (8.5e-6 rad).
#[test]
fn a_payload_leaves_the_closed_form_steady_error_and_the_estimate_removes_it() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let plant = NumericRobot::<7>::new(with_payload(&baxter_model(), 0.5).unwrap()).unwrap();
    let mut s = RunSettings::paper(1.0)
        .unwrap()
        .with_robot_side_loop(Some(RobotSideLoop::mhat()));
    s.duration = 12.0;
    let omega = ServoSettings::default().omega;
    let run = simulate_task(&BaxterLeft, &plant, PlantSpec::nominal("p"), &traj, &s).unwrap();
    let last = run.samples.last().unwrap();
    let (gp, gm) = (plant.gravity(&last.q), BaxterLeft.gravity(&last.q));
    let residual: [f64; 7] = std::array::from_fn(|i| (gp[i] - gm[i]) / (omega * omega));
    let minv = BaxterLeft.mass_matrix_inverse(&last.q);
    let expected: [f64; 7] =
        std::array::from_fn(|i| (0..7).map(|j| minv[i][j] * residual[j]).sum());
    let scale = expected.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    assert!(scale > 1e-3, "the payload must matter: {scale}");
    for (i, (e1, want)) in last.e1.iter().zip(&expected).enumerate() {
        let err = (e1 - want).abs();
        assert!(err < 1e-4 * scale, "joint {i}: e1 {e1} vs {want}");
    }
    s.disturbance_estimate = Some(symdyn_controller::DEFAULT_FILTER);
    let run = simulate_task(&BaxterLeft, &plant, PlantSpec::nominal("p"), &traj, &s).unwrap();
    let e = run.summary.max_err_window.unwrap();
    assert!(
        e < 5e-3 * scale,
        "with the estimate: {e} (without: {scale})"
    );
}
