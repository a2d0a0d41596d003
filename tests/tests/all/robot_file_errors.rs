//! Bad robot files are rejected with an error (never a panic) naming the file, the link and
//! the field at fault; `Builder` on a bad file writes nothing.

use std::path::Path;

use symdyn_model::{MAX_DOF, ModelError, load_robot_file, parse_robot_str};
use symdyn_test_support::Scratch;
use symdyn_tests::PLANAR_TOML;

const FILE: &str = "bad_arm.toml";

/// Parses `text` (under a catch_unwind: a panic fails the test with a clear message).
fn parse(text: &str) -> Result<symdyn_model::Model, ModelError> {
    let t = text.to_string();
    std::panic::catch_unwind(move || parse_robot_str(FILE, Path::new("."), &t))
        .expect("parser panicked")
}

/// Expects an error whose message contains every one of `needles`.
#[track_caller]
fn expect_err(case: &str, text: &str, needles: &[&str]) -> String {
    let msg = match parse(text) {
        Ok(_) => panic!("{case}: accepted a bad robot file:\n{text}"),
        Err(e) => e.to_string(),
    };
    let missing: Vec<&&str> = [&FILE]
        .into_iter()
        .chain(needles)
        .filter(|n| !msg.contains(**n))
        .collect();
    assert!(
        missing.is_empty(),
        "{case}: message does not mention {missing:?}:\n{msg}"
    );
    msg
}

