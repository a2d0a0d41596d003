//! Generated forward kinematics, tool Jacobian and J̇ q̇ of every compiled-in robot against
//! independent numbers: finite differences of the generated pose, the numeric reference
//! (`symdyn_model::numeric`), and for Baxter the DH robot against its URDF twin.

use nalgebra::{Matrix3, Matrix4, Vector3};
use symdyn_generated::AnyRobot;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, Model};
use symdyn_tests::*;

/// Random states per robot.
const STATES: usize = 500;
/// Central-difference step; truncation ~h² and rounding ~1e-16/h both stay below 1e-9.
const H: f64 = 1e-6;
/// Tolerance against finite differences (relative to the quantity's size, floor 1).
const FD_TOL: f64 = 1e-7;
/// Tolerance against the numeric reference (both exact up to rounding).
const REF_TOL: f64 = 1e-11;

fn pose(r: &dyn AnyRobot, q: &[f64]) -> Matrix4<f64> {
    let mut p = [0.0; 16];
    r.tool_pose_into(q, &mut p).unwrap();
    Matrix4::from_row_slice(&p)
}

fn jacobian(r: &dyn AnyRobot, q: &[f64]) -> Vec<f64> {
    let mut j = vec![0.0; 6 * r.dof()];
    r.tool_jacobian_into(q, &mut j).unwrap();
    j
}

fn homogeneous(f: &Frame) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&f.rotation);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&f.translation);
    m
}

/// Column j of the Jacobian by central differences of the generated pose: the linear part
/// from the position, the angular part `vee(Ṙ Rᵀ)`.
fn fd_column(r: &dyn AnyRobot, q: &[f64], j: usize) -> [f64; 6] {
    let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
    qp[j] += H;
    qm[j] -= H;
    let (tp, tm, t) = (pose(r, &qp), pose(r, &qm), pose(r, q));
    let dt = (tp - tm) / (2.0 * H);
    let rot: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let rdot: Matrix3<f64> = dt.fixed_view::<3, 3>(0, 0).into();
    let w = rdot * rot.transpose();
    [
        dt[(0, 3)],
        dt[(1, 3)],
        dt[(2, 3)],
        w[(2, 1)],
        w[(0, 2)],
        w[(1, 0)],
    ]
}

fn check_state(r: &dyn AnyRobot, model: &Model, ws: &mut Workspace, s: &State) {
    let n = r.dof();
    let ctx = |what: &str| format!("{}: {what} at q = {:?}", r.name(), s.q);
    let t = pose(r, &s.q);
    let want = homogeneous(&numeric::tool_pose(model, ws, &s.q).unwrap());
    assert_close(
        &ctx("tool pose vs numeric"),
        t.as_slice(),
        want.as_slice(),
        REF_TOL,
        1.0,
    );

    let mut poses = vec![0.0; 16 * n];
    r.link_poses_into(&s.q, &mut poses).unwrap();
    let mut frames = vec![Frame::identity(); n];
    numeric::link_poses(model, ws, &s.q, &mut frames).unwrap();
    for (i, f) in frames.iter().enumerate() {
        let got = Matrix4::from_row_slice(&poses[16 * i..16 * (i + 1)]);
        assert_close(
            &ctx("link pose"),
            got.as_slice(),
            homogeneous(f).as_slice(),
            REF_TOL,
            1.0,
        );
    }

    let j = jacobian(r, &s.q);
    let mut want = vec![0.0; 6 * n];
    numeric::tool_jacobian(model, ws, &s.q, &mut want).unwrap();
    assert_close(&ctx("J vs numeric"), &j, &want, REF_TOL, 1.0);
    for c in 0..n {
        let col: Vec<f64> = (0..6).map(|row| j[row * n + c]).collect();
        assert_close(
            &ctx(&format!("J column {c} vs FD")),
            &col,
            &fd_column(r, &s.q, c),
            FD_TOL,
            1.0,
        );
    }

    let mut jdqd = [0.0; 6];
    r.tool_jacobian_dot_qd_into(&s.q, &s.qd, &mut jdqd).unwrap();
    let mut want = [0.0; 6];
    numeric::tool_jacobian_dot_qd(model, ws, &s.q, &s.qd, &mut want).unwrap();
    assert_close(&ctx("J̇q̇ vs numeric"), &jdqd, &want, REF_TOL, 1.0);
    // d/dh J(q + h q̇) q̇ at h = 0, by central differences.
    let shifted = |sign: f64| -> Vec<f64> {
        let q: Vec<f64> =
            s.q.iter()
                .zip(&s.qd)
                .map(|(q, v)| q + sign * H * v)
                .collect();
        let j = jacobian(r, &q);
        (0..6)
            .map(|row| (0..n).map(|c| j[row * n + c] * s.qd[c]).sum())
            .collect()
    };
    let (p, m) = (shifted(1.0), shifted(-1.0));
    let fd: Vec<f64> = p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * H)).collect();
    assert_close(&ctx("J̇q̇ vs FD of J q̇"), &jdqd, &fd, FD_TOL, 1.0);
}

