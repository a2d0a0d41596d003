//! Every way a URDF robot file can be rejected: each gives an error (never a panic) that names
//! the file and the element at fault.

use crate::common::load_urdf_str;
use symdyn_model::{ModelError, parse_robot_str};

const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/><origin xyz="0.1 0 0"/></inertial>"#;

fn link(name: &str) -> String {
    format!("<link name=\"{name}\">{LINK}</link>\n")
}

fn joint(name: &str, ty: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{ty}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>{extra}</joint>\n"
    )
}

/// base -> a -> b through j1, j2, with `body` appended inside <robot>.
fn robot(body: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"base\"/>\n{}{}{}{}{body}</robot>\n",
        link("a"),
        link("b"),
        joint("j1", "revolute", "base", "a", ""),
        joint("j2", "revolute", "a", "b", ""),
    )
}

/// Loads and expects an error whose message contains every needle.
#[track_caller]
fn expect_err(tag: &str, urdf: &str, tip: &str, extra: &str, needles: &[&str]) -> ModelError {
    let e = load_urdf_str(tag, urdf, "base", tip, extra).expect_err("should be rejected");
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "`{msg}` lacks `{n}`");
    }
    e
}

#[test]
fn valid_template_loads() {
    let m = load_urdf_str("ok", &robot(""), "base", "b", "").unwrap();
    assert_eq!(m.dof(), 2);
}

#[test]
fn floating_joint_in_chain() {
    let u = robot("").replace(
        "name=\"j2\" type=\"revolute\"",
        "name=\"j2\" type=\"floating\"",
    );
    expect_err(
        "floating",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j2\"", "floating"],
    );
}

#[test]
fn planar_joint_in_chain() {
    let u = robot("").replace(
        "name=\"j1\" type=\"revolute\"",
        "name=\"j1\" type=\"planar\"",
    );
    expect_err(
        "planar",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\"", "planar"],
    );
}

#[test]
fn unknown_joint_type() {
    let u = robot("").replace("type=\"revolute\"", "type=\"hinge\"");
    expect_err(
        "type",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\"", "hinge"],
    );
}

#[test]
fn tip_not_reachable_from_base() {
    // `c` hangs off `base` in another branch; asking for base_link = a, tip = c fails.
    let u = robot(&format!(
        "{}{}",
        link("c"),
        joint("j3", "revolute", "base", "c", "")
    ));
    let e = load_urdf_str("reach", &u, "a", "c", "").expect_err("unreachable");
    let msg = e.to_string();
    assert!(
        msg.contains("robot.toml") && msg.contains("tip_link \"c\""),
        "{msg}"
    );
    assert!(
        msg.contains("not reachable") && msg.contains("robot.urdf"),
        "{msg}"
    );
}

#[test]
fn unknown_base_link() {
    let e = load_urdf_str("ubase", &robot(""), "nope", "b", "").expect_err("unknown base");
    let msg = e.to_string();
    assert!(
        msg.contains("base_link \"nope\"") && msg.contains("robot.urdf"),
        "{msg}"
    );
}

#[test]
fn unknown_tip_link() {
    expect_err(
        "utip",
        &robot(""),
        "nope",
        "",
        &["tip_link \"nope\"", "robot.urdf"],
    );
}

#[test]
fn dangling_joint_parent() {
    let u = robot(&joint("j9", "fixed", "ghost", "b", ""))
        .replace(&joint("j2", "revolute", "a", "b", ""), "");
    expect_err(
        "dparent",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j9\"", "ghost", "dangling"],
    );
}

#[test]
fn dangling_joint_child() {
    let u = robot(&joint("j9", "fixed", "b", "ghost", ""));
    expect_err(
        "dchild",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j9\"", "ghost", "dangling"],
    );
}

#[test]
fn duplicate_link_name() {
    let u = robot(&link("a"));
    expect_err(
        "duplink",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"a\"", "duplicate"],
    );
}

#[test]
fn duplicate_joint_name() {
    let u = robot(&format!(
        "{}{}",
        link("c"),
        joint("j1", "fixed", "b", "c", "")
    ));
    expect_err(
        "dupjoint",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\"", "duplicate"],
    );
}

