//! `symdyn identify`: bad sample files are errors naming the file, the state or row and the
//! field, with exit status 2 and nothing written to `--out`.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;
use serde_json::{Value, json};

/// ur5 has 6 joints.
const N: usize = 6;

fn state(k: usize) -> Value {
    let v = |s: f64| {
        (0..N)
            .map(|j| s * (j + k) as f64 * 0.1)
            .collect::<Vec<f64>>()
    };
    json!({"q": v(1.0), "qd": v(0.5), "qdd": v(-0.2), "tau": v(3.0), "t": k as f64 * 0.01})
}

fn json_file(dir: &Path, name: &str, states: Vec<Value>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(
        &p,
        serde_json::to_string(&json!({"states": states})).unwrap(),
    )
    .unwrap();
    p
}

fn csv_header() -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for f in ["q", "qd", "qdd", "tau"] {
        h.extend((1..=N).map(|j| format!("{f}{j}")));
    }
    h
}

fn csv_file(
    dir: &Path,
    name: &str,
    header: &[String],
    rows: usize,
    edit: &dyn Fn(usize, usize) -> Option<String>,
) -> PathBuf {
    let mut s = header.join(",") + "\n";
    for r in 0..rows {
        let cells: Vec<String> = (0..header.len())
            .map(|c| edit(r, c).unwrap_or_else(|| format!("{}", 0.01 * (r + c) as f64)))
            .collect();
        s += &(cells.join(",") + "\n");
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

/// Runs identify on ur5 with these files; `--out` holds "keep" before and must still after.
fn run_bad(dir: &Path, data: &Path, validate: &Path) -> Output {
    let out = dir.join("result.json");
    std::fs::write(&out, "keep").unwrap();
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        data.to_str().unwrap(),
        "--validate",
        validate.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    o
}

fn good(dir: &Path) -> PathBuf {
    json_file(dir, "good.json", (0..5).map(state).collect())
}

#[test]
fn json_missing_tau_names_file_state_and_field() {
    let d = temp("id-missing-tau");
    let mut states: Vec<Value> = (0..4).map(state).collect();
    states[2].as_object_mut().unwrap().remove("tau");
    let bad = json_file(&d, "bad.json", states);
    let o = run_bad(&d, &bad, &good(&d));
    refused(&o, &["bad.json", "states[2]", "missing field `tau`"]);
}

#[test]
fn json_wrong_lengths_name_the_field() {
    let d = temp("id-json-len");
    let mut states: Vec<Value> = (0..4).map(state).collect();
    states[1]["tau"] = json!([1.0, 2.0]);
    let bad = json_file(&d, "bad.json", states);
    let o = run_bad(&d, &good(&d), &bad);
    refused(
        &o,
        &["bad.json", "states[1].tau", "expected 6 numbers, found 2"],
    );
    let mut states: Vec<Value> = (0..4).map(state).collect();
    states[3]["qd"] = json!([1.0]);
    let bad = json_file(&d, "bad2.json", states);
    let o = run_bad(&d, &bad, &good(&d));
    refused(
        &o,
        &["bad2.json", "states[3].qd", "expected 6 numbers, found 1"],
    );
}

#[test]
fn json_non_numbers_name_state_field_and_joint() {
    let d = temp("id-json-nan");
    let mut states: Vec<Value> = (0..4).map(state).collect();
    states[0]["tau"][4] = json!("NaN");
    let bad = json_file(&d, "bad.json", states);
    let o = run_bad(&d, &bad, &good(&d));
    refused(&o, &["bad.json", "states[0].tau[4]", "finite number"]);
}

#[test]
fn empty_files_and_empty_state_lists() {
    let d = temp("id-empty");
    for (name, text, needle) in [
        ("empty.json", "", "empty file"),
        ("blank.csv", "\n  \n", "empty file"),
        ("none.json", "{\"states\": []}", "`states` is empty"),
        (
            "header.csv",
            &(csv_header().join(",") + "\n"),
            "no data rows",
        ),
    ] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_bad(&d, &p, &good(&d));
        refused(&o, &[name, needle]);
    }
}

#[test]
fn csv_unknown_and_missing_columns_are_named() {
    let d = temp("id-csv-cols");
    let mut h = csv_header();
    h.push("temperature".into());
    let bad = csv_file(&d, "extra.csv", &h, 3, &|_, _| None);
    refused(
        &run_bad(&d, &bad, &good(&d)),
        &["extra.csv", "unknown column `temperature`"],
    );
    // q7 does not exist on a 6-joint arm.
    let mut h = csv_header();
    h[1] = "q7".into();
    let bad = csv_file(&d, "q7.csv", &h, 3, &|_, _| None);
    refused(
        &run_bad(&d, &bad, &good(&d)),
        &["q7.csv", "unknown column `q7`"],
    );
    let mut h = csv_header();
    h.pop();
    let bad = csv_file(&d, "short.csv", &h, 3, &|_, _| None);
    refused(
        &run_bad(&d, &bad, &good(&d)),
        &["short.csv", "missing column `tau6`"],
    );
    let mut h = csv_header();
    h[2] = "q1".into();
    let bad = csv_file(&d, "twice.csv", &h, 3, &|_, _| None);
    refused(
        &run_bad(&d, &bad, &good(&d)),
        &["twice.csv", "column `q1` appears twice"],
    );
}

#[test]
fn csv_bad_numbers_name_row_line_and_column() {
    let d = temp("id-csv-nan");
    let h = csv_header();
    let tau3 = h.iter().position(|c| c == "tau3").unwrap();
    for (name, text) in [
        ("nan.csv", "NaN"),
        ("inf.csv", "inf"),
        ("word.csv", "abc"),
        ("blank.csv", ""),
    ] {
        let bad = csv_file(&d, name, &h, 4, &|r, c| {
            (r == 2 && c == tau3).then(|| text.to_string())
        });
        refused(
            &run_bad(&d, &good(&d), &bad),
            &[name, "row 3 (line 4), column `tau3`", "finite number"],
        );
    }
    let bad = d.join("ragged.csv");
    std::fs::write(&bad, h.join(",") + "\n" + "1,2,3\n").unwrap();
    refused(&run_bad(&d, &bad, &good(&d)), &["ragged.csv", "row 1"]);
}

#[test]
fn out_must_not_be_a_directory_or_an_input() {
    let d = temp("id-out");
    let g = good(&d);
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        g.to_str().unwrap(),
        "--validate",
        g.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    refused(&o, &["is a directory"]);
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        g.to_str().unwrap(),
        "--validate",
        g.to_str().unwrap(),
        "--out",
        g.to_str().unwrap(),
    ]);
    refused(&o, &["is an input of this command"]);
    assert!(std::fs::read_to_string(&g).unwrap().contains("states"));
}

