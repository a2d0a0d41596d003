//! Skipping robots whose output is up to date ([`Builder::skip_unchanged`]).
//!
//! Beside `<out>/<module>.rs` the builder writes `<out>/<module>.key`: a hash of everything the
//! module was generated from (the generator binary, the emit options and every input file's
//! path and text). A later run that computes the same key and finds both files leaves the
//! module as it is, without expanding the robot again.
//!
//! [`Builder::skip_unchanged`]: super::Builder::skip_unchanged

use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};

use crate::emit::EmitOptions;
use crate::model::{Disk, Files, Model, ModelError};

/// What identifies the generator: a hash of the running executable (the build script, which
/// links this crate) and the crate version. `None` if the executable cannot be read, in which
/// case nothing is skipped.
pub(super) fn generator_fingerprint() -> Option<u64> {
    let exe = std::env::current_exe().ok()?;
    let bytes = std::fs::read(exe).ok()?;
    let mut h = hasher();
    env!("CARGO_PKG_VERSION").hash(&mut h);
    bytes.hash(&mut h);
    Some(h.finish())
}

/// The key of one robot's module: the generator, the options and every input file.
pub(super) fn key(generator: u64, model: &Model, opts: &EmitOptions) -> Result<String, ModelError> {
    let mut h = hasher();
    generator.hash(&mut h);
    format!("{opts:?}").hash(&mut h);
    for input in &model.provenance().inputs {
        input.path.hash(&mut h);
        Disk.read(&input.path)?.hash(&mut h);
    }
    Ok(format!("{:016x}\n", h.finish()))
}

/// The key file of `module` in `out`.
pub(super) fn key_file(out: &Path, module: &str) -> PathBuf {
    out.join(format!("{module}.key"))
}

/// Whether `out` holds `module`'s generated file and the key it was generated with is `key`.
pub(super) fn is_current(out: &Path, module: &str, key: &str) -> bool {
    out.join(format!("{module}.rs")).is_file()
        && std::fs::read_to_string(key_file(out, module))
            .ok()
            .as_deref()
            == Some(key)
}

/// A hasher with fixed keys, so that keys compare across runs.
fn hasher() -> std::hash::DefaultHasher {
    std::hash::DefaultHasher::new()
}
