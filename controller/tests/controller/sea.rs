//! Series elastic actuators and torque sensors on the plant, against closed forms: a stiff SEA
//! with a fast torque loop is the rigid plant; the free oscillation of the link against the
//! motor has the two-mass spring's frequency and the torque loop's decay; the loop divides a
//! gearbox Coulomb friction by (1 + K_τ); the spring carries gravity at rest; the torque sensors'
//! quantization and noise show in the reported effort only.

use symdyn_controller::sea::{BAXTER_SEA, SeaJoint, SeriesElastic};
use symdyn_controller::{
    ControllerConfig, Gains, InitialInput, JointFriction, Push, QuinticTrajectory, SampledDelay,
    SimConfig, SimResult, TorqueSensor, simulate,
};
use symdyn_test_support::arms::{Pendulum, TwoLinkArm};

/// The two-link arm tracking a 2 s move with D = 0.1 s (the predictor on), for `duration` s.
fn two_link(initial: InitialInput, duration: f64) -> (QuinticTrajectory<2>, SimConfig<2>) {
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[-0.5, 0.8], [0.3, 0.2]]).expect("task");
    let mut cc = ControllerConfig::new(
        SampledDelay::new(0.1, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.initial_input = initial;
    (traj, SimConfig::new(cc, duration))
}

fn sea(stiffness: f64, motor_inertia: f64, torque_gain: f64) -> Option<SeriesElastic> {
    Some(SeriesElastic::Uniform(SeaJoint {
        stiffness,
        motor_inertia,
        torque_gain,
    }))
}

fn max_q_difference<const N: usize>(a: &SimResult<N>, b: &SimResult<N>) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(x, y)| (0..N).map(move |i| (x.q[i] - y.q[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_stiff_sea_with_a_fast_torque_loop_is_the_rigid_plant() {
    let arm = TwoLinkArm::STANDARD;
    let (traj, cfg) = two_link(InitialInput::Zero, 3.0);
    let rigid = simulate(&arm, &traj, &cfg).unwrap();
    let run = |s| {
        let mut c = cfg;
        c.effects.sea = s;
        simulate(&arm, &traj, &c).unwrap()
    };
    // Quasi-statically (θ̈ ≈ q̈) the loop gives τ_s = τ_d − (B q̈ + D_τ τ̇_s)/(1 + K_τ): the link
    // sees the firmware's torque less an apparent inertia B/(1 + K_τ) and a lag of
    // D_τ/(1 + K_τ) = 2√(B/(k(1 + K_τ))). Here B/(1 + K_τ) ≈ 1e-6 kg·m² (the arm's smallest
    // inertia is ≈ 0.05) and the lag 20 µs (on torque steps of several N·m at each sample): the
    // trajectories agree to 1e-4 rad over a move of 0.8 rad (measured: 4e-5).
    let stiff = max_q_difference(&rigid, &run(sea(1e4, 1e-4, 100.0)));
    assert!(stiff < 1e-4, "stiff SEA vs rigid: {stiff} rad");
    // Softer actuators leave a visible difference, which shrinks as the loop's apparent motor
    // inertia does (the stiff case is the limit, not a coincidence).
    let soft = max_q_difference(&rigid, &run(sea(300.0, 0.05, 1.0)));
    let mid = max_q_difference(&rigid, &run(sea(3e3, 0.01, 10.0)));
    assert!(
        soft > mid && mid > 10.0 * stiff,
        "{soft} > {mid} > 10 × {stiff}"
    );
    // Before the first command arrives the springs hold the initial pose (they start deflected
    // by the gravity compensation's torque): the first samples are the rigid plant's at rest.
    let r = run(sea(300.0, 0.05, 1.0));
    assert!(
        r.samples[..5]
            .iter()
            .all(|s| s.qd.iter().all(|v| v.abs() < 1e-9))
    );
}

/// The pure inertia `J = m l²` with a Coulomb-free SEA, pushed from rest with `push` N·m while
/// no command has arrived (D = 4 s, zero input, no gravity), sampled every 10 ms for `secs` s.
fn pushed_inertia(
    joint: SeaJoint,
    friction: Option<JointFriction>,
    push: f64,
    secs: f64,
) -> SimResult<1> {
    let arm = Pendulum {
        m: 4.0,
        l: 0.5,
        g: 0.0,
    };
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.0], [0.0]]).unwrap();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(4.0, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.predictor = None;
    cc.initial_input = InitialInput::Zero;
    let mut cfg = SimConfig::new(cc, secs);
    cfg.abort_threshold = f64::INFINITY;
    cfg.divergence_threshold = f64::INFINITY;
    cfg.effects.sea = Some(SeriesElastic::Uniform(joint));
    cfg.effects.friction = friction;
    cfg.effects.push = Some(Push {
        joint: 0,
        torque: push,
        t0: 0.0,
        t1: 100.0,
    });
    simulate(&arm, &traj, &cfg).unwrap()
}

/// The times at which `y` crosses `level` upwards, by linear interpolation.
fn upward_crossings(t: &[f64], y: &[f64], level: f64) -> Vec<f64> {
    (1..y.len())
        .filter(|&k| y[k - 1] < level && y[k] >= level)
        .map(|k| t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))
        .collect()
}

#[test]
fn the_free_oscillation_has_the_two_mass_springs_frequency_and_the_loops_decay() {
    // Link inertia J = 1 kg·m², motor B, spring k, torque gain K. The deflection x = θ − q obeys
    // ẍ + (D_τ k / B) ẋ + k ((1 + K)/B + 1/J) x = const: natural frequency
    // ω_n = √(k((1 + K)/B + 1/J)) (√(k(1/B + 1/J)) at K = 0), decay rate D_τ k / (2B) = ω_t =
    // √(k(1 + K)/B) with the critically damped D_τ, so the torque oscillates at
    // ω_d = √(ω_n² − ω_t²) (= √(k/J)).
    let j_link = 1.0;
    for (k, b, gain) in [(100.0, 100.0, 0.0), (400.0, 100.0, 1.0), (100.0, 50.0, 0.0)] {
        let joint = SeaJoint {
            stiffness: k,
            motor_inertia: b,
            torque_gain: gain,
        };
        let r = pushed_inertia(joint, None, 1.0, 3.0);
        let t: Vec<f64> = r.samples.iter().map(|s| s.t).collect();
        let tau: Vec<f64> = r.samples.iter().map(|s| s.tau[0]).collect();
        let wn = (k * ((1.0 + gain) / b + 1.0 / j_link)).sqrt();
        let wt = (k * (1.0 + gain) / b).sqrt();
        let wd = (wn * wn - wt * wt).sqrt();
        // The oscillation's centre, the constant of the x equation: ẍ + 2ω_t ẋ + ω_n² x =
        // −P/J, so τ_s → −k P / (J ω_n²) (P = 1 N·m).
        let level = -k / (j_link * wn * wn);
        let ups = upward_crossings(&t, &tau, level);
        assert!(ups.len() >= 3, "k {k}: crossings {ups:?}");
        let periods = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
        let measured = 2.0 * std::f64::consts::PI / periods;
        assert!(
            (measured - wd).abs() < 0.01 * wd,
            "k {k} B {b} K {gain}: ω measured {measured} vs ω_d {wd}"
        );
        // Successive peaks of |τ_s − level| decay by e^{−ω_t T_d} over a period T_d.
        let peak = |t0: f64, t1: f64| {
            r.samples
                .iter()
                .filter(|s| s.t >= t0 && s.t < t1)
                .map(|s| (s.tau[0] - level).abs())
                .fold(0.0, f64::max)
        };
        let (a0, a1) = (peak(ups[0], ups[1]), peak(ups[1], ups[2]));
        let measured_decay = (a0 / a1).ln() / (ups[1] - ups[0]);
        assert!(
            (measured_decay - wt).abs() < 0.03 * wt,
            "k {k} B {b} K {gain}: decay {measured_decay} vs ω_t {wt}"
        );
    }
}

#[test]
fn the_torque_loop_divides_a_gearbox_coulomb_friction_by_one_plus_its_gain() {
    // Pushed by P with a Coulomb friction c in the gearbox (θ̇ > 0 throughout), link and motor
    // settle to a common acceleration a: J a = τ_s + P and B a = −(1 + K) τ_s − c, so the
    // friction changes the spring torque by Δτ_s = −c J / ((1 + K) J + B): a rigid joint
    // would pass all of −c to the link; the loop passes ≈ c / (1 + K).
    let (c, push, j_link, b) = (0.5, 2.0, 1.0, 0.01);
    let friction = JointFriction {
        viscous: 0.0,
        coulomb: c,
    };
    for gain in [0.0, 4.0, 9.0] {
        let joint = SeaJoint {
            stiffness: 200.0,
            motor_inertia: b,
            torque_gain: gain,
        };
        let spring = |f| {
            pushed_inertia(joint, f, push, 1.0)
                .samples
                .last()
                .unwrap()
                .tau[0]
        };
        let delta = spring(Some(friction)) - spring(None);
        let expected = -c * j_link / ((1.0 + gain) * j_link + b);
        assert!(
            (delta - expected).abs() < 1e-3 * c,
            "K {gain}: Δτ_s {delta} vs {expected}"
        );
        // B ≪ (1 + K) J: the reduction is 1/(1 + K) to within B / J.
        assert!((delta / -c - 1.0 / (1.0 + gain)).abs() < b / j_link + 1e-3);
    }
}

#[test]
fn at_rest_the_spring_carries_the_gravity_torque() {
    // The pendulum held at 0.6 rad in torque mode (the firmware compensates gravity with the
    // exact model): once settled, the spring torque is m g l sin q and the effort the robot
    // reports beyond its compensation vanishes.
    let arm = Pendulum::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 1.0], vec![[0.6], [0.6]]).unwrap();
    let mut cc = ControllerConfig::new(
        SampledDelay::new(0.2, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cc.initial_input = InitialInput::Zero;
    let mut cfg = SimConfig::new(cc, 4.0);
    cfg.effects.sea = sea(250.0, 0.02, 4.0);
    cfg.q0 = Some([0.5]);
    let r = simulate(&arm, &traj, &cfg).unwrap();
    let last = r.samples.last().unwrap();
    let gravity = arm.m * arm.g * arm.l * last.q[0].sin();
    assert!((last.q[0] - 0.6).abs() < 1e-3, "settled at {}", last.q[0]);
    assert!(
        (last.tau[0] - gravity).abs() < 1e-6 * gravity.max(1.0) + 1e-4,
        "{} vs {gravity}",
        last.tau[0]
    );
    assert!(last.effort[0].abs() < 1e-3, "effort {}", last.effort[0]);
}

#[test]
fn torque_sensors_quantize_and_add_noise_to_the_reported_effort_only() {
    let arm = TwoLinkArm::STANDARD;
    // Gravity hold: the plant does not compensate gravity, so the reported effort is the
    // sensors' reading itself.
    let (traj, cfg) = two_link(InitialInput::GravityHold, 3.0);
    let ideal = simulate(&arm, &traj, &cfg).unwrap();
    let with = |sensor: TorqueSensor| {
        let mut c = cfg;
        c.effects.torque_sensor = Some(sensor);
        simulate(&arm, &traj, &c).unwrap()
    };
    let r = 0.05;
    let q = with(TorqueSensor {
        resolution: Some(r),
        noise: 0.0,
        seed: 1,
    });
    for (s, i) in q.samples[1..].iter().zip(&ideal.samples[1..]) {
        for j in 0..2 {
            let m = s.effort[j] / r;
            assert!(
                (m - m.round()).abs() < 1e-9,
                "t {}: effort {}",
                s.t,
                s.effort[j]
            );
            assert!((s.effort[j] - i.effort[j]).abs() <= 0.5 * r + 1e-12);
        }
    }
    let sigma = 0.2;
    let n = with(TorqueSensor {
        resolution: None,
        noise: sigma,
        seed: 7,
    });
    // The controller does not read the effort here (no disturbance estimate): the plant's
    // applied torque and state are the ideal run's, bit for bit.
    for (s, i) in n.samples.iter().zip(&ideal.samples) {
        assert_eq!(s.tau, i.tau);
        assert_eq!(s.q, i.q);
    }
    let d: Vec<f64> = n.samples[1..]
        .iter()
        .zip(&ideal.samples[1..])
        .flat_map(|(s, i)| (0..2).map(move |j| s.effort[j] - i.effort[j]))
        .collect();
    let count = d.len() as f64;
    let mean = d.iter().sum::<f64>() / count;
    let std = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (count - 1.0)).sqrt();
    // 600 Gaussian draws: the sample deviation is within 5 standard errors, σ/√(2(n − 1)) each,
    // of σ (≈ 14 %), the mean within 5 σ/√n.
    assert!(
        (std - sigma).abs() < 5.0 * sigma / (2.0 * (count - 1.0)).sqrt(),
        "std {std}"
    );
    assert!(mean.abs() < 5.0 * sigma / count.sqrt(), "mean {mean}");
    // Seeded: the same seed gives the same readings.
    let again = with(TorqueSensor {
        resolution: None,
        noise: sigma,
        seed: 7,
    });
    assert!(
        n.samples
            .iter()
            .zip(&again.samples)
            .all(|(a, b)| a.effort == b.effort)
    );
}

