//! Hostile input to the `symdyn` binary: a full or closed standard output, devices and
//! endless inputs, output paths that would destroy something, and states whose results
//! overflow. Every case is a clear error with exit status 2 and no panic, and nothing of the
//! user's is replaced.

use crate::common::*;
use std::process::{Command, Stdio};

use serde_json::json;

#[cfg(unix)]
#[test]
fn a_full_standard_output_is_an_error_not_a_panic() {
    let states = root().join("tests/support/fixtures/baxter_left_examples.json");
    for args in [
        vec!["robots"],
        vec!["stats", "ur5"],
        vec!["eval", "baxter_left", "--states", states.to_str().unwrap()],
        vec!["generate", "generated/robots/ur5.toml"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let o = Command::new(env!("CARGO_BIN_EXE_symdyn"))
            .args(&args)
            .current_dir(root())
            .stdout(Stdio::from(full))
            .output()
            .unwrap();
        refused(&o, &["<stdout>"]);
    }
}

#[cfg(unix)]
#[test]
fn endless_and_binary_inputs_fail_at_once() {
    let o = symdyn(&["eval", "ur5", "--states", "/dev/zero"]);
    refused(&o, &["/dev/zero", "JSON"]);
    // A robot file or URDF that never ends is cut at the documented size limit.
    refused(
        &symdyn(&["generate", "/dev/zero"]),
        &["/dev/zero", "larger than the limit"],
    );
    let d = temp("zero");
    let f = d.join("z.toml");
    std::fs::write(
        &f,
        "name = \"z\"\nurdf = \"/dev/zero\"\nbase_link = \"a\"\ntip_link = \"b\"\n",
    )
    .unwrap();
    refused(
        &symdyn(&["stats", f.to_str().unwrap()]),
        &["/dev/zero", "larger than the limit"],
    );
}

#[test]
fn generate_never_overwrites_its_input_or_replaces_a_node() {
    let d = temp("gen");
    let robot = d.join("arm.toml");
    let text = std::fs::read_to_string(root().join("generated/robots/ur5.toml")).unwrap();
    std::fs::write(&robot, &text).unwrap();
    let r = robot.to_str().unwrap();

    refused(&symdyn(&["generate", r, "-o", r]), &["arm.toml", "input"]);
    assert_eq!(std::fs::read_to_string(&robot).unwrap(), text);

    refused(
        &symdyn(&["generate", r, "-o", d.to_str().unwrap()]),
        &["directory"],
    );

    #[cfg(unix)]
    {
        let target = d.join("precious.txt");
        std::fs::write(&target, "mine").unwrap();
        let link = d.join("link.rs");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        refused(
            &symdyn(&["generate", r, "-o", link.to_str().unwrap()]),
            &["symbolic link"],
        );
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
        refused(
            &symdyn(&["generate", r, "-o", "/dev/null"]),
            &["not a regular file"],
        );
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    }

    // A new path and an existing regular file are written.
    let out = d.join("arm.rs");
    assert!(
        symdyn(&["generate", r, "-o", out.to_str().unwrap()])
            .status
            .success()
    );
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .starts_with("// @generated")
    );
    assert!(
        symdyn(&["generate", r, "-o", out.to_str().unwrap()])
            .status
            .success()
    );
}

#[test]
fn results_that_overflow_are_errors_naming_state_and_quantity_on_both_paths() {
    let d = temp("overflow");
    let ok = json!({"q": vec![0.1; 6], "qd": vec![0.2; 6], "qdd": vec![0.3; 6]});
    for (field, value) in [("qd", 1e200), ("qdd", 1e308)] {
        let mut bad = ok.clone();
        bad[field] = json!(vec![value; 6]);
        let f = d.join(format!("{field}.json"));
        std::fs::write(&f, json!({"states": [ok, bad]}).to_string()).unwrap();
        for extra in [&[][..], &["--numeric"][..]] {
            let mut args = vec!["eval", "ur5", "--states", f.to_str().unwrap()];
            args.extend_from_slice(extra);
            let o = symdyn(&args);
            // The quantity named is the first that overflows on that path (C or τ).
            refused(&o, &["states[1]", "is not finite", "overflows"]);
            assert!(
                o.stdout.is_empty(),
                "{extra:?}: output written before the error"
            );
        }
    }
}

