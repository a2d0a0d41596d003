//! The robot-file keys of drive terms, optional limits, `strict`, warnings, magnitude bounds
//! and singular mass matrices: every bad value is an error naming the file, the element and
//! the key; unusual figures are warnings.

use crate::common::load_urdf_str;
use symdyn_model::{InvalidReason, Model, ModelError, WarningKind, parse_robot_str};

/// A two-link DH arm; `link2` is appended to link 2's keys, `top` to the robot's.
fn arm(top: &str, link2: &str) -> String {
    format!(
        "name = \"arm\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n{top}\n\
         [[link]]\njoint = \"shoulder\"\ntype = \"revolute\"\na = 0.5\nd = 0.0\nalpha = 0.0\n\
         theta_offset = 0.0\nmass = 1.0\ncom = [0.25, 0.0, 0.0]\n\
         inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n\
         limits = {{ position = [-1.0, 1.0], velocity = 1.0, effort = 1.0 }}\n\
         [[link]]\njoint = \"elbow\"\ntype = \"revolute\"\na = 0.4\nd = 0.0\nalpha = 0.0\n\
         theta_offset = 0.0\nmass = 1.0\ncom = [0.2, 0.0, 0.0]\n\
         inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n{link2}\n"
    )
}

fn load(text: &str) -> Result<Model, ModelError> {
    parse_robot_str("arm.toml", std::path::Path::new("."), text)
}

#[track_caller]
fn rejects(text: &str, needles: &[&str]) -> ModelError {
    let e = load(text).expect_err("should be rejected");
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "`{msg}` lacks `{n}`");
    }
    e
}

#[test]
fn drive_keys_are_read_and_limits_are_optional() {
    let m = load(&arm("", "armature = 0.3\nviscous = 0.2\ncoulomb = 0.1")).unwrap();
    let d = m.joints()[1].drive;
    assert_eq!((d.armature, d.viscous, d.coulomb), (0.3, 0.2, 0.1));
    assert!(m.joints()[0].drive.is_none());
    // Link 2 has no `limits`: all infinite.
    let l = m.joints()[1].limits;
    assert_eq!((l.lower, l.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!((l.velocity, l.effort), (f64::INFINITY, f64::INFINITY));
    // One field of `limits` only.
    let m = load(&arm("", "limits = { effort = 5.0 }")).unwrap();
    assert_eq!(m.joints()[1].limits.effort, 5.0);
    assert_eq!(m.joints()[1].limits.velocity, f64::INFINITY);
}

#[test]
fn every_bad_drive_value_names_file_link_and_key() {
    for key in ["armature", "viscous", "coulomb"] {
        for (value, why) in [("-0.1", "negative"), ("nan", "finite"), ("inf", "finite")] {
            let e = rejects(
                &arm("", &format!("{key} = {value}")),
                &["arm.toml", "link 2 (elbow)", key, why],
            );
            assert!(matches!(e, ModelError::Invalid { .. }), "{e}");
        }
        rejects(
            &arm("", &format!("{key} = 1e300")),
            &["arm.toml", "elbow", key, "bound"],
        );
    }
}

#[test]
fn huge_finite_figures_are_errors_not_panics() {
    for (key, value) in [("mass", "1e300"), ("a", "1e200")] {
        let text =
            arm("", "").replacen(&format!("\n{key} = "), &format!("\n{key} = {value}\n#"), 2);
        let e = rejects(&text, &["arm.toml", key]);
        let ModelError::Invalid { reason, .. } = e else {
            panic!("{e}")
        };
        assert!(matches!(reason, InvalidReason::TooLarge { .. }), "{reason}");
    }
    let text = arm("", "").replace("com = [0.2, 0.0, 0.0]", "com = [1e300, 0.0, 0.0]");
    rejects(&text, &["arm.toml", "elbow", "com[0]", "bound"]);
    let text = arm("", "").replace("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -1e9]");
    rejects(&text, &["arm.toml", "gravity[2]", "bound"]);
    rejects(
        &arm("friction_smoothing = 0.0", ""),
        &["friction_smoothing", "outside"],
    );
    rejects(
        &arm("friction_smoothing = nan", ""),
        &["friction_smoothing", "finite"],
    );
}

#[test]
fn unusual_inertias_are_warnings_and_strict_refuses_them() {
    let point = "mass = 1.0\ncom = [0.2, 0.0, 0.0]\n\
                 inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]";
    let cases = [
        (
            "mass = 1.0\ncom = [0.2, 0.0, 0.0]\ninertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
            "point mass",
        ),
        (
            "mass = 0.0\ncom = [0.2, 0.0, 0.0]\ninertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
            "zero mass",
        ),
        (
            "mass = 1.0\ncom = [0.2, 0.0, 0.0]\ninertia = [[0.5, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
            "triangle",
        ),
    ];
    for (body, what) in cases {
        let text = arm("", "").replace(point, body);
        assert_ne!(text, arm("", ""), "template changed");
        // The second link's body is replaced (the first match is link 1's, which differs).
        let m = load(&text).unwrap_or_else(|e| panic!("{what}: {e}"));
        let w: Vec<String> = m.warnings().iter().map(|w| w.to_string()).collect();
        assert!(
            w.iter()
                .any(|w| w.contains("arm.toml") && w.contains("elbow") && w.contains(what)),
            "{what}: {w:?}"
        );
        let strict = text.replacen("\n[[link]]", "strict = true\n[[link]]", 1);
        rejects(&strict, &["arm.toml", "elbow", what, "strict = true"]);
    }
    assert!(
        load(&arm("strict = true", ""))
            .unwrap()
            .warnings()
            .is_empty()
    );
}

#[test]
fn point_mass_warning_is_typed() {
    let text = arm("", "").replace(
        "com = [0.2, 0.0, 0.0]\ninertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
        "com = [0.2, 0.0, 0.0]\ninertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
    );
    let m = load(&text).unwrap();
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].kind, WarningKind::PointMass { mass: 1.0 });
    assert_eq!(m.warnings()[0].field, "inertia");
}