#[test]
fn kinematics_match_finite_differences_and_numeric_reference() {
    for (r, model) in robots() {
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(0x6b69);
        for _ in 0..STATES {
            let s = random_state(&mut rng, r.limits());
            check_state(r, &model, &mut ws, &s);
        }
    }
}

/// The tool is the last body frame moved by the model's constant tool offset.
#[test]
fn tool_pose_is_homogeneous_and_last_link_times_tool() {
    for (r, model) in robots() {
        let n = r.dof();
        let s = random_state(&mut Rng::new(3), r.limits());
        let t = pose(r, &s.q);
        assert_eq!(
            [t[(3, 0)], t[(3, 1)], t[(3, 2)], t[(3, 3)]],
            [0.0, 0.0, 0.0, 1.0]
        );
        let rot: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
        assert!((rot.transpose() * rot - Matrix3::identity()).abs().max() < 1e-12);
        let mut poses = vec![0.0; 16 * n];
        r.link_poses_into(&s.q, &mut poses).unwrap();
        let last = Matrix4::from_row_slice(&poses[16 * (n - 1)..]);
        let want = last * homogeneous(model.tool());
        assert_close(r.name(), t.as_slice(), want.as_slice(), 1e-14, 1.0);
    }
}

/// The URDF robot's tool is `left_wrist`, the frame of joint w2 after its rotation; the DH
/// robot's tool is DH frame 7, `d7 = 0.3945` m further along its z axis. The URDF base (torso)
/// is DH frame 0 moved by the `left_s0` joint origin (yaw 0.7854 rad and an offset). So
/// `T_urdf(q) = X_s0 · T_dh(q) · Tz(−d7)` for every q.
#[test]
// 0.7854 is the URDF's own yaw (rounded π/4), not an approximation made here.
#[allow(clippy::approx_constant)]
fn baxter_urdf_tool_matches_dh_tool() {
    let dh = symdyn_generated::robot("baxter_left").unwrap();
    let urdf = symdyn_generated::robot("baxter_left_urdf").unwrap();
    let x_s0 = homogeneous(&Frame::from_rpy_xyz(
        [0.0, 0.0, 0.7854],
        [0.06402723984846331, 0.2590273845077734, 0.129626],
    ));
    let back = homogeneous(&Frame::translation(0.0, 0.0, -0.3945));
    let mut rng = Rng::new(0xba);
    for _ in 0..STATES {
        let s = random_state(&mut rng, dh.limits());
        let want = x_s0 * pose(dh, &s.q) * back;
        assert_close(
            "URDF tool vs DH tool",
            pose(urdf, &s.q).as_slice(),
            want.as_slice(),
            1e-12,
            1.0,
        );
        // The Jacobians then agree up to the base rotation (the tool origins coincide).
        let (jd, ju) = (jacobian(dh, &s.q), jacobian(urdf, &s.q));
        let rot: Matrix3<f64> = x_s0.fixed_view::<3, 3>(0, 0).into();
        let n = dh.dof();
        let shift = pose(dh, &s.q).fixed_view::<3, 3>(0, 0) * Vector3::new(0.0, 0.0, -0.3945);
        for c in 0..n {
            let v = Vector3::new(jd[c], jd[n + c], jd[2 * n + c]);
            let w = Vector3::new(jd[3 * n + c], jd[4 * n + c], jd[5 * n + c]);
            // Moving the point by `shift` adds ω × shift to its velocity.
            let v_urdf = rot * (v + w.cross(&shift));
            let w_urdf = rot * w;
            let got = [
                ju[c],
                ju[n + c],
                ju[2 * n + c],
                ju[3 * n + c],
                ju[4 * n + c],
                ju[5 * n + c],
            ];
            let want = [
                v_urdf[0], v_urdf[1], v_urdf[2], w_urdf[0], w_urdf[1], w_urdf[2],
            ];
            assert_close("URDF J vs DH J", &got, &want, 1e-12, 1.0);
        }
    }
}