/// The planar arm with the second link's `key = ...` line replaced (or removed if `None`).
fn with_link2(key: &str, line: Option<&str>) -> String {
    let (head, tail) = PLANAR_TOML.split_at(PLANAR_TOML.find("joint = \"elbow\"").unwrap());
    let mut out = String::from(head);
    let mut done = false;
    for l in tail.lines() {
        if !done && l.starts_with(&format!("{key} =")) {
            done = true;
            if let Some(r) = line {
                out.push_str(r);
                out.push('\n');
            }
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    assert!(done, "no `{key}` in link 2");
    out
}

fn top(key: &str, line: Option<&str>) -> String {
    let mut out = String::new();
    let mut done = false;
    for l in PLANAR_TOML.lines() {
        if !done && l.starts_with(&format!("{key} =")) {
            done = true;
            if let Some(r) = line {
                out.push_str(r);
                out.push('\n');
            }
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    assert!(done);
    out
}

#[test]
fn the_base_file_is_valid() {
    parse(PLANAR_TOML).unwrap();
}

#[test]
fn unknown_keys() {
    let t = PLANAR_TOML.replacen("convention =", "colour = \"red\"\nconvention =", 1);
    expect_err("unknown top-level key", &t, &["colour"]);
    let t = with_link2("mass", Some("mass = 1.5\nfriction = 0.1"));
    expect_err("unknown link key", &t, &["friction", "line 34"]);
    let t = with_link2(
        "limits",
        Some("limits = { position = [-2.5, 2.5], velocity = 2.0, effort = 20.0, jerk = 1.0 }"),
    );
    expect_err("unknown limits key", &t, &["jerk", "line 36"]);
}

#[test]
fn missing_fields() {
    expect_err(
        "missing top-level gravity",
        &top("gravity", None),
        &["gravity"],
    );
    expect_err(
        "missing link mass",
        &with_link2("mass", None),
        &["mass", "line 26"],
    );
    expect_err(
        "missing link inertia",
        &with_link2("inertia", None),
        &["inertia", "line 26"],
    );
}

#[test]
fn wrong_types() {
    expect_err(
        "string mass",
        &with_link2("mass", Some("mass = \"heavy\"")),
        &["mass", "line 33"],
    );
    expect_err(
        "com of 2",
        &with_link2("com", Some("com = [0.0, 0.0]")),
        &["com", "line 34"],
    );
    expect_err(
        "name not a string",
        &top("name", Some("name = 3")),
        &["name"],
    );
}

/// Errors from the TOML/serde layer (unknown keys in a link, missing link fields, wrong types)
/// name the link too, like every validation error.
#[test]
fn serde_level_errors_name_the_link() {
    let cases = [
        (
            "unknown link key",
            with_link2("mass", Some("mass = 1.5\nfriction = 0.1")),
        ),
        ("missing link mass", with_link2("mass", None)),
        ("string mass", with_link2("mass", Some("mass = \"heavy\""))),
    ];
    for (case, t) in cases {
        expect_err(case, &t, &["link 2", "elbow"]);
    }
}

#[test]
fn non_finite_numbers() {
    expect_err(
        "nan mass",
        &with_link2("mass", Some("mass = nan")),
        &["mass", "link 2", "elbow"],
    );
    expect_err(
        "inf a",
        &with_link2("a", Some("a = inf")),
        &["`a`", "link 2", "elbow"],
    );
    expect_err(
        "nan com",
        &with_link2("com", Some("com = [-0.35, nan, 0.0]")),
        &["com[1]", "link 2", "elbow"],
    );
    expect_err(
        "inf inertia",
        &with_link2(
            "inertia",
            Some("inertia = [[0.005, 0.0, 0.0], [0.0, inf, 0.0], [0.0, 0.0, 0.05]]"),
        ),
        &["inertia[1][1]", "link 2", "elbow"],
    );
    expect_err(
        "nan limit",
        &with_link2(
            "limits",
            Some("limits = { position = [nan, 2.5], velocity = 2.0, effort = 20.0 }"),
        ),
        &["limits.position", "link 2", "elbow"],
    );
    expect_err(
        "inf gravity",
        &top("gravity", Some("gravity = [0.0, -inf, 0.0]")),
        &["gravity[1]"],
    );
}

#[test]
fn bad_inertial_parameters() {
    expect_err(
        "negative mass",
        &with_link2("mass", Some("mass = -1.5")),
        &["mass", "link 2", "elbow", "negative"],
    );
    expect_err(
        "asymmetric inertia",
        &with_link2(
            "inertia",
            Some("inertia = [[0.005, 0.001, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]"),
        ),
        &["inertia", "link 2", "elbow", "symmetric"],
    );
    expect_err(
        "not PSD",
        &with_link2(
            "inertia",
            Some("inertia = [[0.005, 0.0, 0.0], [0.0, -0.05, 0.0], [0.0, 0.0, 0.05]]"),
        ),
        &["inertia", "link 2", "elbow", "positive semi-definite"],
    );
    // Unusual but possible: a warning, and an error only with `strict = true`.
    let triangle = with_link2(
        "inertia",
        Some("inertia = [[0.2, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]"),
    );
    let m = parse(&triangle).expect("a warning, not an error");
    assert!(m.warnings()[0].to_string().contains("triangle"));
    expect_err(
        "triangle inequality with strict",
        &format!("strict = true\n{triangle}"),
        &["inertia", "elbow", "triangle", "strict = true"],
    );
}

#[test]
fn bad_structure() {
    let zero = PLANAR_TOML.split("[[link]]").next().unwrap().to_string();
    expect_err("zero links", &zero, &["no links"]);
    expect_err(
        "unsupported joint type",
        &with_link2("type", Some("type = \"spherical\"")),
        &["type", "link 2", "elbow", "spherical"],
    );
    expect_err(
        "unknown convention",
        &top("convention", Some("convention = \"craig\"")),
        &["convention", "craig"],
    );
    let dup = with_link2("joint", Some("joint = \"shoulder\""));
    let dup = dup.replacen("joint = \"elbow\"", "joint = \"shoulder\"", 1);
    expect_err(
        "duplicate joint names",
        &dup,
        &["joint", "shoulder", "duplicate"],
    );
    expect_err(
        "bad robot name",
        &top("name", Some("name = \"2arm\"")),
        &["name", "2arm"],
    );
}

#[test]
fn too_many_joints() {
    let (head, link) = PLANAR_TOML.split_at(PLANAR_TOML.find("[[link]]").unwrap());
    let link1 = &link[..link[1..].find("[[link]]").unwrap() + 1];
    let mut t = head.to_string();
    for i in 0..=MAX_DOF {
        t.push_str(&link1.replace("joint = \"shoulder\"", &format!("joint = \"j{i}\"")));
    }
    let msg = expect_err(
        "too many joints",
        &t,
        &[&(MAX_DOF + 1).to_string(), &MAX_DOF.to_string()],
    );
    assert!(msg.contains("exceed"), "{msg}");
}

#[test]
fn massless_tail_is_a_singular_mass_matrix() {
    // Loads (M, C, G and inverse dynamics exist) without forward dynamics, naming the joint.
    let t = with_link2("mass", Some("mass = 0.0"));
    let t = t.replace(
        "inertia = [[0.005, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]",
        "inertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
    );
    let m = parse(&t).expect("singular, not invalid");
    let why = m.singularity().expect("no forward dynamics").to_string();
    assert!(why.contains("elbow") && why.contains("armature"), "{why}");
}

#[test]
fn bad_limits() {
    expect_err(
        "lower > upper",
        &with_link2(
            "limits",
            Some("limits = { position = [2.5, -2.5], velocity = 2.0, effort = 20.0 }"),
        ),
        &["limits.position", "joint 2 (elbow)"],
    );
    expect_err(
        "zero velocity",
        &with_link2(
            "limits",
            Some("limits = { position = [-2.5, 2.5], velocity = 0.0, effort = 20.0 }"),
        ),
        &["limits.velocity", "elbow"],
    );
    expect_err(
        "negative effort",
        &with_link2(
            "limits",
            Some("limits = { position = [-2.5, 2.5], velocity = 2.0, effort = -1.0 }"),
        ),
        &["limits.effort", "elbow"],
    );
}

#[test]
fn invalid_toml_and_missing_file() {
    expect_err("not TOML", "name = \"x\"\n[[link]\n", &[]);
    let e = load_robot_file(Path::new("/nonexistent/arm.toml")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/arm.toml"), "{e}");
}

fn temp_dir(tag: &str) -> Scratch {
    Scratch::new(&format!("tests-{tag}"))
}

/// A load through the file system names the path.
#[test]
fn file_errors_name_the_path() {
    let d = temp_dir("path");
    let f = d.join("neg_mass.toml");
    std::fs::write(&f, with_link2("mass", Some("mass = -1.0"))).unwrap();
    let e = load_robot_file(&f).unwrap_err().to_string();
    assert!(
        e.contains(&f.display().to_string()) && e.contains("mass") && e.contains("elbow"),
        "{e}"
    );
}

/// `Builder` with one good and one bad robot writes nothing at all to its out_dir.
#[test]
fn builder_on_a_bad_file_writes_nothing() {
    let d = temp_dir("builder");
    let robots = d.join("robots");
    let out = d.join("out");
    std::fs::create_dir_all(&robots).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(robots.join("a_good.toml"), PLANAR_TOML).unwrap();
    std::fs::write(
        robots.join("b_bad.toml"),
        with_link2("mass", Some("mass = -1.0")).replace("planar_two_link", "bad"),
    )
    .unwrap();
    let r = symdyn_codegen::Builder::new()
        .cargo_directives(false)
        .out_dir(&out)
        .robot_dir(&robots)
        .unwrap()
        .generate();
    let e = r.expect_err("bad robot accepted").to_string();
    assert!(e.contains("b_bad.toml") && e.contains("mass"), "{e}");
    let written: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert!(written.is_empty(), "Builder wrote {written:?}");
    // Sanity: the same builder with only the good file writes.
    std::fs::remove_file(robots.join("b_bad.toml")).unwrap();
    symdyn_codegen::Builder::new()
        .cargo_directives(false)
        .out_dir(&out)
        .robot_dir(&robots)
        .unwrap()
        .generate()
        .unwrap();
    assert!(out.join("robots.rs").is_file() && out.join("planar_two_link.rs").is_file());
}

/// The exact message for `text`.
#[track_caller]
fn message(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted a bad robot file:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn arrays_that_are_too_long_are_errors_not_truncated() {
    // serde's fixed-size arrays ignore extra entries; every one must be an error.
    assert_eq!(
        message(&top("gravity", Some("gravity = [0, 0, -9.81, 1000]"))),
        "bad_arm.toml: robot: field `gravity`: expected 3 values, found 4 (line 12)"
    );
    assert_eq!(
        message(&with_link2("com", Some("com = [-0.35, 0.0, 0.0, 7.0]"))),
        "bad_arm.toml: link 2 (elbow): field `com`: expected 3 values, found 4 (line 34)"
    );
    assert_eq!(
        message(&with_link2(
            "limits",
            Some("limits = { position = [-2.5, 2.5, 9.0], velocity = 2.0, effort = 20.0 }")
        )),
        "bad_arm.toml: link 2 (elbow): field `limits.position`: expected 2 values, found 3 (line 36)"
    );
    assert_eq!(
        message(&with_link2(
            "inertia",
            Some("inertia = [[0.005, 0.0, 0.0], [0.0, 0.05, 0.0, 1.0], [0.0, 0.0, 0.05]]")
        )),
        "bad_arm.toml: link 2 (elbow): field `inertia[1]`: expected 3 values, found 4 (line 35)"
    );
    assert_eq!(
        message(&with_link2(
            "inertia",
            Some(
                "inertia = [[0.005, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05], [0.0, 0.0, 0.0]]"
            )
        )),
        "bad_arm.toml: link 2 (elbow): field `inertia`: expected 3 rows, found 4 (line 35)"
    );
    // Too short is the same error.
    assert_eq!(
        message(&with_link2("com", Some("com = [0.0, 0.0]"))),
        "bad_arm.toml: link 2 (elbow): field `com`: expected 3 values, found 2 (line 34)"
    );
}

#[test]
fn robot_names_that_clash_with_rust_or_generated_items_are_rejected() {
    let named = |n: &str| message(&top("name", Some(&format!("name = \"{n}\""))));
    let prefix = "bad_arm.toml: robot: field `name`: ";
    for kw in [
        "fn", "type", "match", "async", "super", "crate", "dyn", "_", "Self", "self",
    ] {
        assert_eq!(
            named(kw),
            format!("{prefix}`{kw}` cannot name a generated robot: it is a Rust keyword"),
        );
    }
    for item in [
        "math",
        "robot",
        "Robot",
        "ROBOTS",
        "Dynamics",
        "JointLimits",
        "AnyRobot",
    ] {
        assert_eq!(
            named(item),
            format!(
                "{prefix}`{item}` cannot name a generated robot: it collides with the generated \
                 item `{item}` beside the robot modules"
            ),
        );
    }
    // The type of robot `DOF` would be `DOF`, beside the constant `DOF` in its module.
    for (name, ty) in [
        ("DOF", "DOF"),
        ("GRAVITY", "GRAVITY"),
        ("LIMITS", "LIMITS"),
        ("D_O_F", "DOF"),
        ("robots", "Robots"),
    ] {
        if ty == "Robots" {
            // `robots` → `Robots` clashes with nothing: accepted.
            assert!(parse(&top("name", Some(&format!("name = \"{name}\"")))).is_ok());
            continue;
        }
        assert_eq!(
            named(name),
            format!(
                "{prefix}`{name}` cannot name a generated robot: its type name `{ty}` collides \
                 with the generated item `{ty}`"
            ),
        );
    }
    assert_eq!(
        named("f64"),
        format!(
            "{prefix}`f64` cannot name a generated robot: it would shadow the primitive type `f64`"
        )
    );
    assert_eq!(
        named("3arm"),
        format!(
            "{prefix}`3arm` is not an identifier (letters, digits and `_`, not starting with a digit)"
        )
    );
}
