//! The `symdyn` binary end to end: listing, eval against the Pinocchio fixture (generated and
//! `--numeric`), bad states files (exit 2, a message naming the state and field, no panic),
//! `generate` output identical to what build.rs writes, `-o`, and `stats`.

use crate::common::*;
use std::path::PathBuf;

use serde_json::{Value, json};

fn fixture() -> PathBuf {
    root().join("tests/support/fixtures/baxter_left_examples.json")
}

fn rel(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let d = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    d / want.iter().fold(0.0f64, |m, b| m.max(b.abs())).max(1e-3)
}

#[test]
fn robots_lists_baxter() {
    let o = symdyn(&["robots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.starts_with("baxter_left"))
        .unwrap_or_else(|| panic!("no baxter_left in\n{out}"));
    assert!(
        line.contains(" 7 ") && line.contains("generated/robots/baxter_left.toml"),
        "{line}"
    );
    for r in symdyn_generated::ROBOTS {
        assert!(
            out.lines()
                .any(|l| l.split_whitespace().next() == Some(r.name())),
            "{} not listed",
            r.name()
        );
    }
}

fn check_eval(extra: &[&str]) {
    let f = fixture();
    let mut args = vec!["eval", "baxter_left", "--states", f.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = symdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let got: Value = serde_json::from_str(&stdout(&o)).expect("eval prints JSON");
    let want: Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    let (g, w) = (
        got["states"].as_array().unwrap(),
        want["states"].as_array().unwrap(),
    );
    assert_eq!(g.len(), 20);
    for (k, (gs, ws)) in g.iter().zip(w).enumerate() {
        // The state's own fields are passed through untouched.
        assert_eq!(gs["q"], ws["q"]);
        for key in ["M", "C", "G", "Minv", "tau"] {
            let e = rel(&flat(&gs[key]), &flat(&ws[key]));
            assert!(e <= 1e-8, "{extra:?} state {k} {key}: relative error {e:e}");
        }
    }
}

#[test]
fn eval_matches_fixture() {
    check_eval(&[]);
}

#[test]
fn eval_numeric_matches_fixture() {
    check_eval(&["--numeric"]);
}

fn bad_states(tag: &str, doc: Value, needles: &[&str]) {
    let d = temp(tag);
    let f = d.join("states.json");
    std::fs::write(&f, doc.to_string()).unwrap();
    for extra in [&[][..], &["--numeric"][..]] {
        let mut args = vec!["eval", "baxter_left", "--states", f.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = symdyn(&args);
        let err = stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{tag}: exit status, stderr:\n{err}"
        );
        assert!(!err.contains("panicked"), "{tag}: panicked:\n{err}");
        assert!(
            stdout(&o).is_empty(),
            "{tag}: printed results despite the error"
        );
        for n in needles {
            assert!(err.contains(n), "{tag}: stderr lacks `{n}`:\n{err}");
        }
    }
}

fn ok_state() -> Value {
    json!({"q": vec![0.1; 7], "qd": vec![0.2; 7], "qdd": vec![0.3; 7]})
}

#[test]
fn eval_rejects_bad_states() {
    let mut short = ok_state();
    short["qd"] = json!(vec![0.2; 6]);
    bad_states(
        "short",
        json!({"states": [ok_state(), short]}),
        &["states[1].qd", "7", "6"],
    );
    let mut nan = ok_state();
    nan["q"][3] = json!("NaN");
    bad_states(
        "nan-string",
        json!({"states": [ok_state(), ok_state(), nan]}),
        &["states[2].q[3]", "finite"],
    );
    let mut with_null = ok_state();
    with_null["qdd"][0] = Value::Null;
    bad_states(
        "null",
        json!({"states": [with_null]}),
        &["states[0].qdd[0]"],
    );
    let mut missing = ok_state();
    missing.as_object_mut().unwrap().remove("qdd");
    bad_states(
        "missing",
        json!({"states": [ok_state(), missing]}),
        &["states[1]", "qdd"],
    );
    bad_states("no-states", json!({"stats": []}), &["states"]);
    bad_states("not-object", json!({"states": [3]}), &["states[0]"]);
}

#[test]
fn eval_unknown_robot_and_bad_json() {
    let f = fixture();
    let o = symdyn(&["eval", "no_such_robot", "--states", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no_such_robot") && !stderr(&o).contains("panicked"),
        "{}",
        stderr(&o)
    );
    let d = temp("badjson");
    let bad = d.join("s.json");
    std::fs::write(&bad, "{\"states\": [").unwrap();
    let o = symdyn(&["eval", "baxter_left", "--states", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("JSON") && !stderr(&o).contains("panicked"),
        "{}",
        stderr(&o)
    );
    let o = symdyn(&[
        "eval",
        "baxter_left",
        "--states",
        "/nonexistent/states.json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/nonexistent/states.json"),
        "{}",
        stderr(&o)
    );
}

fn expected_generate() -> String {
    let opts = symdyn_codegen::emit::EmitOptions {
        runtime: "::symdyn_runtime".into(),
        source: "robots/baxter_left.toml".into(),
        ..Default::default()
    };
    symdyn_codegen::generate_file(&root().join("generated/robots/baxter_left.toml"), &opts)
        .unwrap()
        .code
}

#[test]
fn generate_prints_what_build_rs_writes() {
    let o = symdyn(&["generate", "generated/robots/baxter_left.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = expected_generate();
    let got = stdout(&o);
    assert!(
        got == want || got == format!("{want}\n"),
        "symdyn generate output differs from generate_file (runtime ::symdyn_runtime, as build.rs)"
    );
    let d = temp("gen");
    let out = d.join("baxter.rs");
    let o = symdyn(&[
        "generate",
        "generated/robots/baxter_left.toml",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        want,
        "-o writes the same code"
    );
}

#[test]
fn generate_bad_file_exits_2() {
    let d = temp("genbad");
    let f = d.join("bad.toml");
    let text = std::fs::read_to_string(root().join("generated/robots/baxter_left.toml"))
        .unwrap()
        .replacen("mass = 5.70044", "mass = -5.7", 1);
    std::fs::write(&f, text).unwrap();
    let out = d.join("out.rs");
    let o = symdyn(&["generate", f.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("bad.toml")
            && err.contains("mass")
            && err.contains("left_s0")
            && !err.contains("panicked"),
        "{err}"
    );
    assert!(!out.exists(), "-o written despite the error");
}

#[test]
fn stats_prints_op_counts() {
    let o = symdyn(&["stats", "baxter_left"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("dof          7"), "{out}");
    let model =
        symdyn_model::load_robot_file(&root().join("generated/robots/baxter_left.toml")).unwrap();
    let g = symdyn_codegen::generate(&model, &Default::default()).unwrap();
    for f in [
        "mass_matrix",
        "coriolis_matrix",
        "gravity",
        "mass_matrix_inverse",
        "bias",
        "forward_dynamics",
        "dynamics",
    ] {
        let line = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(f))
            .unwrap_or_else(|| panic!("no {f} row:\n{out}"));
        let ops = g.stats.ops(f).unwrap();
        let cols: Vec<usize> = line
            .split_whitespace()
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(
            cols,
            vec![ops.mul, ops.add, ops.div, ops.neg, ops.trig, ops.total()],
            "{line}"
        );
        assert!(ops.total() > 0);
    }
    let o = symdyn(&["stats", "no_such_robot"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Controller commands: bad delays, gains and robots exit with status 2, say what is wrong, do
/// not panic and leave nothing in `--out`.
#[test]
fn control_commands_reject_bad_input_and_write_nothing() {
    let dir = temp("control-bad");
    let out = dir.join("run");
    let out_s = out.to_str().unwrap();
    let cases: [(&[&str], &str); 9] = [
        (
            &["simulate", "--delay", "0.015", "--out", out_s],
            "multiple",
        ),
        (&["simulate", "--delay", "-0.5", "--out", out_s], "delay"),
        (&["simulate", "--delay", "NaN", "--out", out_s], "delay"),
        (
            &[
                "simulate", "--delay", "1.0", "--alpha", "-3", "--out", out_s,
            ],
            "alpha",
        ),
        (
            &["reproduce", "--out", out_s, "--robot", "nosuch"],
            "unknown robot",
        ),
        (&["sweep", "--out", out_s, "--robot", "ur5"], "6 joints"),
        (
            &["sweep", "--out", out_s, "--margin-delay-step", "0"],
            "delay step",
        ),
        (
            &["sweep", "--out", out_s, "--margin-delay-step", "NaN"],
            "delay step",
        ),
        (
            &["sweep", "--out", out_s, "--margin-delay-step", "2"],
            "delay step",
        ),
    ];
    for (args, needle) in cases {
        let o = symdyn(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.to_lowercase().contains(needle),
            "{args:?}: `{needle}` not in {err}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// `simulate` runs the predictor at D = 1 s and reports a converged, stable run.
#[test]
fn simulate_with_the_predictor_converges() {
    let o = symdyn(&["simulate", "--delay", "1.0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let start = text.find('{').expect("JSON summary");
    let v: Value = serde_json::from_str(&text[start..]).expect("summary parses");
    let s = if v.get("summary").is_some() {
        &v["summary"]
    } else {
        &v
    };
    assert_eq!(s["predictor"], json!(true));
    assert_eq!(s["unstable"], json!(false));
    assert!(s["max_err_window"].as_f64().unwrap() < 1e-2, "{s}");
    assert_eq!(
        s["window"],
        json!([5.0, 6.0]),
        "default window: the last second"
    );
}
