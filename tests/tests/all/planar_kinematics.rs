//! Kinematics and dynamics derivatives of the planar two-link arm
//! (`tests/robots/planar_two_link.toml`) against closed forms derived by hand, through the
//! code compiled by `tests/build.rs` and through the symbolic expansion.
//!
//! With `c1 = cos q1`, `c12 = cos(q1 + q2)`, …: the tool (DH frame 2) is at
//! `(l1 c1 + l2 c12, l1 s1 + l2 s12, 0)` rotated by `q1 + q2` about z; τ = M q̈ + C q̇ + G with
//! `M11 = a + 2b c2`, `M12 = M21 = d + b c2`, `b = m2 l1 lc2`, `C q̇ = (h(2 q̇1 q̇2 + q̇2²), −h q̇1²)`,
//! `h = −b s2`, and `G` from `symdyn_tests::two_link`.

use std::path::Path;

use symdyn_codegen::dynamics::expand;
use symdyn_generated::Derivatives;
use symdyn_model::parse_robot_str;
use symdyn_tests::planar::planar_two_link as compiled;
use symdyn_tests::two_link as cf;
use symdyn_tests::*;

const L2: f64 = 0.6;
const TOL: f64 = 1e-12;

fn states() -> Vec<([f64; 2], [f64; 2], [f64; 2])> {
    let mut rng = Rng::new(77);
    let mut v = vec![([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])];
    for _ in 0..500 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-2.5, 2.5)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let x = [rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)];
        v.push((q, qd, x));
    }
    v
}

fn pose(q: &[f64; 2]) -> [[f64; 4]; 4] {
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    [
        [c12, -s12, 0.0, cf::L1 * c1 + L2 * c12],
        [s12, c12, 0.0, cf::L1 * s1 + L2 * s12],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn jacobian(q: &[f64; 2]) -> [[f64; 2]; 6] {
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    [
        [-cf::L1 * s1 - L2 * s12, -L2 * s12],
        [cf::L1 * c1 + L2 * c12, L2 * c12],
        [0.0; 2],
        [0.0; 2],
        [0.0; 2],
        [1.0, 1.0],
    ]
}

/// p̈ at q̈ = 0: centripetal terms of both links; ω̇ = 0 in the plane.
fn jdot_qd(q: &[f64; 2], qd: &[f64; 2]) -> [f64; 6] {
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let w12 = (qd[0] + qd[1]).powi(2);
    [
        -cf::L1 * c1 * qd[0] * qd[0] - L2 * c12 * w12,
        -cf::L1 * s1 * qd[0] * qd[0] - L2 * s12 * w12,
        0.0,
        0.0,
        0.0,
        0.0,
    ]
}

/// (∂τ/∂q, ∂τ/∂q̇) row-major, by hand.
fn dtau(q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2]) -> ([f64; 4], [f64; 4]) {
    let b = cf::M2 * cf::L1 * cf::LC2;
    let (s2, c2) = q[1].sin_cos();
    let s1 = q[0].sin();
    let s12 = (q[0] + q[1]).sin();
    let h = -b * s2;
    let dh = -b * c2; // ∂h/∂q2
    let g2 = cf::M2 * cf::LC2 * cf::G * s12; // −∂G2/∂q1 = −∂G2/∂q2
    let g1 = (cf::M1 * cf::LC1 + cf::M2 * cf::L1) * cf::G * s1;
    let dq = [
        -g1 - g2,
        -2.0 * b * s2 * qdd[0] - b * s2 * qdd[1] + dh * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) - g2,
        -g2,
        -b * s2 * qdd[0] - dh * qd[0] * qd[0] - g2,
    ];
    let dqd = [
        2.0 * h * qd[1],
        2.0 * h * (qd[0] + qd[1]),
        -2.0 * h * qd[0],
        0.0,
    ];
    (dq, dqd)
}

fn minus_minv_times(q: &[f64; 2], a: &[f64; 4]) -> Vec<f64> {
    matmul(&cf::mass_inverse(q), a, 2)
        .iter()
        .map(|x| -x)
        .collect()
}

