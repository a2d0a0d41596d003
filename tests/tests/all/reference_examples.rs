//! Baxter's generated code on the 20 states of the Pinocchio fixture
//! (`tests/support/fixtures/baxter_left_examples.json`, values from Pinocchio 4.1.0):
//! M, C, G, M⁻¹ and τ = M q̈ + C q̇ + G within 1e-8 relative.

use symdyn_generated::baxter_left;
use symdyn_tests::*;

const TOL: f64 = 1e-8;
const FLOOR: f64 = 1e-3;

fn arr(v: &[f64]) -> [f64; 7] {
    v.try_into().expect("7 values")
}

#[test]
fn baxter_matches_pinocchio_fixture() {
    let states = baxter_fixture();
    for (k, s) in states.iter().enumerate() {
        let (q, qd, qdd) = (arr(&s.q), arr(&s.qd), arr(&s.qdd));
        let ctx = |f: &str| format!("fixture state {k}: {f}");
        let m = flat(&baxter_left::mass_matrix(&q));
        let c = flat(&baxter_left::coriolis_matrix(&q, &qd));
        let g = baxter_left::gravity(&q);
        let minv = flat(&baxter_left::mass_matrix_inverse(&q));
        assert_close(&ctx("M"), &m, &flatten_rows(&s.m), TOL, FLOOR);
        assert_close(&ctx("C"), &c, &flatten_rows(&s.c), TOL, FLOOR);
        assert_close(&ctx("G"), &g, &s.g, TOL, FLOOR);
        assert_close(&ctx("Minv"), &minv, &flatten_rows(&s.minv), TOL, FLOOR);

        // τ = M q̈ + C q̇ + G from the generated parts, and from bias (any implementation).
        let mq = matvec(&m, &qdd);
        let cq = matvec(&c, &qd);
        let tau: Vec<f64> = (0..7).map(|i| mq[i] + cq[i] + g[i]).collect();
        assert_close(&ctx("tau = M qdd + C qd + G"), &tau, &s.tau, TOL, FLOOR);
        let b = baxter_left::bias(&q, &qd);
        let tau_b: Vec<f64> = (0..7).map(|i| mq[i] + b[i]).collect();
        assert_close(&ctx("tau = M qdd + bias"), &tau_b, &s.tau, TOL, FLOOR);

        // Forward dynamics recovers the fixture's q̈ from its τ.
        let qdd_fd = baxter_left::forward_dynamics(&q, &qd, &arr(&s.tau));
        assert_close(
            &ctx("forward_dynamics(tau) = qdd"),
            &qdd_fd,
            &s.qdd,
            1e-7,
            FLOOR,
        );

        // The combined function.
        let d = baxter_left::dynamics(&q, &qd);
        assert_close(
            &ctx("dynamics.m"),
            &flat(&d.m),
            &flatten_rows(&s.m),
            TOL,
            FLOOR,
        );
        assert_close(
            &ctx("dynamics.c"),
            &flat(&d.c),
            &flatten_rows(&s.c),
            TOL,
            FLOOR,
        );
        assert_close(&ctx("dynamics.g"), &d.g, &s.g, TOL, FLOOR);
        assert_close(
            &ctx("dynamics.minv"),
            &flat(&d.minv),
            &flatten_rows(&s.minv),
            TOL,
            FLOOR,
        );
    }
}

#[test]
fn fixture_joint_names_match() {
    let text = include_str!("../../support/fixtures/baxter_left_examples.json");
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let names: Vec<&str> = v["header"]["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(names, baxter_left::JOINT_NAMES.to_vec());
}
