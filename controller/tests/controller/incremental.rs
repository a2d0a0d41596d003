//! The incremental predictor against the full re-simulation it approximates (the second
//! algorithm): equal to rounding on an exact plant, within its monitor's reach on plants the
//! model does not match, the same closed loop, and its settings checked.

use symdyn_controller::incremental::{IncrementalSettings, IncrementalStats};
use symdyn_controller::{
    Controller, ControllerConfig, Gains, InitialInput, JointFriction, Noise, Push,
    QuinticTrajectory, SampledDelay, Scheme, SimConfig, SimResult, Trajectory, simulate,
};
use symdyn_test_support::arms::TwoLinkArm;

/// A change to the simulated plant (the model stays the two-link arm).
type PlantChange = dyn Fn(&mut SimConfig<2>);

fn trajectory() -> QuinticTrajectory<2> {
    QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap()
}

fn incremental(settings: IncrementalSettings) -> Scheme {
    Scheme::Incremental {
        midpoint: true,
        settings,
    }
}

fn audited(tolerance: f64) -> IncrementalSettings {
    IncrementalSettings {
        tolerance,
        audit: true,
        ..IncrementalSettings::default()
    }
}

/// A 3 s run of the two-link arm at D = 0.3 s, started off the trajectory so that it swings.
fn run(scheme: Scheme, plant: impl FnOnce(&mut SimConfig<2>)) -> SimResult<2> {
    let arm = TwoLinkArm::STANDARD;
    let traj = trajectory();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(0.3, 0.01).unwrap(),
        Gains::uniform(4.0, 6.0).unwrap(),
    );
    cc.predictor = Some(scheme);
    let mut cfg = SimConfig::new(cc, 3.0);
    let d0 = traj.sample(0.0).q;
    cfg.q0 = Some([d0[0] + 0.1, d0[1] - 0.2]);
    plant(&mut cfg);
    simulate(&arm, &traj, &cfg).unwrap()
}

fn stats(r: &SimResult<2>) -> IncrementalStats {
    r.summary
        .incremental
        .expect("the incremental predictor reports")
}

fn largest_gap(a: &SimResult<2>, b: &SimResult<2>) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples.iter().zip(&b.samples).fold(0.0f64, |m, (x, y)| {
        (0..2).fold(m, |m, j| m.max((x.q[j] - y.q[j]).abs()))
    })
}

#[test]
fn on_the_exact_plant_it_is_the_resimulation_to_rounding() {
    let inc = run(incremental(audited(1e-6)), |_| {});
    let s = stats(&inc);
    let audit = s.max_audited.unwrap();
    eprintln!("exact plant: {s:?}");
    // The measured state differs from the model's RK4 at Ts only by the plant's 1 kHz
    // integration: the first-order update is exact to far below the tolerance.
    assert!(audit < 1e-9, "gap to the full re-simulation {audit:e} rad");
    assert_eq!(s.steps, inc.samples.len());
    // Only the start and the refresh period (every 100 steps) ran the full re-simulation.
    assert!(s.full <= 1 + s.steps / 100, "{s:?}");
    let resim = run(Scheme::default(), |_| {});
    let gap = largest_gap(&inc, &resim);
    assert!(gap < 1e-9, "closed loops differ by {gap:e} rad");
    assert!(resim.summary.incremental.is_none());
}