#[test]
fn compiled_kinematics_match_closed_form() {
    for (q, qd, _) in states() {
        let ctx = |f: &str| format!("{f} at q = {q:?}, qd = {qd:?}");
        let got = compiled::tool_pose(&q);
        assert_close(
            &ctx("pose"),
            got.as_flattened(),
            pose(&q).as_flattened(),
            TOL,
            1.0,
        );
        // Body frame 2 is the elbow's joint frame after its rotation: DH frame 2 without a2.
        let mut elbow = pose(&q);
        elbow[0][3] -= L2 * (q[0] + q[1]).cos();
        elbow[1][3] -= L2 * (q[0] + q[1]).sin();
        let got = compiled::link_poses(&q);
        assert_close(
            &ctx("link 2 pose"),
            got[1].as_flattened(),
            elbow.as_flattened(),
            TOL,
            1.0,
        );
        let got = compiled::tool_jacobian(&q);
        assert_close(
            &ctx("J"),
            got.as_flattened(),
            jacobian(&q).as_flattened(),
            TOL,
            1.0,
        );
        let got = compiled::tool_jacobian_dot_qd(&q, &qd);
        assert_close(&ctx("J̇q̇"), &got, &jdot_qd(&q, &qd), TOL, 1.0);
    }
}

#[test]
fn compiled_derivatives_match_closed_form() {
    let arm = compiled::PlanarTwoLink;
    for (q, qd, x) in states() {
        let ctx = |f: &str| format!("{f} at q = {q:?}, qd = {qd:?}, x = {x:?}");
        let (dq, dqd) = dtau(&q, &qd, &x);
        let d = arm.inverse_dynamics_derivatives(&q, &qd, &x);
        assert_close(&ctx("dtau/dq"), d.dtau_dq.as_flattened(), &dq, TOL, 1.0);
        assert_close(&ctx("dtau/dqd"), d.dtau_dqd.as_flattened(), &dqd, TOL, 1.0);
        // Forward dynamics at τ = x: the hand derivatives at q̈ = FD(q, q̇, τ).
        let qdd = cf::forward(&q, &qd, &x);
        let (dq, dqd) = dtau(&q, &qd, &qdd);
        let f = arm.forward_dynamics_derivatives(&q, &qd, &x);
        assert_close(&ctx("qdd"), &f.qdd, &qdd, 1e-11, 1.0);
        assert_close(
            &ctx("dqdd/dq"),
            f.dqdd_dq.as_flattened(),
            &minus_minv_times(&q, &dq),
            1e-11,
            1.0,
        );
        assert_close(
            &ctx("dqdd/dqd"),
            f.dqdd_dqd.as_flattened(),
            &minus_minv_times(&q, &dqd),
            1e-11,
            1.0,
        );
        assert_close(
            &ctx("dqdd/dtau"),
            f.dqdd_dtau.as_flattened(),
            &cf::mass_inverse(&q),
            1e-11,
            1.0,
        );
    }
}

#[test]
fn symbolic_expansion_matches_closed_form() {
    let model = parse_robot_str("planar_two_link.toml", Path::new("."), PLANAR_TOML).unwrap();
    let e = expand(&model);
    for (q, qd, x) in states() {
        // Variables: q, q̇, τ, then q̈.
        let inputs = [q[0], q[1], qd[0], qd[1], 0.0, 0.0, x[0], x[1]];
        let ctx = |f: &str| format!("expand: {f} at q = {q:?}");
        let k = &e.kinematics;
        let got = e.graph.eval(&k.tool_pose, &inputs);
        assert_close(&ctx("pose"), &got, pose(&q).as_flattened(), TOL, 1.0);
        let got = e.graph.eval(&k.tool_jacobian, &inputs);
        assert_close(&ctx("J"), &got, jacobian(&q).as_flattened(), TOL, 1.0);
        let (dq, dqd) = dtau(&q, &qd, &x);
        assert_close(
            &ctx("dtau/dq"),
            &e.graph.eval(&e.derivatives.dtau_dq, &inputs),
            &dq,
            TOL,
            1.0,
        );
        assert_close(
            &ctx("dtau/dqd"),
            &e.graph.eval(&e.derivatives.dtau_dqd, &inputs),
            &dqd,
            TOL,
            1.0,
        );
    }
}
