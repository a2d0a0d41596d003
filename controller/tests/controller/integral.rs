//! Integral action on a 1-DOF double integrator (a pure inertia) with input delay, in torque
//! mode, against closed forms: a constant torque disturbance is removed in steady state, and the
//! loop is stable below and unstable above the integral gain margin of its quasi-polynomial
//! `s³ + (α + β)s² + αβ s + k_I e^{−sD}`, which Routh's criterion gives at D = 0 and Newton's
//! method on the quasi-polynomial (a second algorithm) checks at D > 0.

use num_complex_free::C;
use symdyn_controller::TorqueOffset;
use symdyn_controller::integral::{IntegralAction, gain_for_delay, integral_margin};
use symdyn_controller::plant::Adjusted;
use symdyn_controller::{
    Controller, ControllerConfig, Gains, InitialInput, QuinticTrajectory, RobotSideLoop,
    SampledDelay, Scheme, SimConfig, simulate_plant,
};
use symdyn_test_support::arms::Pendulum;

/// A minimal complex type (the test needs `e^{−sD}` and a division).
mod num_complex_free {
    #[derive(Clone, Copy, Debug)]
    pub struct C(pub f64, pub f64);
    impl C {
        pub fn add(self, o: C) -> C {
            C(self.0 + o.0, self.1 + o.1)
        }
        pub fn mul(self, o: C) -> C {
            C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
        }
        pub fn scale(self, k: f64) -> C {
            C(k * self.0, k * self.1)
        }
        pub fn div(self, o: C) -> C {
            let d = o.0 * o.0 + o.1 * o.1;
            C(
                (self.0 * o.0 + self.1 * o.1) / d,
                (self.1 * o.0 - self.0 * o.1) / d,
            )
        }
        pub fn exp(self) -> C {
            let r = self.0.exp();
            C(r * self.1.cos(), r * self.1.sin())
        }
        pub fn abs(self) -> f64 {
            self.0.hypot(self.1)
        }
    }
}

const ARM: Pendulum = Pendulum {
    m: 2.0,
    l: 0.5,
    g: 0.0,
};
const GAIN: f64 = 3.0;

/// The rightmost root Newton's method finds on the quasi-polynomial from a grid of starts.
fn rightmost_root(k_i: f64, delay: f64) -> C {
    let (kd, kp) = (2.0 * GAIN, GAIN * GAIN);
    let f = |s: C| {
        let e = s.scale(-delay).exp().scale(k_i);
        s.mul(s)
            .mul(s)
            .add(s.mul(s).scale(kd))
            .add(s.scale(kp))
            .add(e)
    };
    let df = |s: C| {
        let e = s.scale(-delay).exp().scale(-delay * k_i);
        s.mul(s)
            .scale(3.0)
            .add(s.scale(2.0 * kd))
            .add(C(kp, 0.0))
            .add(e)
    };
    let mut best = C(f64::NEG_INFINITY, 0.0);
    for i in 0..20 {
        for j in 0..30 {
            let mut s = C(-3.0 + 0.2 * i as f64, 0.3 * j as f64);
            for _ in 0..100 {
                s = C(s.0, s.1).add(f(s).div(df(s)).scale(-1.0));
            }
            if f(s).abs() < 1e-9 && s.0 > best.0 {
                best = s;
            }
        }
    }
    best
}

fn config(delay: f64, integral: Option<f64>) -> ControllerConfig<1> {
    let mut cc = ControllerConfig::new(
        SampledDelay::new(delay, 0.01).unwrap(),
        Gains::uniform(GAIN, GAIN).unwrap(),
    );
    cc.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    cc.initial_input = InitialInput::Zero;
    cc.integral = integral.map(IntegralAction::new);
    cc
}

/// max |e₁| over `window` of a run held at q = 0.3 rad against a constant torque `d`, and
/// whether it diverged.
fn run(delay: f64, k_i: Option<f64>, d: f64, duration: f64, window: [f64; 2]) -> (f64, bool) {
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.3], [0.3]]).unwrap();
    let plant = Adjusted::with(&ARM, TorqueOffset([d]));
    let mut cfg = SimConfig::new(config(delay, k_i), duration);
    cfg.window = Some(window);
    let r = simulate_plant(&ARM, &plant, &traj, &cfg).unwrap();
    (
        r.summary.max_err_window.unwrap_or(f64::INFINITY),
        r.summary.diverged,
    )
}