#[test]
fn tool_frame_is_validated() {
    let model = load_model(symdyn_generated::robot("baxter_left").unwrap());
    let mut bad = Frame::identity();
    bad.translation[1] = f64::NAN;
    let err = model
        .clone()
        .with_tool("t.toml", bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("tool") && err.contains("finite"), "{err}");
    let mut skew = Frame::identity();
    skew.rotation[(0, 1)] = 0.5;
    let err = model
        .clone()
        .with_tool("t.toml", skew)
        .unwrap_err()
        .to_string();
    assert!(err.contains("orthonormal"), "{err}");
    let moved = model
        .with_tool("t.toml", Frame::translation(0.0, 0.0, 0.1))
        .unwrap();
    assert_eq!(moved.tool().translation[2], 0.1);
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(numbers).collect(),
        v => vec![v.as_f64().expect("a number")],
    }
}

/// The symbolic kinematics (the graph every backend runs) of the UR5 and Panda URDF robot files
/// place the tool frame at the `tip_link` (`tool0`, `panda_hand_tcp`): pose and Jacobian
/// against Pinocchio's frame placement and frame Jacobian, stored as figures in
/// `tests/support/fixtures/tool_frames_pinocchio.json`. (The numeric reference is held to the
/// same figures in symdyn-model's tests: the two no longer share an unchecked reduction.)
#[test]
fn urdf_tool_frame_in_the_expansion_matches_pinocchio() {
    use symdyn_codegen::dynamics::expand;
    let fixture = symdyn_test_support::fixture("tool_frames_pinocchio.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
    for robot in doc["robots"].as_array().unwrap() {
        let name = robot["name"].as_str().unwrap();
        let path = symdyn_test_support::fixture(&format!("{name}.toml"));
        let model = symdyn_model::load_robot_file(&path).unwrap();
        let n = model.dof();
        let e = expand(&model);
        let (g, k) = (&e.graph, &e.kinematics);
        for s in robot["states"].as_array().unwrap() {
            let mut x = numbers(&s["q"]);
            // The graph's inputs are q, q̇, τ, q̈; the pose and Jacobian read q only.
            x.resize(4 * n, 0.0);
            let pose = g.eval(&k.tool_pose, &x);
            let want = Matrix4::from_fn(|r, c| match (r, c) {
                (3, 3) => 1.0,
                (3, _) => 0.0,
                (r, 3) => numbers(&s["translation"])[r],
                (r, c) => numbers(&s["rotation"])[3 * r + c],
            });
            // `want` is column-major; the graph's pose is row-major.
            let want: Vec<f64> = want.transpose().iter().copied().collect();
            assert_close(&format!("{name}: tool pose"), &pose, &want, 1e-12, 1.0);
            let jac = g.eval(&k.tool_jacobian, &x);
            assert_close(
                &format!("{name}: tool Jacobian"),
                &jac,
                &numbers(&s["jacobian"]),
                1e-12,
                1.0,
            );
        }
    }
}
