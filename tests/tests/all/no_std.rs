//! The generated code builds `#![no_std]`: builds symdyn-generated without its `std` feature
//! (the crate is then `#![no_std]` itself, so any `std::` path or std-only float method in the
//! generated code fails to compile), and `tests/no_std_check`, a `#![no_std]` library calling
//! the generated functions. Separate target dir under `target/` (the outer `cargo test` holds
//! the lock on the main one); debug builds; `--offline` with the workspace's lock file.

use std::path::PathBuf;
use std::process::Command;

fn cargo() -> Command {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(symdyn_tests::workspace_root());
    // Do not inherit the outer build's flags/target that would change the build.
    c.env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET");
    c
}

fn target_dir() -> PathBuf {
    symdyn_tests::workspace_root().join("target/no_std_check")
}

fn run(mut c: Command, what: &str) {
    let out = c.output().expect("run cargo");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{what} failed:\n{stderr}");
}

#[test]
fn generated_crate_and_a_no_std_user_build() {
    let mut c = cargo();
    c.args([
        "build",
        "--offline",
        "--quiet",
        "-p",
        "symdyn-generated",
        "--no-default-features",
        "--target-dir",
    ])
    .arg(target_dir());
    run(c, "cargo build -p symdyn-generated --no-default-features");

    let mut c = cargo();
    c.args([
        "build",
        "--offline",
        "--quiet",
        "--manifest-path",
        "tests/no_std_check/Cargo.toml",
        "--target-dir",
    ])
    .arg(target_dir());
    run(c, "cargo build of the #![no_std] crate tests/no_std_check");
}