#[test]
fn the_margin_is_routh_at_zero_delay_and_a_root_crossing_beyond() {
    // Routh on s³ + (α+β)s² + αβ s + k_I: stable iff k_I < (α+β)αβ.
    let routh = (2.0 * GAIN) * GAIN * GAIN;
    assert!((integral_margin(GAIN, GAIN, 0.0) - routh).abs() < 1e-9 * routh);
    for delay in [0.5, 1.0] {
        let k = integral_margin(GAIN, GAIN, delay);
        assert!(k < routh && k > 0.0);
        let below = rightmost_root(0.9 * k, delay);
        let above = rightmost_root(1.1 * k, delay);
        assert!(
            below.0 < 0.0 && above.0 > 0.0,
            "D = {delay}: {below:?}, {above:?}"
        );
    }
}

#[test]
fn a_constant_torque_is_removed_at_d_one_second() {
    let (d, delay) = (0.4, 1.0);
    // Without integral action: the closed-form steady error of the anchored predictor,
    // τ (1 + αβD²/2 + (α+β)D) = m l² αβ e₁ (tests/disturbance.rs), about 1 rad.
    let (a, b, m) = (GAIN, GAIN, 0.5);
    let expected = (1.0 + a * b * delay * delay / 2.0 + (a + b) * delay) * d / (m * a * b);
    let (e, _) = run(delay, None, d, 40.0, [39.0, 40.0]);
    assert!((e - expected).abs() < 1e-6, "{e} vs {expected}");
    // With k_I a third of the margin the slowest root decays at σ = −Re s (≈ 0.39 /s, Newton
    // on the quasi-polynomial): by t = 39 s a transient of ~1 rad is e^{−39σ} ≈ 2e-7 of it.
    // The tolerance 1e-5 rad allows a transient amplitude 40 × the steady error without it.
    let k = gain_for_delay(&Gains::<1>::uniform(GAIN, GAIN).unwrap(), delay);
    let sigma = -rightmost_root(k, delay).0;
    assert!(sigma > 0.3, "slowest decay {sigma} /s");
    let (e, diverged) = run(delay, Some(k), d, 40.0, [39.0, 40.0]);
    assert!(
        !diverged && e < 1e-5,
        "steady error with integral action: {e}"
    );
}

#[test]
fn the_loop_is_stable_below_and_unstable_above_the_margin() {
    let (d, delay) = (0.4, 0.5);
    let k = integral_margin(GAIN, GAIN, delay);
    // 20 % either side: the rightmost root's real part is −0.11 /s below, +0.10 /s above
    // (Newton); decaying below 1e-4 rad by 120 s below the margin, growing above it.
    let (late, diverged) = run(delay, Some(0.8 * k), d, 120.0, [119.0, 120.0]);
    assert!(!diverged && late < 1e-4, "k_I = 0.8 k*: {late} rad");
    let (early, _) = run(delay, Some(1.2 * k), d, 60.0, [10.0, 20.0]);
    let (late, diverged) = run(delay, Some(1.2 * k), d, 60.0, [50.0, 60.0]);
    assert!(
        diverged || late > 10.0 * early,
        "k_I = 1.2 k*: {early} rad early, {late} rad late"
    );
}

#[test]
fn integral_action_refuses_bad_gains_and_the_robot_side_loop() {
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.3], [0.3]]).unwrap();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let cc = config(0.5, Some(bad));
        assert!(
            Controller::new(&ARM, &traj, cc, &[0.3]).is_err(),
            "k_I = {bad}"
        );
    }
    let mut cc = config(0.5, Some(1.0));
    cc.initial_input = InitialInput::Hold;
    cc.robot_side_loop = Some(RobotSideLoop::mhat());
    assert!(Controller::new(&ARM, &traj, cc, &[0.3]).is_err());
}
