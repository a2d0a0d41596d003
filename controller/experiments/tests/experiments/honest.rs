//! The paper's setting as the default, and the open-loop ablation that measures what feedback
//! through the delay adds (issue 22): open loop equals the default on an exact plant and not
//! under a payload picked up mid-task; the summary says what feedback passes through the delay;
//! the total joint torque (gravity compensation included) never exceeds an effort limit.

use std::path::Path;

use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::with_payload;
use symdyn_controller::{InitialInput, JointPd, RobotSideLoop, Sample, ServoSettings};
use symdyn_experiments::{
    PlantSpec, RunSettings, baxter_pick_and_place, simulate_task, simulate_task_switched,
};
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

fn spec() -> PlantSpec {
    PlantSpec::nominal("baxter_left")
}

fn max_dq(a: &[Sample<7>], b: &[Sample<7>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..7).map(move |i| (x.q[i] - y.q[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn the_default_is_the_papers_torque_mode() {
    let s = RunSettings::paper(1.0).unwrap();
    assert_eq!(s.robot_side_loop, None);
    assert_eq!(s.initial_input, InitialInput::Zero);
    assert!(!s.open_loop);
    assert!(s.initial_input.plant_compensates_gravity());
}

/// On an exact plant the nominal simulation the open-loop controller reads is the plant itself
/// (same model, same firmware, same integrator): the runs agree sample for sample, in torque
/// mode and with the robot-side loop.
#[test]
fn open_loop_equals_the_default_on_an_exact_plant() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    for l in [None, Some(RobotSideLoop::mhat())] {
        let mut closed = RunSettings::paper(1.0).unwrap().with_robot_side_loop(l);
        closed.duration = 3.0;
        let mut open = closed;
        open.open_loop = true;
        let a = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &closed).unwrap();
        let b = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &open).unwrap();
        let dq = max_dq(&a.samples, &b.samples);
        assert!(dq < 1e-12, "{l:?}: max |Δq| {dq}");
        for (x, y) in a.samples.iter().zip(&b.samples) {
            assert_eq!(x.tau_cmd, y.tau_cmd, "{l:?} at {}", x.t);
        }
        assert_eq!(a.summary.feedback_through_delay, "state");
        assert_eq!(b.summary.feedback_through_delay, "none");
    }
}

/// A 1 kg payload picked up at 3 s: nothing in the model predicts it, so the open-loop commands
/// cannot react and the runs part; the closed loop reads the sag through the delay.
#[test]
fn open_loop_differs_from_the_default_under_a_payload_picked_up_mid_task() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let after = NumericRobot::<7>::new(with_payload(&baxter_model(), 1.0).unwrap()).unwrap();
    let mut closed = RunSettings::paper(1.0).unwrap();
    closed.duration = 5.0;
    let mut open = closed;
    open.open_loop = true;
    let run = |s: &RunSettings<7>| {
        simulate_task_switched(
            &BaxterLeft,
            &BaxterLeft,
            Some((3.0, &after)),
            spec(),
            &traj,
            s,
        )
        .unwrap()
    };
    let (a, b) = (run(&closed), run(&open));
    // Identical before the pick-up…
    let before = a.samples.iter().take_while(|s| s.t <= 3.0 + 1e-9).count();
    let dq_before = max_dq(&a.samples[..before], &b.samples[..before]);
    assert!(dq_before < 1e-12, "before the pick-up: {dq_before}");
    // …and the commands part once the payload's sag reaches the controller.
    let n = a.samples.len().min(b.samples.len());
    let dtau = a.samples[..n]
        .iter()
        .zip(&b.samples[..n])
        .flat_map(|(x, y)| (0..7).map(move |i| (x.tau_cmd[i] - y.tau_cmd[i]).abs()))
        .fold(0.0, f64::max);
    assert!(dtau > 0.1, "the commands must differ: max |Δτ_cmd| {dtau}");
}

