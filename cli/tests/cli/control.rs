//! The control commands on any arm, against other plants, and their hardening: caps, task-file
//! errors with nothing written, output folders that hold the user's files, signals.

use crate::common::*;
use std::process::{Command, Output};

fn summary(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn the_nan_reproducer_is_unstable_and_its_summary_has_no_nan() {
    let o = symdyn(&[
        "simulate",
        "--delay",
        "0.8",
        "--alpha",
        "30",
        "--initial",
        "zero",
        "--plant-delay",
        "0.816",
    ]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(!text.contains("NaN") && !text.contains("nan"), "{text}");
    let s = &summary(&o)["summary"];
    assert_eq!(s["unstable"], true);
}

#[test]
fn simulate_summary_carries_the_window_settling_and_plant() {
    let o = symdyn(&[
        "simulate",
        "--robot",
        "ur5",
        "--trajectory",
        "examples/tasks/ur5_task.toml",
        "--delay",
        "0.2",
        "--duration",
        "2",
        "--plant-model",
        "ur5",
        "--payload",
        "0.1",
        "--torque-lag",
        "0.005",
    ]);
    let v = summary(&o);
    let s = &v["summary"];
    assert_eq!(s["window"], serde_json::json!([1.0, 2.0]));
    for k in ["unstable", "max_err_window", "settle_time", "peak_torque"] {
        assert!(s.get(k).is_some(), "{k}");
    }
    assert_eq!(s["peak_torque"].as_array().unwrap().len(), 6);
    let p = &v["plant"];
    assert_eq!(p["model"], "ur5");
    assert_eq!(p["payload"], 0.1);
    assert_eq!(p["torque_lag"], 0.005);
    assert_eq!(p["gravity_compensation"], true);
}

#[test]
fn a_bad_servo_bandwidth_is_an_error_and_writes_nothing() {
    let d = temp("servo");
    let out = d.join("a/run");
    let o = out.to_str().unwrap();
    for (w, needle) in [
        ("-5", "positive"),
        ("NaN", "positive"),
        ("inf", "positive"),
        ("fast", "expected off"),
        ("150", "too high"),
    ] {
        let o = symdyn(&[
            "simulate",
            "--delay",
            "0.1",
            "--duration",
            "0.5",
            "--servo",
            w,
            "--out",
            o,
        ]);
        refused(&o, &[needle]);
    }
    // The robot-side loop needs the re-simulation predictor and the robot holding its pose.
    refused(
        &symdyn(&[
            "simulate",
            "--delay",
            "0.1",
            "--servo",
            "20",
            "--initial",
            "zero",
            "--out",
            o,
        ]),
        &["robot-side loop", "hold"],
    );
    refused(&symdyn(&["robustness", "--servo", "-1"]), &["positive"]);
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
}

#[test]
fn the_summary_reports_the_robot_side_loop_and_the_feedback_through_the_delay() {
    let run = |extra: &[&str]| {
        let mut a = vec!["simulate", "--delay", "0.1", "--duration", "0.3"];
        a.extend_from_slice(extra);
        summary(&symdyn(&a))
    };
    // The default: the paper's torque mode, the state fed back through the delay.
    let s = run(&[]);
    assert!(s["plant"]["robot_side_loop"].is_null(), "{s}");
    assert!(s["summary"]["robot_side_loop"].is_null(), "{s}");
    assert_eq!(s["summary"]["feedback_through_delay"], "state");
    assert_eq!(s["plant"]["gravity_compensation"], true);
    // `--servo` is a hidden alias of `--robot-side-loop`; a bare number is `mhat:OMEGA`.
    let l = &run(&["--servo", "35"])["summary"]["robot_side_loop"];
    assert_eq!(l["kind"], "mhat", "{l}");
    assert_eq!(l["omega"], 35.0);
    assert_eq!(l["damping"], 1.0);
    let l = &run(&["--robot-side-loop", "diagonal:20,2"])["summary"]["robot_side_loop"];
    assert_eq!(l["kind"], "diagonal", "{l}");
    assert_eq!(l["kp"], 20.0);
    let l = &run(&["--robot-side-loop", "diagonal:10"])["plant"]["robot_side_loop"];
    assert_eq!(l["kind"], "diagonal-inertia", "{l}");
    assert!(run(&["--robot-side-loop", "off"])["plant"]["robot_side_loop"].is_null());
    let s = run(&["--open-loop"]);
    assert_eq!(s["summary"]["feedback_through_delay"], "none");
    let s = run(&["--open-loop", "--disturbance-estimate"]);
    assert_eq!(s["summary"]["feedback_through_delay"], "disturbance");
    let s = run(&["--disturbance-estimate"]);
    assert_eq!(s["summary"]["feedback_through_delay"], "state+disturbance");
    let s = run(&[
        "--plant-friction",
        "0.1,0.2",
        "--push",
        "1,5,0.1,0.2",
        "--encoder-resolution",
        "3.8e-4",
    ]);
    let e = &s["plant"]["effects"];
    assert_eq!(e["friction"]["coulomb"], 0.2, "{s}");
    assert_eq!(e["push"]["joint"], 1);
    assert_eq!(e["encoder_resolution"], 3.8e-4);
    let s = run(&["--payload", "0.5", "--payload-at", "0.1"]);
    assert_eq!(s["plant"]["payload_at"], 0.1, "{s}");
}

/// `--integral KI|auto`: the summary reports the gain and the loop's margin for it, the
/// integral reads the state the predictor is anchored on (so the feedback through the delay is
/// still `state`, and `none` open loop); bad gains are errors, exit 2, nothing written.
#[test]
fn integral_action_is_reported_and_bad_gains_are_refused() {
    let run = |extra: &[&str]| {
        let mut a = vec!["simulate", "--delay", "0.1", "--duration", "0.3"];
        a.extend_from_slice(extra);
        summary(&symdyn(&a))
    };
    let s = &run(&[])["summary"];
    assert!(
        s["integral_gain"].is_null() && s["integral_margin"].is_null(),
        "{s}"
    );
    let s = &run(&["--integral", "2.5"])["summary"];
    assert_eq!(s["integral_gain"], 2.5);
    assert_eq!(s["feedback_through_delay"], "state");
    // The margin of s³ + 6s² + 9s + k_I e^{−0.1 s}: below Routh's 54 at D = 0.
    let margin = s["integral_margin"].as_f64().unwrap();
    assert!(margin > 20.0 && margin < 54.0, "{margin}");
    let s = &run(&["--integral", "auto", "--open-loop"])["summary"];
    assert!((s["integral_gain"].as_f64().unwrap() - margin / 3.0).abs() < 1e-9 * margin);
    assert_eq!(s["feedback_through_delay"], "none");
    simulate_refuses_and_writes_nothing(
        "integral-flags",
        &[
            (&["--integral", "-1"][..], "integral gain"),
            (&["--integral", "nan"], "integral gain"),
            (&["--integral", "fast"], "integral gain"),
            (
                &["--integral", "1", "--robot-side-loop", "mhat:20"],
                "torque mode",
            ),
        ],
    );
}

/// Bad values of the plant and mode flags of issue 22: exit 2, a message naming the problem,
/// nothing written.
#[test]
fn bad_plant_and_mode_flags_are_errors_and_write_nothing() {
    simulate_refuses_and_writes_nothing(
        "plant-flags",
        &[
            (&["--plant-friction", "-1,0"][..], "friction"),
            (&["--plant-friction", "0.1"], "VISCOUS,COULOMB"),
            (&["--plant-friction", "0.1,nan"], "friction"),
            (&["--push", "9,1,0,1"], "joint 9"),
            (&["--push", "1.5,1,0,1"], "joint"),
            (&["--push", "1,1,2,1"], "push interval"),
            (&["--push", "1,1,0"], "JOINT,NM,T0,T1"),
            (&["--encoder-resolution", "0"], "encoder resolution"),
            (&["--encoder-resolution", "1"], "encoder resolution"),
            (&["--payload-at", "-1", "--payload", "1"], "--payload-at"),
            (&["--payload-at", "1"], "--payload"),
            (&["--robot-side-loop", "diagonal:1e6,1e4"], "too stiff"),
            (&["--robot-side-loop", "diagonal:-3"], "positive"),
            (&["--robot-side-loop", "foo:3"], "robot-side loop"),
            (&["--robot-side-loop", "mhat:x"], "not a number"),
            (&["--plant-sea", "0,0.1,4"], "stiffness"),
            // A value beginning with `-` needs `=` (the flag's value is optional).
            (&["--plant-sea=-843,0.1,4"], "stiffness"),
            (&["--plant-sea", "nan,0.1,4"], "stiffness"),
            (&["--plant-sea", "843,0,4"], "motor inertia"),
            (&["--plant-sea", "843,0.1,-1"], "torque-loop gain"),
            (&["--plant-sea", "843,0.1"], "--plant-sea"),
            (&["--plant-sea", "843,0.1,4,1"], "--plant-sea"),
            (&["--plant-sea", "stiff"], "--plant-sea"),
            (&["--plant-sea", "1e5,1e-6,1000"], "substeps"),
            (
                &["--scheme", "incremental", "--incremental-tolerance", "0"],
                "--incremental-tolerance",
            ),
            (
                &["--scheme", "incremental", "--incremental-tolerance", "nan"],
                "--incremental-tolerance",
            ),
            (
                &["--scheme", "incremental", "--incremental-refresh", "0"],
                "--incremental-refresh",
            ),
            (
                &["--incremental-tolerance", "1e-5"],
                "need --scheme incremental",
            ),
            (&["--incremental-audit"], "need --scheme incremental"),
            (
                &["--scheme", "incremental", "--disturbance-estimate"],
                "fixed model",
            ),
            (
                &["--scheme", "incremental", "--robot-side-loop", "mhat:20"],
                "fixed model",
            ),
            (
                &["--torque-sensor-resolution", "0"],
                "--torque-sensor-resolution",
            ),
            (
                &["--torque-sensor-resolution", "-0.1"],
                "--torque-sensor-resolution",
            ),
            (
                &["--torque-sensor-resolution", "nan"],
                "--torque-sensor-resolution",
            ),
            (&["--torque-sensor-noise", "-1"], "--torque-sensor-noise"),
            (&["--torque-sensor-noise", "nan"], "--torque-sensor-noise"),
        ],
    );
    // Baxter's actuators are for a 7-joint arm.
    simulate_refuses_and_writes_nothing(
        "sea-joints",
        &[(
            &[
                "--robot",
                "ur5",
                "--trajectory",
                "examples/tasks/ur5_task.toml",
                "--plant-sea",
            ][..],
            "--plant-sea: invalid setting: the Baxter series-elastic actuators are for a 7-joint arm",
        )],
    );
}

/// `--plant-sea` and the torque sensors reach summary.json (`plant.effects`), and the
/// reported effort (simulation.csv's `effort_*` columns) is a multiple of the resolution: with
/// `--initial gravity-hold` the plant does not compensate gravity, so the effort is the reading.
#[test]
fn sea_and_torque_sensors_are_reported_and_the_effort_is_quantized() {
    let d = temp("sea-csv");
    let out = d.join("run");
    let o = out.to_str().unwrap();
    let e = &summary(&symdyn(&[
        "simulate",
        "--delay",
        "0.1",
        "--duration",
        "0.3",
    ]))["plant"]["effects"];
    assert!(e["sea"].is_null() && e["torque_sensor"].is_null(), "{e}");
    let s = summary(&symdyn(&[
        "simulate",
        "--delay",
        "0.1",
        "--duration",
        "0.3",
        "--initial",
        "gravity-hold",
        "--plant-sea",
        "--plant-friction",
        "0.1,0.1",
        "--torque-sensor-resolution",
        "0.05",
        "--torque-sensor-noise",
        "0.02",
        "--out",
        o,
    ]));
    let e = &s["plant"]["effects"];
    assert_eq!(e["sea"]["preset"], "baxter", "{e}");
    let joints = e["sea"]["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 7);
    assert_eq!(joints[0]["stiffness"], 843.0);
    assert_eq!(joints[6]["stiffness"], 250.0);
    // The derived damping of the critically damped torque loop: 2√(B(1 + K)/k).
    let damping = joints[0]["torque_damping"].as_f64().unwrap();
    assert!((damping - 2.0 * (0.1 * 5.0 / 843.0f64).sqrt()).abs() < 1e-12);
    assert_eq!(e["torque_sensor"]["resolution"], 0.05);
    assert_eq!(e["torque_sensor"]["noise"], 0.02);
    assert_eq!(e["friction"]["coulomb"], 0.1);
    let csv = std::fs::read_to_string(out.join("simulation.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> = (0..head.len())
        .filter(|&i| head[i].starts_with("effort_"))
        .collect();
    assert_eq!(cols.len(), 7, "{head:?}");
    // The first sample reports the initial torque; every later one a sensor reading.
    for line in lines.skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        for &c in &cols {
            let m = v[c].parse::<f64>().unwrap() / 0.05;
            assert!((m - m.round()).abs() < 1e-6, "{line}");
        }
    }
    let u = &summary(&symdyn(&[
        "simulate",
        "--delay",
        "0.1",
        "--duration",
        "0.3",
        "--plant-sea",
        "300,0.05,2",
    ]))["plant"]["effects"]["sea"];
    assert_eq!(u["preset"], "uniform", "{u}");
    assert_eq!(u["joints"][0]["torque_gain"], 2.0);
}

#[test]
fn caps_and_bad_tasks_are_errors_and_write_nothing() {
    let d = temp("caps");
    let out = d.join("a/b/run");
    let o = out.to_str().unwrap();
    refused(
        &symdyn(&["simulate", "--delay", "1000", "--out", o]),
        &["cap", "10 s"],
    );
    refused(
        &symdyn(&[
            "simulate",
            "--delay",
            "0.1",
            "--duration",
            "601",
            "--out",
            o,
        ]),
        &["600"],
    );
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        "[[waypoint]]\nt = 0.0\nq = [0, 0, 0, 0, 0, 0]\n[[waypoint]]\nt = 1.0\nq = [0, 0, 0]\n",
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    refused(
        &symdyn(&[
            "simulate",
            "--robot",
            "ur5",
            "--trajectory",
            b,
            "--delay",
            "0.1",
            "--out",
            o,
        ]),
        &["bad.toml", "waypoint 2", "`q`"],
    );
    refused(
        &symdyn(&["simulate", "--robot", "panda", "--delay", "0.1", "--out", o]),
        &["panda", "--trajectory"],
    );
    let entries: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        entries,
        vec![std::ffi::OsString::from("bad.toml")],
        "nothing written"
    );
}

#[test]
fn rerunning_keeps_the_users_files_and_names_them() {
    let d = temp("manifest");
    let out = d.join("prev");
    let o = out.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec![
            "simulate",
            "--delay",
            "0.01",
            "--duration",
            "0.05",
            "--out",
            o,
        ];
        a.extend_from_slice(extra);
        symdyn(&a)
    };
    assert!(run(&[]).status.success());
    let manifest = std::fs::read_to_string(out.join(".symdyn-manifest")).unwrap();
    assert!(manifest.contains("summary.json") && manifest.contains("simulation.csv"));
    assert!(
        run(&[]).status.success(),
        "a rerun replaces symdyn's own output"
    );
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    refused(&run(&[]), &["notes.txt", "not written by symdyn"]);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(out.join("summary.json").is_file());
}

#[cfg(unix)]
#[test]
fn a_signalled_sweep_leaves_no_staging_folder_or_created_parent() {
    for signal in [libc::SIGTERM, libc::SIGINT] {
        let d = temp(&format!("signal{signal}"));
        let out = d.join("x/y/sweep");
        let mut child = Command::new(env!("CARGO_BIN_EXE_symdyn"))
            .args(["sweep", "--quiet", "--out", out.to_str().unwrap()])
            .current_dir(root())
            .spawn()
            .unwrap();
        // Wait until the staging folder exists, then signal.
        let staged = || {
            d.join("x/y")
                .read_dir()
                .map(|mut r| r.next().is_some())
                .unwrap_or(false)
        };
        let t0 = std::time::Instant::now();
        while !staged() && t0.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(staged(), "the sweep never staged its output");
        // SAFETY: sending a signal to our own child process.
        unsafe { libc::kill(child.id() as i32, signal) };
        let status = child.wait().unwrap();
        assert!(!status.success());
        let left: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    }
}

/// `--scheme incremental --incremental-audit` reports what the incremental predictor did in
/// summary.json; on the exact plant its predictions are the full re-simulation's to the plant
/// integrator's rounding (the audit), and so is the closed loop's error.
#[test]
fn the_incremental_predictor_reports_its_audit() {
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "--delay", "0.5", "--duration", "1.5"];
        args.extend_from_slice(extra);
        summary(&symdyn(&args))
    };
    let full = run(&[]);
    let inc = run(&["--scheme", "incremental", "--incremental-audit"]);
    let s = &inc["summary"];
    assert_eq!(s["scheme"], "incremental-mid");
    let stats = &s["incremental"];
    assert_eq!(stats["steps"], 151, "{stats}");
    assert!(stats["max_audited"].as_f64().unwrap() < 1e-9, "{stats}");
    assert!(full["summary"]["incremental"].is_null());
    let (a, b) = (
        full["summary"]["max_err_window"].as_f64().unwrap(),
        s["max_err_window"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
}
