//! Nothing of the user's is ever deleted or overwritten: a crafted manifest reaches nothing
//! outside its folder, a refused rerun leaves the previous output whole, every input is
//! protected by file identity (the URDF a robot file points at, other spellings, hard links),
//! two outputs never share a path, and a command whose report fails on a full standard output
//! leaves no output behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::*;

/// Every file below `dir` with its bytes, sorted (directories as a marker).
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if e.file_type().unwrap().is_dir() {
            for (n, b) in tree(&e.path()) {
                out.push((format!("{name}/{n}"), b));
            }
            out.push((name, b"<dir>".to_vec()));
        } else {
            out.push((name, std::fs::read(e.path()).unwrap()));
        }
    }
    out.sort();
    out
}

/// `symdyn simulate` of 0.05 s with `--out out` and `extra` flags.
fn simulate(out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "simulate",
        "--delay",
        "0.01",
        "--duration",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ];
    a.extend_from_slice(extra);
    symdyn(&a)
}

/// Runs `symdyn args…` in `dir` (relative spellings of the paths there).
fn symdyn_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Runs `symdyn args…` with standard output on `/dev/full` (ENOSPC on every write).
#[cfg(unix)]
fn symdyn_full(args: &[&str]) -> Output {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .current_dir(root())
        .stdout(Stdio::from(full))
        .output()
        .unwrap()
}

#[test]
fn a_crafted_manifest_removes_nothing_outside_its_folder() {
    let d = temp("manifest-escape");
    let out = d.join("run");
    assert!(simulate(&out, &[]).status.success());
    let outside = d.join("precious.txt");
    std::fs::write(&outside, "mine").unwrap();
    let manifest = out.join(".symdyn-manifest");
    let own = std::fs::read_to_string(&manifest).unwrap();
    for bad in [
        "../precious.txt".to_string(),
        outside.display().to_string(),
        "sub/../../precious.txt".into(),
    ] {
        std::fs::write(&manifest, format!("{own}{bad}\n")).unwrap();
        let before = tree(&d);
        refused(&simulate(&out, &[]), &[".symdyn-manifest", "line", &bad]);
        assert_eq!(std::fs::read_to_string(&outside).unwrap(), "mine", "{bad}");
        assert_eq!(tree(&d), before, "{bad}: nothing moved");
    }
}

#[test]
fn a_refused_rerun_leaves_the_previous_output_whole() {
    let d = temp("half-delete");
    let out = d.join("run");
    assert!(simulate(&out, &[]).status.success());
    // A directory in the way, under a name the manifest lists.
    std::fs::remove_file(out.join("errors.svg")).unwrap();
    std::fs::create_dir(out.join("errors.svg")).unwrap();
    std::fs::write(out.join("errors.svg/keep.txt"), "mine").unwrap();
    let before = tree(&d);
    refused(&simulate(&out, &[]), &["errors.svg", "not a regular file"]);
    assert_eq!(
        tree(&d),
        before,
        "the manifest and every file are still there"
    );
    assert!(out.join(".symdyn-manifest").is_file());
    assert!(out.join("summary.json").is_file());
}

/// A copy of the UR5's robot file pointing at a URDF next to it: Baxter's URDF robot file and
/// its URDF, copied into `dir`. Returns (robot file, URDF).
fn urdf_robot(dir: &Path) -> (PathBuf, PathBuf) {
    let robots = root().join("generated/robots");
    let toml = dir.join("arm.toml");
    let urdf = dir.join("arm.urdf");
    let text = std::fs::read_to_string(robots.join("baxter_left_urdf.toml"))
        .unwrap()
        .replace("baxter_left.urdf", "arm.urdf")
        .replace("name = \"baxter_left_urdf\"", "name = \"arm\"");
    std::fs::write(&toml, text).unwrap();
    std::fs::copy(robots.join("baxter_left.urdf"), &urdf).unwrap();
    (toml, urdf)
}

