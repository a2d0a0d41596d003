//! Where the workspace keeps its fixtures and robot files.

use std::path::{Path, PathBuf};

/// The workspace root (this crate lives in `tests/support/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file of `tests/support/fixtures/` (reference data, URDFs used by several crates' tests).
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

/// The folder of the compiled-in robot files, `generated/robots/`.
pub fn robots_dir() -> PathBuf {
    workspace_root().join("generated/robots")
}

/// A compiled-in robot's file, `generated/robots/<name>.toml`.
pub fn robot_file(name: &str) -> PathBuf {
    robots_dir().join(format!("{name}.toml"))
}