#[test]
fn on_mismatched_plants_the_monitor_keeps_it_near_the_resimulation() {
    let friction = JointFriction {
        viscous: 0.05,
        coulomb: 0.02,
    };
    let push = Push {
        joint: 1,
        torque: 2.0,
        t0: 1.5,
        t1: 1.6,
    };
    let cases: [(&str, Box<PlantChange>); 4] = [
        ("mass +2 %", Box::new(|c| c.mass_scale = 1.02)),
        // A sudden change after a quiet second: the jump rule must not extrapolate.
        ("push", Box::new(move |c| c.effects.push = Some(push))),
        (
            "friction",
            Box::new(move |c| c.effects.friction = Some(friction)),
        ),
        (
            "noise",
            Box::new(|c| {
                c.noise = Some(Noise {
                    q_std: 1e-4,
                    qd_std: 1e-3,
                    seed: 7,
                })
            }),
        ),
    ];
    let tolerance = 1e-6;
    for (name, plant) in cases {
        let inc = run(incremental(audited(tolerance)), &plant);
        let s = stats(&inc);
        eprintln!("{name}: {s:?}");
        // Every step is the update accepted, a full re-simulation, or suspended.
        let accepted = s.steps - s.full - s.suspended;
        if accepted > 0 {
            // The estimate is not a bound: the audit measures what it let through.
            let audit = s.max_audited.unwrap();
            assert!(audit < 10.0 * tolerance, "{name}: gap {audit:e} rad, {s:?}");
        }
        let resim = run(Scheme::default(), &plant);
        let gap = largest_gap(&inc, &resim);
        assert!(gap < 1e-4, "{name}: closed loops differ by {gap:e} rad");
    }
}

#[test]
fn a_plant_far_from_the_model_suspends_the_update() {
    let s = stats(&run(incremental(audited(1e-6)), |c| c.mass_scale = 1.2));
    eprintln!("mass +20 %: {s:?}");
    assert!(s.suspended > s.steps / 2, "{s:?}");
    // While suspended the steps are the plain re-simulation; the closed loop is the full
    // re-simulation's (the few accepted updates within their audit).
    let inc = run(incremental(audited(1e-6)), |c| c.mass_scale = 1.2);
    let resim = run(Scheme::default(), |c| c.mass_scale = 1.2);
    let gap = largest_gap(&inc, &resim);
    assert!(gap < 1e-4, "closed loops differ by {gap:e} rad");
}

/// Steps the incremental and the full re-simulation controllers with the same measurements
/// and returns the largest difference of their predicted joint angles from step `from` on.
fn replay(
    states: &[([f64; 2], [f64; 2])],
    delay: f64,
    from: usize,
    reset_at: Option<usize>,
) -> f64 {
    let arm = TwoLinkArm::STANDARD;
    let traj = trajectory();
    let config = |scheme| {
        let mut cc = ControllerConfig::new(
            SampledDelay::new(delay, 0.01).unwrap(),
            Gains::uniform(4.0, 6.0).unwrap(),
        );
        cc.predictor = Some(scheme);
        cc
    };
    let q0 = traj.sample(0.0).q;
    let mut a = Controller::new(&arm, &traj, config(incremental(audited(1e-6))), &q0).unwrap();
    let mut b = Controller::new(&arm, &traj, config(Scheme::default()), &q0).unwrap();
    let mut worst = 0.0f64;
    for (k, (q, qd)) in states.iter().enumerate() {
        if Some(k) == reset_at {
            a.reset();
            b.reset();
        }
        let t = k as f64 * 0.01;
        let (x, y) = (a.step(t, q, qd), b.step(t, q, qd));
        if k >= from {
            for j in 0..2 {
                worst = worst.max((a.prediction().0[j] - b.prediction().0[j]).abs());
                assert!(x[j].is_finite() && y[j].is_finite(), "step {k}");
            }
        }
    }
    worst
}

/// The measured states of a closed loop of the two-link arm (the full re-simulation, exact
/// plant), D = 0.3 s.
fn measured_states() -> Vec<([f64; 2], [f64; 2])> {
    run(Scheme::default(), |_| {})
        .samples
        .iter()
        .map(|s| (s.q, s.qd))
        .collect()
}

#[test]
fn an_outlier_measurement_is_met_by_the_full_resimulation() {
    let mut states = measured_states();
    // One velocity reading 50 rad/s off: the update's correction jumps a thousandfold.
    states[120].1[0] += 50.0;
    let gap = replay(&states, 0.3, 0, None);
    assert!(gap < 1e-6, "{gap:e}");
}

