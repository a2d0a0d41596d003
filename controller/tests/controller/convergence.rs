//! The delay-free loop follows the closed-form error dynamics the gains set:
//! ė₂ = −βe₂ ⇒ e₂(t) = e₂(0)e^{−βt}, and ė₁ = e₂ − αe₁ ⇒
//! e₁(t) = e₁(0)e^{−αt} + e₂(0)(e^{−βt} − e^{−αt})/(α − β).

use symdyn_controller::{
    ControllerConfig, ErrorState, Gains, QuinticTrajectory, SimConfig, TrackingLaw, Trajectory,
    simulate,
};
use symdyn_generated::InverseDynamics;
use symdyn_test_support::arms::TwoLinkArm;

#[test]
fn delay_free_loop_converges_at_the_rate_the_gains_set() {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(
        vec![0.0, 1.0, 2.0],
        vec![[0.2, 0.4], [0.9, 1.3], [0.5, 0.8]],
    )
    .unwrap();
    let (alpha, beta) = ([3.0, 4.0], [5.0, 7.0]);
    let gains = Gains::new(alpha, beta).unwrap();
    let mut cc = ControllerConfig::new(
        symdyn_controller::SampledDelay::zero(2.5e-5).unwrap(),
        gains,
    );
    cc.predictor = None;
    // Fine sampling: the zero-order hold lags q̈_des by ≈ Ts/2, a forcing of order
    // (Ts/2)·jerk on ė₂ (≈ 4e-4 rad/s offset at Ts = 1e-4 for this trajectory).
    let mut cfg = SimConfig::new(cc, 2.0);
    cfg.plant_substeps = 1;
    let d0 = traj.sample(0.0);
    let e10 = [0.1, -0.05];
    cfg.q0 = Some([d0.q[0] - e10[0], d0.q[1] - e10[1]]);
    cfg.qd0 = [-0.3, 0.4];
    let r = simulate(&arm, &traj, &cfg).unwrap();
    let e20: Vec<f64> = (0..2)
        .map(|i| (d0.qd[i] - cfg.qd0[i]) + alpha[i] * e10[i])
        .collect();
    for &t in &[0.2, 0.5, 1.0, 1.5] {
        let s = r.samples.iter().find(|s| (s.t - t).abs() < 1e-9).unwrap();
        for i in 0..2 {
            let e2 = (s.qd_des[i] - s.qd[i]) + alpha[i] * s.e1[i];
            let want_e2 = e20[i] * (-beta[i] * t).exp();
            assert!(
                (e2 - want_e2).abs() < 2e-3 * e20[i].abs(),
                "e2[{i}]({t}) = {e2}, closed form {want_e2}"
            );
            let want_e1 = e10[i] * (-alpha[i] * t).exp()
                + e20[i] * ((-beta[i] * t).exp() - (-alpha[i] * t).exp()) / (alpha[i] - beta[i]);
            assert!(
                (s.e1[i] - want_e1).abs() < 2e-3 * e10[i].abs(),
                "e1[{i}]({t}) = {}, closed form {want_e1}",
                s.e1[i]
            );
        }
    }
}

/// Points on the 2-link arm for the algebraic checks.
type Point = ([f64; 2], [f64; 2], [f64; 2], [f64; 2], [f64; 2]);

fn states() -> Vec<Point> {
    vec![
        (
            [0.3, -0.7],
            [0.5, 1.1],
            [0.1, 0.9],
            [-0.4, 0.2],
            [1.5, -2.0],
        ),
        (
            [-1.2, 2.1],
            [-0.3, 0.4],
            [-1.0, 1.7],
            [0.8, -0.6],
            [-0.5, 0.3],
        ),
        ([2.0, 0.1], [1.0, -1.0], [2.2, -0.3], [0.0, 0.0], [0.0, 3.0]),
    ]
}

#[test]
fn efficient_law_equals_the_papers_formula() {
    let arm = TwoLinkArm::STANDARD;
    let law = TrackingLaw::new(Gains::new([2.0, 3.0], [4.0, 1.5]).unwrap());
    for (q, qd, qdes, qddes, qdddes) in states() {
        let des = symdyn_controller::DesiredState {
            q: qdes,
            qd: qddes,
            qdd: qdddes,
        };
        let e = law.error_state(&q, &qd, &des);
        let a = law.torque(&arm, &q, &qd, &des);
        let b = law.torque_paper(&arm, &e, &des);
        for i in 0..2 {
            assert!(
                (a[i] - b[i]).abs() < 1e-10 * (1.0 + a[i].abs()),
                "{a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn law_makes_e2_decay_at_beta_in_the_error_dynamics() {
    // Independent physics: q̈ from M q̈ = τ − C q̇ − G (closed form), then ė₂ = q̈_des − q̈ + α ė₁.
    let arm = TwoLinkArm::STANDARD;
    let alpha = [2.0, 3.0];
    let beta = [4.0, 1.5];
    let law = TrackingLaw::new(Gains::new(alpha, beta).unwrap());
    for (q, qd, qdes, qddes, qdddes) in states() {
        let des = symdyn_controller::DesiredState {
            q: qdes,
            qd: qddes,
            qdd: qdddes,
        };
        let tau = law.torque(&arm, &q, &qd, &des);
        let m = arm.mass_matrix(&q);
        let b = arm.bias(&q, &qd);
        let r = [tau[0] - b[0], tau[1] - b[1]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let qdd = [
            (m[1][1] * r[0] - m[0][1] * r[1]) / det,
            (-m[1][0] * r[0] + m[0][0] * r[1]) / det,
        ];
        let e: ErrorState<2> = law.error_state(&q, &qd, &des);
        let f16 = law.error_rate(&arm, &e, &tau, &des);
        for i in 0..2 {
            let e1d = qddes[i] - qd[i];
            let e2d = qdddes[i] - qdd[i] + alpha[i] * e1d;
            assert!((e2d + beta[i] * e.e2[i]).abs() < 1e-9, "ė₂ ≠ −βe₂");
            assert!((f16.e2[i] - e2d).abs() < 1e-9, "Eq. (16) disagrees");
            assert!((f16.e1[i] - e1d).abs() < 1e-12);
        }
    }
}