#[test]
fn unknown_friction_terms_are_usage_errors() {
    let d = temp("id-friction");
    let g = good(&d);
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        g.to_str().unwrap(),
        "--validate",
        g.to_str().unwrap(),
        "--out",
        d.join("r.json").to_str().unwrap(),
        "--friction",
        "viscous,stiction",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("stiction"), "{}", stderr(&o));
    assert!(!d.join("r.json").exists());
}

/// Random states of `robot` with torques from its generated inverse dynamics plus viscous
/// (0.4) and Coulomb (0.25) friction per joint.
pub fn measured(
    robot: &dyn symdyn_generated::AnyRobot,
    count: usize,
    seed: u64,
    at_rest: bool,
) -> Vec<[Vec<f64>; 4]> {
    let n = robot.dof();
    let mut rng = symdyn_test_support::Rng::new(seed);
    (0..count)
        .map(|_| {
            let q = rng.vec(n, -3.0, 3.0);
            let (qd, qdd) = if at_rest {
                (vec![0.0; n], vec![0.0; n])
            } else {
                (rng.vec(n, -1.5, 1.5), rng.vec(n, -4.0, 4.0))
            };
            let mut tau = vec![0.0; n];
            robot
                .inverse_dynamics_into(&q, &qd, &qdd, &mut tau)
                .unwrap();
            for j in 0..n {
                let sign = if qd[j] == 0.0 { 0.0 } else { qd[j].signum() };
                tau[j] += 0.4 * qd[j] + 0.25 * sign;
            }
            [q, qd, qdd, tau]
        })
        .collect()
}

pub fn write_json(path: &Path, rows: &[[Vec<f64>; 4]]) {
    let states: Vec<Value> = rows
        .iter()
        .map(|[q, qd, qdd, tau]| json!({"q": q, "qd": qd, "qdd": qdd, "tau": tau, "note": "extra fields are ignored"}))
        .collect();
    std::fs::write(
        path,
        serde_json::to_string(&json!({"states": states})).unwrap(),
    )
    .unwrap();
}

