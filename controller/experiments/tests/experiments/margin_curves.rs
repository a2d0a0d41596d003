//! The pick-up's free-fall bound of `sweep`'s margin curves against a simulation: the loaded arm
//! released at rest under the firmware's nominal gravity compensation, integrated by RK4, falls
//! `½ M⁻¹ΔG D²` to second order in D; and the curves' grid of delays.

use std::path::Path;

use symdyn_controller::numeric::NumericRobot;
use symdyn_controller::perturb::with_payload;
use symdyn_controller::{Trajectory, plant::rk4_step};
use symdyn_experiments::baxter_pick_and_place;
use symdyn_experiments::margin_curves::fall_per_kg;
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

#[test]
fn the_fall_bound_matches_a_simulated_free_fall() {
    let model = baxter_model();
    let task = baxter_pick_and_place(BaxterLeft.joint_names(), BaxterLeft.limits()).unwrap();
    let (at, delay, h): (f64, f64, f64) = (3.0, 0.1, 1e-4);
    let loaded = NumericRobot::<7>::new(with_payload(&model, 1.0).unwrap()).unwrap();
    let q0 = task.sample(at).q;
    let (mut q, mut qd) = (q0, [0.0; 7]);
    // The firmware holds the nominal gravity; no command acts over the delay.
    let hold = BaxterLeft.gravity(&q0);
    for _ in 0..(delay / h).round() as usize {
        let tau = hold;
        rk4_step(&loaded, &mut q, &mut qd, &tau, h);
    }
    let fall = (0..7).map(|i| (q[i] - q0[i]).abs()).fold(0.0, f64::max);
    let bound = fall_per_kg(&model, &task, at, delay).unwrap();
    // Second order in D: the relative difference is O(D) of the arm's motion, a few percent
    // over 0.1 s (the fall is 0.035 rad).
    assert!(
        (fall - bound).abs() < 0.05 * bound,
        "simulated {fall}, bound {bound}"
    );
    let quadruple = fall_per_kg(&model, &task, at, 2.0 * delay).unwrap();
    assert!((quadruple - 4.0 * bound).abs() < 1e-12 * bound);
}

/// The margin curves' delays are the multiples of the step up to the largest delay, the end
/// included when it is a multiple; steps outside (0, 1] s are refused.
#[test]
fn the_margin_delays_are_the_multiples_of_the_step() {
    use symdyn_experiments::margin_curves::MarginSettings;
    let d = MarginSettings::default().delays;
    assert_eq!(d.len(), 6);
    for (k, x) in d.iter().enumerate() {
        assert!((x - 0.2 * k as f64).abs() < 1e-15, "{d:?}");
    }
    assert_eq!(
        MarginSettings::with_delay_step(0.1, 1.0)
            .unwrap()
            .delays
            .len(),
        11
    );
    assert_eq!(
        MarginSettings::with_delay_step(0.3, 1.0)
            .unwrap()
            .delays
            .len(),
        4
    );
    assert_eq!(
        MarginSettings::with_delay_step(0.2, 0.5).unwrap().delays,
        [0.0, 0.2, 0.4]
    );
    for bad in [0.0, -0.1, 1.5, f64::NAN, f64::INFINITY] {
        assert!(MarginSettings::with_delay_step(bad, 1.0).is_err(), "{bad}");
    }
    assert!(MarginSettings::with_delay_step(0.2, f64::NAN).is_err());
}
