//! NaN-safety: a non-finite sample ends the run as unstable at its time, and no figure of merit
//! is computed from it (checked against closed forms over the finite samples).

use symdyn_controller::RunInfo;
use symdyn_controller::{ControllerConfig, Gains, Sample, SampledDelay, Summary};
use symdyn_generated::{InverseDynamics, Robot};
use symdyn_test_support::arms::TwoLinkArm;

fn sample(t: f64, e: f64, tau: f64) -> Sample<2> {
    Sample {
        t,
        q: [0.0; 2],
        qd: [0.0; 2],
        q_des: [e; 2],
        qd_des: [0.0; 2],
        e1: [e, -e],
        tau_cmd: [tau; 2],
        tau: [tau, -tau],
        q_pred: [0.0; 2],
        effort: [0.0; 2],
    }
}

fn summarize(samples: &[Sample<2>], aborted: bool) -> Summary {
    let cc = ControllerConfig::new(
        SampledDelay::new(0.1, 0.01).unwrap(),
        Gains::uniform(1.0, 1.0).unwrap(),
    );
    let info = RunInfo {
        controller: &cc,
        limits: TwoLinkArm::STANDARD.limits(),
        plant_delay: 0.1,
        mass_scale: 1.0,
        divergence_threshold: 1.0,
        aborted,
        window: [0.0, 1.0],
        open_loop: false,
    };
    Summary::from_samples(samples, &info)
}

#[test]
fn max_abs_keeps_nan() {
    let with_e1 = |e1: [f64; 3]| Sample {
        t: 0.0,
        q: [0.0; 3],
        qd: [0.0; 3],
        q_des: [0.0; 3],
        qd_des: [0.0; 3],
        e1,
        tau_cmd: [0.0; 3],
        tau: [0.0; 3],
        q_pred: [0.0; 3],
        effort: [0.0; 3],
    };
    assert_eq!(with_e1([-3.0, 2.0, 0.0]).max_abs_e1(), 3.0);
    assert!(with_e1([1.0, f64::NAN, 2.0]).max_abs_e1().is_nan());
    assert!(with_e1([f64::NAN, 5.0, 0.0]).max_abs_e1().is_nan());
    assert_eq!(
        with_e1([f64::NEG_INFINITY, 1.0, 0.0]).max_abs_e1(),
        f64::INFINITY
    );
}

#[test]
fn finite_run_has_closed_form_figures() {
    let s: Vec<_> = (0..=100)
        .map(|k| sample(k as f64 * 0.01, 1e-4, 2.0))
        .collect();
    let sum = summarize(&s, false);
    assert!(!sum.unstable);
    assert!((sum.rms_err - 1e-4).abs() < 1e-16, "{}", sum.rms_err);
    assert_eq!(sum.peak_torque, vec![2.0, 2.0]);
    assert_eq!(sum.max_err_window, Some(1e-4));
    assert_eq!(sum.window, [0.0, 1.0]);
}

#[test]
fn an_injected_nan_marks_the_run_unstable_at_its_time() {
    for field in 0..4 {
        let mut s: Vec<_> = (0..=100)
            .map(|k| sample(k as f64 * 0.01, 1e-4, 2.0))
            .collect();
        let k = 37;
        match field {
            0 => s[k].tau[1] = f64::NAN,
            1 => s[k].qd[0] = f64::NAN,
            2 => s[k].e1[0] = f64::INFINITY,
            _ => s[k].tau_cmd[0] = f64::NAN,
        }
        // Later samples carry huge values that must not enter the figures either.
        for x in &mut s[k + 1..] {
            x.tau = [1e9; 2];
        }
        let sum = summarize(&s, false);
        assert!(sum.unstable && sum.diverged && sum.aborted, "field {field}");
        assert_eq!(sum.diverged_at, Some(s[k].t));
        assert!(
            (sum.rms_err - 1e-4).abs() < 1e-16,
            "over the 37 finite samples only"
        );
        assert_eq!(sum.peak_torque, vec![2.0, 2.0]);
        assert_eq!(sum.max_err_window, None);
        assert_eq!(sum.final_err, None);
        assert_eq!(sum.settle_time, None);
        assert!(sum.saturated_fraction_last_s.is_finite());
    }
}

