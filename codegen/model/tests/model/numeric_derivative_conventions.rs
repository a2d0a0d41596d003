//! The numeric reference's derivatives follow the generated code's conventions, checked
//! against a closed form: a pendulum with viscous and Coulomb friction, I q̈ = τ − m g l cos q −
//! b q̇ − c sign(q̇). The derivative of sign is 0 (as the generated `sign` node's), also within a
//! step of q̇ = 0, and the angle's derivatives keep their accuracy at |q| = 1000 rad.

use std::path::Path;

use symdyn_model::numeric::{Workspace, forward_dynamics_derivatives};
use symdyn_model::parse_robot_str;

const M: f64 = 2.0;
const L: f64 = 0.5;
const IZZ: f64 = 0.1;
const B: f64 = 0.3;
const C: f64 = 2.0;
const G: f64 = 9.81;

fn pendulum() -> symdyn_model::Model {
    // DH frame 1 at the link's end; centre of mass at the end (x = 0 in frame 1), gravity
    // along −y: the gravity torque is m g l cos q.
    let text = format!(
        "name = \"pendulum\"\nconvention = \"standard\"\ngravity = [0.0, -{G}, 0.0]\n\
         [[link]]\njoint = \"j\"\ntype = \"revolute\"\na = {L}\nd = 0.0\nalpha = 0.0\n\
         theta_offset = 0.0\nmass = {M}\ncom = [0.0, 0.0, 0.0]\n\
         inertia = [[{IZZ}, 0.0, 0.0], [0.0, {IZZ}, 0.0], [0.0, 0.0, {IZZ}]]\n\
         viscous = {B}\ncoulomb = {C}\n"
    );
    parse_robot_str("pendulum.toml", Path::new("."), &text).unwrap()
}

/// ∂q̈/∂q and ∂q̈/∂q̇ of the numeric reference at (q, q̇, τ).
fn numeric(q: f64, qd: f64, tau: f64) -> (f64, f64) {
    let model = pendulum();
    let mut ws = Workspace::new(&model);
    let (mut dq, mut dqd, mut dtau) = ([0.0], [0.0], [0.0]);
    forward_dynamics_derivatives(
        &model,
        &mut ws,
        &[q],
        &[qd],
        &[tau],
        &mut dq,
        &mut dqd,
        &mut dtau,
    )
    .unwrap();
    (dq[0], dqd[0])
}

#[test]
fn the_coulomb_sign_has_no_derivative_even_next_to_zero_speed() {
    let inertia = IZZ + M * L * L;
    for qd in [1.0, 1e-4, 0.0, -3e-4] {
        let (_, dqd) = numeric(0.3, qd, 1.0);
        let want = -B / inertia;
        assert!((dqd - want).abs() < 1e-8, "q̇ = {qd}: {dqd} vs {want}");
    }
}

#[test]
fn angle_derivatives_keep_their_accuracy_far_from_zero() {
    let inertia = IZZ + M * L * L;
    for q in [0.7, 100.0, 1000.0, -1e4] {
        let (dq, _) = numeric(q, 0.5, 1.0);
        let want = M * G * L * q.sin() / inertia;
        let rel = (dq - want).abs() / want.abs().max(1e-3);
        assert!(
            rel < 1e-8,
            "q = {q}: {dq} vs {want} (relative error {rel:e})"
        );
    }
}
