//! `symdyn excite` and `symdyn measure`: the trajectory stays within the robot's limits, the
//! measured torques are the numeric reference's (a second implementation) plus noise of the
//! stated σ, and bad input is an error naming the field, exit 2, with nothing written.

use std::path::Path;

use crate::common::{stderr, stdout, symdyn, temp};
use symdyn_model::numeric;

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn excite(dir: &Path, robot: &str) -> std::path::PathBuf {
    let out = dir.join("traj.csv");
    let o = symdyn(&[
        "excite",
        robot,
        "--duration",
        "4",
        "--rate",
        "50",
        "--evaluations",
        "200",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("condition number"), "{}", stdout(&o));
    out
}

#[test]
fn excite_writes_a_trajectory_within_the_limits() {
    let dir = temp("excite-ok");
    let out = excite(&dir, "baxter_left");
    let (header, rows) = read_csv(&out);
    let mut expected = vec!["t".to_string()];
    for p in ["q", "qd", "qdd"] {
        expected.extend((1..=7).map(|i| format!("{p}{i}")));
    }
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 200);
    let limits = symdyn_generated::robot("baxter_left").unwrap().limits();
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - k as f64 / 50.0).abs() < 1e-12);
        for (i, l) in limits.iter().enumerate() {
            assert!(
                row[1 + i] >= l.lower && row[1 + i] <= l.upper,
                "q{} = {}",
                i + 1,
                row[1 + i]
            );
            assert!(
                row[8 + i].abs() <= l.velocity,
                "qd{} = {}",
                i + 1,
                row[8 + i]
            );
        }
    }
}

