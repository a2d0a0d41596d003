//! The numeric reference against Pinocchio 4.1.0 on Baxter's left arm: 20 states with M, C
//! (Christoffel), G, M⁻¹ and τ, copied verbatim into `fixtures/baxter_left_examples.json`.

use serde_json::Value;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Model, load_robot_file};

const ROBOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../generated/robots/baxter_left.toml"
);
const FIXTURE: &str = include_str!("../../../../tests/support/fixtures/baxter_left_examples.json");
const TOL: f64 = 1e-8;
/// Forward dynamics inverts M, whose condition number (~1e3 for Baxter) amplifies the ~1e-11
/// agreement of M and τ with the reference; the sampled q̈ comes back to a few 1e-9.
const FD_TOL: f64 = 1e-7;

struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    m: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    minv: Vec<f64>,
    tau: Vec<f64>,
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Nested row-major lists flattened row-major.
fn matrix(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("rows")
        .iter()
        .flat_map(vector)
        .collect()
}

fn states() -> Vec<State> {
    let doc: Value = serde_json::from_str(FIXTURE).expect("fixture is JSON");
    let names: Vec<&str> = doc["header"]["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let model = model();
    let model_names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, model_names, "fixture joint order");
    assert_eq!(
        vector(&doc["header"]["gravity_frame0"]),
        model.gravity().as_slice()
    );
    doc["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| State {
            q: vector(&s["q"]),
            qd: vector(&s["qd"]),
            qdd: vector(&s["qdd"]),
            m: matrix(&s["M"]),
            c: matrix(&s["C"]),
            g: vector(&s["G"]),
            minv: matrix(&s["Minv"]),
            tau: vector(&s["tau"]),
        })
        .collect()
}

fn model() -> Model {
    load_robot_file(ROBOT.as_ref()).expect("Baxter robot file loads")
}

/// ‖got − want‖∞ / ‖want‖∞, the entry-wise max norm.
fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let diff = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let norm = want.iter().map(|b| b.abs()).fold(0.0, f64::max);
    diff / norm
}

fn assert_close(what: &str, index: usize, got: &[f64], want: &[f64]) {
    let e = rel_err(got, want);
    assert!(
        e < TOL,
        "state {index}: {what} relative error {e:.3e}\n got  {got:?}\n want {want:?}"
    );
}

#[test]
fn fixture_has_twenty_states() {
    assert_eq!(states().len(), 20);
}

