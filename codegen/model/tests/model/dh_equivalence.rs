//! A 3-DOF revolute–prismatic–revolute arm written as standard DH, modified DH and URDF:
//! the kinematics of each are checked against a hand-derived closed form and against each
//! other, and a mass matrix from finite-difference Jacobians of the closed form against one
//! from geometric Jacobians of the model.

use crate::common::{Rng, fixtures, fk, mass_matrix, max_diff};
use nalgebra::{DMatrix, Matrix3, Vector3};
use symdyn_model::{JointKind, Model, parse_robot_str};

/// Standard DH. Joint 2 slides along z1 with d = q2 + 0.1.
const STANDARD: &str = r#"
name = "rpr_std"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[link]]
joint = "j1"
type = "revolute"
a = 0.0
d = 0.5
alpha = 1.5707963267948966
theta_offset = 0.0
mass = 3.0
com = [0.05, -0.1, 0.02]
inertia = [[0.02, 0.001, 0.0], [0.001, 0.03, 0.002], [0.0, 0.002, 0.025]]
limits = { position = [-3.0, 3.0], velocity = 2.0, effort = 100.0 }

[[link]]
joint = "j2"
type = "prismatic"
a = 0.0
d = 0.1
alpha = 0.0
theta_offset = 0.0
mass = 2.0
com = [0.0, 0.0, -0.05]
inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.004]]
limits = { position = [-0.1, 0.4], velocity = 0.5, effort = 200.0 }

[[link]]
joint = "j3"
type = "revolute"
a = 0.3
d = 0.0
alpha = 0.0
theta_offset = 0.0
mass = 1.2
com = [-0.15, 0.0, 0.01]
inertia = [[0.002, 0.0, 0.0005], [0.0, 0.012, 0.0], [0.0005, 0.0, 0.011]]
limits = { position = [-3.0, 3.0], velocity = 3.0, effort = 50.0 }
"#;

/// The same arm in modified DH. Frame 1 = Rz(q1) Tz(0.5) is standard frame 1 without its
/// Rx(π/2), so link 1's figures are rotated by Rx(π/2): (x, y, z) -> (x, -z, y). Frame 2 is the
/// standard frame 2. Standard frame 3 = modified frame 3 · Tx(0.3), so link 3's COM shifts by
/// 0.3 in x. (Hand-derived.)
const MODIFIED: &str = r#"
name = "rpr_mod"
convention = "modified"
gravity = [0.0, 0.0, -9.81]

[[link]]
joint = "j1"
type = "revolute"
a = 0.0
d = 0.5
alpha = 0.0
theta_offset = 0.0
mass = 3.0
com = [0.05, -0.02, -0.1]
inertia = [[0.02, 0.0, 0.001], [0.0, 0.025, -0.002], [0.001, -0.002, 0.03]]
limits = { position = [-3.0, 3.0], velocity = 2.0, effort = 100.0 }

[[link]]
joint = "j2"
type = "prismatic"
a = 0.0
d = 0.1
alpha = 1.5707963267948966
theta_offset = 0.0
mass = 2.0
com = [0.0, 0.0, -0.05]
inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.004]]
limits = { position = [-0.1, 0.4], velocity = 0.5, effort = 200.0 }

[[link]]
joint = "j3"
type = "revolute"
a = 0.0
d = 0.0
alpha = 0.0
theta_offset = 0.0
mass = 1.2
com = [0.15, 0.0, 0.01]
inertia = [[0.002, 0.0, 0.0005], [0.0, 0.012, 0.0], [0.0005, 0.0, 0.011]]
limits = { position = [-3.0, 3.0], velocity = 3.0, effort = 50.0 }
"#;

fn standard() -> Model {
    parse_robot_str("rpr_std.toml", std::path::Path::new("."), STANDARD).unwrap()
}
fn modified() -> Model {
    parse_robot_str("rpr_mod.toml", std::path::Path::new("."), MODIFIED).unwrap()
}
fn urdf() -> Model {
    let toml =
        "name = \"rpr_urdf\"\nurdf = \"rpr_arm.urdf\"\nbase_link = \"base\"\ntip_link = \"l3\"\n";
    parse_robot_str("rpr_urdf.toml", &fixtures(), toml).unwrap()
}

/// Closed form, derived by hand from the standard DH table:
/// x1 = (c1, s1, 0), y1 = (0, 0, 1), z1 = (s1, -c1, 0); frame 2 has frame 1's axes at
/// o2 = (0, 0, 0.5) + (q2 + 0.1) z1; x3 = c3 x1 + s3 y1, y3 = -s3 x1 + c3 y1, z3 = z1,
/// o3 = o2 + 0.3 x3. Returns (COM, rotation) per link.
fn closed_form(q: &[f64]) -> [(Vector3<f64>, Matrix3<f64>); 3] {
    let (s1, c1) = q[0].sin_cos();
    let (s3, c3) = q[2].sin_cos();
    let x1 = Vector3::new(c1, s1, 0.0);
    let y1 = Vector3::new(0.0, 0.0, 1.0);
    let z1 = Vector3::new(s1, -c1, 0.0);
    let o1 = Vector3::new(0.0, 0.0, 0.5);
    let o2 = o1 + (q[1] + 0.1) * z1;
    let x3 = c3 * x1 + s3 * y1;
    let y3 = -s3 * x1 + c3 * y1;
    let o3 = o2 + 0.3 * x3;
    let r1 = Matrix3::from_columns(&[x1, y1, z1]);
    let r3 = Matrix3::from_columns(&[x3, y3, z1]);
    [
        (o1 + 0.05 * x1 - 0.1 * y1 + 0.02 * z1, r1),
        (o2 - 0.05 * z1, r1),
        (o3 - 0.15 * x3 + 0.01 * z1, r3),
    ]
}