#[test]
fn a_nan_first_sample_leaves_no_nan_fields() {
    let mut s = vec![sample(0.0, 0.0, 0.0)];
    s[0].q[0] = f64::NAN;
    let sum = summarize(&s, false);
    assert!(sum.unstable);
    assert_eq!(sum.diverged_at, Some(0.0));
    assert_eq!(sum.rms_err, 0.0);
    assert_eq!(sum.peak_torque, vec![0.0, 0.0]);
}

/// A model whose bias is NaN: the first commanded torque is NaN.
struct NanBias(TwoLinkArm);

impl InverseDynamics<2> for NanBias {
    fn name(&self) -> &'static str {
        "nan_bias"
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
    fn bias(&self, _q: &[f64; 2], _qd: &[f64; 2]) -> [f64; 2] {
        [f64::NAN; 2]
    }
}

impl Robot<2> for NanBias {
    fn mass_matrix_inverse(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        self.0.mass_matrix_inverse(q)
    }
}

#[test]
fn a_nan_command_stops_the_simulation_when_it_is_sent() {
    use symdyn_controller::{QuinticTrajectory, SimConfig, simulate};
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0, 0.0], [1.0, 1.0]]).unwrap();
    for delay in [0.0, 0.2] {
        let mut cc = ControllerConfig::new(
            SampledDelay::new(delay, 0.01).unwrap(),
            Gains::uniform(1.0, 1.0).unwrap(),
        );
        // Without a predictor the plant still acts on the finite initial input until t = D,
        // but the run must stop at t = 0, when the NaN command is sent.
        cc.predictor = None;
        let r = simulate(
            &NanBias(TwoLinkArm::STANDARD),
            &traj,
            &SimConfig::new(cc, 1.0),
        )
        .unwrap();
        let s = &r.summary;
        assert!(s.unstable && s.aborted, "D = {delay}");
        assert_eq!(s.diverged_at, Some(0.0));
        assert_eq!(r.samples.len(), 1);
        assert_eq!(s.rms_err, 0.0);
    }
}

mod property {
    //! The NaN-propagation invariant for any run: a non-finite value anywhere in any sample
    //! makes the run unstable and aborted at that sample's time, and leaves no NaN in the
    //! summary.
    use super::{sample, summarize};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        #[test]
        fn any_non_finite_sample_makes_the_run_unstable(
            errs in prop::collection::vec(-0.5..0.5f64, 2..200),
            at in any::<prop::sample::Index>(),
            field in 0usize..10,
            bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        ) {
            let mut s: Vec<_> = errs
                .iter()
                .enumerate()
                .map(|(k, &e)| sample(k as f64 * 0.01, e, 10.0 * e))
                .collect();
            let k = at.index(s.len());
            let x = &mut s[k];
            match field {
                0 => x.q[0] = bad,
                1 => x.qd[1] = bad,
                2 => x.q_des[0] = bad,
                3 => x.qd_des[1] = bad,
                4 => x.e1[0] = bad,
                5 => x.tau_cmd[1] = bad,
                6 => x.tau[0] = bad,
                7 => x.q_pred[1] = bad,
                8 => x.effort[0] = bad,
                _ => x.t = bad,
            }
            let m = summarize(&s, false);
            prop_assert!(m.unstable && m.aborted && m.diverged, "{m:?}");
            if field != 9 {
                prop_assert_eq!(m.diverged_at, Some(k as f64 * 0.01));
            }
            prop_assert!(!m.rms_err.is_nan());
            prop_assert!(m.peak_torque.iter().all(|t| !t.is_nan()));
            for v in [m.max_err_window, m.settle_time, m.final_err, m.diverged_at].into_iter().flatten() {
                prop_assert!(!v.is_nan(), "{m:?}");
            }
        }
    }
}
