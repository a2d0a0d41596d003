//! URDF chains: the lumping fixture against hand-lumped figures, and the Baxter URDF robot
//! file against the DH robot file.

use crate::common::{Rng, fixtures, fk, max_diff, robots};
use nalgebra::{Matrix3, Vector3};
use symdyn_model::{Frame, JointKind, Model, load_robot_file, parse_robot_str};

fn lumped(locked: &str) -> Model {
    let toml = format!(
        "name = \"lumped\"\nurdf = \"lumped_arm.urdf\"\nbase_link = \"world\"\ntip_link = \"link3\"\n{locked}"
    );
    parse_robot_str("lumped.toml", &fixtures(), &toml).unwrap()
}

fn close(a: &Matrix3<f64>, b: &Matrix3<f64>) -> bool {
    max_diff(a.iter(), b.iter()) < 1e-15
}

#[test]
fn fixture_chain_structure() {
    let m = lumped("[locked]\nfinger_l_joint = 0.02\n");
    let j = m.joints();
    assert_eq!(m.dof(), 3);
    assert_eq!(
        j.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        ["j1", "j2", "j3"]
    );
    assert_eq!(
        j.iter().map(|j| j.kind).collect::<Vec<_>>(),
        [
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute
        ]
    );
    // world_to_base (z 0.1) folds into j1's origin (z 0.2).
    assert!((j[0].origin.translation - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
    assert_eq!(j[0].origin.rotation, Matrix3::identity());
    // j2: Rx(-π/2), snapped to exact entries.
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
    assert_eq!(j[1].origin.rotation, rx);
    assert_eq!(j[1].axis, Vector3::z()); // "0 0 2" normalised
    let s = std::f64::consts::FRAC_1_SQRT_2;
    assert!((j[2].axis - Vector3::new(s, s, 0.0)).norm() < 1e-15);
    // Continuous: unbounded position, velocity/effort from the URDF.
    assert_eq!(j[0].limits.lower, f64::NEG_INFINITY);
    assert_eq!(j[0].limits.upper, f64::INFINITY);
    assert_eq!((j[0].limits.velocity, j[0].limits.effort), (3.0, 20.0));
    assert_eq!((j[1].limits.lower, j[1].limits.upper), (-0.1, 0.3));
}

/// Hand-lumped (parallel-axis theorem, exact fractions):
/// body 1 = link1 (2 kg at (0,0,0.1), Rz(π/2) turns diag(0.01,0.02,0.03) into
/// diag(0.02,0.01,0.03)) + cover (1 kg at (0.1,0,0), diag(0.001)):
/// COM (1/30, 0, 1/15), I = [[83/3000, 0, 1/150], [0, 73/3000, 0], [1/150, 0, 113/3000]].
#[test]
fn fixture_body1_hand_lumped() {
    let b = lumped("").joints()[0].body;
    assert!((b.mass - 3.0).abs() < 1e-15);
    assert!((b.com - Vector3::new(1.0 / 30.0, 0.0, 1.0 / 15.0)).norm() < 1e-15);
    let i = Matrix3::new(
        83.0 / 3000.0,
        0.0,
        1.0 / 150.0,
        0.0,
        73.0 / 3000.0,
        0.0,
        1.0 / 150.0,
        0.0,
        113.0 / 3000.0,
    );
    assert!(close(&b.inertia, &i), "{}", b.inertia);
}

/// body 3 = link3 (1.5 kg at (0.1,0,0), Rx(π/2) turns diag(0.004,0.005,0.006) into
/// diag(0.004,0.006,0.005)) + hand (0.5 kg at (0.2,0,0), diag(0.001)) + ft_sensor (0.1 kg at
/// (0.25,0,0)) + finger_l locked at 0.02 (0.05 kg at (0.3,0.02,0)) + finger_l_tip (0.01 kg at
/// (0.32,0.02,0)) + finger_r at 0 (0.05 kg at (0.3,0,0)); camera is massless:
/// m = 2.21, COM (1541/11050, 3/5525, 0),
/// I = [[13877/2762500, -2173/11050000, 0], [.., 337983/22100000, 0], [0, 0, 316399/22100000]].
#[test]
fn fixture_body3_hand_lumped_with_locked_fingers() {
    let m = lumped("[locked]\nfinger_l_joint = 0.02\n");
    let b = m.joints()[2].body;
    assert!((b.mass - 2.21).abs() < 1e-14);
    assert!((b.com - Vector3::new(1541.0 / 11050.0, 3.0 / 5525.0, 0.0)).norm() < 1e-15);
    let ixy = -2173.0 / 11_050_000.0;
    let i = Matrix3::new(
        13877.0 / 2_762_500.0,
        ixy,
        0.0,
        ixy,
        337_983.0 / 22_100_000.0,
        0.0,
        0.0,
        0.0,
        316_399.0 / 22_100_000.0,
    );
    assert!(close(&b.inertia, &i), "{}", b.inertia);
    // Body 2 (link2) has no <inertial>: massless, but j2 still moves body 3.
    assert_eq!(m.joints()[1].body.mass, 0.0);
}

#[test]
fn fixture_fingers_default_to_zero() {
    let b = lumped("").joints()[2].body;
    // Both fingers at 0: the finger masses sit on the x axis, y of the COM is 0.
    assert!(b.com.y.abs() < 1e-15);
    assert!((b.mass - 2.21).abs() < 1e-14);
}

#[test]
fn fixture_notes_record_the_reduction() {
    let m = lumped("[locked]\nfinger_l_joint = 0.02\n");
    let notes = notes(&m);
    for needle in [
        "joint finger_l_joint (prismatic) locked at 0.02",
        "joint finger_r_joint (prismatic) locked at 0 (its mimic of finger_l_joint is ignored)",
        "body of j3 lumps links: link3, hand, camera, ft_sensor, finger_l, finger_l_tip, finger_r",
        "body of j1 lumps links: link1, cover",
        "left out (fixed to the base, or not below world): world, base, plate, head",
        "links without <inertial> (massless, as the URDF spec says): link2, camera",
        "folded into the origin of j1: world_to_base",
    ] {
        assert!(notes.contains(needle), "missing `{needle}` in\n{notes}");
    }
}

#[test]
fn base_link_inside_the_tree() {
    // Starting the chain at `base` instead of `world` drops the world_to_base offset.
    let toml = "name = \"lumped\"\nurdf = \"lumped_arm.urdf\"\nbase_link = \"base\"\ntip_link = \"link2\"\n";
    let m = parse_robot_str("x.toml", &fixtures(), toml);
    // Tip link2 is massless and nothing hangs below it in this chain except link3 via j3,
    // which is *off* this chain and locked into link2's body: so the chain is valid.
    let m = m.unwrap();
    assert_eq!(m.dof(), 2);
    assert!((m.joints()[0].origin.translation.z - 0.2).abs() < 1e-15);
    assert!((m.joints()[1].body.mass - 2.21).abs() < 1e-14);
}

/// URDF base (torso) -> DH frame 0 of the Baxter reference: Rz(0.7854) plus an offset.
// The reference's yaw is 0.7854 rad exactly (cos = 0.7071054825112363), not π/4.
#[allow(clippy::approx_constant)]
fn baxter_base_transform() -> Frame {
    Frame::from_rpy_xyz(
        [0.0, 0.0, 0.7854],
        [0.06402723984846331, 0.2590273845077734, 0.129626],
    )
}

#[test]
fn baxter_base_transform_matches_reference_matrix() {
    // The reference gives the rotation as [[0.7071054825112363, -0.7071080798594735], ...].
    let b = baxter_base_transform();
    assert!((b.rotation[(0, 0)] - 0.7071054825112363).abs() < 1e-15);
    assert!((b.rotation[(1, 0)] - 0.7071080798594735).abs() < 1e-15);
}

#[test]
fn baxter_urdf_matches_dh() {
    let dh = load_robot_file(&robots().join("baxter_left.toml")).unwrap();
    let ur = load_robot_file(&robots().join("baxter_left_urdf.toml")).unwrap();
    assert_eq!(dh.dof(), 7);
    assert_eq!(ur.dof(), 7);
    let b = baxter_base_transform();
    // Gravity: the same physical vector.
    assert!((b.rotation * dh.gravity() - ur.gravity()).norm() < 1e-12);
    for (a, c) in dh.joints().iter().zip(ur.joints()) {
        assert_eq!(a.name, c.name);
        assert_eq!(a.limits, c.limits);
    }
    let mut rng = Rng::new(42);
    for _ in 0..50 {
        let q = rng.vec(7, -2.0, 2.0);
        let sd = fk(&dh, &q);
        let su = fk(&ur, &q);
        for i in 0..7 {
            let com = b.apply(&sd[i].com);
            assert!((com - su[i].com).norm() < 1e-12, "COM {i}");
            let iw = b.rotation * sd[i].inertia * b.rotation.transpose();
            assert!(
                max_diff(iw.iter(), su[i].inertia.iter()) < 1e-12,
                "inertia {i}"
            );
            assert!(
                (b.rotation * sd[i].axis - su[i].axis).norm() < 1e-12,
                "axis {i}"
            );
            assert!((b.apply(&sd[i].joint_pos) - su[i].joint_pos).norm() < 1e-12);
            assert!((sd[i].mass - su[i].mass).abs() < 1e-12);
        }
    }
    let notes = notes(&ur);
    assert!(
        notes.contains("body of left_w2 lumps links: left_wrist, left_hand"),
        "{notes}"
    );
    assert!(notes.contains("head"), "{notes}");
}

#[test]
fn locking_a_joint_off_the_base_is_noted() {
    let m = lumped("[locked]\nhead_pan = 0.5\n");
    let notes = notes(&m);
    assert!(
        notes.contains("locked joint head_pan does not move with the chain"),
        "{notes}"
    );
}

/// The reduction steps as `symdyn stats` prints them, one per line.
fn notes(m: &symdyn_model::Model) -> String {
    let steps: Vec<String> = m.provenance().steps.iter().map(|s| s.to_string()).collect();
    steps.join("\n")
}
