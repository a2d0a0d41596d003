//! The delay controller stepped by a caller's loop (`symdyn_session::StepController`, behind
//! `symdyn.Controller`) against `symdyn simulate`'s own closed loop: fed the measured states of
//! a simulated run, it must send exactly the commands the simulator's controller sent, bit for
//! bit, on Baxter's compiled code, on a robot file through the JIT and with a robot-side loop.
//! Also: no allocation per step, the documented errors, and the controller on arms of 5, 4 and
//! 10 joints (robot files, through the JIT) converging on their example tasks.

use symdyn_session::{
    CommandOut, SimulateSettings, StepController, StepError, parse_robot_side_loop, simulate,
};
use symdyn_test_support::{allocations, workspace_root};

/// `examples/…` as a path string.
fn example(rel: &str) -> String {
    workspace_root()
        .join("examples")
        .join(rel)
        .display()
        .to_string()
}

/// The settings of the example arm `name` (a robot file and its task) at delay `d`.
fn example_arm(name: &str, d: f64) -> SimulateSettings {
    let mut s = SimulateSettings::new(d);
    s.robot = example(&format!("robots/{name}.toml"));
    s.trajectory = Some(example(&format!("tasks/{name}_task.toml")).into());
    s
}

/// A series of a run, one row per sample.
fn series<'a>(run: &'a symdyn_session::Simulation, name: &str) -> Vec<&'a [f64]> {
    let n = run.joint_names.len();
    let (_, v) = run
        .series
        .iter()
        .find(|(k, _)| *k == name)
        .expect("the run has the series");
    v.chunks(n).collect()
}

/// Steps a `StepController` of `settings` through the measured states of `simulate(settings)`
/// and checks every command against the simulator's, bit for bit.
fn reproduces(settings: &SimulateSettings) {
    let run = simulate(settings).expect("the run");
    let (q, qd, tau) = (
        series(&run, "q"),
        series(&run, "qd"),
        series(&run, "tau_cmd"),
    );
    let mut c = StepController::new(settings).expect("the controller");
    let mut out = CommandOut::new(c.dof());
    for k in 0..run.t.len() {
        c.command(run.t[k], q[k], qd[k], None, &mut out)
            .expect("a step on time");
        let same = out
            .tau
            .iter()
            .zip(tau[k])
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(
            same,
            "{}: step {k} (t = {}): {:?} vs the simulator's {:?}",
            settings.robot, run.t[k], out.tau, tau[k]
        );
    }
    assert_eq!(c.steps(), run.t.len());
}

#[test]
fn reproduces_the_simulators_commands_on_baxter() {
    reproduces(&SimulateSettings::new(1.0));
}

#[test]
fn reproduces_the_simulators_commands_with_a_robot_side_loop() {
    let mut s = SimulateSettings::new(0.5);
    s.robot_side_loop = parse_robot_side_loop("diagonal:10").expect("a loop");
    s.duration = 2.0;
    let mut c = s.clone();
    c.duration = SimulateSettings::new(0.5).duration;
    // The controller has no duration: stepping it over the 2 s run checks those 2 s.
    let run = simulate(&s).expect("the run");
    let mut ctrl = StepController::new(&c).expect("the controller");
    assert!(ctrl.robot_side_loop && ctrl.robot_compensates_gravity);
    let (q, qd, tau) = (
        series(&run, "q"),
        series(&run, "qd"),
        series(&run, "tau_cmd"),
    );
    let mut out = CommandOut::new(7);
    for k in 0..run.t.len() {
        ctrl.command(run.t[k], q[k], qd[k], None, &mut out).unwrap();
        assert_eq!(out.tau.as_slice(), tau[k], "step {k}");
    }
}

#[test]
fn reproduces_the_simulators_commands_on_a_robot_file_through_the_jit() {
    let mut s = example_arm("arm5", 0.5);
    s.duration = 2.0;
    let run = simulate(&s).expect("the run");
    s.duration = SimulateSettings::new(0.5).duration;
    let mut c = StepController::new(&s).expect("the controller");
    assert_eq!(c.dof(), 5);
    let (q, qd, tau) = (
        series(&run, "q"),
        series(&run, "qd"),
        series(&run, "tau_cmd"),
    );
    let mut out = CommandOut::new(5);
    for k in 0..run.t.len() {
        c.command(run.t[k], q[k], qd[k], None, &mut out).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&out.tau), bits(tau[k]), "step {k}");
    }
}

