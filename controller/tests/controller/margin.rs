//! The delay margin: formula checked against the characteristic equation, and a pendulum loop
//! without a predictor stable just below it and unstable just above.

use symdyn_controller::analysis::{delay_margin, min_delay_margin};
use symdyn_controller::{ControllerConfig, Gains, QuinticTrajectory, SimConfig, simulate};
use symdyn_test_support::arms::Pendulum;

/// |s² + ((α+β)s + αβ)e^{−sD}| at s = jω.
fn residual(alpha: f64, beta: f64, omega: f64, d: f64) -> f64 {
    let (c, s) = ((omega * d).cos(), -(omega * d).sin());
    let (nr, ni) = (alpha * beta, (alpha + beta) * omega);
    let re = -omega * omega + nr * c - ni * s;
    let im = nr * s + ni * c;
    re.hypot(im)
}

#[test]
fn margin_solves_the_characteristic_equation() {
    for &(a, b) in &[
        (1.0, 1.0),
        (5.0, 5.0),
        (30.0, 30.0),
        (2.0, 9.0),
        (0.3, 40.0),
    ] {
        let m = delay_margin(a, b);
        assert!(residual(a, b, m.omega, m.delay) < 1e-9 * m.omega * m.omega);
        assert!(m.delay > 0.0);
    }
    // α = β = 1 by hand: ω² = (4 + √20)/2 = 4.2360680, ω = 2.0581710,
    // D = atan(2ω)/ω = 1.3328/2.0582 = 0.64752 s.
    let m = delay_margin(1.0, 1.0);
    assert!((m.omega - 2.058_171).abs() < 1e-6, "{}", m.omega);
    assert!((m.delay - 0.647_5).abs() < 2e-4, "{}", m.delay);
    // 1/gain scaling.
    assert!((delay_margin(10.0, 10.0).delay - m.delay / 10.0).abs() < 1e-12);
}

/// Peak |e₁| over the last 5 s of a 40 s run from a 0.01 rad initial error.
fn late_error(delay: f64, gains: Gains<1>) -> f64 {
    let p = Pendulum {
        m: 1.0,
        l: 1.0,
        g: 0.0,
    };
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0], [0.0]]).unwrap();
    let mut cc = ControllerConfig::new(
        symdyn_controller::SampledDelay::new(delay, 1e-3).unwrap(),
        gains,
    );
    cc.predictor = None;
    cc.saturate = false;
    let mut cfg = SimConfig::new(cc, 40.0);
    cfg.plant_substeps = 1;
    cfg.q0 = Some([0.01]);
    cfg.divergence_threshold = 1e9;
    cfg.abort_threshold = 1e9;
    let r = simulate(&p, &traj, &cfg).unwrap();
    if r.summary.aborted {
        return f64::INFINITY; // grew past 1e9 rad
    }
    r.samples
        .iter()
        .filter(|s| s.t >= 35.0)
        .map(|s| s.e1[0].abs())
        .fold(0.0, f64::max)
}

#[test]
fn pendulum_stable_below_margin_unstable_above() {
    let gains = Gains::uniform(6.0, 8.0).unwrap();
    let dstar = min_delay_margin(&gains);
    assert!(dstar > 0.08 && dstar < 0.12, "{dstar}");
    // 1 ms sampling: zero-order hold adds ≈ 0.5 ms of lag, well inside the ±5 % bracket.
    let below = ((0.95 * dstar) / 1e-3).floor() * 1e-3;
    let above = ((1.05 * dstar) / 1e-3).ceil() * 1e-3;
    let eb = late_error(below, gains);
    let ea = late_error(above, gains);
    eprintln!("D* = {dstar:.5} s; late error at {below} s: {eb:e}, at {above} s: {ea:e}");
    assert!(eb < 0.002, "D = {below} (0.95 D*): late error {eb}");
    assert!(ea > 0.05, "D = {above} (1.05 D*): late error {ea}");
}
