//! Drive terms (armature, viscous and Coulomb friction) and singular mass matrices, against
//! closed forms on a one- and a two-link arm, the numeric reference and the compiled fixtures.

use symdyn_codegen::dynamics::expand;
use symdyn_model::{Model, numeric, parse_robot_str};
use symdyn_tests::{PLANAR_TOML, Rng, assert_close, robots, two_link};

/// The planar two-link arm with drive terms after each joint's `limits` line.
fn planar_with(drives: [&str; 2], top: &str) -> Model {
    let mut text = String::new();
    let mut k = 0;
    for line in PLANAR_TOML.lines() {
        if line.starts_with("[[link]]") && k == 0 && !top.is_empty() {
            text.push_str(top);
            text.push('\n');
        }
        text.push_str(line);
        text.push('\n');
        if line.starts_with("limits") {
            text.push_str(drives[k]);
            text.push('\n');
            k += 1;
        }
    }
    parse_robot_str("planar_drives.toml", std::path::Path::new("."), &text).unwrap()
}

fn sign(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x.signum() }
}

/// Generated expressions (the expansion the emitted code is printed from) at (q, q̇, τ).
struct Eval {
    m: Vec<f64>,
    c: Vec<f64>,
    f: Vec<f64>,
    fs: Vec<f64>,
    qdd: Vec<f64>,
}

fn generated(model: &Model, q: &[f64], qd: &[f64], tau: &[f64]) -> Eval {
    let e = expand(model);
    let x: Vec<f64> = q.iter().chain(qd).chain(tau).copied().collect();
    Eval {
        m: e.graph.eval(&e.m, &x),
        c: e.graph.eval(&e.c, &x),
        f: e.graph.eval(&e.friction, &x),
        fs: e.graph.eval(&e.friction_smooth, &x),
        qdd: e.graph.eval(&e.qdd, &x),
    }
}

#[test]
fn pendulum_with_armature_and_friction_matches_its_closed_form() {
    let (ja, b, c, eps) = (0.4, 0.3, 0.7, 0.05);
    // The planar arm's first link alone: a pendulum, with a smoothing ε for the smooth friction.
    let text = PLANAR_TOML[..PLANAR_TOML.rfind("\n[[link]]").unwrap()]
        .replacen(
            "\n[[link]]",
            &format!("\nfriction_smoothing = {eps}\n[[link]]"),
            1,
        )
        .replacen(
            "\nlimits",
            &format!("\narmature = {ja}\nviscous = {b}\ncoulomb = {c}\nlimits"),
            1,
        );
    let model = parse_robot_str("pendulum.toml", std::path::Path::new("."), &text).unwrap();
    // Closed form: M = I_zz + m l_c² + J_a, G = m g l_c cos q, F = b q̇ + c sign q̇.
    let (m, lc, izz, g) = (two_link::M1, two_link::L1 - 0.45, two_link::I1, two_link::G);
    let mass = izz + m * lc * lc + ja;
    let mut ws = numeric::Workspace::new(&model);
    for (q, qd, tau) in [(0.3, 1.2, 5.0), (-1.1, -0.4, -2.0), (2.0, 0.0, 1.0)] {
        let gq = m * g * lc * f64::cos(q);
        let fr = b * qd + c * sign(qd);
        let frs = b * qd + c * (qd / eps).tanh();
        let qdd = (tau - gq - fr) / mass;
        let e = generated(&model, &[q], &[qd], &[tau]);
        assert_close("generated M", &e.m, &[mass], 1e-14, 1e-9);
        assert_close("generated F", &e.f, &[fr], 1e-14, 1e-9);
        assert_close("generated smooth F", &e.fs, &[frs], 1e-14, 1e-9);
        assert_close("generated qdd", &e.qdd, &[qdd], 1e-12, 1e-9);
        let mut out = [0.0];
        numeric::forward_dynamics(&model, &mut ws, &[q], &[qd], &[tau], &mut out).unwrap();
        assert_close("numeric qdd", &out, &[qdd], 1e-12, 1e-9);
        numeric::friction(&model, &[qd], &mut out).unwrap();
        assert_close("numeric F", &out, &[fr], 1e-14, 1e-9);
        numeric::friction_smooth(&model, &[qd], &mut out).unwrap();
        assert_close("numeric smooth F", &out, &[frs], 1e-14, 1e-9);
        // τ of inverse dynamics = M q̈ + C q̇ + G with M including the armature.
        numeric::rnea(&model, &mut ws, &[q], &[qd], &[qdd], &mut out).unwrap();
        assert_close("numeric rnea", &out, &[mass * qdd + gq], 1e-12, 1e-9);
    }
    // sign(0) = 0: no Coulomb torque at rest.
    let e = generated(&model, &[0.2], &[0.0], &[0.0]);
    assert_eq!(e.f, [0.0]);
}