#[test]
fn matches_pinocchio_on_all_states() {
    let model = model();
    let n = model.dof();
    let mut ws = Workspace::new(&model);
    let (mut m, mut c, mut minv) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    let (mut g, mut tau, mut b, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut worst = [0.0f64; 6];
    for (k, s) in states().iter().enumerate() {
        numeric::mass_matrix(&model, &mut ws, &s.q, &mut m).unwrap();
        assert_close("M", k, &m, &s.m);
        numeric::coriolis_matrix(&model, &mut ws, &s.q, &s.qd, &mut c).unwrap();
        assert_close("C", k, &c, &s.c);
        numeric::gravity(&model, &mut ws, &s.q, &mut g).unwrap();
        assert_close("G", k, &g, &s.g);
        numeric::mass_matrix_inverse(&model, &mut ws, &s.q, &mut minv).unwrap();
        assert_close("Minv", k, &minv, &s.minv);
        numeric::rnea(&model, &mut ws, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
        assert_close("tau", k, &tau, &s.tau);
        // Forward dynamics of Pinocchio's torque gives back the sampled acceleration.
        numeric::forward_dynamics(&model, &mut ws, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
        let e = rel_err(&qdd, &s.qdd);
        assert!(
            e < FD_TOL,
            "state {k}: forward dynamics relative error {e:.3e}"
        );
        // bias = C q̇ + G from the reference matrices.
        numeric::bias(&model, &mut ws, &s.q, &s.qd, &mut b).unwrap();
        let want: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| s.c[i * n + j] * s.qd[j]).sum::<f64>() + s.g[i])
            .collect();
        assert_close("bias", k, &b, &want);
        for (w, e) in worst.iter_mut().zip([
            rel_err(&m, &s.m),
            rel_err(&c, &s.c),
            rel_err(&g, &s.g),
            rel_err(&minv, &s.minv),
            rel_err(&tau, &s.tau),
            rel_err(&qdd, &s.qdd),
        ]) {
            *w = w.max(e);
        }
    }
    eprintln!(
        "worst relative errors M, C, G, Minv, tau, qdd: {:?}",
        worst.map(|e| format!("{e:.1e}"))
    );
}

/// Standard DH table of the left arm as published with the reference data
/// (`baxter_left_arm_dh.json`): (a, d, α, θ_offset) per link, with d3 = 0.36442 m.
const DH: [(f64, f64, f64, f64); 7] = [
    (0.069, 0.27035, -std::f64::consts::FRAC_PI_2, 0.0),
    (
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
    ),
    (0.069, 0.36442, -std::f64::consts::FRAC_PI_2, 0.0),
    (0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0),
    (0.01, 0.37429, -std::f64::consts::FRAC_PI_2, 0.0),
    (0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0),
    (0.0, 0.3945, 0.0, 0.0),
];

/// Centres of mass in DH frame i, from the same table.
const COM_DH: [[f64; 3]; 7] = [
    [
        -0.05116999999999998,
        0.07907999999999998,
        0.0008599999999999668,
    ],
    [
        0.0026899166429093795,
        -0.005289836074717711,
        0.06845119457838045,
    ],
    [
        -0.07176000000128492,
        0.08155999999966215,
        0.0013200000016228663,
    ],
    [
        0.0015899232671885049,
        -0.011169460947338658,
        0.026112986738813744,
    ],
    [
        -0.011682439971454335,
        0.1311808688101172,
        0.004599795264698713,
    ],
    [
        0.006969999997389588,
        0.0060000000048791025,
        0.06041000000038702,
    ],
    [
        0.0030977222231716225,
        0.0005753714595681256,
        -0.19133432888692622,
    ],
];

/// `Rz(θ) Tz(d) Tx(a) Rx(α)` as a homogeneous matrix.
fn dh_matrix(theta: f64, (a, d, alpha, _): (f64, f64, f64, f64)) -> nalgebra::Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    nalgebra::Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Body i's frame is DH frame i − 1 turned by θ_i (the rest of link i's transform belongs to the
/// next joint's origin), and centres of mass given in DH frame i land where the DH product
/// puts them.
#[test]
fn kinematics_match_the_dh_product() {
    let model = model();
    let mut ws = Workspace::new(&model);
    let mut poses = [symdyn_model::Frame::identity(); 7];
    let mut coms = [nalgebra::Vector3::zeros(); 7];
    for s in states() {
        numeric::link_poses(&model, &mut ws, &s.q, &mut poses).unwrap();
        numeric::com_positions(&model, &mut ws, &s.q, &mut coms).unwrap();
        let mut t = nalgebra::Matrix4::identity();
        for (i, row) in DH.iter().enumerate() {
            let theta = s.q[i] + row.3;
            let (st, ct) = theta.sin_cos();
            let body: nalgebra::Matrix4<f64> = t * nalgebra::Matrix4::new(
                ct, -st, 0.0, 0.0, st, ct, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            );
            let rot = body.fixed_view::<3, 3>(0, 0);
            let pos = body.fixed_view::<3, 1>(0, 3);
            assert!(
                (poses[i].rotation - rot).abs().max() < 1e-12,
                "body {i} rotation"
            );
            assert!(
                (poses[i].translation - pos).abs().max() < 1e-12,
                "body {i} origin"
            );
            t *= dh_matrix(theta, *row);
            let c = COM_DH[i];
            let world = (t * nalgebra::Vector4::new(c[0], c[1], c[2], 1.0)).xyz();
            assert!((coms[i] - world).norm() < 1e-12, "body {i} COM");
        }
    }
}
