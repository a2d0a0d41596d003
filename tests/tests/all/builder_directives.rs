//! `Builder` tells cargo to re-run the build script when any file a robot was read from
//! changes: the robot file and, for a URDF robot file, the URDF. The test runs the builder in a
//! child process (this test binary, re-executed) and reads the directives it prints on stdout,
//! exactly as cargo would.

use std::path::{Path, PathBuf};
use std::process::Command;

const CHILD: &str = "SYMDYN_BUILDER_DIRECTIVES_CHILD";

/// The full name of test `name` of this module, as `--exact` wants it (the module path
/// without the crate: `builder_directives::name`).
fn exact(name: &str) -> String {
    match module_path!().split_once("::") {
        Some((_, module)) => format!("{module}::{name}"),
        None => name.to_string(),
    }
}

fn fixtures() -> PathBuf {
    symdyn_tests::workspace_root().join("tests/support/fixtures")
}

/// In the child: generate the robot file named by the environment into a temporary folder.
fn child(robot: &Path) {
    let out = robot.parent().unwrap().join("out");
    std::fs::create_dir_all(&out).unwrap();
    symdyn_codegen::Builder::new()
        .robot(robot)
        .out_dir(&out)
        .cargo_directives(true)
        .generate()
        .unwrap();
}

#[test]
fn builder_prints_rerun_if_changed_for_the_urdf() {
    if let Some(robot) = std::env::var_os(CHILD) {
        return child(Path::new(&robot));
    }
    let dir = symdyn_test_support::Scratch::new("builder-rerun");
    let urdf = fixtures().join("lumped_arm.urdf");
    let robot = dir.join("lumped.toml");
    std::fs::write(
        &robot,
        format!(
            "name = \"lumped\"\nurdf = \"{}\"\nbase_link = \"world\"\ntip_link = \"link3\"\n",
            urdf.display()
        ),
    )
    .unwrap();
    let out = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            &exact("builder_prints_rerun_if_changed_for_the_urdf"),
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, &robot)
        .output()
        .expect("run the child");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "child failed:\n{stdout}");
    // The test harness prints `test … ` on the same line as the first directive.
    let directives: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.find("cargo::").map(|at| &l[at..]))
        .collect();
    assert_eq!(
        directives,
        [
            format!("cargo::rerun-if-changed={}", robot.display()),
            format!("cargo::rerun-if-changed={}", urdf.display()),
        ],
        "{stdout}"
    );
}

#[test]
fn provenance_lists_the_robot_file_and_the_urdf() {
    use symdyn_model::{InputFile, InputKind};
    let robots = symdyn_tests::workspace_root().join("generated/robots");
    let path = robots.join("baxter_left_urdf.toml");
    let m = symdyn_model::load_robot_file(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let urdf = text
        .lines()
        .find_map(|l| l.strip_prefix("urdf = \""))
        .and_then(|l| l.strip_suffix('"'))
        .unwrap();
    assert_eq!(
        m.provenance().inputs,
        [
            InputFile {
                path: path.clone(),
                kind: InputKind::RobotFile
            },
            InputFile {
                path: robots.join(urdf),
                kind: InputKind::Urdf
            },
        ]
    );
    assert_eq!(m.provenance().robot_file(), Some(path.as_path()));
    // A DH robot file reads only itself.
    let dh = symdyn_model::load_robot_file(&robots.join("baxter_left.toml")).unwrap();
    assert_eq!(dh.provenance().inputs.len(), 1);
    assert_eq!(
        dh.provenance().steps,
        [symdyn_model::Reduction::DhTable {
            convention: symdyn_model::DhConvention::Standard,
            links: 7
        }]
    );
}

/// Warnings are never silent in a build script: `Builder` prints each model warning, and why a
/// mass matrix is singular, as `cargo::warning=` (what build.rs of symdyn-generated runs).
#[test]
fn builder_prints_model_warnings_for_cargo() {
    const TEST: &str = "builder_prints_model_warnings_for_cargo";
    if let Some(robot) = std::env::var_os(CHILD) {
        return child(Path::new(&robot));
    }
    let dir = symdyn_test_support::Scratch::new("builder-warn");
    let robot = dir.join("ur5_point_mass.toml");
    let fixture = symdyn_tests::workspace_root().join("tests/robots/ur5_point_mass.toml");
    std::fs::copy(&fixture, &robot).unwrap();
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", &exact(TEST), "--nocapture", "--test-threads=1"])
        .env(CHILD, &robot)
        .output()
        .expect("run the child");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "child failed:\n{stdout}");
    let warnings: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.find("cargo::warning=").map(|at| &l[at..]))
        .collect();
    // Six point masses (one per link) and the singular mass matrix.
    let points: Vec<_> = warnings
        .iter()
        .filter(|w| w.contains("point mass"))
        .collect();
    assert_eq!(points.len(), 6, "{stdout}");
    // Each says how to acknowledge it.
    assert!(
        points
            .iter()
            .all(|w| w.contains("acknowledge_warnings = [\"point_mass\"]")),
        "{stdout}"
    );
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("singular") && w.contains("wrist_3") && w.contains("armature")),
        "{stdout}"
    );
}