#[test]
fn two_link_arm_with_drive_terms_matches_its_closed_form() {
    let (ja, b, c) = ([0.3, 0.05], [0.2, 0.1], [0.5, 0.25]);
    let model = planar_with(
        [
            &format!(
                "armature = {}\nviscous = {}\ncoulomb = {}",
                ja[0], b[0], c[0]
            ),
            &format!(
                "armature = {}\nviscous = {}\ncoulomb = {}",
                ja[1], b[1], c[1]
            ),
        ],
        "",
    );
    let rigid = model.without_drives();
    let mut ws = numeric::Workspace::new(&model);
    let mut rng = Rng::new(77);
    for _ in 0..20 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-2.5, 2.5)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let tau = [rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)];
        let mut m = two_link::mass(&q);
        m[0] += ja[0];
        m[3] += ja[1];
        let cm = two_link::coriolis(&q, &qd);
        let gq = two_link::gravity(&q);
        let fr = [
            b[0] * qd[0] + c[0] * sign(qd[0]),
            b[1] * qd[1] + c[1] * sign(qd[1]),
        ];
        let r: Vec<f64> = (0..2)
            .map(|i| tau[i] - cm[2 * i] * qd[0] - cm[2 * i + 1] * qd[1] - gq[i] - fr[i])
            .collect();
        let det = m[0] * m[3] - m[1] * m[2];
        let qdd = [
            (m[3] * r[0] - m[1] * r[1]) / det,
            (m[0] * r[1] - m[2] * r[0]) / det,
        ];
        let e = generated(&model, &q, &qd, &tau);
        assert_close("generated M", &e.m, &m, 1e-13, 1e-9);
        assert_close("generated F", &e.f, &fr, 1e-14, 1e-9);
        assert_close("generated qdd", &e.qdd, &qdd, 1e-11, 1e-9);
        // The armature does not enter C: Ṁ − 2C stays skew-symmetric.
        let e0 = generated(&rigid, &q, &qd, &tau);
        assert_close("C unchanged by the drives", &e.c, &e0.c, 1e-15, 1e-12);
        let mut out = [0.0; 2];
        numeric::forward_dynamics(&model, &mut ws, &q, &qd, &tau, &mut out).unwrap();
        assert_close("numeric qdd", &out, &qdd, 1e-11, 1e-9);
        let mut mm = [0.0; 4];
        numeric::mass_matrix(&model, &mut ws, &q, &mut mm).unwrap();
        assert_close("numeric M", &mm, &m, 1e-13, 1e-9);
    }
}

/// The compiled-in robots' friction agrees with the numeric reference (forward dynamics with
/// friction is checked by generated_vs_numeric).
#[test]
fn compiled_friction_matches_the_numeric_reference() {
    let mut rng = Rng::new(5);
    for (r, model) in robots() {
        let n = r.dof();
        for _ in 0..10 {
            let mut qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            qd[0] = 0.0; // sign(0) = 0 in both
            let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
            r.friction_into(&qd, &mut got).unwrap();
            numeric::friction(&model, &qd, &mut want).unwrap();
            assert_close(&format!("{} friction", r.name()), &got, &want, 1e-14, 1e-9);
        }
    }
}

