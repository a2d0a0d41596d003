//! Existing trees and manifest contents → `symdyn_session::output::StagedDir` (the output
//! folder of `simulate`, `reproduce` and `sweep`): the target folder is absent or holds
//! fuzzed entries (files, folders, symbolic links and hard links to files outside, an input of
//! the run) and a fuzzed `.symdyn-manifest` (lines naming entries, `../x`, absolute paths,
//! arbitrary bytes). Whatever the tree, nothing outside the folder changes; a refused or
//! dropped run changes nothing at all; a rerun succeeds exactly when the folder holds only
//! regular files its manifest lists by plain name, and then leaves only the new output.
#![no_main]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use symdyn_session::output::{Inputs, MANIFEST, StagedDir};

/// What is at a path of the tree: a file's bytes, a folder, or a link's target.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Node {
    File(Vec<u8>),
    Dir,
    Link(PathBuf),
}

/// Every node below `dir`, by path relative to it (symbolic links never followed).
fn snapshot(dir: &Path, prefix: &str, out: &mut BTreeMap<String, Node>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = format!("{prefix}{}", e.file_name().to_string_lossy());
        let path = e.path();
        let kind = e.file_type().unwrap();
        if kind.is_symlink() {
            out.insert(name, Node::Link(std::fs::read_link(&path).unwrap()));
        } else if kind.is_dir() {
            snapshot(&path, &format!("{name}/"), out);
            out.insert(name, Node::Dir);
        } else {
            out.insert(name, Node::File(std::fs::read(&path).unwrap_or_default()));
        }
    }
}

fn tree(root: &Path) -> BTreeMap<String, Node> {
    let mut t = BTreeMap::new();
    snapshot(root, "", &mut t);
    t
}

/// An entry name: one of symdyn's, a tricky one, or fuzzed (a valid single name).
fn name(u: &mut Unstructured) -> Result<String> {
    const NAMES: [&str; 8] = [
        "simulation.csv",
        "summary.json",
        "notes.txt",
        "..x",
        "a b",
        ".hidden",
        "sub",
        "errors.svg",
    ];
    if u.ratio(3, 4)? {
        return Ok(u.choose(&NAMES)?.to_string());
    }
    let s: String = u.arbitrary()?;
    let s: String = s
        .chars()
        .filter(|c| *c != '/' && *c != '\0')
        .take(40)
        .collect();
    Ok(match s.as_str() {
        "" | "." | ".." | MANIFEST => "x".into(),
        _ => s,
    })
}

/// A manifest line: an entry's name, a path reaching outside, or fuzzed text.
fn line(u: &mut Unstructured, entries: &[String], root: &Path) -> Result<String> {
    Ok(match u.int_in_range(0..=7)? {
        0 | 1 if !entries.is_empty() => u.choose(entries)?.clone(),
        2 => "../outside.txt".into(),
        3 => root.join("outside.txt").display().to_string(),
        4 => "../keep/kept.txt".into(),
        5 => format!("{}/x", u.choose(&["sub", ".", ".."])?),
        6 => "input.toml".into(),
        _ => u.arbitrary::<String>()?.replace('\n', ""),
    })
}

/// Whether `line` is a plain file name (the oracle, written independently of the session).
fn plain(line: &str) -> bool {
    !line.contains('/') && line != "." && line != ".."
}

/// Whether a manifest of `bytes` is one a rerun may trust and lists every entry of `names`.
fn lists_all(bytes: &[u8], names: &[String]) -> bool {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return false;
    };
    let listed: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
    listed.iter().all(|l| plain(l)) && names.iter().all(|n| listed.contains(&n.as_str()))
}

struct Case {
    /// The run is dropped before its commit.
    drop_early: bool,
}

