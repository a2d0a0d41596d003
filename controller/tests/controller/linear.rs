//! The Smith-style linearized prediction is exact for a linear plant and differs from the
//! re-simulation for a nonlinear one.

use symdyn_controller::analysis::Linearized;
use symdyn_test_support::arms::Pendulum;

#[test]
fn linearized_prediction_is_exact_for_a_pure_inertia_and_first_order_for_a_pendulum() {
    // A pure inertia m l² q̈ = τ: over 1 s of τ = 0.2, q = q0 + v0 t + τ t²/(2 m l²).
    let arm = Pendulum {
        m: 2.0,
        l: 0.5,
        g: 0.0,
    };
    let lin = Linearized::at(&arm, &[0.3], &[0.1], &[0.0]);
    let (mut q, mut qd) = ([0.3], [0.1]);
    for _ in 0..100 {
        lin.rk4_step(&mut q, &mut qd, &[0.2], 0.01);
    }
    let exact = 0.3 + 0.1 + 0.2 / (2.0 * 0.5);
    assert!((q[0] - exact).abs() < 1e-9, "{} vs {exact}", q[0]);
    // The pendulum's linearization at q0: q̈ ≈ −(g/l) cos q0 (q − q0) − (g/l) sin q0.
    let p = Pendulum {
        m: 1.0,
        l: 0.5,
        g: 9.81,
    };
    let lin = Linearized::at(&p, &[0.4], &[0.0], &[0.0]);
    let a = lin.acceleration(&[0.45], &[0.0], &[0.0])[0];
    let expect = -(9.81 / 0.5) * (0.4f64.sin() + 0.4f64.cos() * 0.05);
    assert!((a - expect).abs() < 1e-4, "{a} vs {expect}");
}