/// A robot file that acknowledges a warning kind (`acknowledge_warnings`) builds without
/// printing warnings of that kind; what it does not acknowledge (the singular mass matrix) is
/// still printed.
#[test]
fn builder_leaves_out_acknowledged_warnings() {
    const TEST: &str = "builder_leaves_out_acknowledged_warnings";
    if let Some(robot) = std::env::var_os(CHILD) {
        return child(Path::new(&robot));
    }
    let dir = symdyn_test_support::Scratch::new("builder-ack");
    let robot = dir.join("ur5_point_mass.toml");
    let fixture = symdyn_tests::workspace_root().join("tests/robots/ur5_point_mass.toml");
    let text = std::fs::read_to_string(&fixture).unwrap().replacen(
        "\n[[link]]",
        "\nacknowledge_warnings = [\"point_mass\"]\n[[link]]",
        1,
    );
    std::fs::write(&robot, text).unwrap();
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", &exact(TEST), "--nocapture", "--test-threads=1"])
        .env(CHILD, &robot)
        .output()
        .expect("run the child");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "child failed:\n{stdout}");
    let warnings: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.find("cargo::warning=").map(|at| &l[at..]))
        .collect();
    assert!(
        !warnings.iter().any(|w| w.contains("point mass")),
        "{stdout}"
    );
    assert!(
        warnings.len() == 1 && warnings[0].contains("singular"),
        "{stdout}"
    );
}

/// `Builder::skip_unchanged`: a robot whose module in the output folder was generated from the
/// same files and options is not expanded again (nor its file rewritten, so its mtime stays),
/// but is still listed in `robots.rs`; changing its robot file, its options or generating it
/// without a key regenerates it.
#[test]
fn builder_skips_robots_whose_files_did_not_change() {
    let dir = symdyn_test_support::Scratch::new("builder-skip");
    let (robots, out) = (dir.join("robots"), dir.join("out"));
    std::fs::create_dir_all(&robots).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let planar = symdyn_tests::PLANAR_TOML;
    std::fs::write(robots.join("a.toml"), planar).unwrap();
    let second = planar.replace("name = \"planar_two_link\"", "name = \"second\"");
    assert_ne!(second, planar, "template changed");
    std::fs::write(robots.join("b.toml"), &second).unwrap();
    let run = |skip: bool, max_ops: usize| -> Vec<String> {
        symdyn_codegen::Builder::new()
            .cargo_directives(false)
            .skip_unchanged(skip)
            .max_ops_per_function(max_ops)
            .out_dir(&out)
            .robot_dir(&robots)
            .unwrap()
            .generate()
            .unwrap()
            .into_iter()
            .map(|g| g.module)
            .collect()
    };
    let mtime = |f: &str| std::fs::metadata(out.join(f)).unwrap().modified().unwrap();
    assert_eq!(run(true, 1500), ["planar_two_link", "second"]);
    assert!(out.join("planar_two_link.key").is_file() && out.join("second.key").is_file());
    let (before, index) = (mtime("planar_two_link.rs"), mtime("robots.rs"));
    std::thread::sleep(std::time::Duration::from_millis(20));
    // Nothing changed: nothing is expanded, no file is rewritten.
    assert!(run(true, 1500).is_empty());
    assert_eq!(mtime("planar_two_link.rs"), before);
    assert_eq!(mtime("robots.rs"), index);
    let text = std::fs::read_to_string(out.join("robots.rs")).unwrap();
    assert!(
        text.contains("pub mod planar_two_link") && text.contains("pub mod second"),
        "{text}"
    );
    // One robot file changes: only that robot is generated again.
    let heavier = second.replacen("mass = 1.5", "mass = 1.75", 1);
    assert_ne!(heavier, second, "template changed");
    std::fs::write(robots.join("b.toml"), &heavier).unwrap();
    assert_eq!(run(true, 1500), ["second"]);
    assert_eq!(mtime("planar_two_link.rs"), before);
    // Other options: both again.
    assert_eq!(run(true, 400), ["planar_two_link", "second"]);
    // Without skip_unchanged everything is generated and the keys are removed, so a later run
    // with skip_unchanged cannot trust a module written without one.
    assert_eq!(run(false, 1500), ["planar_two_link", "second"]);
    assert!(!out.join("planar_two_link.key").exists());
    assert_eq!(run(true, 1500), ["planar_two_link", "second"]);
    assert!(run(true, 1500).is_empty());
}
