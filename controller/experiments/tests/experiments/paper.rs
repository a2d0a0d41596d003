//! The paper's qualitative claims on the generated Baxter arm, against independent numbers:
//! the linearized delay margin (closed form, [`delay_margin`] checked in `margin.rs`) plus the
//! zero-order hold's Ts/2 lag brackets the simulated onset; the predictor keeps D = 0.8…1 s
//! stable and within the settling band after the paper's 4 s mark.

use symdyn_controller::InitialInput;
use symdyn_experiments::reproduce;
use symdyn_generated::baxter_left::BaxterLeft;

#[test]
fn paper_cases_reproduce() {
    let r = reproduce(&BaxterLeft, InitialInput::GravityHold).unwrap();
    let by = |name: &str| r.cases.iter().find(|c| c.case.name == name).unwrap();
    // Without predictor, α = β = 30: margin 0.0216 s, 0.0166 s after the hold's 5 ms lag.
    assert!((r.margin.delay_margin - 0.0216).abs() < 1e-4);
    for stable in ["nopred_d0.00", "nopred_d0.01"] {
        let s = &by(stable).summary;
        assert!(!s.unstable, "{stable}");
        assert!(s.max_err_window.unwrap() < 1e-3, "{stable}");
    }
    for unstable in ["nopred_d0.02", "nopred_d0.04"] {
        assert!(by(unstable).summary.unstable, "{unstable}");
    }
    assert_eq!(r.margin.simulated_last_stable, Some(0.01));
    assert_eq!(r.margin.simulated_onset, Some(0.02));
    for c in &r.cases {
        assert_eq!(c.summary.window, [4.0, 6.0], "{}", c.case.name);
    }
    // With the predictor: stable, converged before 4 s, within the torque limits by construction.
    for name in ["pred_d0.80", "pred_d0.90", "pred_d1.00"] {
        let s = &by(name).summary;
        assert!(!s.unstable, "{name}");
        assert!(
            s.max_err_window.unwrap() < 1e-3,
            "{name}: {:?}",
            s.max_err_window
        );
        assert!(s.settle_time.unwrap() < 4.0, "{name}: {:?}", s.settle_time);
    }
}
