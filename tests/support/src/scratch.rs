//! Temporary folders that tests write into, removed when the test ends.
//!
//! Each test used to build its own `temp_dir()/symdyn-…-<pid>` path and leave it behind, so every
//! run of the suite left gigabytes in `/tmp` (a copied 230 MB binary per run of one CLI test
//! alone) until the disk filled. A [`Scratch`] is removed when it is dropped, including when
//! the test fails by panicking, because unwinding drops it.

use std::ops::Deref;
use std::path::Path;

/// A fresh, empty folder under the system's temporary folder, unique to this call (two tests
/// with the same tag get different folders), removed with everything in it when dropped.
///
/// It dereferences to a [`Path`], so `scratch.join("x")` and `&*scratch` work where a path did.
#[derive(Debug)]
pub struct Scratch(tempfile::TempDir);

impl Scratch {
    /// A new folder whose name starts with `symdyn-<tag>-`, so a leftover (from a killed test
    /// process) says which test made it.
    ///
    /// # Panics
    /// When the temporary folder cannot be created: a test cannot run without it.
    pub fn new(tag: &str) -> Scratch {
        let dir = tempfile::Builder::new()
            .prefix(&format!("symdyn-{tag}-"))
            .tempdir()
            .unwrap_or_else(|e| panic!("cannot create a temporary folder for {tag}: {e}"));
        Scratch(dir)
    }

    /// The folder's path.
    pub fn path(&self) -> &Path {
        self.0.path()
    }
}

impl Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

#[cfg(test)]
mod tests {
    use super::Scratch;

    #[test]
    fn a_scratch_folder_is_empty_unique_and_removed_on_drop() {
        let a = Scratch::new("unit");
        let b = Scratch::new("unit");
        assert_ne!(a.path(), b.path());
        assert_eq!(std::fs::read_dir(&a).unwrap().count(), 0);
        std::fs::create_dir_all(a.join("x/y")).unwrap();
        std::fs::write(a.join("x/y/z.txt"), "z").unwrap();
        let kept = a.path().to_path_buf();
        drop(a);
        assert!(!kept.exists(), "{} was left behind", kept.display());
        assert!(b.exists());
    }

    #[test]
    fn a_panicking_test_still_removes_its_folder() {
        let kept = std::panic::catch_unwind(|| {
            let s = Scratch::new("unwind");
            let p = s.path().to_path_buf();
            std::fs::write(s.join("f"), "f").unwrap();
            std::panic::panic_any(p);
        })
        .unwrap_err()
        .downcast::<std::path::PathBuf>()
        .unwrap();
        assert!(!kept.exists(), "{} was left behind", kept.display());
    }
}
