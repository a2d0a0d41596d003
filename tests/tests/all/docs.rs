//! The documentation holds together: links resolve, the book lists every page, the README stays
//! a front page, and its examples are code that the workspace compiles or the pytest suite runs.
//!
//! std only: the Markdown is scanned as text (links, images and fenced code blocks), which is
//! all the checks need.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The most lines README.md may have.
const README_MAX_LINES: usize = 200;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every file under `dir`, recursively, sorted.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The Markdown files whose links are checked: README, ARCHITECTURE, CHANGELOG and docs/**.
fn markdown_files() -> Vec<PathBuf> {
    let root = root();
    let mut files: Vec<PathBuf> = ["README.md", "ARCHITECTURE.md", "CHANGELOG.md"]
        .iter()
        .map(|f| root.join(f))
        .collect();
    files.extend(
        files_under(&root.join("docs"))
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "md")),
    );
    files
}

/// A fenced code block: its info string (`rust`, `sh`, …) and its text.
struct Block {
    lang: String,
    text: String,
}

/// The text outside fenced code blocks (blocks replaced by empty lines, so line numbers stay),
/// and the blocks.
fn split_fences(markdown: &str) -> (String, Vec<Block>) {
    let mut prose = String::new();
    let mut blocks = Vec::new();
    let mut current: Option<Block> = None;
    for line in markdown.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") {
            match current.take() {
                Some(block) => blocks.push(block),
                None => {
                    current = Some(Block {
                        lang: trimmed.trim_start_matches('`').trim().to_string(),
                        text: String::new(),
                    })
                }
            }
            prose.push('\n');
        } else if let Some(block) = current.as_mut() {
            block.text.push_str(line);
            block.text.push('\n');
            prose.push('\n');
        } else {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    assert!(current.is_none(), "an unterminated code block");
    (prose, blocks)
}

/// Removes inline code spans (`` `…` ``), whose brackets are not links.
fn strip_inline_code(line: &str) -> String {
    let mut out = String::new();
    let mut in_code = false;
    for c in line.chars() {
        if c == '`' {
            in_code = !in_code;
        } else if !in_code {
            out.push(c);
        }
    }
    out
}

/// The targets of inline links and images, `[text](target)` and `![alt](target)`, with their
/// line numbers (1-based).
fn link_targets(prose: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in prose.lines().enumerate() {
        let line = strip_inline_code(line);
        let mut rest = line.as_str();
        while let Some(pos) = rest.find("](") {
            let after = &rest[pos + 2..];
            let Some(end) = after.find(')') else { break };
            let target = after[..end].trim();
            // `[text](target "title")`: the target is the first word.
            let target = target.split_whitespace().next().unwrap_or("");
            let target = target.trim_start_matches('<').trim_end_matches('>');
            out.push((i + 1, target.to_string()));
            rest = &after[end..];
        }
    }
    out
}

fn is_external(target: &str) -> bool {
    ["http://", "https://", "mailto:"]
        .iter()
        .any(|p| target.starts_with(p))
}

#[test]
fn relative_links_and_images_resolve() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in markdown_files() {
        let (prose, _) = split_fences(&read(&file));
        let dir = file.parent().expect("a file has a folder");
        for (line, target) in link_targets(&prose) {
            if target.is_empty() || is_external(&target) || target.starts_with('#') {
                continue;
            }
            let path = target.split('#').next().expect("split yields one part");
            checked += 1;
            if !dir.join(path).exists() {
                broken.push(format!("{}:{line}: {target}", file.display()));
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} links found: is the scanner broken?"
    );
    assert!(
        broken.is_empty(),
        "links to missing files:\n{}",
        broken.join("\n")
    );
}

#[test]
fn readme_is_a_front_page() {
    let readme = read(&root().join("README.md"));
    let lines = readme.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, at most {README_MAX_LINES}: move the detail into docs/"
    );
}

#[test]
fn summary_lists_every_page_and_pages_use_every_figure() {
    let src = root().join("docs/src");
    let summary = read(&src.join("SUMMARY.md"));
    let listed: BTreeSet<PathBuf> = link_targets(&split_fences(&summary).0)
        .into_iter()
        .map(|(_, t)| src.join(t.split('#').next().expect("one part")))
        .collect();
    // Everything the pages link to or show (figures), resolved to paths.
    let mut referenced = BTreeSet::new();
    let mut unlisted = Vec::new();
    for file in files_under(&src) {
        if file.extension().is_some_and(|e| e == "md") {
            if file.file_name().is_some_and(|n| n == "SUMMARY.md") {
                continue;
            }
            if !listed.contains(&file) {
                unlisted.push(file.display().to_string());
            }
            let dir = file.parent().expect("a folder");
            for (_, t) in link_targets(&split_fences(&read(&file)).0) {
                if !is_external(&t) {
                    let p = dir.join(t.split('#').next().expect("one part"));
                    if let Ok(p) = p.canonicalize() {
                        referenced.insert(p);
                    }
                }
            }
        }
    }
    assert!(
        unlisted.is_empty(),
        "pages missing from docs/src/SUMMARY.md:\n{}",
        unlisted.join("\n")
    );
    for page in &listed {
        assert!(
            page.exists(),
            "SUMMARY.md lists {}, which does not exist",
            page.display()
        );
    }
    let unused: Vec<String> = files_under(&src)
        .into_iter()
        .filter(|f| f.extension().is_none_or(|e| e != "md"))
        .filter(|f| !referenced.contains(&f.canonicalize().expect("exists")))
        .map(|f| f.display().to_string())
        .collect();
    assert!(
        unused.is_empty(),
        "files in docs/src that no page shows or links:\n{}",
        unused.join("\n")
    );
}

/// The subcommands of `symdyn`: the variants of `enum Command` in cli/src/lib.rs, lowercased
/// (clap's default naming; every variant is one word).
fn subcommands() -> BTreeSet<String> {
    let lib = read(&root().join("cli/src/lib.rs"));
    let start = lib
        .find("enum Command {")
        .expect("cli/src/lib.rs has `enum Command`");
    let body = &lib[start + "enum Command {".len()..];
    let mut names = BTreeSet::new();
    let mut depth = 0usize;
    for line in body.lines() {
        let trimmed = line.trim();
        if depth == 0 {
            if trimmed.starts_with('}') {
                break;
            }
            let name: String = trimmed
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            if name.starts_with(|c: char| c.is_ascii_uppercase()) {
                names.insert(name.to_lowercase());
            }
        }
        for c in trimmed.chars() {
            match c {
                '{' => depth += 1,
                '}' => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
    }
    names
}

#[test]
fn subcommand_list_is_read() {
    let names = subcommands();
    for expected in [
        "robots",
        "generate",
        "stats",
        "eval",
        "bench",
        "simulate",
        "reproduce",
        "sweep",
        "robustness",
        "identify",
        "excite",
        "measure",
    ] {
        assert!(
            names.contains(expected),
            "`{expected}` not found in {names:?}"
        );
    }
}

/// The word after `symdyn ` or `--bin symdyn -- ` in a shell line, if any.
fn invoked_subcommands(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let words: Vec<&str> = line.split_whitespace().collect();
    for (i, w) in words.iter().enumerate() {
        let next = if *w == "symdyn" || w.ends_with("/symdyn") {
            // `--bin symdyn -- sub` or `symdyn sub`
            match words.get(i + 1) {
                Some(&"--") => words.get(i + 2),
                other => other,
            }
        } else {
            None
        };
        if let Some(sub) = next {
            out.push(sub.to_string());
        }
    }
    out
}

#[test]
fn readme_commands_exist() {
    let known = subcommands();
    let (_, blocks) = split_fences(&read(&root().join("README.md")));
    let mut seen = 0;
    let mut unknown = Vec::new();
    for block in blocks
        .iter()
        .filter(|b| b.lang == "sh" || b.lang == "console")
    {
        for line in block.text.lines() {
            let line = line.split('#').next().expect("one part");
            for sub in invoked_subcommands(line) {
                seen += 1;
                if !known.contains(&sub) {
                    unknown.push(format!("`{}`: `{sub}`", line.trim()));
                }
            }
        }
    }
    assert!(
        seen >= 2,
        "the README's shell blocks name {seen} symdyn commands"
    );
    assert!(
        unknown.is_empty(),
        "README names unknown subcommands (known: {known:?}):\n{}",
        unknown.join("\n")
    );
}

fn normalize(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Every ```rust block of the README is the text (whitespace aside) of a file of the downstream
/// example crate, which `cargo build --workspace` and the tests compile.
#[test]
fn readme_rust_examples_are_compiled_code() {
    let root = root();
    let sources: Vec<(PathBuf, String)> = [
        "examples/downstream/build.rs",
        "examples/downstream/src/lib.rs",
    ]
    .iter()
    .map(|f| (root.join(f), normalize(&read(&root.join(f)))))
    .collect();
    let (_, blocks) = split_fences(&read(&root.join("README.md")));
    let rust: Vec<&Block> = blocks.iter().filter(|b| b.lang == "rust").collect();
    assert!(!rust.is_empty(), "the README has no Rust example");
    for block in rust {
        let text = normalize(&block.text);
        assert!(
            sources.iter().any(|(_, s)| s.contains(&text)),
            "this README Rust block is not in examples/downstream/{{build.rs,src/lib.rs}}, so \
             nothing compiles it:\n{}",
            block.text
        );
    }
}

/// The attribute calls of a Python block (`.name(`), e.g. `symdyn.Robot(`, `.mass_matrix(`.
fn python_calls(code: &str) -> BTreeSet<String> {
    let mut calls = BTreeSet::new();
    for line in code.lines() {
        let line = line.split('#').next().expect("one part");
        let bytes = line.as_bytes();
        for (i, _) in line.match_indices('.') {
            let name: String = line[i + 1..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let after = i + 1 + name.len();
            if !name.is_empty()
                && !name.starts_with(|c: char| c.is_ascii_digit())
                && bytes.get(after) == Some(&b'(')
            {
                calls.insert(name);
            }
        }
    }
    calls
}

/// Every call of the README's Python example is one the pytest suite (python/tests/, run by
/// `cargo test --workspace` through tests/tests/all/python.rs) makes too.
#[test]
fn readme_python_example_calls_are_tested() {
    let root = root();
    let tests: String = files_under(&root.join("python/tests"))
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "py"))
        .map(|p| read(&p))
        .collect();
    let tested = python_calls(&tests);
    let (_, blocks) = split_fences(&read(&root.join("README.md")));
    let python: Vec<&Block> = blocks.iter().filter(|b| b.lang == "python").collect();
    assert!(!python.is_empty(), "the README has no Python example");
    for block in python {
        let calls = python_calls(&block.text);
        assert!(
            calls.contains("Robot"),
            "the example opens no robot: {calls:?}"
        );
        let untested: Vec<&String> = calls.difference(&tested).collect();
        assert!(
            untested.is_empty(),
            "the README's Python example calls {untested:?}, which python/tests/ never calls"
        );
    }
}

#[test]
fn scanners_work() {
    let (prose, blocks) =
        split_fences("a [x](y.md#z) `[no](link)`\n```sh\nsymdyn stats r\n```\n![i](f.svg)\n");
    assert_eq!(
        link_targets(&prose),
        vec![(1, "y.md#z".to_string()), (5, "f.svg".to_string())]
    );
    assert_eq!(blocks.len(), 1);
    assert_eq!(
        invoked_subcommands("cargo run --release --bin symdyn -- reproduce --out out"),
        ["reproduce"]
    );
    assert_eq!(invoked_subcommands("symdyn eval baxter_left"), ["eval"]);
    assert!(invoked_subcommands("cargo test --workspace").is_empty());
    assert_eq!(
        python_calls("r = symdyn.Robot(\"x\").mass_matrix(q)  # .no(")
            .into_iter()
            .collect::<Vec<_>>(),
        ["Robot", "mass_matrix"]
    );
}