#[test]
fn link_with_two_parents() {
    let u = robot(&joint("j3", "fixed", "base", "b", ""));
    expect_err(
        "twoparents",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"b\"", "two parents"],
    );
}

#[test]
fn cycle_of_joints() {
    // c -> d -> c: each has one parent, but the loop has no root.
    let u = robot(&format!(
        "{}{}{}{}",
        link("c"),
        link("d"),
        joint("j3", "fixed", "c", "d", ""),
        joint("j4", "fixed", "d", "c", "")
    ));
    expect_err("cycle", &u, "b", "", &["robot.urdf", "cycle"]);
}

#[test]
fn xacro_by_extension() {
    let dir = std::env::temp_dir();
    let toml =
        "name = \"t\"\nurdf = \"robot.urdf.xacro\"\nbase_link = \"base\"\ntip_link = \"b\"\n";
    let e = parse_robot_str("robot.toml", &dir, toml).expect_err("xacro");
    let msg = e.to_string();
    assert!(
        msg.contains("robot.urdf.xacro") && msg.contains("xacro robot.urdf.xacro > robot.urdf"),
        "{msg}"
    );
}

#[test]
fn xacro_by_content() {
    let u = robot("<xacro:property name=\"x\" value=\"1\"/>").replace(
        "<robot name=\"r\">",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">",
    );
    expect_err(
        "xacro",
        &u,
        "b",
        "",
        &["robot.urdf", "xacro", "expand it first"],
    );
}

#[test]
fn xacro_substitution_is_detected() {
    let u = robot("").replacen("value=\"1\"", "value=\"${mass}\"", 1);
    expect_err("xacrosub", &u, "b", "", &["robot.urdf", "xacro"]);
}

#[test]
fn expanded_xacro_with_namespace_declaration_loads() {
    let u = robot("").replace(
        "<robot name=\"r\">",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">",
    );
    assert_eq!(
        load_urdf_str("xacrons", &u, "base", "b", "").unwrap().dof(),
        2
    );
}

#[test]
fn not_xml() {
    expect_err(
        "notxml",
        "this is { not xml",
        "b",
        "",
        &["robot.urdf", "XML"],
    );
    expect_err(
        "badnest",
        "<robot><link name=\"a\"></robot>",
        "b",
        "",
        &["robot.urdf", "XML"],
    );
}

#[test]
fn root_is_not_robot() {
    expect_err(
        "root",
        "<model name=\"x\"/>",
        "b",
        "",
        &["robot.urdf", "<model>", "<robot>"],
    );
}

#[test]
fn missing_attribute() {
    let u = robot("").replace(
        "<joint name=\"j2\" type=\"revolute\">",
        "<joint name=\"j2\">",
    );
    expect_err(
        "noattr",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j2\"", "`type`"],
    );
    let u = robot("").replace("<link name=\"b\">", "<link>");
    expect_err("noname", &u, "b", "", &["robot.urdf", "link #3", "`name`"]);
    let u = robot("").replace("<mass value=\"1\"/>", "<mass/>");
    expect_err(
        "nomass",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"a\" <inertial> <mass>", "`value`"],
    );
}

#[test]
fn missing_inertia_element() {
    let u = robot("").replacen(
        "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>",
        "",
        1,
    );
    expect_err(
        "noinertia",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"a\" <inertial>", "<inertia>"],
    );
}

#[test]
fn non_numeric_values() {
    let u = robot("").replacen(
        "<origin xyz=\"0.1 0 0\"/>",
        "<origin xyz=\"0.1 0 abc\"/>",
        1,
    );
    expect_err(
        "nan1",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"a\" <inertial> <origin>", "abc"],
    );
    // urdf-rs would silently drop the stray entry; we refuse it.
    let u = robot("").replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1 x\"/>", 1);
    expect_err(
        "nan2",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\" <axis>", "3 numbers"],
    );
    let u = robot("").replacen("ixx=\"0.01\"", "ixx=\"heavy\"", 1);
    expect_err("nan3", &u, "b", "", &["robot.urdf", "<inertia>", "ixx"]);
    let u = robot("").replacen("velocity=\"1\"", "velocity=\"fast\"", 1);
    expect_err(
        "nan4",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\" <limit>", "velocity"],
    );
}

