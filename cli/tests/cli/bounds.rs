//! Bounded cost and no wrong number (issue #21, items 11–18): endless or huge inputs are
//! refused at once, pipes are read once, far-future waypoints and sub-millisecond segments are
//! checked exactly, stable runs under a long delay are not "unstable", singular plants are
//! refused, overflowing noise and data are errors naming file, sample and column, identified
//! friction reaches the robot file, and fields a backend cannot give are errors.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::*;
use serde_json::Value;

const BAXTER_Q0: &str = "[0.55, 0.10, -0.20, 1.30, 0.15, 1.05, -0.30]";

fn task(dir: &Path, name: &str, t1: &str, q1: &str) -> PathBuf {
    let p = dir.join(name);
    let text =
        format!("[[waypoint]]\nt = 0.0\nq = {BAXTER_Q0}\n[[waypoint]]\nt = {t1}\nq = {q1}\n");
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `symdyn args…` with `input` on its standard input (a pipe).
fn piped(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

#[test]
fn a_waypoint_far_in_the_future_costs_nothing_extra() {
    let d = temp("far");
    for t1 in ["1e6", "1e20"] {
        let q1 = "[0.40, -0.45, -0.10, 1.60, 0.40, 0.90, -0.10]";
        let f = task(&d, &format!("far{t1}.toml"), t1, q1);
        let start = Instant::now();
        let o = symdyn(&[
            "simulate",
            "--delay",
            "0.1",
            "--duration",
            "0.2",
            "--trajectory",
            f.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "{t1}: {:?}",
            start.elapsed()
        );
    }
}

#[test]
fn a_jump_in_a_tenth_of_a_millisecond_is_refused() {
    let d = temp("jump");
    let q1 = "[1.15, 0.10, -0.20, 1.30, 0.15, 1.05, -0.30]";
    let f = task(&d, "jump.toml", "1e-4", q1);
    let o = symdyn(&[
        "simulate",
        "--delay",
        "0.1",
        "--trajectory",
        f.to_str().unwrap(),
    ]);
    refused(&o, &["jump.toml", "velocity limits of joint 1"]);
}

#[test]
fn endless_inputs_are_refused_at_once() {
    let d = temp("zero");
    let out = d.join("x.json");
    let start = Instant::now();
    let o = symdyn(&["simulate", "--delay", "0.1", "--trajectory", "/dev/zero"]);
    refused(&o, &["/dev/zero", "larger than the limit of 4194304 bytes"]);
    let good = d.join("good.csv");
    std::fs::write(&good, "q1\n").unwrap();
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        "/dev/zero",
        "--validate",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["/dev/zero", "a line longer than the limit"]);
    let o = symdyn(&[
        "measure",
        "ur5",
        "--trajectory",
        "/dev/zero",
        "--noise",
        "0",
        "--out",
        d.join("m.csv").to_str().unwrap(),
    ]);
    refused(&o, &["/dev/zero", "a line longer than the limit"]);
    assert!(!out.exists() && !d.join("m.csv").exists());
    assert!(
        start.elapsed() < Duration::from_secs(60),
        "{:?}",
        start.elapsed()
    );
}

/// A trajectory and its noise-free measurements on `robot`; returns the data CSV.
fn measured(d: &Path, robot: &str) -> PathBuf {
    let traj = d.join("traj.csv");
    let o = symdyn(&[
        "excite",
        "ur5",
        "--duration",
        "2",
        "--rate",
        "100",
        "--evaluations",
        "20",
        "--out",
        traj.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let data = d.join(format!(
        "{}.csv",
        Path::new(robot).file_stem().unwrap().display()
    ));
    let o = symdyn(&[
        "measure",
        robot,
        "--trajectory",
        traj.to_str().unwrap(),
        "--noise",
        "0",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    data
}

#[test]
fn pipes_are_read_once() {
    let d = temp("pipe");
    let data = measured(&d, "ur5");
    let bytes = std::fs::read(&data).unwrap();
    let out = d.join("id.json");
    let o = piped(
        &[
            "identify",
            "ur5",
            "--data",
            "/dev/stdin",
            "--validate",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &bytes,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let states =
        br#"{"states": [{"q": [0,0,0,0,0,0], "qd": [0,0,0,0,0,0], "qdd": [0,0,0,0,0,0]}]}"#;
    let o = piped(
        &["eval", "ur5", "--states", "/dev/stdin", "--only", "G"],
        states,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["states"][0]["G"].as_array().unwrap().len(), 6);
}

#[test]
fn the_same_file_for_data_and_validation_is_read_once_with_a_warning() {
    let d = temp("same");
    let data = measured(&d, "ur5");
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        data.to_str().unwrap(),
        "--validate",
        data.to_str().unwrap(),
        "--out",
        d.join("id.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("is the --data file"), "{}", stderr(&o));
}

#[test]
fn identified_friction_reaches_the_robot_file() {
    let d = temp("friction");
    let src = std::fs::read_to_string(root().join("generated/robots/ur5.toml")).unwrap();
    // The "true" arm: the UR5 with 5.8 N·m·s/rad of viscous friction at every joint.
    let mut truth = String::new();
    for line in src.lines() {
        truth += &line.replace("name = \"ur5\"", "name = \"ur5_viscous\"");
        truth.push('\n');
        if line.starts_with("[[link]]") {
            truth += "viscous = 5.8\n";
        }
    }
    let truth_file = d.join("ur5_viscous.toml");
    std::fs::write(&truth_file, truth).unwrap();
    let nominal = d.join("ur5_nominal.toml");
    std::fs::write(
        &nominal,
        src.replace("name = \"ur5\"", "name = \"ur5_nominal\""),
    )
    .unwrap();
    let data = measured(&d, truth_file.to_str().unwrap());
    let rf = d.join("identified.toml");
    let o = symdyn(&[
        "identify",
        nominal.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--validate",
        data.to_str().unwrap(),
        "--friction",
        "viscous",
        "--out",
        d.join("id.json").to_str().unwrap(),
        "--robot-file",
        rf.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let written = std::fs::read_to_string(&rf).unwrap();
    let viscous: Vec<f64> = written
        .lines()
        .filter_map(|l| l.trim().strip_prefix("viscous = "))
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(viscous.len(), 6, "{written}");
    for v in viscous {
        assert!((v - 5.8).abs() < 1e-6, "{v}");
    }
    // The written file reproduces the measurements without identifying friction again.
    let o = symdyn(&[
        "identify",
        rf.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--validate",
        data.to_str().unwrap(),
        "--out",
        d.join("id2.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("id2.json")).unwrap()).unwrap();
    assert!(
        r["rms_train"].as_f64().unwrap() < 1e-8,
        "{}",
        r["rms_train"]
    );
}

#[test]
fn overflowing_noise_and_data_are_errors_naming_the_element() {
    let d = temp("overflow");
    let data = measured(&d, "ur5");
    let traj = d.join("traj.csv");
    let out = d.join("noisy.csv");
    let o = symdyn(&[
        "measure",
        "ur5",
        "--trajectory",
        traj.to_str().unwrap(),
        "--noise",
        "1e308",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["traj.csv", "plus noise", "not finite"]);
    assert!(!out.exists());
    // τ = 1e200 in the fifth data row overflows the least squares.
    let text = std::fs::read_to_string(&data).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let col = lines[0].split(',').position(|c| c == "tau3").unwrap();
    let mut row: Vec<String> = lines[5].split(',').map(String::from).collect();
    row[col] = "1e200".into();
    lines[5] = row.join(",");
    let big = d.join("big.csv");
    std::fs::write(&big, lines.join("\n") + "\n").unwrap();
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        big.to_str().unwrap(),
        "--validate",
        data.to_str().unwrap(),
        "--out",
        d.join("id.json").to_str().unwrap(),
    ]);
    refused(&o, &["big.csv", "1e200", "sample 5", "tau3"]);
    // A time that is not a number is refused too, though identification does not use it.
    let mut row: Vec<String> = lines[6].split(',').map(String::from).collect();
    row[0] = "abc".into();
    lines[6] = row.join(",");
    let bad_t = d.join("bad_t.csv");
    std::fs::write(&bad_t, lines.join("\n") + "\n").unwrap();
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        bad_t.to_str().unwrap(),
        "--validate",
        data.to_str().unwrap(),
        "--out",
        d.join("id.json").to_str().unwrap(),
    ]);
    refused(&o, &["bad_t.csv", "row 6", "column `t`", "abc"]);
}

#[test]
fn a_stable_run_under_a_five_second_delay_is_not_unstable() {
    let o = symdyn(&["simulate", "--delay", "5", "--duration", "13"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["summary"];
    assert!(s["final_err"].as_f64().unwrap() < 1e-6, "{s}");
    assert_eq!(s["diverged"], false, "{s}");
    assert_eq!(s["unstable"], false, "{s}");
}

#[test]
fn a_singular_plant_is_refused() {
    let plant = "tests/robots/ur5_point_mass.toml";
    let o = symdyn(&[
        "simulate",
        "--robot",
        "ur5",
        "--trajectory",
        "examples/tasks/ur5_task.toml",
        "--delay",
        "0.1",
        "--duration",
        "0.5",
        "--plant-model",
        plant,
    ]);
    refused(&o, &["--plant-model", "singular"]);
    let o = symdyn(&[
        "robustness",
        "--robot",
        "ur5",
        "--trajectory",
        "examples/tasks/ur5_task.toml",
        "--other-plant",
        plant,
    ]);
    refused(&o, &["--other-plant", "singular"]);
}

#[test]
fn fields_a_backend_cannot_give_are_errors() {
    let d = temp("only");
    let states = d.join("s.json");
    std::fs::write(
        &states,
        r#"{"states": [{"q": [0,0,0,0,0,0], "qd": [0,0,0,0,0,0], "qdd": [0,0,0,0,0,0]}]}"#,
    )
    .unwrap();
    let s = states.to_str().unwrap();
    let o = symdyn(&["eval", "ur5", "--states", s, "--numeric", "--only", "Y"]);
    refused(&o, &["--only Y", "numeric reference"]);
    assert!(o.stdout.is_empty());
    let o = symdyn(&[
        "eval",
        "tests/robots/ur5_point_mass.toml",
        "--states",
        s,
        "--only",
        "dqdd_dq",
    ]);
    refused(&o, &["--only dqdd_dq", "singular"]);
}

#[test]
fn malformed_settings_and_states_are_refused() {
    let d = temp("malformed");
    let states = d.join("dup.json");
    std::fs::write(
        &states,
        r#"{"states": [{"q": [0,0,0,0,0,0], "qd": [0,0,0,0,0,0], "qdd": [0,0,0,0,0,0], "q": [1,1,1,1,1,1]}]}"#,
    )
    .unwrap();
    let o = symdyn(&["eval", "ur5", "--states", states.to_str().unwrap()]);
    refused(&o, &["dup.json", "states[0]", "`q` appears twice"]);
    // A run shorter than one sample has nothing to summarize.
    let o = symdyn(&["simulate", "--delay", "0", "--duration", "0.005"]);
    refused(&o, &["--duration", "one sampling period"]);
    // A delay below one sample is not on the delay grid.
    let o = symdyn(&["simulate", "--delay", "0.004", "--duration", "1"]);
    refused(&o, &["delay 0.004", "whole number of samples"]);
}
