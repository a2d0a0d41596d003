//! `symdyn eval`'s kinematics and derivative fields on its three paths (compiled-in code, the
//! interpreted expansion of a robot file that is not compiled in, `--numeric`), and `--only`.

use crate::common::*;

use serde_json::Value;

const DERIVED: [&str; 7] = [
    "T_tip",
    "J_tip",
    "dtau_dq",
    "dtau_dqd",
    "dqdd_dq",
    "dqdd_dqd",
    "dqdd_dtau",
];

fn eval(robot: &str, extra: &[&str]) -> Vec<Value> {
    let f = root().join("tests/support/fixtures/baxter_left_examples.json");
    let mut args = vec!["eval", robot, "--states", f.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = symdyn(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON");
    v["states"].as_array().unwrap().clone()
}

fn close(what: &str, a: &Value, b: &Value, tol: f64) {
    let (a, b) = (flat(a), flat(b));
    assert_eq!(a.len(), b.len(), "{what}: shapes");
    let size = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        err <= tol * size,
        "{what}: error {err:e} > {tol:e} · {size}"
    );
}

#[test]
fn three_paths_agree_on_kinematics_and_derivatives() {
    let only = format!("--only={}", DERIVED.join(","));
    let compiled = eval("baxter_left", &[&only]);
    let numeric = eval("baxter_left", &[&only, "--numeric"]);
    // A copy of the robot file elsewhere is not compiled in: interpreted.
    let dir = symdyn_test_support::Scratch::new("derived");
    let copy = dir.join("baxter_left.toml");
    std::fs::copy(root().join("generated/robots/baxter_left.toml"), &copy).unwrap();
    let interpreted = eval(copy.to_str().unwrap(), &[&only]);
    assert_eq!(compiled.len(), 20);
    for (k, ((c, n), i)) in compiled.iter().zip(&numeric).zip(&interpreted).enumerate() {
        for f in DERIVED {
            close(&format!("state {k} {f} interpreted"), &i[f], &c[f], 1e-12);
            let tol = if f.starts_with('d') { 1e-6 } else { 1e-12 };
            close(&format!("state {k} {f} numeric"), &n[f], &c[f], tol);
        }
        assert_eq!(c["J_tip"].as_array().unwrap().len(), 6);
        assert_eq!(c["T_tip"].as_array().unwrap().len(), 4);
    }
}

#[test]
fn only_limits_fields_and_rejects_unknown_ones() {
    // A states file with only q, q̇, q̈ (the fixture's states carry M, C, … of their own).
    let dir = symdyn_test_support::Scratch::new("only");
    let states = dir.join("states.json");
    let q = "[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]";
    let doc = format!(r#"{{"states": [{{"q": {q}, "qd": {q}, "qdd": {q}}}]}}"#);
    std::fs::write(&states, doc).unwrap();
    let o = symdyn(&[
        "eval",
        "baxter_left",
        "--states",
        states.to_str().unwrap(),
        "--only",
        "tau,T_tip",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let s = v["states"].as_array().unwrap();
    let keys: Vec<&str> = s[0]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    for k in ["tau", "T_tip"] {
        assert!(keys.contains(&k), "{keys:?}");
    }
    for k in ["M", "C", "J_tip", "dtau_dq"] {
        assert!(!keys.contains(&k), "{keys:?}");
    }
    let o = symdyn(&[
        "eval",
        "baxter_left",
        "--states",
        states.to_str().unwrap(),
        "--only",
        "M,Jtip",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("`Jtip`") && err.contains("J_tip") && err.contains("dqdd_dtau"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

/// `Y·pi` and `Yb·pib` against the state's `tau` less the armature's share, compiled in and
/// interpreted (a renamed copy, which no compiled robot matches); `--numeric` has no regressor.
#[test]
fn regressor_fields_reproduce_tau() {
    let text =
        std::fs::read_to_string(root().join("generated/robots/baxter_left_armature.toml")).unwrap();
    let armature: Vec<f64> = text
        .lines()
        .filter_map(|l| l.split_once("{ armature = "))
        .map(|(_, v)| v.trim_end_matches('}').trim().parse().unwrap())
        .collect();
    assert_eq!(armature.len(), 7, "armature of every joint");
    let dir = symdyn_test_support::Scratch::new("regressor");
    let copy = dir.join("renamed.toml");
    std::fs::copy(
        root().join("generated/robots/baxter_left.urdf"),
        dir.join("baxter_left.urdf"),
    )
    .unwrap();
    std::fs::write(
        &copy,
        text.replace("name = \"baxter_left_armature\"", "name = \"renamed\""),
    )
    .unwrap();
    let only = "--only=tau,Y,pi,Yb,pib";
    let mut pib_of = Vec::new();
    for robot in ["baxter_left_armature", copy.to_str().unwrap()] {
        let states = eval(robot, &[only]);
        for (k, s) in states.iter().enumerate() {
            let y = s["Y"].as_array().unwrap();
            let yb = s["Yb"].as_array().unwrap();
            let (pi, pib) = (flat(&s["pi"]), flat(&s["pib"]));
            assert_eq!((y.len(), pi.len()), (7, 70));
            let qdd = flat(&s["qdd"]);
            let want: Vec<f64> = flat(&s["tau"])
                .iter()
                .zip(armature.iter().zip(&qdd))
                .map(|(t, (a, a_qdd))| t - a * a_qdd)
                .collect();
            let times = |rows: &[Value], p: &[f64]| -> Vec<f64> {
                rows.iter()
                    .map(|r| flat(r).iter().zip(p).map(|(a, b)| a * b).sum())
                    .collect()
            };
            let want = Value::from(want);
            close(
                &format!("{robot} state {k}: Y·pi"),
                &times(y, &pi).into(),
                &want,
                1e-12,
            );
            close(
                &format!("{robot} state {k}: Yb·pib"),
                &times(yb, &pib).into(),
                &want,
                1e-12,
            );
            pib_of.push(pib);
        }
    }
    assert_eq!(pib_of[0].len(), 43);
    // The numeric reference has no regressor: without `--only` it leaves Y out, but asked for
    // by name it is an error, not a silent omission.
    let f = root().join("tests/support/fixtures/baxter_left_examples.json");
    let states = f.to_str().unwrap();
    let numeric = symdyn(&["eval", "baxter_left", "--states", states, "--numeric"]);
    assert!(numeric.status.success(), "{}", stderr(&numeric));
    let v: Value = serde_json::from_slice(&numeric.stdout).unwrap();
    assert!(v["states"][0].get("Y").is_none() && v["states"][0].get("tau").is_some());
    let named = symdyn(&["eval", "baxter_left", "--states", states, only, "--numeric"]);
    refused(&named, &["--only Y", "numeric reference"]);
}
