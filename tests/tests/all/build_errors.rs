//! build.rs on a bad robot file: the build fails with a `cargo::error=` message naming the
//! file, the link and the field, and does not panic. Runs `cargo build -p symdyn-generated`
//! with `SYMDYN_ROBOTS_DIR` pointing at a folder holding one good and one bad robot file, in the
//! same separate target dir as the no_std test (the outer `cargo test` holds the main one).

use std::process::Command;

#[test]
fn build_rs_reports_a_bad_robot_file_with_cargo_error() {
    let root = symdyn_tests::workspace_root();
    let dir = symdyn_test_support::Scratch::new("bad-robots");
    let good = std::fs::read_to_string(root.join("generated/robots/baxter_left.toml")).unwrap();
    std::fs::write(dir.join("baxter_left.toml"), &good).unwrap();
    // The second link's mass made negative.
    let second = good.match_indices("[[link]]").nth(1).unwrap().0;
    let at = second + good[second..].find("mass = ").unwrap();
    let end = at + good[at..].find('\n').unwrap();
    let bad = format!("{}mass = -3.2{}", &good[..at], &good[end..])
        .replace("name = \"baxter_left\"", "name = \"broken_arm\"");
    std::fs::write(dir.join("broken_arm.toml"), bad).unwrap();

    let out = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
        .current_dir(&root)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .env("SYMDYN_ROBOTS_DIR", dir.path())
        .args([
            "build",
            "--offline",
            "-p",
            "symdyn-generated",
            "--no-default-features",
            "--target-dir",
        ])
        .arg(root.join("target/no_std_check"))
        .output()
        .expect("run cargo");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a bad robot file must fail the build:\n{stderr}"
    );
    let line = stderr
        .lines()
        .find(|l| l.starts_with("error:") && l.contains("broken_arm.toml"))
        .unwrap_or_else(|| panic!("no cargo error naming the file:\n{stderr}"));
    for needle in ["link 2", "left_s1", "mass", "negative"] {
        assert!(line.contains(needle), "`{needle}` missing from `{line}`");
    }
    assert!(!stderr.contains("panicked"), "build.rs panicked:\n{stderr}");
}
