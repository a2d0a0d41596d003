//! The tool frame. Of a DH robot file: DH frame n moved by the `tool` key, against the closed
//! form of a planar arm. Of a URDF robot file: its `tip_link`, fixed joints after the last moving
//! joint included: the numeric reference's tool pose and Jacobian against Pinocchio's frame
//! placement and frame Jacobian of the `tip_link` on the UR5 (`tool0`, 8.2 cm and 90° past
//! wrist 3) and the Panda (`panda_hand_tcp`, 21 cm and 45° past joint 7), figures stored in
//! `tests/support/fixtures/tool_frames_pinocchio.json` by `scripts/pinocchio_tool_frames.py`.

use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, Reduction, load_robot_file, parse_robot_str};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/support/fixtures");
const FIGURES: &str = include_str!("../../../../tests/support/fixtures/tool_frames_pinocchio.json");
/// Both sides are exact up to rounding; the URDFs' angles (1.57079632679) are read alike.
const TOL: f64 = 1e-12;

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        v => vec![v.as_f64().expect("a number")],
    }
}

fn close(what: &str, got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "{what}");
    let err = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        err <= TOL,
        "{what}: max error {err:e}\n got {got:?}\nwant {want:?}"
    );
    err
}

#[test]
fn urdf_tool_frame_is_the_tip_link_as_pinocchio_places_it() {
    let doc: Value = serde_json::from_str(FIGURES).unwrap();
    assert!(
        doc["header"]["source"]
            .as_str()
            .unwrap()
            .contains("pinocchio")
    );
    for robot in doc["robots"].as_array().unwrap() {
        let name = robot["name"].as_str().unwrap();
        let path = format!("{FIXTURES}/{name}.toml");
        let model = load_robot_file(path.as_ref()).unwrap();
        let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        let want: Vec<&str> = robot["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        assert_eq!(joints, want, "{name}: joint order");
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut last_body_offset = f64::INFINITY;
        for (k, s) in robot["states"].as_array().unwrap().iter().enumerate() {
            let q = numbers(&s["q"]);
            let what = format!("{name} state {k}");
            let pose = numeric::tool_pose(&model, &mut ws, &q).unwrap();
            // Row-major, as the fixture's nested lists.
            let rot: Vec<f64> = pose.rotation.transpose().iter().copied().collect();
            close(&format!("{what}: rotation"), &rot, &numbers(&s["rotation"]));
            let t = numbers(&s["translation"]);
            close(
                &format!("{what}: translation"),
                pose.translation.as_slice(),
                &t,
            );
            let mut jac = vec![0.0; 6 * n];
            numeric::tool_jacobian(&model, &mut ws, &q, &mut jac).unwrap();
            close(&format!("{what}: jacobian"), &jac, &numbers(&s["jacobian"]));
            // The last body's frame, which the tool frame used to be, is far from the tip.
            let mut frames = vec![Frame::identity(); n];
            numeric::link_poses(&model, &mut ws, &q, &mut frames).unwrap();
            let off = (frames[n - 1].translation - Vector3::from_column_slice(&t)).norm();
            last_body_offset = last_body_offset.min(off);
        }
        // `symdyn stats` says which fixed joints make up the tool frame.
        let fixed: &[&str] = match name {
            "ur5" => &["wrist_3_link-tool0_fixed_joint"],
            _ => &["panda_joint8", "panda_hand_joint", "panda_hand_tcp_joint"],
        };
        let note = model.provenance().steps.iter().find_map(|s| match s {
            Reduction::ToolFrame { fixed, .. } => Some(fixed.clone()),
            _ => None,
        });
        assert_eq!(
            note.as_deref(),
            Some(&fixed.iter().map(|f| f.to_string()).collect::<Vec<_>>()[..])
        );
        let expected = match name {
            "ur5" => 0.0823,
            "panda" => 0.107 + 0.1034,
            other => panic!("no offset known for {other}"),
        };
        assert!(
            (last_body_offset - expected).abs() < 1e-9,
            "{name}: the last body frame is {last_body_offset} m from the tip"
        );
        // The tool frame is a rotation too: 90° (UR5) and 45° (Panda) from the last body.
        let angle = Matrix3::from(model.tool().rotation).trace();
        let want = match name {
            "ur5" => 1.0,                                       // 1 + 2 cos 90°
            _ => 1.0 + 2.0 * std::f64::consts::FRAC_PI_4.cos(), // 1 + 2 cos 45°
        };
        assert!(
            (angle - want).abs() < 1e-9,
            "{name}: tool rotation trace {angle}"
        );
    }
}

/// A planar standard-DH arm (a1 = 0.5, a2 = 0.4 about parallel z axes) with
/// `tool = { xyz = [0.1, 0.05, 0.2], rpy = [0, 0, pi/2] }`: the tool origin is
/// `(0.5 c1 + 0.4 c12 + 0.1 c12 − 0.05 s12, 0.5 s1 + 0.4 s12 + 0.1 s12 + 0.05 c12, 0.2)`, its
/// rotation `Rz(q1 + q2 + π/2)`, and the Jacobian's columns `z × (p − o_i)` with `o_1 = 0`,
/// `o_2 = (0.5 c1, 0.5 s1, 0)`.
#[test]
fn dh_tool_key_moves_the_tool_frame_as_the_closed_form() {
    let file = |tool: &str| {
        format!(
            "name = \"planar\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n{tool}\n\
             [[link]]\njoint = \"j1\"\ntype = \"revolute\"\na = 0.5\nd = 0.0\nalpha = 0.0\n\
             theta_offset = 0.0\nmass = 1.0\ncom = [-0.25, 0.0, 0.0]\n\
             inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n\
             [[link]]\njoint = \"j2\"\ntype = \"revolute\"\na = 0.4\nd = 0.0\nalpha = 0.0\n\
             theta_offset = 0.0\nmass = 1.0\ncom = [-0.2, 0.0, 0.0]\n\
             inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n"
        )
    };
    let load = |t: &str| parse_robot_str("planar.toml", ".".as_ref(), &file(t));
    let tool = "tool = { xyz = [0.1, 0.05, 0.2], rpy = [0.0, 0.0, 1.5707963267948966] }";
    let model = load(tool).unwrap();
    let mut ws = Workspace::new(&model);
    for q in [[0.0_f64, 0.0], [0.3, -1.1], [2.5, 0.7], [-1.9, 3.0]] {
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let p = Vector3::new(
            0.5 * c1 + 0.5 * c12 - 0.05 * s12,
            0.5 * s1 + 0.5 * s12 + 0.05 * c12,
            0.2,
        );
        let pose = numeric::tool_pose(&model, &mut ws, &q).unwrap();
        let what = format!("q = {q:?}");
        close(
            &format!("{what}: position"),
            pose.translation.as_slice(),
            p.as_slice(),
        );
        let yaw = q[0] + q[1] + std::f64::consts::FRAC_PI_2;
        let r = Matrix3::new(
            yaw.cos(),
            -yaw.sin(),
            0.0,
            yaw.sin(),
            yaw.cos(),
            0.0,
            0.0,
            0.0,
            1.0,
        );
        close(
            &format!("{what}: rotation"),
            pose.rotation.as_slice(),
            r.as_slice(),
        );
        let mut jac = vec![0.0; 12];
        numeric::tool_jacobian(&model, &mut ws, &q, &mut jac).unwrap();
        let o2 = Vector3::new(0.5 * c1, 0.5 * s1, 0.0);
        let (v1, v2) = (Vector3::z().cross(&p), Vector3::z().cross(&(p - o2)));
        let want = [
            v1[0], v2[0], v1[1], v2[1], v1[2], v2[2], 0.0, 0.0, 0.0, 0.0, 1.0, 1.0,
        ];
        close(&format!("{what}: jacobian"), &jac, &want);
    }
    // Without the key the tool is DH frame 2; a bad key names the file, `tool` and the field.
    assert_eq!(
        load("").unwrap().tool().translation,
        Vector3::new(0.4, 0.0, 0.0)
    );
    let e = load("tool = { xyz = [0.1, 0.0] }").unwrap_err().to_string();
    assert!(
        e.contains("planar.toml") && e.contains("tool") && e.contains("xyz"),
        "{e}"
    );
    let e = load("tool = { rpy = [0.0, 0.0, 1e9] }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("tool") && e.contains("rpy[2]"), "{e}");
    let e = load("tool = { xyz = [0.0, 0.0, 0.0], scale = 2 }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("scale"), "{e}");
}
