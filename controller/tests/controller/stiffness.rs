//! The gravity stiffness against the pendulum's closed form, and the delay margin with gravity
//! against the characteristic equation it solves.

use symdyn_controller::analysis::delay_margin;
use symdyn_controller::analysis::{
    delay_margin_with_gravity, gravity_stiffness, jacobi_eigenvalues,
};
use symdyn_test_support::arms::Pendulum;

#[test]
fn pendulum_stiffness_is_g_cos_q_over_l() {
    let p = Pendulum {
        m: 2.0,
        l: 0.7,
        g: 9.81,
    };
    for q in [0.0, 0.4, 1.2, 2.5, std::f64::consts::PI] {
        let k = gravity_stiffness(&p, &[q])[0];
        // m g l cos q / (m l²): restoring hanging down, toppling upright (rate √(g/l)).
        let exact = 9.81 * q.cos() / 0.7;
        assert!(
            (k - exact).abs() < 1e-6 * (1.0 + exact.abs()),
            "q {q}: {k} vs {exact}"
        );
    }
}

#[test]
fn jacobi_finds_the_eigenvalues_of_a_known_matrix() {
    // [[2, 1], [1, 2]] has eigenvalues 1 and 3; a rotated diag(−1, 0.5, 4) keeps its spectrum.
    let mut a = [[2.0, 1.0], [1.0, 2.0]];
    let e = jacobi_eigenvalues(&mut a);
    assert!((e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12);
    let (c, s) = (0.3f64.cos(), 0.3f64.sin());
    let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let d = [-1.0, 0.5, 4.0];
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
        }
    }
    let e = jacobi_eigenvalues(&mut m);
    for (x, y) in e.iter().zip([-1.0, 0.5, 4.0]) {
        assert!((x - y).abs() < 1e-12);
    }
}

#[test]
fn margin_with_gravity_puts_a_root_on_the_imaginary_axis() {
    // k = 0 is the closed form of `margin`.
    let m0 = delay_margin(30.0, 30.0);
    assert!((delay_margin_with_gravity(30.0, 30.0, 0.0) - m0.delay).abs() < 1e-12);
    for k in [-40.0, -5.0, 3.0, 20.0] {
        let d = delay_margin_with_gravity(30.0, 30.0, k);
        assert!(d.is_finite() && d > 0.0, "k {k}: {d}");
        // Some ω makes s² + k + ((α+β)s + αβ − k)e^{−sD} vanish at s = jω.
        let residual = |w: f64| {
            let (re, im) = ((w * d).cos(), -(w * d).sin());
            let (br, bi) = (900.0 - k, 60.0 * w);
            let (pr, pi) = (br * re - bi * im, br * im + bi * re);
            ((k - w * w + pr).powi(2) + pi.powi(2)).sqrt()
        };
        let best = (1..200_000)
            .map(|i| residual(i as f64 * 1e-3))
            .fold(f64::INFINITY, f64::min);
        assert!(best < 0.5, "k {k}: D {d}, min |char| {best}");
        // Toppling (k < 0) shortens the margin, restoring gravity lengthens it.
        assert_eq!(d < m0.delay, k < 0.0, "k {k}: {d} vs {}", m0.delay);
    }
}
