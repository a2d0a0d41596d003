//! The command line on textbook arms: warnings from `stats` and `generate`, `strict = true`,
//! singular robots in `stats` and `eval` (`"Minv": null`), friction in `eval`, huge figures.

use crate::common::*;
use std::path::{Path, PathBuf};

use serde_json::Value;

fn states(dir: &Path, n: usize) -> PathBuf {
    let p = dir.join("states.json");
    let q: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 + 1.0)).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
    let doc = serde_json::json!({"states": [{"q": q, "qd": qd, "qdd": vec![0.5; n]}]});
    std::fs::write(&p, doc.to_string()).unwrap();
    p
}

/// The Puma 560's robot file without its `acknowledge_warnings` key, as a user would write it,
/// in a fresh folder: its documented figures are warnings again.
fn unacknowledged_puma(tag: &str) -> (Scratch, PathBuf) {
    let src = std::fs::read_to_string(root().join("generated/robots/puma560.toml")).unwrap();
    let line = src
        .lines()
        .find(|l| l.starts_with("acknowledge_warnings"))
        .expect("puma560.toml acknowledges its warnings");
    let dir = temp(tag);
    let file = dir.join("puma_user.toml");
    std::fs::write(&file, src.replacen(line, "", 1)).unwrap();
    (dir, file)
}

#[test]
fn stats_and_generate_print_the_warnings() {
    let (_dir, file) = unacknowledged_puma("warnings");
    let file = file.to_str().unwrap();
    let o = symdyn(&["stats", file]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        out.contains("warnings:") && out.contains("zero mass"),
        "{out}"
    );
    assert!(
        out.contains("triangle inequality") && out.contains("j1"),
        "{out}"
    );
    assert!(out.contains("forward dyn  yes"), "{out}");
    assert!(out.contains("friction"), "{out}");
    let o = symdyn(&["generate", file]);
    assert!(o.status.success());
    let err = text(&o.stderr);
    assert!(
        err.contains("warning") && err.contains("zero mass"),
        "{err}"
    );
    assert!(
        !text(&o.stdout).contains("warning:"),
        "warnings stay off the code"
    );
}

#[test]
fn strict_refuses_what_would_be_a_warning() {
    let (_dir, puma) = unacknowledged_puma("strict");
    let src = std::fs::read_to_string(puma).unwrap();
    let d = temp("strict-copy");
    let file = d.join("puma_strict.toml");
    std::fs::write(
        &file,
        src.replacen("\n[[link]]", "\nstrict = true\n[[link]]", 1),
    )
    .unwrap();
    let o = symdyn(&["stats", file.to_str().unwrap()]);
    let err = text(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("puma_strict.toml") && err.contains("j1"),
        "{err}"
    );
    assert!(err.contains("strict = true"), "{err}");
}

#[test]
fn a_singular_robot_has_no_minv_in_stats_and_eval() {
    let robot = "tests/robots/ur5_point_mass.toml";
    let o = symdyn(&["stats", robot]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        out.contains("forward dyn  no") && out.contains("wrist_3"),
        "{out}"
    );
    assert!(out.contains("armature"), "{out}");
    assert!(!out.contains("mass_matrix_inverse"), "{out}");
    let dir = temp("singular");
    let st = states(&dir, 6);
    for extra in [&[][..], &["--numeric"][..]] {
        let mut args = vec!["eval", robot, "--states", st.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = symdyn(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        let s = &doc["states"][0];
        assert!(s["Minv"].is_null(), "{s}");
        assert_eq!(s["F"].as_array().unwrap().len(), 6);
        assert_eq!(s["M"].as_array().unwrap().len(), 6);
    }
}

#[test]
fn eval_prints_friction_and_agrees_with_the_numeric_reference() {
    let dir = temp("friction");
    let st = states(&dir, 6);
    let get = |extra: &[&str]| {
        let mut args = vec!["eval", "puma560", "--states", st.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = symdyn(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        doc["states"][0].clone()
    };
    let (g, n) = (get(&[]), get(&["--numeric"]));
    let f = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (fg, fn_) = (f(&g["F"]), f(&n["F"]));
    // Joint 1 of the Puma: viscous B G² = 5.8018 N m s/rad, Coulomb 25.98 N m, at q̇ = 0.3.
    assert!(
        (fg[0] - (5.801821767950799 * 0.3 + 25.983606500000004)).abs() < 1e-9,
        "{fg:?}"
    );
    for (a, b) in fg.iter().zip(&fn_) {
        assert!((a - b).abs() < 1e-9, "{fg:?} vs {fn_:?}");
    }
    assert!(!g["Minv"].is_null());
}

#[test]
fn huge_figures_are_errors_not_panics() {
    let dir = temp("huge");
    let src = std::fs::read_to_string(root().join("tests/robots/planar_two_link.toml")).unwrap();
    for (tag, from, to) in [
        ("mass", "mass = 2.5", "mass = 1e300"),
        ("a", "a = 0.8", "a = 1e200"),
        ("com", "com = [-0.45, 0.0, 0.0]", "com = [1e300, 0.0, 0.0]"),
    ] {
        let file = dir.join(format!("huge_{tag}.toml"));
        assert!(src.contains(from));
        std::fs::write(&file, src.replacen(from, to, 1)).unwrap();
        for cmd in ["stats", "generate"] {
            let o = symdyn(&[cmd, file.to_str().unwrap()]);
            let err = text(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{cmd} {tag}: {err}");
            assert!(!err.contains("panicked"), "{err}");
            assert!(
                err.contains("bound") && err.contains("shoulder"),
                "{cmd} {tag}: {err}"
            );
        }
    }
}
