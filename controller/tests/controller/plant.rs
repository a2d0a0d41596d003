//! Plant wrappers: uniform mass scaling and ideal gravity compensation behave like the physics
//! says (checked against the arm's closed-form M, C, G).

#![allow(clippy::needless_range_loop)]

use symdyn_controller::plant::{GravityCompensated, Scaled};
use symdyn_generated::{InverseDynamics, Robot};
use symdyn_test_support::arms::TwoLinkArm;

#[test]
fn scaled_arm_equals_arm_with_scaled_inertial_parameters() {
    let arm = TwoLinkArm::STANDARD;
    let k = 1.1;
    // Scaling every mass and inertia by k is the arm with m, I multiplied by k.
    let heavy = TwoLinkArm {
        m: [arm.m[0] * k, arm.m[1] * k],
        inertia: [arm.inertia[0] * k, arm.inertia[1] * k],
        ..arm
    };
    let s = Scaled::new(&arm, k);
    let (q, qd, tau) = ([0.4, -1.1], [0.7, 2.0], [3.0, -1.0]);
    let (a, b) = (
        s.forward_dynamics(&q, &qd, &tau),
        heavy.forward_dynamics(&q, &qd, &tau),
    );
    let (ma, mb) = (s.mass_matrix(&q), heavy.mass_matrix(&q));
    let (ia, ib) = (s.mass_matrix_inverse(&q), heavy.mass_matrix_inverse(&q));
    let (ga, gb) = (s.gravity(&q), heavy.gravity(&q));
    let (ca, cb) = (s.coriolis_matrix(&q, &qd), heavy.coriolis_matrix(&q, &qd));
    for i in 0..2 {
        assert!((a[i] - b[i]).abs() < 1e-12);
        assert!((ga[i] - gb[i]).abs() < 1e-12);
        for j in 0..2 {
            assert!((ma[i][j] - mb[i][j]).abs() < 1e-12);
            assert!((ia[i][j] - ib[i][j]).abs() < 1e-12);
            assert!((ca[i][j] - cb[i][j]).abs() < 1e-12);
        }
    }
}

#[test]
fn gravity_compensated_arm_is_the_arm_without_gravity() {
    let arm = TwoLinkArm::STANDARD;
    let free = arm.without_gravity();
    let c = GravityCompensated::new(&arm, true);
    let (q, qd, tau) = ([0.4, -1.1], [0.7, 2.0], [3.0, -1.0]);
    let (a, b) = (
        c.forward_dynamics(&q, &qd, &tau),
        free.forward_dynamics(&q, &qd, &tau),
    );
    let (ba, bb) = (c.bias(&q, &qd), free.bias(&q, &qd));
    for i in 0..2 {
        assert!((a[i] - b[i]).abs() < 1e-12);
        assert!((ba[i] - bb[i]).abs() < 1e-12);
        assert_eq!(c.gravity(&q)[i], 0.0);
    }
    let off = GravityCompensated::new(&arm, false);
    assert_eq!(off.gravity(&q), arm.gravity(&q));
}

/// The arm through only the trait's required methods (M, C, G, M⁻¹): the defaults of `bias`,
/// `forward_dynamics` and `dynamics` must equal the arm's own closed forms.
struct RequiredOnly(TwoLinkArm);

impl InverseDynamics<2> for RequiredOnly {
    fn name(&self) -> &'static str {
        "required_only"
    }
    fn joint_names(&self) -> &'static [&'static str; 2] {
        self.0.joint_names()
    }
    fn limits(&self) -> &'static [symdyn_generated::JointLimits; 2] {
        self.0.limits()
    }
    fn mass_matrix(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        self.0.gravity(q)
    }
}

impl Robot<2> for RequiredOnly {
    fn mass_matrix_inverse(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.mass_matrix_inverse(q)
    }
}

#[test]
fn trait_defaults_match_the_closed_forms() {
    let arm = TwoLinkArm::STANDARD;
    let r = RequiredOnly(arm);
    let (q, qd, tau) = ([0.4, -1.1], [0.7, 2.0], [3.0, -1.0]);
    let (a, b) = (
        r.forward_dynamics(&q, &qd, &tau),
        arm.forward_dynamics(&q, &qd, &tau),
    );
    let (ba, bb) = (r.bias(&q, &qd), arm.bias(&q, &qd));
    let (da, db) = (r.dynamics(&q, &qd), arm.dynamics(&q, &qd));
    for i in 0..2 {
        assert!((a[i] - b[i]).abs() < 1e-12);
        assert!((ba[i] - bb[i]).abs() < 1e-12);
        assert!((da.g[i] - db.g[i]).abs() < 1e-12);
        for j in 0..2 {
            assert!((da.m[i][j] - db.m[i][j]).abs() < 1e-12);
            assert!((da.c[i][j] - db.c[i][j]).abs() < 1e-12);
            assert!((da.minv[i][j] - db.minv[i][j]).abs() < 1e-12);
        }
    }
    // τ = M q̈ + C q̇ + G inverts the forward dynamics.
    let back = r.inverse_dynamics(&q, &qd, &a);
    for i in 0..2 {
        assert!((back[i] - tau[i]).abs() < 1e-12);
    }
}

#[test]
fn adjusted_dynamics_agree_with_the_single_functions() {
    let arm = TwoLinkArm::STANDARD;
    let (q, qd) = ([0.4, -1.1], [0.7, 2.0]);
    let s = Scaled::new(&arm, 0.8);
    let c = GravityCompensated::new(&s, true);
    let d = c.dynamics(&q, &qd);
    assert_eq!(d.g, [0.0, 0.0]);
    let (m, minv) = (c.mass_matrix(&q), c.mass_matrix_inverse(&q));
    for i in 0..2 {
        for j in 0..2 {
            assert!((d.m[i][j] - 0.8 * arm.mass_matrix(&q)[i][j]).abs() < 1e-12);
            assert!((d.m[i][j] - m[i][j]).abs() < 1e-12);
            assert!((d.minv[i][j] - minv[i][j]).abs() < 1e-12);
        }
    }
    assert_eq!(s.factor(), 0.8);
    assert!(c.enabled());
}