#[test]
fn a_robot_without_moving_mass_is_an_error() {
    let text = arm("", "").replace("mass = 1.0", "mass = 0.0").replace(
        "[[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
        "[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
    );
    let e = rejects(&text, &["arm.toml", "moves nothing"]);
    assert!(matches!(e, ModelError::NoMovingMass { .. }));
}

#[test]
fn singular_mass_matrices_are_detected_and_armature_fixes_them() {
    // Link 2 a point mass on joint 2's axis (com at its origin): joint 2 moves no inertia.
    let point_on_axis = arm("", "").replace(
        "com = [0.2, 0.0, 0.0]\ninertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
        "com = [-0.4, 0.0, 0.0]\ninertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
    );
    let m = load(&point_on_axis).unwrap();
    let why = m.singularity().expect("singular");
    assert_eq!(why.joints, ["elbow"]);
    let m = load(&format!("{point_on_axis}armature = 0.01\n")).unwrap();
    assert!(m.has_forward_dynamics());
    // A subnormal mass is as good as none.
    let subnormal = point_on_axis.replace("com = [-0.4, 0.0, 0.0]", "com = [0.2, 0.0, 0.0]");
    let subnormal = subnormal.replacen("mass = 1.0\ncom = [0.2", "mass = 1e-310\ncom = [0.2", 2);
    let subnormal = subnormal.replacen("mass = 1e-310", "mass = 1.0", 1);
    assert!(
        load(&subnormal).unwrap().singularity().is_some(),
        "subnormal mass"
    );
    // A regular arm is regular.
    assert!(load(&arm("", "")).unwrap().has_forward_dynamics());
}