#[test]
fn the_urdf_a_robot_file_points_at_is_an_input_under_every_spelling() {
    let d = temp("urdf-input");
    let (toml, urdf) = urdf_robot(&d);
    let bytes = std::fs::read(&urdf).unwrap();
    let folder = d.file_name().unwrap().to_str().unwrap().to_string();
    let dotted = format!("../{folder}/arm.urdf");
    let absolute = urdf.to_str().unwrap().to_string();
    for spelling in ["arm.urdf", "./arm.urdf", dotted.as_str(), absolute.as_str()] {
        let o = symdyn_in(&d, &["generate", "./arm.toml", "-o", spelling]);
        refused(&o, &["input", "arm.urdf"]);
        for args in [
            vec!["excite", "./arm.toml", "--duration", "2", "--out", spelling],
            vec![
                "measure",
                "./arm.toml",
                "--trajectory",
                "t.csv",
                "--noise",
                "0",
            ],
        ] {
            let mut args = args;
            if args[0] == "measure" {
                std::fs::write(d.join("t.csv"), "q1\n").unwrap();
                args.extend(["--out", spelling]);
            }
            refused(&symdyn_in(&d, &args), &["input", "arm.urdf"]);
        }
        let o = symdyn_in(
            &d,
            &[
                "identify",
                "./arm.toml",
                "--data",
                "t.csv",
                "--validate",
                "t.csv",
                "--out",
                spelling,
            ],
        );
        refused(&o, &["input", "arm.urdf"]);
        assert_eq!(std::fs::read(&urdf).unwrap(), bytes, "{spelling}");
    }
    assert!(toml.is_file());
}

#[cfg(unix)]
#[test]
fn a_hard_link_to_an_input_is_not_written_through() {
    let d = temp("hard-link");
    let (_toml, urdf) = urdf_robot(&d);
    let bytes = std::fs::read(&urdf).unwrap();
    let link = d.join("out.rs");
    std::fs::hard_link(&urdf, &link).unwrap();
    refused(
        &symdyn_in(&d, &["generate", "arm.toml", "-o", "out.rs"]),
        &["out.rs", "input"],
    );
    assert_eq!(std::fs::read(&urdf).unwrap(), bytes);
    // A trajectory reached through a hard link, as `measure --out`.
    let traj = d.join("traj.csv");
    std::fs::write(&traj, "q1,q2,q3,q4,q5,q6\n").unwrap();
    let link = d.join("data.csv");
    std::fs::hard_link(&traj, &link).unwrap();
    let o = symdyn(&[
        "measure",
        "ur5",
        "--trajectory",
        traj.to_str().unwrap(),
        "--noise",
        "0",
        "--out",
        link.to_str().unwrap(),
    ]);
    refused(&o, &["data.csv", "input", "traj.csv"]);
    assert_eq!(
        std::fs::read_to_string(&traj).unwrap(),
        "q1,q2,q3,q4,q5,q6\n"
    );
}

#[test]
fn two_outputs_at_one_path_are_refused_before_anything_is_written() {
    let d = temp("two-outputs");
    let data = d.join("data.json");
    std::fs::write(&data, "{\"states\": []}").unwrap();
    let folder = d.file_name().unwrap().to_str().unwrap().to_string();
    let other = format!("../{folder}/id.json");
    for second in ["id.json", "./id.json", other.as_str()] {
        let o = symdyn_in(
            &d,
            &[
                "identify",
                "puma560",
                "--data",
                "data.json",
                "--validate",
                "data.json",
                "--out",
                "id.json",
                "--robot-file",
                second,
            ],
        );
        refused(&o, &["id.json", "also the path of"]);
        assert!(!d.join("id.json").exists(), "{second}");
    }
}

