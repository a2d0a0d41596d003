//! `symdyn identify`: bad sample files are errors naming the file, the state or row and the
//! field, with exit status 2 and nothing written to `--out`.

#[allow(dead_code)] // each test binary uses a part of the helpers
mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::*;
use serde_json::{Value, json};

/// ur5 has 6 joints.
const N: usize = 6;

fn refused(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
}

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
