//! The crate graph of ARCHITECTURE.md holds: the no_std runtime, the controller, the
//! experiments and identification never depend on the code emitter (syn, quote, prettyplease)
//! or on the generator; identify depends on the runtime and the model, the model on the
//! runtime only.

use std::process::Command;

/// Normal (non-dev, non-build) dependencies of `package` that are linked into it, as
/// `cargo tree` prints them: proc-macro crates (serde_derive, thiserror-impl, which use syn
/// at compile time only) are left out, the emitter (syn, quote, prettyplease as libraries) is not.
fn tree(package: &str, features: &[&str]) -> String {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(symdyn_test_support::workspace_root()).args([
        "tree",
        "--offline",
        "-e",
        "normal,no-proc-macro",
        "--prefix",
        "none",
        "-p",
        package,
    ]);
    for f in features {
        c.args(["--features", f]);
    }
    let out = c.output().expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree -p {package} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

fn crates(tree: &str) -> Vec<&str> {
    tree.lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect()
}

#[test]
fn run_time_crates_do_not_depend_on_the_emitter() {
    // The check sees the emitter where it is, so it can fail.
    let g = tree("symdyn-codegen", &[]);
    assert!(
        crates(&g).contains(&"syn") && crates(&g).contains(&"prettyplease"),
        "{g}"
    );
    for (package, features) in [
        ("symdyn-runtime", &[][..]),
        ("symdyn-runtime", &["nalgebra"][..]),
        ("symdyn-generated", &[][..]),
        ("symdyn-controller", &["numeric"][..]),
        ("symdyn-experiments", &["numeric"][..]),
        ("symdyn-identify", &[][..]),
    ] {
        let t = tree(package, features);
        let names = crates(&t);
        assert!(
            names.contains(&package),
            "{package}: unexpected cargo tree output:\n{t}"
        );
        for banned in [
            "syn",
            "quote",
            "prettyplease",
            "proc-macro2",
            "symdyn-codegen",
        ] {
            assert!(
                !names.contains(&banned),
                "{package} {features:?} depends on {banned}:\n{t}"
            );
        }
    }
}

#[test]
fn the_runtime_depends_on_no_symdyn_crate_and_the_model_emits_nothing() {
    let t = tree("symdyn-runtime", &["nalgebra"]);
    let own: Vec<&str> = crates(&t)
        .into_iter()
        .filter(|c| c.starts_with("symdyn") && *c != "symdyn-runtime")
        .collect();
    assert!(own.is_empty(), "symdyn-runtime depends on {own:?}");
    let m = tree("symdyn-model", &[]);
    for banned in ["syn", "quote", "prettyplease", "symdyn-codegen"] {
        assert!(
            !crates(&m).contains(&banned),
            "symdyn-model depends on {banned}"
        );
    }
}

#[test]
fn the_session_and_the_python_package_link_no_command_line_crates() {
    // The check sees the command line's crates where they are, so it can fail.
    let cli = tree("symdyn", &[]);
    assert!(
        crates(&cli).contains(&"clap") && crates(&cli).contains(&"plotters"),
        "{cli}"
    );
    for package in ["symdyn-session", "symdyn-python"] {
        let t = tree(package, &[]);
        let names = crates(&t);
        assert!(
            names.contains(&package),
            "{package}: unexpected cargo tree output:\n{t}"
        );
        for banned in ["clap", "plotters", "indicatif", "ctrlc", "symdyn"] {
            assert!(
                !names.contains(&banned),
                "{package} depends on {banned}:\n{t}"
            );
        }
    }
}

/// The symdyn crates `package` depends on (normal dependencies, itself left out).
fn own_dependencies(package: &str) -> Vec<String> {
    let t = tree(package, &[]);
    let mut own: Vec<String> = crates(&t)
        .into_iter()
        .filter(|c| c.starts_with("symdyn") && *c != package)
        .map(str::to_string)
        .collect();
    own.sort();
    own.dedup();
    own
}

#[test]
fn identify_depends_on_the_runtime_and_the_model_only() {
    // ARCHITECTURE.md: the runtime, and symdyn-model for the robot-file writer and the
    // numeric-reference measurements.
    assert_eq!(
        own_dependencies("symdyn-identify"),
        ["symdyn-model", "symdyn-runtime"],
    );
}

#[test]
fn the_model_depends_on_the_runtime_only() {
    // ARCHITECTURE.md: the model uses the runtime's seeded generator, nothing else of symdyn.
    assert_eq!(own_dependencies("symdyn-model"), ["symdyn-runtime"]);
}