#[test]
fn eval_streams_many_states() {
    // 5 000 states: the output has one line per state, in order.
    let d = temp("many");
    let f = d.join("many.json");
    let mut text = String::from("{\"note\": \"kept\", \"states\": [");
    for k in 0..5_000 {
        if k > 0 {
            text.push(',');
        }
        let x = (k as f64) * 1e-4;
        text.push_str(&format!(
            "{{\"q\":[{x},0,0,0,0,0],\"qd\":[0,{x},0,0,0,0],\"qdd\":[0,0,{x},0,0,0]}}"
        ));
    }
    text.push_str("]}");
    std::fs::write(&f, text).unwrap();
    let o = symdyn(&["eval", "ur5", "--states", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("valid JSON");
    assert_eq!(doc["note"], "kept");
    let states = doc["states"].as_array().unwrap();
    assert_eq!(states.len(), 5_000);
    let last = &states[4_999];
    assert_eq!(last["q"][0].as_f64().unwrap(), 4_999.0 * 1e-4);
    assert_eq!(last["tau"].as_array().unwrap().len(), 6);
}

/// The compiled-in robots do not depend on the source tree at run time: a copy of the binary
/// in another folder, run from there, still knows every robot's model (URDF included), and
/// the generated and numeric paths agree because both use the model embedded at build time.
#[test]
fn an_installed_binary_works_away_from_the_source_tree() {
    let d = temp("installed");
    let bin = d.join("symdyn");
    std::fs::copy(env!("CARGO_BIN_EXE_symdyn"), &bin).unwrap();
    let states = d.join("s.json");
    std::fs::copy(
        root().join("tests/support/fixtures/baxter_left_examples.json"),
        &states,
    )
    .unwrap();
    let run = |args: &[&str]| {
        Command::new(&bin)
            .args(args)
            .current_dir(&d)
            .env_remove("CARGO_MANIFEST_DIR")
            .output()
            .unwrap()
    };
    let o = run(&["stats", "baxter_left_urdf"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("lumps links: left_wrist"), "{text}");
    let mut tau = Vec::new();
    for extra in [&[][..], &["--numeric"][..]] {
        let mut args = vec!["eval", "baxter_left_urdf", "--states", "s.json"];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        tau.push(doc["states"][3]["tau"].clone());
    }
    let (a, b) = (tau[0].as_array().unwrap(), tau[1].as_array().unwrap());
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{x} vs {y}");
    }
}

/// A robot file edited after the build is not mistaken for the compiled-in robot of the same
/// name: it is interpreted, and agrees with the numeric reference on the edited figures.
#[test]
fn an_edited_copy_of_a_compiled_robot_file_is_not_the_compiled_robot() {
    let d = temp("edited");
    let text = std::fs::read_to_string(root().join("generated/robots/ur5.toml")).unwrap();
    // The upper arm's mass (the second link's): it loads the shoulder under gravity.
    let first = text.find("mass = ").unwrap();
    let second = first + 1 + text[first + 1..].find("mass = ").unwrap();
    let end = second + text[second..].find('\n').unwrap();
    let edited = format!("{}mass = 15.0{}", &text[..second], &text[end..]);
    let f = d.join("ur5.toml");
    std::fs::write(&f, edited).unwrap();
    let states = d.join("s.json");
    std::fs::write(
        &states,
        json!({"states": [{"q": vec![0.3; 6], "qd": vec![0.2; 6], "qdd": vec![0.1; 6]}]})
            .to_string(),
    )
    .unwrap();
    let s = states.to_str().unwrap();
    let tau = |robot: &str, extra: &[&str]| -> Vec<f64> {
        let mut args = vec!["eval", robot, "--states", s];
        args.extend_from_slice(extra);
        let o = symdyn(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        doc["states"][0]["tau"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let compiled = tau("ur5", &[]);
    let interpreted = tau(f.to_str().unwrap(), &[]);
    let numeric = tau(f.to_str().unwrap(), &["--numeric"]);
    for (i, n) in interpreted.iter().zip(&numeric) {
        assert!((i - n).abs() <= 1e-9 * (1.0 + n.abs()), "{i} vs {n}");
    }
    assert!(
        compiled
            .iter()
            .zip(&interpreted)
            .any(|(c, i)| (c - i).abs() > 1e-3),
        "the edited file gave the compiled robot's torques"
    );
}