#[test]
fn the_point_mass_ur5_has_inverse_but_no_forward_dynamics() {
    use symdyn_runtime::{AnyRobot, CallError, InverseDynamics};
    use symdyn_tests::planar::ur5_point_mass::Ur5PointMass;
    let r = &Ur5PointMass;
    assert!(!AnyRobot::has_forward_dynamics(r));
    let n = 6;
    let (q, qd) = (
        [0.1, -0.5, 0.8, 0.2, -0.3, 0.4],
        [0.2, 0.1, -0.3, 0.5, 0.2, -0.1],
    );
    let (mut m, mut c, mut g, mut minv) = (
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n * n],
    );
    let e = r
        .dynamics_into(&q, &qd, &mut m, &mut c, &mut g, &mut minv)
        .unwrap_err();
    assert_eq!(
        e,
        CallError::NoForwardDynamics {
            robot: "ur5_point_mass"
        }
    );
    assert!(e.to_string().contains("armature"), "{e}");
    let e = r
        .forward_dynamics_into(&q, &qd, &[0.0; 6], &mut [0.0; 6])
        .unwrap_err();
    assert!(matches!(e, CallError::NoForwardDynamics { .. }));
    // M, C, G and τ exist and agree with the numeric reference.
    let path = symdyn_tests::workspace_root().join("tests/robots/ur5_point_mass.toml");
    let model = symdyn_model::load_robot_file(&path).unwrap();
    assert!(model.singularity().is_some());
    let mut ws = numeric::Workspace::new(&model);
    r.mass_coriolis_gravity_into(&q, &qd, &mut m, &mut c, &mut g)
        .unwrap();
    let mut want = vec![0.0; n * n];
    numeric::mass_matrix(&model, &mut ws, &q, &mut want).unwrap();
    assert_close("singular M", &m, &want, 1e-12, 1e-9);
    let qdd = [0.3, -0.2, 0.1, 0.4, -0.5, 0.6];
    let tau = InverseDynamics::inverse_dynamics(r, &q, &qd, &qdd);
    let mut want = vec![0.0; n];
    numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut want).unwrap();
    assert_close("singular tau", &tau, &want, 1e-12, 1e-9);
    // M is singular: joint 6 moves nothing, its row and column vanish.
    let mm = InverseDynamics::mass_matrix(r, &q);
    assert!(mm[5].iter().all(|v| v.abs() < 1e-15), "{:?}", mm[5]);
}

#[test]
fn armature_makes_the_point_mass_ur5_regular() {
    use symdyn_runtime::{AnyRobot, Robot};
    use symdyn_tests::planar::ur5_point_mass_armature::Ur5PointMassArmature;
    let r = &Ur5PointMassArmature;
    assert!(AnyRobot::has_forward_dynamics(r));
    let path = symdyn_tests::workspace_root().join("tests/robots/ur5_point_mass_armature.toml");
    let model = symdyn_model::load_robot_file(&path).unwrap();
    let mut ws = numeric::Workspace::new(&model);
    let (q, qd, tau) = (
        [0.1, -0.5, 0.8, 0.2, -0.3, 0.4],
        [0.2, 0.1, -0.3, 0.5, 0.2, -0.1],
        [1.0, -2.0, 0.5, 0.1, 0.2, -0.1],
    );
    let got = Robot::forward_dynamics(r, &q, &qd, &tau);
    let mut want = [0.0; 6];
    numeric::forward_dynamics(&model, &mut ws, &q, &qd, &tau, &mut want).unwrap();
    assert_close("regularised qdd", &got, &want, 1e-10, 1e-9);
}
