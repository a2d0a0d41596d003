//! The paper's Eq. (9) predictor against the anchored re-simulation on an inverted pendulum.
//! Its prediction error obeys ε(t) = ∫_{t−D}^{t} λ ε(θ) dθ for the open-loop toppling rate
//! λ = √(g/l) (the pendulum balanced upright), which has a growing mode s = λ(1 − e^{−sD}) with
//! s > 0 exactly when λD > 1. Re-simulation has no such mode.

use symdyn_controller::{ControllerConfig, Gains, QuinticTrajectory, Scheme, SimConfig, simulate};
use symdyn_test_support::arms::Pendulum;

fn run(delay: f64, scheme: Scheme) -> bool {
    let p = Pendulum {
        m: 1.0,
        l: 0.5,
        g: 9.81,
    };
    let up = std::f64::consts::PI;
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[up], [up]]).unwrap();
    let mut cc = ControllerConfig::new(
        symdyn_controller::SampledDelay::new(delay, 0.01).unwrap(),
        Gains::uniform(2.0, 2.0).unwrap(),
    );
    cc.predictor = Some(scheme);
    cc.saturate = false;
    let mut cfg = SimConfig::new(cc, 15.0);
    // Already upright at rest: the gravity-holding history (zero at q = π) keeps it there
    // exactly; a 0.01 rad initial error excites the modes.
    cfg.q0 = Some([up + 0.01]);
    let r = simulate(&p, &traj, &cfg).unwrap();
    !r.summary.unstable && r.summary.final_err.unwrap() < 1e-3
}

#[test]
fn eq9_works_for_short_delays_and_fails_beyond_one_over_lambda() {
    let lambda = (9.81_f64 / 0.5).sqrt(); // 4.43 rad/s → 1/λ = 0.226 s
    assert!(0.1 * lambda < 1.0 && 0.5 * lambda > 1.0);
    assert!(
        run(0.1, Scheme::Eq9),
        "Eq. (9) at λD = 0.44 should stabilise"
    );
    assert!(
        run(0.18, Scheme::Eq9),
        "Eq. (9) at λD = 0.80 should stabilise"
    );
    assert!(!run(0.29, Scheme::Eq9), "Eq. (9) at λD = 1.28 should fail");
    assert!(!run(0.5, Scheme::Eq9), "Eq. (9) at λD = 2.2 should fail");
    let resim = Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    };
    assert!(run(0.1, resim));
    assert!(run(0.5, resim), "re-simulation has no internal mode");
}