/// Builds the tree under `root` from `u`; returns the case and whether a rerun must succeed.
fn build(u: &mut Unstructured, root: &Path, target: &Path) -> Result<(Case, bool)> {
    let outside = root.join("outside.txt");
    std::fs::write(&outside, b"outside").unwrap();
    std::fs::create_dir(root.join("keep")).unwrap();
    std::fs::write(root.join("keep/kept.txt"), b"kept").unwrap();
    let input = root.join("input.toml");
    std::fs::write(&input, b"input").unwrap();
    let case = Case {
        drop_early: u.ratio(1, 8)?,
    };
    if u.ratio(1, 6)? {
        return Ok((case, true));
    }
    std::fs::create_dir(target).unwrap();
    let mut ok = true;
    let mut names = Vec::new();
    let mut regular = Vec::new();
    for _ in 0..u.int_in_range(0..=5)? {
        let n = name(u)?;
        if names.contains(&n) {
            continue;
        }
        let p = target.join(&n);
        let file = match u.int_in_range(0..=5)? {
            0 | 1 => {
                let len = u.int_in_range(0..=8)?;
                if std::fs::write(&p, u.bytes(len)?).is_err() {
                    continue;
                }
                true
            }
            2 => {
                std::fs::create_dir(&p).unwrap();
                std::fs::write(p.join("inner.txt"), b"inner").unwrap();
                false
            }
            3 => {
                let to = if u.arbitrary()? {
                    &outside
                } else {
                    &root.join("keep")
                };
                std::os::unix::fs::symlink(to, &p).unwrap();
                false
            }
            4 => {
                std::fs::hard_link(&outside, &p).unwrap();
                true
            }
            _ => {
                // A hard link to the run's input: the folder holds an input.
                std::fs::hard_link(&input, &p).unwrap();
                ok = false;
                true
            }
        };
        if file {
            regular.push(n.clone());
        } else {
            ok = false;
        }
        names.push(n);
    }
    match u.int_in_range(0..=5)? {
        0 => {
            // No manifest: only an empty folder may be replaced.
            ok &= names.is_empty();
        }
        1 => {
            std::os::unix::fs::symlink(&outside, target.join(MANIFEST)).unwrap();
            ok = false;
        }
        2 => {
            let len = u.int_in_range(0..=64)?;
            let bytes = u.bytes(len)?.to_vec();
            ok &= lists_all(&bytes, &names);
            std::fs::write(target.join(MANIFEST), bytes).unwrap();
        }
        _ => {
            let mut lines: Vec<String> = Vec::new();
            // Usually every entry is listed, so that the bad lines are what is tested.
            if u.ratio(3, 4)? {
                lines.extend(names.iter().cloned());
            }
            for _ in 0..u.int_in_range(0..=3)? {
                lines.push(line(u, &names, root)?);
            }
            let text = lines.join("\n") + "\n";
            ok &= lists_all(text.as_bytes(), &names);
            std::fs::write(target.join(MANIFEST), text).unwrap();
        }
    }
    Ok((case, ok))
}

fuzz_target!(|data: &[u8]| {
    let root = std::env::temp_dir().join(format!("symdyn-fuzz-output-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let target = root.join("run");
    let mut u = Unstructured::new(data);
    let Ok((case, expect_ok)) = build(&mut u, &root, &target) else {
        return;
    };
    let inputs = Inputs::from_paths(&[&root.join("input.toml")]);
    let before = tree(&root);
    let result = StagedDir::new(&target, &inputs).and_then(|dir| {
        dir.write("new.csv", "new")?;
        if case.drop_early {
            return Ok(None);
        }
        dir.commit().map(Some)
    });
    let after = tree(&root);
    // Outside the folder, nothing ever changes.
    assert_eq!(std::fs::read(root.join("outside.txt")).unwrap(), b"outside");
    assert_eq!(std::fs::read(root.join("keep/kept.txt")).unwrap(), b"kept");
    assert_eq!(std::fs::read(root.join("input.toml")).unwrap(), b"input");
    let outside = |t: &BTreeMap<String, Node>| -> Vec<(String, Node)> {
        t.iter()
            .filter(|(k, _)| *k != "run" && !k.starts_with("run/"))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    };
    assert_eq!(
        outside(&after),
        outside(&before),
        "nothing beside the folder changed"
    );
    match result {
        Err(e) => {
            assert!(!expect_ok, "refused a folder that may be replaced: {e}");
            assert!(
                e.to_string().contains("run"),
                "the message names the folder: {e}"
            );
            assert_eq!(after, before, "a refused run changes nothing");
        }
        Ok(None) => assert_eq!(after, before, "a dropped run changes nothing"),
        Ok(Some(done)) => {
            assert!(
                expect_ok,
                "replaced a folder that must be refused: {before:?}"
            );
            assert_eq!(done.previous_kept, None);
            let run: Vec<(String, Node)> = after
                .iter()
                .filter(|(k, _)| k.starts_with("run/"))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            assert_eq!(
                run,
                vec![
                    (format!("run/{MANIFEST}"), Node::File(b"new.csv\n".to_vec())),
                    ("run/new.csv".into(), Node::File(b"new".to_vec())),
                ]
            );
        }
    }
});
