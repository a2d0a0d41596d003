//! The robot-file key `acknowledge_warnings`: a file that lists a warning kind is silent about
//! warnings of that kind (they move to `acknowledged_warnings`, and `strict` accepts them) and
//! still warns about every other kind; a name that is no kind is an error naming the file and
//! the key. The project's own robots acknowledge their documented figures and load clean.

use crate::common::{load_urdf_str, robots};
use symdyn_model::{
    InvalidReason, Model, ModelError, WarningCode, WarningCodes, load_robot_file, parse_robot_str,
};

/// A two-link arm whose second body has zero mass and inertia diag(0, 0.35, 0) (the Puma 560's
/// link 1): two warnings, `massless_with_inertia` and `triangle_inequality`. `top` is added to
/// the robot's keys.
fn arm(top: &str) -> String {
    format!(
        "name = \"arm\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n{top}\n\
         [[link]]\njoint = \"shoulder\"\ntype = \"revolute\"\na = 0.5\nd = 0.0\nalpha = 0.0\n\
         theta_offset = 0.0\nmass = 1.0\ncom = [0.25, 0.0, 0.0]\n\
         inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n\
         [[link]]\njoint = \"elbow\"\ntype = \"revolute\"\na = 0.4\nd = 0.0\nalpha = 0.0\n\
         theta_offset = 0.0\nmass = 0.0\ncom = [0.0, 0.0, 0.0]\n\
         inertia = [[0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.0]]\n"
    )
}

fn load(text: &str) -> Result<Model, ModelError> {
    parse_robot_str("arm.toml", std::path::Path::new("."), text)
}

fn codes(warnings: &[symdyn_model::Warning]) -> Vec<WarningCode> {
    warnings.iter().map(symdyn_model::Warning::code).collect()
}

#[test]
fn without_the_key_both_kinds_warn() {
    let m = load(&arm("")).unwrap();
    assert_eq!(
        codes(m.warnings()),
        [
            WarningCode::TriangleInequality,
            WarningCode::MasslessWithInertia
        ]
    );
    assert!(m.acknowledged_warnings().is_empty());
}

#[test]
fn an_acknowledged_kind_is_silent_and_the_others_still_warn() {
    let m = load(&arm("acknowledge_warnings = [\"massless_with_inertia\"]")).unwrap();
    assert_eq!(codes(m.warnings()), [WarningCode::TriangleInequality]);
    assert!(m.warnings()[0].to_string().contains("elbow"));
    assert_eq!(
        codes(m.acknowledged_warnings()),
        [WarningCode::MasslessWithInertia]
    );
    // Both kinds: nothing to report, the figures are still known.
    let both = "acknowledge_warnings = [\"triangle_inequality\", \"massless_with_inertia\"]";
    let m = load(&arm(both)).unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    assert_eq!(m.acknowledged_warnings().len(), 2);
    // A kind the file does not have changes nothing.
    let m = load(&arm("acknowledge_warnings = [\"point_mass\"]")).unwrap();
    assert_eq!(m.warnings().len(), 2);
}

#[test]
fn strict_refuses_only_what_is_not_acknowledged() {
    let e = load(&arm(
        "strict = true\nacknowledge_warnings = [\"massless_with_inertia\"]",
    ))
    .expect_err("the triangle inequality is not acknowledged");
    let msg = e.to_string();
    assert!(
        msg.contains("triangle inequality") && msg.contains("strict = true"),
        "{msg}"
    );
    let m = load(&arm(
        "strict = true\nacknowledge_warnings = [\"massless_with_inertia\", \"triangle_inequality\"]",
    ))
    .unwrap();
    assert!(m.warnings().is_empty());
    assert_eq!(m.acknowledged_warnings().len(), 2);
}

#[test]
fn an_unknown_kind_is_an_error_naming_the_file_and_the_key() {
    let e = load(&arm("acknowledge_warnings = [\"triangle\"]")).expect_err("unknown kind");
    assert_eq!(
        e.to_string(),
        "arm.toml: robot: field `acknowledge_warnings`: unknown warning kind `triangle`; expected \
         one of \"triangle_inequality\", \"massless_with_inertia\", \"point_mass\", \
         \"inertia_noise\", \"degenerate_limit\""
    );
    assert!(matches!(
        e,
        ModelError::Invalid { reason: InvalidReason::UnknownWarningKind { ref found }, .. }
            if found == "triangle"
    ));
    // Not a list of strings: the TOML reader's own message, naming the key.
    let e = load(&arm("acknowledge_warnings = \"point_mass\"")).expect_err("a string");
    assert!(e.to_string().contains("acknowledge_warnings"), "{e}");
}

#[test]
fn urdf_robot_files_read_the_key_too() {
    let urdf = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"base\"/>\n\
        <link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" \
        iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n\
        <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>\
        <origin xyz=\"0.3 0 0\"/><axis xyz=\"0 0 1\"/>\
        <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n";
    let m = load_urdf_str("ack_none", urdf, "base", "a", "").unwrap();
    assert_eq!(codes(m.warnings()), [WarningCode::PointMass]);
    let key = "acknowledge_warnings = [\"point_mass\"]";
    let m = load_urdf_str("ack_point", urdf, "base", "a", key).unwrap();
    assert!(m.warnings().is_empty());
    assert_eq!(codes(m.acknowledged_warnings()), [WarningCode::PointMass]);
    let e = load_urdf_str(
        "ack_bad",
        urdf,
        "base",
        "a",
        "acknowledge_warnings = [\"x\"]",
    )
    .expect_err("unknown kind");
    let msg = e.to_string();
    assert!(
        msg.starts_with(
            "robot.toml: robot: field `acknowledge_warnings`: unknown warning kind `x`"
        ),
        "{msg}"
    );
}

#[test]
fn every_kind_has_a_name_that_reads_back() {
    for code in WarningCode::ALL {
        assert_eq!(WarningCode::from_name(code.name()), Some(code));
        assert_eq!(code.to_string(), code.name());
    }
    let set: WarningCodes = WarningCode::ALL.into_iter().collect();
    assert_eq!(set.iter().collect::<Vec<_>>(), WarningCode::ALL);
    assert!(WarningCodes::NONE.is_empty());
    assert_eq!(
        WarningCodes::parse("f.toml", &["point_mass", "point_mass"])
            .unwrap()
            .iter()
            .collect::<Vec<_>>(),
        [WarningCode::PointMass]
    );
}

/// A fresh build of symdyn-generated prints no warning: every robot file of the project
/// acknowledges the documented figures it has, and the Puma 560 and the Stanford arm still
/// have them.
#[test]
fn the_project_robots_load_clean_and_keep_their_acknowledged_figures() {
    let mut files: Vec<_> = std::fs::read_dir(robots())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 2);
    for f in &files {
        let m = load_robot_file(f).unwrap();
        assert!(
            m.warnings().is_empty(),
            "{}: {:?}",
            f.display(),
            m.warnings()
        );
    }
    let puma = load_robot_file(&robots().join("puma560.toml")).unwrap();
    assert_eq!(
        codes(puma.acknowledged_warnings()),
        [
            WarningCode::TriangleInequality,
            WarningCode::MasslessWithInertia,
            WarningCode::TriangleInequality
        ]
    );
    let stanford = load_robot_file(&robots().join("stanford.toml")).unwrap();
    assert_eq!(
        codes(stanford.acknowledged_warnings()),
        [WarningCode::TriangleInequality]
    );
}