#[test]
fn zero_axis() {
    let u = robot("").replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", 1);
    expect_err(
        "zeroaxis",
        &u,
        "b",
        "",
        &["robot.urdf", "joint \"j1\" <axis>", "zero"],
    );
}

#[test]
fn physically_invalid_inertial() {
    let u = robot("").replacen("<mass value=\"1\"/>", "<mass value=\"-1\"/>", 1);
    expect_err(
        "negmass",
        &u,
        "b",
        "",
        &["robot.urdf", "link \"a\"", "negative"],
    );
    // Unusual, not impossible: a warning naming the chain body, an error with `strict`.
    let u = robot("").replacen("izz=\"0.01\"", "izz=\"0.5\"", 1);
    let m = load_urdf_str("triangle", &u, "base", "b", "").unwrap();
    let w = m
        .warnings()
        .iter()
        .map(|w| w.to_string())
        .collect::<Vec<_>>();
    assert!(
        w.iter()
            .any(|w| w.contains("robot.urdf") && w.contains("j1") && w.contains("triangle")),
        "{w:?}"
    );
    expect_err(
        "triangle",
        &u,
        "b",
        "strict = true",
        &["robot.urdf", "j1", "triangle", "strict = true"],
    );
}

#[test]
fn joint_moving_only_massless_links() {
    // `c` has no <inertial>: j3 moves nothing, so M is singular at every q. The model loads,
    // without forward dynamics, and says which joint.
    let u = robot(&format!(
        "<link name=\"c\"/><link name=\"d\"/>{}{}",
        joint("j3", "revolute", "b", "c", ""),
        joint("j4", "fixed", "c", "d", "")
    ));
    let m = load_urdf_str("singular", &u, "base", "c", "").unwrap();
    let why = m.singularity().expect("singular");
    assert_eq!(why.joints, ["j3"]);
    assert!(why.to_string().contains("armature"), "{why}");
    // Armature on j3 makes it regular.
    let extra = "[drives.j3]\narmature = 0.01";
    let m = load_urdf_str("singular_armature", &u, "base", "c", extra).unwrap();
    assert!(m.has_forward_dynamics());
}

#[test]
fn unknown_locked_joint() {
    expect_err(
        "locked",
        &robot(""),
        "b",
        "[locked]\nfinger = 0.1\n",
        &["robot.toml", "locked \"finger\"", "robot.urdf", "no joint"],
    );
}

#[test]
fn locked_chain_joint() {
    expect_err(
        "lockedchain",
        &robot(""),
        "b",
        "[locked]\nj2 = 0.1\n",
        &["robot.toml", "locked \"j2\"", "chain"],
    );
}

#[test]
fn missing_urdf_file() {
    let dir = std::env::temp_dir();
    let toml = "name = \"t\"\nurdf = \"no_such_symdyn_file.urdf\"\nbase_link = \"base\"\ntip_link = \"b\"\n";
    let e = parse_robot_str("robot.toml", &dir, toml).expect_err("missing");
    assert!(matches!(e, ModelError::Io { .. }));
    assert!(e.to_string().contains("no_such_symdyn_file.urdf"));
}

#[test]
fn chain_without_moving_joints() {
    let u = robot(&format!(
        "{}{}",
        link("c"),
        joint("j3", "fixed", "b", "c", "")
    ));
    let e = load_urdf_str("nojoints", &u, "b", "c", "").expect_err("no joints");
    assert!(matches!(e, ModelError::NoJoints { .. }), "{e}");
    assert!(e.to_string().contains("robot.urdf"));
}

/// The template with a finger `f` hanging off `b` through prismatic joint `fj` (along z),
/// with limits [-1, 1] if `limited`.
fn with_finger(limited: bool) -> String {
    let fj = if limited {
        joint("fj", "prismatic", "b", "f", "")
    } else {
        "<joint name=\"fj\" type=\"prismatic\"><parent link=\"b\"/><child link=\"f\"/>\
         <axis xyz=\"0 0 1\"/></joint>\n"
            .to_string()
    };
    robot(&format!("{}{fj}", link("f")))
}