#[test]
fn a_step_allocates_nothing() {
    for settings in [SimulateSettings::new(1.0), example_arm("arm5", 0.5)] {
        let mut c = StepController::new(&settings).unwrap();
        let n = c.dof();
        let mut out = CommandOut::new(n);
        let (q, qd) = (vec![0.1; n], vec![0.0; n]);
        c.command(0.0, &q, &qd, None, &mut out).unwrap();
        let ts = c.ts;
        let count = allocations(|| {
            for k in 1..50 {
                c.command(k as f64 * ts, &q, &qd, None, &mut out).unwrap();
            }
        });
        assert_eq!(count, 0, "{}: allocations in 49 steps", settings.robot);
        // The counter counts: a `Vec` is seen.
        assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 8]))) > 0);
    }
}

#[test]
fn bad_steps_are_refused_naming_the_cause() {
    let mut c = StepController::new(&SimulateSettings::new(1.0)).unwrap();
    let mut out = CommandOut::new(7);
    let (q, qd) = ([0.0; 7], [0.0; 7]);
    let err = c.command(0.0, &q[..6], &qd, None, &mut out).unwrap_err();
    assert!(
        matches!(
            err,
            StepError::Shape {
                argument: "q",
                expected: 7,
                found: 6
            }
        ),
        "{err}"
    );
    let mut bad = q;
    bad[2] = f64::NAN;
    let err = c.command(0.0, &q, &bad, None, &mut out).unwrap_err();
    assert!(
        matches!(
            err,
            StepError::NonFinite {
                argument: "qd",
                joint: 3,
                ..
            }
        ),
        "{err}"
    );
    // Late (the first step is due at 0), then on time, then early, then backwards.
    assert!(matches!(
        c.command(0.002, &q, &qd, None, &mut out),
        Err(StepError::Timing { step: 1, .. })
    ));
    c.command(0.0005, &q, &qd, None, &mut out).unwrap();
    for t in [0.0085, 0.0, f64::NAN] {
        let err = c.command(t, &q, &qd, None, &mut out).unwrap_err();
        assert!(
            matches!(err, StepError::Timing { step: 2, .. }),
            "t = {t}: {err}"
        );
    }
    assert_eq!(c.steps(), 1);
    let err = c
        .command(0.01, &q, &qd, None, &mut CommandOut::new(6))
        .unwrap_err();
    assert!(
        matches!(
            err,
            StepError::Shape {
                argument: "out",
                ..
            }
        ),
        "{err}"
    );
    c.reset();
    c.command(0.0, &q, &qd, None, &mut out).unwrap();
}

#[test]
fn plant_settings_are_refused() {
    let mut s = SimulateSettings::new(1.0);
    s.noise = 1e-4;
    s.mass_scale = 1.1;
    let e = StepController::new(&s).err().expect("refused").to_string();
    assert!(e.contains("mass_scale") && e.contains("noise"), "{e}");
}

#[test]
fn arms_of_five_four_and_ten_joints_converge_on_their_tasks() {
    for (name, dof, delay) in [("arm5", 5, 0.5), ("scara4", 4, 0.5), ("arm10", 10, 1.0)] {
        let run = simulate(&example_arm(name, delay)).expect("the run");
        assert_eq!(run.joint_names.len(), dof);
        let summary = &run.report["summary"];
        let err = summary["max_err_window"].as_f64().unwrap();
        assert!(!summary["unstable"].as_bool().unwrap(), "{name}: {summary}");
        // Tracking error over the last second of the task, after the final waypoint (rad or m).
        assert!(err < 1e-3, "{name}: max |e1| over the last second {err}");
    }
}

#[test]
fn the_link_settings_are_refused_and_the_measurement_delay_is_compensated() {
    let mut s = SimulateSettings::new(0.5);
    s.delay_jitter = 0.1;
    s.packet_loss = 0.05;
    s.command_rate_limit = Some(1000.0);
    let e = StepController::new(&s).err().expect("refused").to_string();
    for name in ["delay_jitter", "packet_loss", "command_rate_limit"] {
        assert!(e.contains(name), "{name}: {e}");
    }
    // The measurement delay is the controller's to compensate: D + S.
    let mut s = SimulateSettings::new(0.5);
    s.measurement_delay = 0.1;
    let c = StepController::new(&s).unwrap();
    assert!((c.delay - 0.6).abs() < 1e-12, "{}", c.delay);
}
