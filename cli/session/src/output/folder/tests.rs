//! Output folders: a crafted manifest reaches nothing outside, a refused rerun changes nothing,
//! and a folder holding an input is refused.

use super::*;

/// Every entry below `dir` with its kind and content, sorted: the tree before and after.
fn tree(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        let kind = e.file_type().unwrap();
        if kind.is_symlink() {
            out.push((
                name,
                format!("-> {}", std::fs::read_link(&p).unwrap().display()),
            ));
        } else if kind.is_dir() {
            for (n, c) in tree(&p) {
                out.push((format!("{name}/{n}"), c));
            }
            out.push((name, "dir".into()));
        } else {
            out.push((name, std::fs::read_to_string(&p).unwrap_or_default()));
        }
    }
    out.sort();
    out
}

/// A previous output `parent/run` with `a.csv` and the manifest `manifest`, and `outside.txt`
/// beside it.
fn previous(manifest: &str) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let run = d.path().join("run");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(run.join("a.csv"), "old").unwrap();
    std::fs::write(run.join(MANIFEST), manifest).unwrap();
    std::fs::write(d.path().join("outside.txt"), "mine").unwrap();
    (d, run)
}

fn rerun(run: &Path, inputs: &Inputs) -> Result<Committed, Error> {
    let dir = StagedDir::new(run, inputs)?;
    dir.write("b.csv", "new")?;
    dir.commit()
}

#[test]
fn a_manifest_naming_anything_but_a_plain_name_is_refused_and_nothing_moves() {
    let (d, run) = previous("");
    let outside = d.path().join("outside.txt");
    for bad in [
        "../outside.txt".to_string(),
        outside.display().to_string(),
        "sub/a.csv".into(),
        "./a.csv".into(),
        "..".into(),
        "a.csv/".into(),
    ] {
        std::fs::write(run.join(MANIFEST), format!("a.csv\n{bad}\n")).unwrap();
        let before = tree(d.path());
        let e = rerun(&run, &Inputs::new()).unwrap_err();
        assert!(matches!(e, Error::Manifest { .. }), "{bad}: {e}");
        let msg = e.to_string();
        assert!(msg.contains(MANIFEST) && msg.contains("line 2"), "{msg}");
        assert_eq!(tree(d.path()), before, "{bad}: nothing moved");
    }
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "mine");
}

#[cfg(unix)]
#[test]
fn a_listed_directory_or_symbolic_link_is_refused_before_anything_is_removed() {
    let (d, run) = previous("a.csv\nlink\nsub\n");
    let outside = d.path().join("outside.txt");
    std::os::unix::fs::symlink(&outside, run.join("link")).unwrap();
    let before = tree(d.path());
    let e = rerun(&run, &Inputs::new()).unwrap_err().to_string();
    assert!(
        e.contains("link") && e.contains("not a regular file"),
        "{e}"
    );
    assert_eq!(tree(d.path()), before);
    std::fs::remove_file(run.join("link")).unwrap();
    std::fs::create_dir(run.join("sub")).unwrap();
    std::fs::write(run.join("sub/keep.txt"), "keep").unwrap();
    let before = tree(d.path());
    let e = rerun(&run, &Inputs::new()).unwrap_err().to_string();
    assert!(e.contains("sub") && e.contains("not a regular file"), "{e}");
    assert_eq!(tree(d.path()), before, "the previous output is whole");
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "mine");
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_as_the_folder_or_the_manifest_is_refused() {
    let (d, run) = previous("a.csv\n");
    let link = d.path().join("linked");
    std::os::unix::fs::symlink(&run, &link).unwrap();
    let e = rerun(&link, &Inputs::new()).unwrap_err().to_string();
    assert!(e.contains("symbolic link"), "{e}");
    assert!(run.join("a.csv").is_file());
    std::fs::remove_file(run.join(MANIFEST)).unwrap();
    std::os::unix::fs::symlink(d.path().join("outside.txt"), run.join(MANIFEST)).unwrap();
    let e = rerun(&run, &Inputs::new()).unwrap_err().to_string();
    assert!(
        e.contains(MANIFEST) && e.contains("not a regular file"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(d.path().join("outside.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn a_rerun_replaces_only_the_listed_files_and_leaves_nothing_beside() {
    let (d, run) = previous("a.csv\nnot-there.csv\n");
    let done = rerun(&run, &Inputs::new()).unwrap();
    assert_eq!(done.previous_kept, None);
    assert_eq!(
        tree(d.path()),
        vec![
            ("outside.txt".into(), "mine".into()),
            ("run".into(), "dir".into()),
            ("run/.symdyn-manifest".into(), "b.csv\n".into()),
            ("run/b.csv".into(), "new".into()),
        ]
    );
}

#[test]
fn a_foreign_file_added_while_the_command_runs_refuses_the_commit_whole() {
    let (d, run) = previous("a.csv\n");
    let dir = StagedDir::new(&run, &Inputs::new()).unwrap();
    dir.write("b.csv", "new").unwrap();
    std::fs::write(run.join("notes.txt"), "mine").unwrap();
    let before = tree(d.path());
    let e = dir.commit().unwrap_err();
    assert!(matches!(e, Error::ForeignEntry { .. }), "{e}");
    assert!(e.to_string().contains("notes.txt"), "{e}");
    // The staging folder is gone, the previous output untouched.
    assert_eq!(
        tree(d.path())
            .into_iter()
            .filter(|(n, _)| !n.starts_with(".run.tmp-"))
            .collect::<Vec<_>>(),
        before
            .into_iter()
            .filter(|(n, _)| !n.starts_with(".run.tmp-"))
            .collect::<Vec<_>>()
    );
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 2);
    assert_eq!(std::fs::read_to_string(run.join("a.csv")).unwrap(), "old");
}

#[test]
fn a_folder_holding_an_input_is_refused() {
    let (d, run) = previous("a.csv\n");
    let input = run.join("a.csv");
    let e = rerun(&run, &Inputs::from_paths(&[&input])).unwrap_err();
    assert!(matches!(e, Error::OutputHoldsInput { .. }), "{e}");
    assert!(e.to_string().contains("a.csv"), "{e}");
    assert_eq!(std::fs::read_to_string(&input).unwrap(), "old");
    #[cfg(unix)]
    {
        // A hard link in the folder to an input elsewhere is the input.
        let elsewhere = d.path().join("task.toml");
        std::fs::write(&elsewhere, "task").unwrap();
        std::fs::remove_file(&input).unwrap();
        std::fs::hard_link(&elsewhere, &input).unwrap();
        let e = rerun(&run, &Inputs::from_paths(&[&elsewhere])).unwrap_err();
        assert!(matches!(e, Error::OutputHoldsInput { .. }), "{e}");
        assert!(input.is_file());
    }
}

#[test]
fn an_oversized_or_binary_manifest_is_refused() {
    let (_d, run) = previous("");
    std::fs::write(run.join(MANIFEST), [0xff, 0xfe, b'\n']).unwrap();
    let e = rerun(&run, &Inputs::new()).unwrap_err().to_string();
    assert!(e.contains("UTF-8"), "{e}");
    let big = "a.csv\n".repeat((MAX_MANIFEST_BYTES / 6 + 1) as usize);
    std::fs::write(run.join(MANIFEST), big).unwrap();
    let e = rerun(&run, &Inputs::new()).unwrap_err().to_string();
    assert!(e.contains("larger than"), "{e}");
    assert!(run.join("a.csv").is_file());
}