#[test]
fn locked_position_outside_the_limits_names_the_locked_key() {
    let e = load_urdf_str(
        "lockedrange",
        &with_finger(true),
        "base",
        "b",
        "[locked]\nfj = 5.0\n",
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "robot.toml: locked \"fj\": the locked position 5 is outside the joint's limits [-1, 1]"
    );
    // 1e300 used to surface as a non-finite lumped inertia blamed on joint j2.
    let e = load_urdf_str(
        "lockedhuge",
        &with_finger(true),
        "base",
        "b",
        "[locked]\nfj = 1e300\n",
    )
    .unwrap_err();
    assert!(
        matches!(
            &e,
            ModelError::Urdf { element, reason: symdyn_model::UrdfReason::LockedOutOfRange { position, lower, upper }, .. }
                if element == "locked \"fj\"" && *position == 1e300 && *lower == -1.0 && *upper == 1.0
        ),
        "{e}"
    );
}

#[test]
fn locked_position_that_overflows_the_lumped_inertia_names_the_locked_key() {
    // Without <limit> any finite position is allowed, but 1e300 m throws the finger's
    // inertia (m d² with d = 1e300) to infinity.
    let e = load_urdf_str(
        "lockedinf",
        &with_finger(false),
        "base",
        "b",
        "[locked]\nfj = 1e300\n",
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "robot.toml: locked \"fj\": locking at {} moves link f so far that the lumped inertia \
             of the body of j2 is not finite",
            1e300
        )
    );
}

#[test]
fn locked_finger_is_lumped_at_its_position() {
    use symdyn_model::Reduction;
    let m = load_urdf_str(
        "lockedok",
        &with_finger(true),
        "base",
        "b",
        "[locked]\nfj = 0.5\n",
    )
    .unwrap();
    // Body of j2: link b (1 kg at x = 0.1) and finger f (1 kg at x = 0.1, z = 0.5).
    let b = m.joints()[1].body;
    assert_eq!(b.mass, 2.0);
    assert!(
        (b.com - nalgebra::Vector3::new(0.1, 0.0, 0.25)).norm() < 1e-15,
        "{}",
        b.com
    );
    assert!(m.provenance().steps.contains(&Reduction::Locked {
        joint: "fj".into(),
        kind: "prismatic",
        position: Some(0.5),
        mimic: None,
        link: "f".into(),
        body: "j2".into(),
    }));
}

#[test]
fn nesting_beyond_the_limit_is_an_error_not_a_stack_overflow() {
    // 30 000 levels would overflow the parsers' stacks; the lexical pre-check stops it.
    let n = 30_000;
    let deep = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<a>".repeat(n),
        "</a>".repeat(n)
    );
    expect_err(
        "deep",
        &deep,
        "b",
        "",
        &["nested deeper than 64 levels", "line 1"],
    );
    // Self-closing tags, comments and quoted `>` do not count as nesting.
    let benign = robot(&format!(
        "<!-- <a><a><a> -->{}<link name=\"c\" note=\"x>y\"/>",
        "<material name=\"m\"/>".repeat(100)
    ));
    load_urdf_str("benign", &benign, "base", "b", "").expect("benign nesting loads");
}

#[test]
fn too_many_links_is_an_error() {
    let mut body = String::new();
    for i in 0..=symdyn_model::urdf::MAX_ELEMENTS {
        body.push_str(&format!("<link name=\"x{i}\"/>"));
    }
    expect_err(
        "many",
        &robot(&body),
        "b",
        "",
        &["<link> elements exceed the limit of 4096"],
    );
}

#[test]
fn a_long_chain_of_fixed_links_reduces() {
    // 4000 links in one chain (linear cycle check and reduction): the mass is all lumped.
    let n = 4000;
    let mut body = String::new();
    let mut prev = "b".to_string();
    for i in 0..n {
        let name = format!("f{i}");
        body.push_str(&link(&name));
        body.push_str(&joint(&format!("fj{i}"), "fixed", &prev, &name, ""));
        prev = name;
    }
    let m = load_urdf_str("long", &robot(&body), "base", &prev, "").expect("loads");
    assert_eq!(m.dof(), 2);
    let mass: f64 = m.joints().iter().map(|j| j.body.mass).sum();
    assert!((mass - (n as f64 + 2.0)).abs() < 1e-9, "{mass}");
}