const MASSES: [f64; 3] = [3.0, 2.0, 1.2];

fn inertia_std(i: usize) -> Matrix3<f64> {
    match i {
        0 => Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025),
        1 => Matrix3::new(0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.004),
        _ => Matrix3::new(0.002, 0.0, 0.0005, 0.0, 0.012, 0.0, 0.0005, 0.0, 0.011),
    }
}

#[test]
fn prismatic_joint_kind_and_axis() {
    let m = standard();
    assert_eq!(m.joints()[1].kind, JointKind::Prismatic);
    assert_eq!(m.joints()[1].limits.lower, -0.1);
    for m in [standard(), modified(), urdf()] {
        assert_eq!(m.dof(), 3);
        assert_eq!(m.joints()[1].kind, JointKind::Prismatic);
    }
}

#[test]
fn standard_dh_matches_closed_form() {
    let m = standard();
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let q = rng.vec(3, -2.0, 2.0);
        let s = fk(&m, &q);
        let cf = closed_form(&q);
        for i in 0..3 {
            assert!((s[i].com - cf[i].0).norm() < 1e-12, "COM {i} at {q:?}");
            let iw = cf[i].1 * inertia_std(i) * cf[i].1.transpose();
            assert!(
                max_diff(s[i].inertia.iter(), iw.iter()) < 1e-12,
                "inertia {i}"
            );
            assert_eq!(s[i].mass, MASSES[i]);
        }
    }
}

/// M from finite-difference COM Jacobians of the closed form and angular-velocity Jacobians
/// read off the chain (ω1 = ω2 = q̇1 z0, ω3 = q̇1 z0 + q̇3 z1).
fn closed_form_mass_matrix(q: &[f64]) -> DMatrix<f64> {
    let h = 1e-6;
    let mut jv = [
        DMatrix::zeros(3, 3),
        DMatrix::zeros(3, 3),
        DMatrix::zeros(3, 3),
    ];
    for k in 0..3 {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[k] += h;
        qm[k] -= h;
        let (p, m) = (closed_form(&qp), closed_form(&qm));
        for (i, jvi) in jv.iter_mut().enumerate() {
            let d = (p[i].0 - m[i].0) / (2.0 * h);
            jvi.fixed_view_mut::<3, 1>(0, k).copy_from(&d);
        }
    }
    let cf = closed_form(q);
    let z0 = Vector3::z();
    let z1 = cf[0].1.column(2).into_owned();
    let mut out = DMatrix::zeros(3, 3);
    for i in 0..3 {
        let mut jw = DMatrix::zeros(3, 3);
        jw.fixed_view_mut::<3, 1>(0, 0).copy_from(&z0);
        if i == 2 {
            jw.fixed_view_mut::<3, 1>(0, 2).copy_from(&z1);
        }
        let iw = cf[i].1 * inertia_std(i) * cf[i].1.transpose();
        let iw = DMatrix::from_iterator(3, 3, iw.iter().copied());
        out += jv[i].transpose() * &jv[i] * MASSES[i] + jw.transpose() * iw * &jw;
    }
    out
}

#[test]
fn mass_matrix_matches_closed_form() {
    let mut rng = Rng::new(11);
    for m in [standard(), modified(), urdf()] {
        for _ in 0..10 {
            let q = rng.vec(3, -2.0, 2.0);
            let a = mass_matrix(&m, &q);
            let b = closed_form_mass_matrix(&q);
            assert!(
                max_diff(a.iter(), b.iter()) < 1e-7,
                "{}: {a} vs {b}",
                m.name()
            );
        }
    }
}

#[test]
fn standard_modified_and_urdf_agree() {
    let (s, md, u) = (standard(), modified(), urdf());
    let mut rng = Rng::new(3);
    for _ in 0..50 {
        let q = rng.vec(3, -2.0, 2.0);
        let a = fk(&s, &q);
        for other in [&md, &u] {
            let b = fk(other, &q);
            for i in 0..3 {
                assert!(
                    (a[i].com - b[i].com).norm() < 1e-12,
                    "{} COM {i}",
                    other.name()
                );
                assert!(
                    max_diff(a[i].inertia.iter(), b[i].inertia.iter()) < 1e-12,
                    "{} inertia {i}",
                    other.name()
                );
                assert!(
                    (a[i].axis - b[i].axis).norm() < 1e-12,
                    "{} axis {i}",
                    other.name()
                );
                assert!((a[i].mass - b[i].mass).abs() < 1e-12);
            }
        }
    }
}

/// M, C and G through the numeric reference agree across the three descriptions.
#[test]
fn numeric_dynamics_agree() {
    use symdyn_model::numeric::{Workspace, coriolis_matrix, gravity, mass_matrix as crba};
    let models = [standard(), modified(), urdf()];
    let mut rng = Rng::new(17);
    for _ in 0..20 {
        let q = rng.vec(3, -2.0, 2.0);
        let qd = rng.vec(3, -2.0, 2.0);
        let mut results = Vec::new();
        for m in &models {
            let mut ws = Workspace::new(m);
            let (mut mm, mut c, mut g) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 3]);
            crba(m, &mut ws, &q, &mut mm).unwrap();
            coriolis_matrix(m, &mut ws, &q, &qd, &mut c).unwrap();
            gravity(m, &mut ws, &q, &mut g).unwrap();
            results.push((mm, c, g));
        }
        for r in &results[1..] {
            assert!(max_diff(&results[0].0, &r.0) < 1e-12);
            assert!(max_diff(&results[0].1, &r.1) < 1e-12);
            assert!(max_diff(&results[0].2, &r.2) < 1e-11);
        }
    }
}