/// `feedback_through_delay` for every combination of open loop and disturbance estimate, and
/// `robot_side_loop` in the summary.
#[test]
fn the_summary_says_what_feedback_passes_through_the_delay() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let loops = [None, Some(RobotSideLoop::mhat())];
    for l in loops {
        for (open, dhat, want) in [
            (false, false, "state"),
            (false, true, "state+disturbance"),
            (true, true, "disturbance"),
            (true, false, "none"),
        ] {
            let mut s = RunSettings::paper(0.2).unwrap().with_robot_side_loop(l);
            s.duration = 0.5;
            s.open_loop = open;
            s.disturbance_estimate = dhat.then_some(0.5);
            let run = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &s).unwrap();
            assert_eq!(
                run.summary.feedback_through_delay, want,
                "{l:?} {open} {dhat}"
            );
            assert_eq!(run.summary.robot_side_loop, l);
            let json = serde_json::to_value(&run).unwrap();
            assert_eq!(json["summary"]["feedback_through_delay"], want);
            match l {
                None => assert!(json["summary"]["robot_side_loop"].is_null()),
                Some(_) => assert_eq!(json["summary"]["robot_side_loop"]["kind"], "mhat"),
            }
        }
    }
    // The plain law reads the measured state too.
    let mut s = RunSettings::paper(0.02).unwrap();
    s.predictor = None;
    s.duration = 0.2;
    let run = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &s).unwrap();
    assert_eq!(run.summary.feedback_through_delay, "state");
}

/// Every sample of every mode: |τ_applied| ≤ effort, with τ_applied the total motor torque
/// (gravity compensation included). The case `--no-predictor --delay 0.02 --initial
/// zero` applied 94.3 N·m on s1 against its 50 N·m limit; it is now held at the limit.
#[test]
fn the_total_torque_never_exceeds_an_effort_limit() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let effort: Vec<f64> = BaxterLeft.limits().iter().map(|l| l.effort).collect();
    let plant = NumericRobot::<7>::new(with_payload(&baxter_model(), 1.0).unwrap()).unwrap();
    let mhat = Some(RobotSideLoop::mhat());
    let diag = Some(RobotSideLoop::DiagonalInertia(ServoSettings::from_omega(
        10.0,
    )));
    let pd = Some(RobotSideLoop::Diagonal(JointPd { kp: 20.0, kd: 2.0 }));
    let mut cases: Vec<(String, RunSettings<7>)> = Vec::new();
    let mut plain = RunSettings::new(0.02, symdyn_controller::Gains::uniform(30.0, 30.0).unwrap());
    plain.predictor = None;
    cases.push(("no predictor, zero".into(), plain));
    for initial in [
        InitialInput::Zero,
        InitialInput::Hold,
        InitialInput::GravityHold,
    ] {
        for open in [false, true] {
            let mut s = RunSettings::paper(0.5).unwrap();
            s.initial_input = initial;
            s.open_loop = open;
            cases.push((format!("{initial:?}, open loop {open}"), s));
        }
    }
    for l in [mhat, diag, pd] {
        for open in [false, true] {
            let mut s = RunSettings::paper(0.5).unwrap().with_robot_side_loop(l);
            s.open_loop = open;
            cases.push((format!("{l:?}, open loop {open}"), s));
        }
    }
    let mut saturated_somewhere = false;
    for (name, mut s) in cases {
        s.duration = 2.0;
        // A payload the model does not know, and gains that ask for more than the motors give.
        let run = simulate_task(&BaxterLeft, &plant, spec(), &traj, &s).unwrap();
        for x in &run.samples {
            for (i, (&tau, &limit)) in x.tau.iter().zip(&effort).enumerate() {
                assert!(
                    tau.abs() <= limit * (1.0 + 1e-12),
                    "{name}: joint {i} at {} s applies {tau} N·m (limit {limit})",
                    x.t,
                );
                saturated_somewhere |= tau.abs() >= limit * (1.0 - 1e-9);
            }
        }
    }
    assert!(saturated_somewhere, "some case must reach a limit");
}

/// The per-joint robot-side loop (diagonal gains, modelled in the predictor at the firmware's
/// rate): on an exact plant it adds (almost) nothing to the torque-mode run, as the
/// inertia-shaped one.
#[test]
fn the_per_joint_loop_is_nominally_silent() {
    let traj = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let diag = Some(RobotSideLoop::DiagonalInertia(ServoSettings::from_omega(
        10.0,
    )));
    let mut looped = RunSettings::paper(1.0).unwrap().with_robot_side_loop(diag);
    looped.duration = 3.0;
    let mut torque = looped;
    torque.robot_side_loop = None;
    let a = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &looped).unwrap();
    let b = simulate_task(&BaxterLeft, &BaxterLeft, spec(), &traj, &torque).unwrap();
    let dq = max_dq(&a.samples, &b.samples);
    assert!(!a.summary.unstable, "{:?}", a.summary);
    assert!(dq < 1e-4, "max |Δq| {dq}");
}