/// CSV with the columns in a shuffled order (tau first) and a time column.
fn write_csv(path: &Path, rows: &[[Vec<f64>; 4]]) {
    let n = rows[0][0].len();
    let order = [3usize, 0, 2, 1];
    let names = ["q", "qd", "qdd", "tau"];
    let mut s = String::from("t");
    for &f in &order {
        for j in 1..=n {
            s += &format!(",{}{j}", names[f]);
        }
    }
    s += "\n";
    for (i, r) in rows.iter().enumerate() {
        s += &format!("{}", i as f64 * 0.002);
        for &f in &order {
            for x in &r[f] {
                s += &format!(",{x:e}");
            }
        }
        s += "\n";
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn ur5_from_json_and_csv_recovers_its_base_parameters_and_friction() {
    let d = temp("id-ur5");
    let robot = symdyn_generated::robot("ur5").unwrap();
    write_json(&d.join("train.json"), &measured(robot, 800, 1, false));
    write_csv(&d.join("test.csv"), &measured(robot, 200, 2, false));
    let out = d.join("result.json");
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        d.join("train.json").to_str().unwrap(),
        "--validate",
        d.join("test.csv").to_str().unwrap(),
        "--friction",
        "viscous,coulomb",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let base = robot.inertial_parameters().base;
    assert_eq!(r["n_base_parameters"], base.len() + 12);
    assert!(
        r["warnings"].as_array().unwrap().is_empty(),
        "{}",
        r["warnings"]
    );
    let params = r["base_parameters"].as_array().unwrap();
    let names = robot.inertial_parameters().base_names;
    for ((p, t), name) in params.iter().zip(base).zip(names) {
        assert_eq!(p["name"], *name);
        // K π as the solver forms it, against the generated π_b: equal up to rounding.
        assert!(
            (p["nominal"].as_f64().unwrap() - t).abs() < 1e-12 * t.abs().max(1.0),
            "{name}"
        );
        let v = p["value"].as_f64().unwrap();
        assert!(
            (v - t).abs() < 1e-8 * t.abs().max(1e-3),
            "{name}: {v} vs {t}"
        );
        assert!(p["std_dev"].as_f64().is_some());
    }
    for f in r["friction"].as_array().unwrap() {
        assert!(
            (f["viscous"]["value"].as_f64().unwrap() - 0.4).abs() < 1e-8,
            "{f}"
        );
        assert!(
            (f["coulomb"]["value"].as_f64().unwrap() - 0.25).abs() < 1e-8,
            "{f}"
        );
    }
    assert!(
        r["rms_validate"].as_f64().unwrap() < 1e-8,
        "{}",
        r["rms_validate"]
    );
    assert_eq!(r["validate"]["per_joint"].as_array().unwrap().len(), 6);
    let table = stdout(&o);
    assert!(table.starts_with("parameter"), "{table}");
    assert!(
        table.contains("fc6") && table.contains("rms validate"),
        "{table}"
    );
}

#[test]
fn samples_at_rest_warn_and_leave_the_inertias_at_the_robot_files_values() {
    let d = temp("id-rest");
    let robot = symdyn_generated::robot("ur5").unwrap();
    write_json(&d.join("train.json"), &measured(robot, 300, 3, true));
    write_json(&d.join("test.json"), &measured(robot, 50, 4, true));
    let out = d.join("result.json");
    let o = symdyn(&[
        "identify",
        "ur5",
        "--data",
        d.join("train.json").to_str().unwrap(),
        "--validate",
        d.join("test.json").to_str().unwrap(),
        "--friction",
        "viscous",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: rank-deficient data"),
        "{}",
        stderr(&o)
    );
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(r["condition_number"].is_null());
    let params = r["base_parameters"].as_array().unwrap();
    let not_identified: Vec<&Value> = params.iter().filter(|p| p["identified"] == false).collect();
    assert!(!not_identified.is_empty());
    for p in not_identified {
        assert!(p["std_dev"].is_null());
    }
    assert!(stdout(&o).contains("not identified"));
    // Still a model of the data: the gravity torques are reproduced.
    assert!(
        r["rms_validate"].as_f64().unwrap() < 1e-8,
        "{}",
        r["rms_validate"]
    );
}

/// A robot file that is not compiled in (an edited copy of ur5.toml: link 6 heavier) is
/// interpreted; its nominal values are the edited file's, the identified ones the data's.
#[test]
fn an_interpreted_robot_file_reports_its_own_nominal_values() {
    let d = temp("id-interp");
    let text = std::fs::read_to_string(root().join("generated/robots/ur5.toml")).unwrap();
    let edited = text.replacen("mass = 0.1879", "mass = 0.25", 1);
    assert_ne!(edited, text);
    std::fs::write(d.join("ur5_edit.toml"), &edited).unwrap();
    let robot = symdyn_generated::robot("ur5").unwrap();
    write_json(&d.join("train.json"), &measured(robot, 200, 5, false));
    write_json(&d.join("test.json"), &measured(robot, 50, 6, false));
    let out = d.join("result.json");
    let o = symdyn(&[
        "identify",
        d.join("ur5_edit.toml").to_str().unwrap(),
        "--data",
        d.join("train.json").to_str().unwrap(),
        "--validate",
        d.join("test.json").to_str().unwrap(),
        "--friction",
        "viscous,coulomb",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let base = robot.inertial_parameters().base;
    let params = r["base_parameters"].as_array().unwrap();
    assert_eq!(params.len(), base.len());
    let mut differ = 0;
    for (p, t) in params.iter().zip(base) {
        let v = p["value"].as_f64().unwrap();
        assert!(
            (v - t).abs() < 1e-8 * t.abs().max(1e-3),
            "{}: {v} vs {t}",
            p["name"]
        );
        differ += usize::from((p["nominal"].as_f64().unwrap() - t).abs() > 1e-6);
    }
    assert!(differ > 0, "the edited file's nominal values should differ");
}