#[test]
fn measure_adds_noise_of_sigma_to_the_reference_torques() {
    let dir = temp("measure-ok");
    let traj = excite(&dir, "ur5");
    let run = |noise: &str, name: &str| {
        let out = dir.join(name);
        let o = symdyn(&[
            "measure",
            "ur5",
            "--trajectory",
            traj.to_str().unwrap(),
            "--noise",
            noise,
            "--seed",
            "9",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        read_csv(&out)
    };
    let (header, clean) = run("0", "clean.csv");
    assert_eq!(header.len(), 1 + 4 * 6);
    assert_eq!(header.last().unwrap(), "tau6");
    let sel = symdyn_generated::robot("ur5").unwrap();
    let files: Vec<(&str, &str)> = sel
        .source_files()
        .iter()
        .map(|f| (f.path, f.text))
        .collect();
    let model = symdyn_model::load_robot_file_from(
        Path::new(sel.source()),
        &symdyn_model::Embedded(&files),
    )
    .unwrap();
    let mut ws = numeric::Workspace::new(&model);
    for row in &clean {
        let (q, qd, qdd) = (&row[1..7], &row[7..13], &row[13..19]);
        let (mut tau, mut f) = ([0.0; 6], [0.0; 6]);
        numeric::rnea(&model, &mut ws, q, qd, qdd, &mut tau).unwrap();
        numeric::friction(&model, qd, &mut f).unwrap();
        for i in 0..6 {
            let want = tau[i] + f[i];
            assert!(
                (row[19 + i] - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "{} vs {want}",
                row[19 + i]
            );
        }
    }
    let (_, noisy) = run("0.5", "noisy.csv");
    let e: Vec<f64> = noisy
        .iter()
        .zip(&clean)
        .flat_map(|(a, b)| (19..25).map(move |c| a[c] - b[c]))
        .collect();
    let sd = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    // 1200 deviates: the standard error of σ is 2 %.
    assert!((sd - 0.5).abs() < 0.05, "noise σ {sd}");
    // The state columns are copied through unchanged.
    assert!(noisy.iter().zip(&clean).all(|(a, b)| a[..19] == b[..19]));
}

/// Runs a command that must fail: exit 2, the error names `needle`, and `out` is untouched.
fn refused(args: &[&str], needle: &str, out: &Path, before: Option<&str>) {
    let o = symdyn(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(
        stderr(&o).contains(needle),
        "{args:?}: `{}` should name {needle}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    match before {
        None => assert!(!out.exists(), "{args:?} wrote {}", out.display()),
        Some(text) => assert_eq!(std::fs::read_to_string(out).unwrap(), text),
    }
}

#[test]
fn bad_excite_arguments_are_errors_naming_the_field() {
    let dir = temp("excite-bad");
    let out = dir.join("t.csv");
    let o = out.to_str().unwrap();
    for (duration, needle) in [
        ("0", "duration"),
        ("-2", "duration"),
        ("nan", "duration"),
        ("inf", "duration"),
        ("abc", "--duration"),
    ] {
        refused(
            &["excite", "ur5", "--duration", duration, "--out", o],
            needle,
            &out,
            None,
        );
    }
    refused(
        &[
            "excite",
            "ur5",
            "--duration",
            "3",
            "--rate",
            "0",
            "--out",
            o,
        ],
        "rate",
        &out,
        None,
    );
    refused(
        &[
            "excite",
            "ur5",
            "--duration",
            "3",
            "--harmonics",
            "0",
            "--out",
            o,
        ],
        "harmonics",
        &out,
        None,
    );
    refused(
        &["excite", "no_such_robot", "--duration", "3", "--out", o],
        "unknown robot",
        &out,
        None,
    );
    let missing = dir.join("nowhere").join("t.csv");
    refused(
        &[
            "excite",
            "ur5",
            "--duration",
            "3",
            "--evaluations",
            "20",
            "--out",
            missing.to_str().unwrap(),
        ],
        "nowhere",
        &missing,
        None,
    );
    refused(
        &[
            "excite",
            "ur5",
            "--duration",
            "3",
            "--out",
            dir.to_str().unwrap(),
        ],
        "directory",
        &out,
        None,
    );
    // An existing file is not touched by a failing run.
    std::fs::write(&out, "keep").unwrap();
    refused(
        &["excite", "ur5", "--duration", "-1", "--out", o],
        "duration",
        &out,
        Some("keep"),
    );
}

#[test]
fn bad_measure_input_is_an_error_naming_file_line_and_column() {
    let dir = temp("measure-bad");
    let traj = excite(&dir, "ur5");
    let text = std::fs::read_to_string(&traj).unwrap();
    let out = dir.join("data.csv");
    let o = out.to_str().unwrap();
    let write = |name: &str, body: String| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    // Drop column qd3 (index 1 + 6 + 2).
    let dropped: String = text
        .lines()
        .map(|l| {
            let mut v: Vec<&str> = l.split(',').collect();
            v.remove(9);
            v.join(",") + "\n"
        })
        .collect();
    let p = write("missing.csv", dropped);
    let args = |p: &Path| {
        vec![
            "measure".to_string(),
            "ur5".into(),
            "--trajectory".into(),
            p.to_str().unwrap().into(),
            "--noise".into(),
            "0.1".into(),
            "--out".into(),
            o.into(),
        ]
    };
    let run = |p: &Path, needle: &str| {
        let a = args(p);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        refused(&a, needle, &out, None);
    };
    run(&p, "missing column `qd3`");
    run(&p, "missing.csv");
    let with_q2 = |value: &str| -> String {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut v: Vec<String> = lines[5].split(',').map(String::from).collect();
        v[2] = value.to_string();
        lines[5] = v.join(",");
        lines.join("\n")
    };
    run(
        &write("word.csv", with_q2("oops")),
        "line 6, column `q2`: `oops` is not a number",
    );
    run(
        &write("nan.csv", with_q2("NaN")),
        "line 6, column `q2`: `NaN` is not finite",
    );
    run(
        &write("extra.csv", text.replacen("qdd6", "qdd6,tau1", 1)),
        "unknown column `tau1`",
    );
    run(&write("empty.csv", String::new()), "empty.csv");
    run(
        &write(
            "header.csv",
            text.lines().next().unwrap().to_string() + "\n",
        ),
        "no samples",
    );
    run(&dir.join("absent.csv"), "absent.csv");
    for noise in ["-1", "nan"] {
        let a = [
            "measure",
            "ur5",
            "--trajectory",
            traj.to_str().unwrap(),
            "--noise",
            noise,
            "--out",
            o,
        ];
        refused(&a, "--noise", &out, None);
    }
    // The trajectory is an input: never overwritten by the output.
    let a = [
        "measure",
        "ur5",
        "--trajectory",
        traj.to_str().unwrap(),
        "--noise",
        "0",
        "--out",
        traj.to_str().unwrap(),
    ];
    refused(&a, "input", &traj, Some(&text));
}

#[test]
fn a_robot_file_that_is_not_compiled_in_is_excited_and_measured_too() {
    let dir = temp("excite-file");
    let text = std::fs::read_to_string(crate::common::root().join("generated/robots/puma560.toml"))
        .unwrap()
        .replace("name = \"puma560\"", "name = \"puma_copy\"");
    let file = dir.join("puma_copy.toml");
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    let traj = dir.join("traj.csv");
    let o = symdyn(&[
        "excite",
        f,
        "--duration",
        "2",
        "--rate",
        "20",
        "--evaluations",
        "30",
        "--out",
        traj.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("no velocity limit on joints 1, 2, 3, 4, 5, 6"));
    // The interpreted robot's torques (numeric reference) are the compiled one's (generated).
    let measure = |robot: &str, name: &str| {
        let out = dir.join(name);
        let o = symdyn(&[
            "measure",
            robot,
            "--trajectory",
            traj.to_str().unwrap(),
            "--noise",
            "0",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        read_csv(&out).1
    };
    let (a, b) = (measure(f, "a.csv"), measure("puma560", "b.csv"));
    assert_eq!(a.len(), 40);
    for (ra, rb) in a.iter().zip(&b) {
        for c in 19..25 {
            assert!(
                (ra[c] - rb[c]).abs() <= 1e-9 * (1.0 + rb[c].abs()),
                "{} vs {}",
                ra[c],
                rb[c]
            );
        }
    }
}