#[test]
fn an_output_folder_holding_an_input_of_the_run_is_refused() {
    let d = temp("folder-input");
    let out = d.join("run");
    assert!(simulate(&out, &[]).status.success());
    let manifest = out.join(".symdyn-manifest");
    let own = std::fs::read_to_string(&manifest).unwrap();
    // A task file and a plant model inside the folder, listed in its manifest (a rerun would
    // have removed them).
    let task = out.join("task.toml");
    std::fs::copy(root().join("examples/tasks/baxter_task.toml"), &task).unwrap();
    let plant = out.join("plant.toml");
    std::fs::copy(root().join("generated/robots/baxter_left.toml"), &plant).unwrap();
    std::fs::write(&manifest, format!("{own}task.toml\nplant.toml\n")).unwrap();
    let task_bytes = std::fs::read(&task).unwrap();
    let plant_bytes = std::fs::read(&plant).unwrap();
    let t = task.to_str().unwrap();
    let p = plant.to_str().unwrap();
    refused(
        &simulate(&out, &["--trajectory", t]),
        &["holds", "task.toml", "input"],
    );
    refused(
        &simulate(&out, &["--plant-model", p]),
        &["holds", "plant.toml", "input"],
    );
    assert_eq!(std::fs::read(&task).unwrap(), task_bytes);
    assert_eq!(std::fs::read(&plant).unwrap(), plant_bytes);
    // Not listed (a file of the user's), it is refused too, as foreign.
    std::fs::remove_file(&plant).unwrap();
    std::fs::write(&manifest, &own).unwrap();
    refused(&simulate(&out, &["--trajectory", t]), &["task.toml"]);
    assert_eq!(std::fs::read(&task).unwrap(), task_bytes);
}

#[cfg(unix)]
#[test]
fn a_full_standard_output_leaves_no_output_behind() {
    let d = temp("enospc");
    // A file output that did not exist stays absent; one that existed keeps its bytes.
    let traj = d.join("traj.csv");
    let o = symdyn_full(&[
        "excite",
        "ur5",
        "--duration",
        "2",
        "--rate",
        "50",
        "--evaluations",
        "20",
        "--out",
        traj.to_str().unwrap(),
    ]);
    refused(&o, &["<stdout>"]);
    assert!(!traj.exists());
    let o = symdyn(&[
        "excite",
        "ur5",
        "--duration",
        "2",
        "--rate",
        "50",
        "--evaluations",
        "20",
        "--out",
        traj.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let data = d.join("data.csv");
    std::fs::write(&data, "previous").unwrap();
    let o = symdyn_full(&[
        "measure",
        "ur5",
        "--trajectory",
        traj.to_str().unwrap(),
        "--noise",
        "0.01",
        "--out",
        data.to_str().unwrap(),
    ]);
    refused(&o, &["<stdout>"]);
    assert_eq!(std::fs::read_to_string(&data).unwrap(), "previous");

    let robot = symdyn_generated::robot("ur5").unwrap();
    let train = d.join("train.json");
    crate::identify::write_json(&train, &crate::identify::measured(robot, 300, 1, false));
    let test = d.join("test.json");
    crate::identify::write_json(&test, &crate::identify::measured(robot, 100, 2, false));
    let id = d.join("id.json");
    let rf = d.join("id.toml");
    let o = symdyn_full(&[
        "identify",
        "ur5",
        "--data",
        train.to_str().unwrap(),
        "--validate",
        test.to_str().unwrap(),
        "--out",
        id.to_str().unwrap(),
        "--robot-file",
        rf.to_str().unwrap(),
    ]);
    refused(&o, &["<stdout>"]);
    assert!(!id.exists() && !rf.exists());

    let run = d.join("run");
    let o = symdyn_full(&[
        "simulate",
        "--delay",
        "0.01",
        "--duration",
        "0.05",
        "--out",
        run.to_str().unwrap(),
    ]);
    refused(&o, &["<stdout>"]);
    assert!(!run.exists());
    // Nothing staged is left beside the outputs either.
    let mut left: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["data.csv", "test.json", "train.json", "traj.csv"]);
}