#[test]
fn coaxial_joints_with_a_massless_first_body_are_singular() {
    // Link 1 of length 0, massless: joints 1 and 2 turn about the same axis, moving the same body.
    let text = arm("", "")
        .replacen("a = 0.5", "a = 0.0", 1)
        .replacen("mass = 1.0\ncom = [0.25, 0.0, 0.0]\ninertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]",
            "mass = 0.0\ncom = [0.0, 0.0, 0.0]\ninertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]", 1);
    let why = load(&text)
        .unwrap()
        .singularity()
        .cloned()
        .expect("singular");
    assert_eq!(why.joints.len(), 2, "{why}");
}

const URDF_LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/><origin xyz="0.1 0 0"/></inertial>"#;

fn urdf(dynamics: &str) -> String {
    let joint = |name: &str, parent: &str, child: &str, extra: &str| {
        format!(
            "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"0.3 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>{extra}</joint>\n"
        )
    };
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"base\"/>\n\
         <link name=\"a\">{URDF_LINK}</link>\n<link name=\"b\">{URDF_LINK}</link>\n<link name=\"side\">{URDF_LINK}</link>\n{}{}{}</robot>\n",
        joint("j1", "base", "a", dynamics),
        joint("j2", "a", "b", ""),
        joint("off", "base", "side", ""),
    )
}

#[test]
fn urdf_dynamics_and_the_drives_table() {
    let m = load_urdf_str(
        "dyn",
        &urdf("<dynamics damping=\"0.7\" friction=\"0.2\"/>"),
        "base",
        "b",
        "",
    )
    .unwrap();
    let d = m.joints()[0].drive;
    assert_eq!((d.armature, d.viscous, d.coulomb), (0.0, 0.7, 0.2));
    // `drives` overrides key by key and adds.
    let extra = "[drives.j1]\nviscous = 0.5\n[drives.j2]\narmature = 0.05\ncoulomb = 0.3";
    let m = load_urdf_str(
        "drives",
        &urdf("<dynamics damping=\"0.7\" friction=\"0.2\"/>"),
        "base",
        "b",
        extra,
    )
    .unwrap();
    let (d1, d2) = (m.joints()[0].drive, m.joints()[1].drive);
    assert_eq!((d1.armature, d1.viscous, d1.coulomb), (0.0, 0.5, 0.2));
    assert_eq!((d2.armature, d2.viscous, d2.coulomb), (0.05, 0.0, 0.3));
}

#[test]
fn every_bad_drives_entry_names_file_joint_and_key() {
    let u = urdf("");
    let cases: [(&str, &[&str]); 6] = [
        (
            "[drives.nope]\narmature = 0.1",
            &["robot.toml", "drives \"nope\"", "no joint named `nope`"],
        ),
        (
            "[drives.off]\narmature = 0.1",
            &["robot.toml", "drives \"off\"", "not a joint of the chain"],
        ),
        (
            "[drives.j2]\narmature = -0.1",
            &["robot.toml", "drives \"j2\"", "armature", "negative"],
        ),
        (
            "[drives.j2]\nviscous = nan",
            &["robot.toml", "drives \"j2\"", "viscous", "finite"],
        ),
        (
            "[drives.j2]\ncoulomb = -1.0",
            &["robot.toml", "drives \"j2\"", "coulomb", "negative"],
        ),
        ("[drives.j2]\nstiffness = 1.0", &["robot.toml", "stiffness"]),
    ];
    for (extra, needles) in cases {
        let e = load_urdf_str("bad_drives", &u, "base", "b", extra).expect_err(extra);
        let msg = e.to_string();
        for n in needles {
            assert!(msg.contains(n), "`{msg}` lacks `{n}`");
        }
    }
    // Negative or non-numeric <dynamics> in the URDF itself.
    let e = load_urdf_str(
        "neg_dyn",
        &urdf("<dynamics damping=\"-1\"/>"),
        "base",
        "b",
        "",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("j1") && e.to_string().contains("viscous"),
        "{e}"
    );
    let e = load_urdf_str(
        "nan_dyn",
        &urdf("<dynamics friction=\"x\"/>"),
        "base",
        "b",
        "",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("j1") && e.to_string().contains("friction"),
        "{e}"
    );
}
