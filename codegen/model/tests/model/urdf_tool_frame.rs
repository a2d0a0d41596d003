//! The tool frame of a URDF robot file is its `tip_link`, fixed joints after the last moving
//! joint included: the numeric reference's tool pose and Jacobian against Pinocchio's frame
//! placement and frame Jacobian of the `tip_link` on the UR5 (`tool0`, 8.2 cm and 90° past
//! wrist 3) and the Panda (`panda_hand_tcp`, 21 cm and 45° past joint 7), figures stored in
//! `tests/support/fixtures/tool_frames_pinocchio.json` by `scripts/pinocchio_tool_frames.py`.

use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, load_robot_file};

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
