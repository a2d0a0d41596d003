//! Running the `symdyn` binary from the tests: the workspace root, the command, its output,
//! refusals, JSON numbers and temporary folders. Every module uses a part of them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
pub use symdyn_test_support::Scratch;

/// The workspace root (the binary runs there, so relative robot paths work).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs `symdyn args…` in the workspace root.
pub fn symdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run symdyn")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Bytes (an output stream) as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Asserts that `o` is a usage error (exit status 2, no panic) whose message holds `needles`.
#[track_caller]
pub fn refused(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
}

/// Runs a short `simulate --out` for each bad set of `flags` and asserts each is refused naming
/// its needle, with nothing written in a fresh folder tagged `tag`.
#[track_caller]
pub fn simulate_refuses_and_writes_nothing(tag: &str, cases: &[(&[&str], &str)]) {
    let d = temp(tag);
    let out = d.join("a/run");
    let o = out.to_str().unwrap();
    for (flags, needle) in cases {
        let mut a = vec![
            "simulate",
            "--delay",
            "0.1",
            "--duration",
            "0.3",
            "--out",
            o,
        ];
        a.extend_from_slice(flags);
        refused(&symdyn(&a), &[needle]);
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
}

/// Every number of a JSON value (nested arrays flattened, row-major).
pub fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        x => vec![x.as_f64().expect("number")],
    }
}

/// A fresh, empty temporary folder for one test (its own even if another test of the binary
/// uses the same tag), removed with its contents when the returned value is dropped.
pub fn temp(tag: &str) -> Scratch {
    Scratch::new(&format!("cli-{tag}"))
}