#[test]
fn bad_actuators_and_sensors_are_refused() {
    let arm = TwoLinkArm::STANDARD;
    let (traj, cfg) = two_link(InitialInput::Zero, 0.1);
    let refused = |f: &dyn Fn(&mut SimConfig<2>), needle: &str| {
        let mut c = cfg;
        f(&mut c);
        let e = simulate(&arm, &traj, &c).expect_err(needle).to_string();
        assert!(e.contains(needle), "`{e}` does not say `{needle}`");
    };
    for (k, b, g, needle) in [
        (0.0, 0.1, 1.0, "stiffness"),
        (-5.0, 0.1, 1.0, "stiffness"),
        (f64::NAN, 0.1, 1.0, "stiffness"),
        (100.0, 0.0, 1.0, "motor inertia"),
        (100.0, f64::INFINITY, 1.0, "motor inertia"),
        (100.0, 0.1, -1.0, "torque-loop gain"),
        (1e5, 1e-6, 1000.0, "substeps"),
    ] {
        refused(&|c| c.effects.sea = sea(k, b, g), needle);
    }
    refused(&|c| c.effects.sea = Some(SeriesElastic::Baxter), "7-joint");
    for (res, noise, needle) in [
        (Some(0.0), 0.0, "torque-sensor resolution"),
        (Some(f64::NAN), 0.0, "torque-sensor resolution"),
        (None, -1.0, "torque-sensor noise"),
        (None, f64::NAN, "torque-sensor noise"),
    ] {
        let t = TorqueSensor {
            resolution: res,
            noise,
            seed: 1,
        };
        refused(&|c| c.effects.torque_sensor = Some(t), needle);
    }
    assert_eq!(BAXTER_SEA.len(), 7);
}