#[test]
fn a_reset_and_a_zero_delay_behave_like_the_resimulation() {
    let states = measured_states();
    let gap = replay(&states, 0.3, 0, Some(150));
    assert!(gap < 1e-9, "reset mid-run: {gap:e}");
    // No delay: the prediction is the measurement itself.
    let gap = replay(&states, 0.0, 0, None);
    assert_eq!(gap, 0.0);
}

#[test]
fn a_loose_tolerance_runs_fewer_full_resimulations_and_errs_more() {
    let plant = |c: &mut SimConfig<2>| c.mass_scale = 1.02;
    let tight = stats(&run(incremental(audited(1e-6)), plant));
    let loose = stats(&run(incremental(audited(1e-3)), plant));
    eprintln!("tight {tight:?}\nloose {loose:?}");
    let resimulated = |s: &IncrementalStats| s.full + s.suspended;
    assert!(
        resimulated(&loose) < resimulated(&tight),
        "{tight:?} {loose:?}"
    );
    let audit = |s: &IncrementalStats| s.max_audited.unwrap_or(0.0);
    assert!(audit(&loose) >= audit(&tight), "{tight:?} {loose:?}");
}

#[test]
fn refresh_every_step_is_the_full_resimulation() {
    let settings = IncrementalSettings {
        refresh_every: 1,
        ..audited(1.0)
    };
    let inc = run(incremental(settings), |c| c.mass_scale = 1.2);
    let s = stats(&inc);
    assert_eq!(s.full, s.steps);
    let resim = run(Scheme::default(), |c| c.mass_scale = 1.2);
    assert_eq!(largest_gap(&inc, &resim), 0.0);
}

#[test]
fn before_a_step_the_controller_gives_the_full_resimulation_it_approximates() {
    let arm = TwoLinkArm::STANDARD;
    let traj = trajectory();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(0.2, 0.01).unwrap(),
        Gains::uniform(4.0, 6.0).unwrap(),
    );
    cc.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    let mut c = Controller::new(&arm, &traj, cc, &[0.0, 0.5]).unwrap();
    for k in 0..50 {
        let (q, qd) = ([0.01 * k as f64, 0.5], [0.01, -0.02]);
        let expected = c.resimulated_prediction(&q, &qd);
        c.step(k as f64 * 0.01, &q, &qd);
        assert_eq!(c.prediction(), expected, "step {k}");
    }
}

#[test]
fn the_incremental_predictor_refuses_what_changes_its_model_and_bad_settings() {
    let arm = TwoLinkArm::STANDARD;
    let traj = trajectory();
    let base = || {
        let mut cc = ControllerConfig::new(
            SampledDelay::new(0.3, 0.01).unwrap(),
            Gains::uniform(4.0, 6.0).unwrap(),
        );
        cc.predictor = Some(incremental(IncrementalSettings::default()));
        cc
    };
    let refused = |cc: ControllerConfig<2>| {
        let e = Controller::new(&arm, &traj, cc, &[0.0, 0.5]).unwrap_err();
        e.to_string()
    };
    let mut cc = base();
    cc.disturbance_filter = Some(0.5);
    assert!(refused(cc).contains("fixed model"));
    let mut cc = base();
    cc.prediction_observer = Some(1.0);
    assert!(refused(cc).contains("fixed model"));
    let mut cc = base();
    cc.initial_input = InitialInput::Hold;
    cc.robot_side_loop = Some(symdyn_controller::RobotSideLoop::mhat());
    assert!(refused(cc).contains("fixed model"));
    for (tolerance, refresh_every) in [(0.0, 10), (-1.0, 10), (f64::NAN, 10), (1e-6, 0)] {
        let mut cc = base();
        cc.predictor = Some(incremental(IncrementalSettings {
            tolerance,
            refresh_every,
            audit: false,
        }));
        assert!(
            refused(cc).contains("tolerance"),
            "{tolerance} {refresh_every}"
        );
    }
}
