//! Regenerates the dynamics of every robot file in `robots/` into `OUT_DIR`.
//!
//! A thin wrapper over `symdyn_codegen::Builder` (the same `generate()` that `symdyn generate`
//! prints). Errors are reported with `cargo::error=`, naming the file and field; nothing is
//! written unless every robot generates. Robots whose files did not change keep their module
//! (`skip_unchanged`), and the crate is compiled incrementally in release builds (the
//! workspace's `[profile.release.package.symdyn-generated]`), so touching one robot file
//! rebuilds that robot only.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    // SYMDYN_ROBOTS_DIR replaces robots/ (used by the tests to feed build.rs a bad robot file).
    println!("cargo::rerun-if-env-changed=SYMDYN_ROBOTS_DIR");
    let robots = std::env::var_os("SYMDYN_ROBOTS_DIR")
        .map_or_else(|| manifest.join("robots"), PathBuf::from);
    let out = match std::env::var_os("OUT_DIR") {
        Some(d) => PathBuf::from(d),
        None => {
            println!("cargo::error=OUT_DIR is not set; build.rs must run under cargo");
            return;
        }
    };
    let builder = symdyn_codegen::Builder::new()
        .runtime("::symdyn_runtime")
        .source_base(&manifest)
        // Batched lanes (five copies of eight functions each) for the paper's arm and a 6-joint
        // one; every further robot adds about 8 s of CPU to the release build (the Panda ~13 s).
        .batched(["baxter_left", "ur5"])
        // Cargo sets CARGO_FEATURE_GENERIC for the `generic` feature (and reruns build.rs when
        // features change).
        .generic(std::env::var_os("CARGO_FEATURE_GENERIC").is_some())
        // The `batch-derivatives` feature: lane copies of the batched robots' derivatives.
        .batched_derivatives(std::env::var_os("CARGO_FEATURE_BATCH_DERIVATIVES").is_some())
        // Robots whose files did not change keep their module (not expanded again, and the
        // incremental release build of this crate does not recompile them).
        .skip_unchanged(true)
        .out_dir(&out);
    let builder = match builder.robot_dir(&robots) {
        Ok(b) => b,
        Err(e) => return report(&e),
    };
    if let Err(e) = builder.generate() {
        report(&e);
    }
}

fn report(e: &dyn std::fmt::Display) {
    for line in e.to_string().lines() {
        println!("cargo::error={line}");
    }
}
