//! The robot's side of the link (issue #22, items 2 and 4): network jitter behind the robot's
//! time-stamped buffer, packet loss, a measurement delay, and the command-rate limit, each
//! checked against numbers built outside the simulator (the constant-delay run, a hand-built
//! hold of the command sequence, the run with the delays moved to the input, the limit itself).

use symdyn_controller::{
    ControllerConfig, Gains, Network, QuinticTrajectory, SampledDelay, SimConfig, SimResult,
    simulate,
};
use symdyn_test_support::arms::TwoLinkArm;

const TS: f64 = 0.01;

fn task() -> QuinticTrajectory<2> {
    QuinticTrajectory::new(
        vec![0.0, 1.0, 2.0, 3.0],
        vec![[0.2, 0.4], [0.9, 1.3], [0.5, 0.8], [0.5, 0.8]],
    )
    .unwrap()
}

/// The two-link arm under delay `d` (the controller compensates `d`), α = β = 3, 4 s.
fn config(d: f64) -> SimConfig<2> {
    let gains = Gains::new([3.0; 2], [3.0; 2]).unwrap();
    let cc = ControllerConfig::new(SampledDelay::new(d, TS).unwrap(), gains);
    SimConfig::new(cc, 4.0)
}

fn run(cfg: &SimConfig<2>) -> SimResult<2> {
    simulate(&TwoLinkArm::STANDARD, &task(), cfg).unwrap()
}

/// SplitMix64, written out here (the simulator's generator is not used to check it).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

#[test]
fn jitter_behind_the_buffer_is_the_constant_delay_bit_for_bit() {
    let plain = run(&config(0.3));
    let mut cfg = config(0.3);
    // Network delays uniform on [0.05, 0.29] s, all within D = 0.3 s.
    cfg.network = Some(Network {
        min_delay: 0.05,
        jitter: 0.24,
        loss: 0.0,
        seed: 5,
    });
    let jittered = run(&cfg);
    assert_eq!(jittered.samples, plain.samples);
    assert!(!plain.summary.unstable);
}

#[test]
fn a_network_slower_than_the_delay_is_refused() {
    let mut cfg = config(0.3);
    cfg.network = Some(Network {
        min_delay: 0.1,
        jitter: 0.25,
        loss: 0.0,
        seed: 1,
    });
    let e = simulate(&TwoLinkArm::STANDARD, &task(), &cfg).unwrap_err();
    assert!(e.to_string().contains("largest network delay"), "{e}");
    for loss in [1.0, -0.1, f64::NAN] {
        cfg.network = Some(Network {
            min_delay: 0.0,
            jitter: 0.0,
            loss,
            seed: 1,
        });
        let e = simulate(&TwoLinkArm::STANDARD, &task(), &cfg).unwrap_err();
        assert!(e.to_string().contains("packet loss"), "{e}");
    }
}

#[test]
fn a_lost_command_holds_the_last_applied_one() {
    let (d, seed, loss) = (0.3, 11, 0.2);
    let mut cfg = config(d);
    cfg.network = Some(Network {
        min_delay: 0.0,
        jitter: 0.1,
        loss,
        seed,
    });
    let r = run(&cfg);
    // The documented draws: per command, the delay's uniform then the loss's, from SplitMix64
    // seeded with seed ^ the bytes of "network".
    let mut state = seed ^ 0x006E_6574_776F_726B;
    let lost: Vec<bool> = (0..r.samples.len())
        .map(|_| {
            splitmix(&mut state);
            splitmix(&mut state) < loss
        })
        .collect();
    let n = lost.iter().filter(|&&l| l).count();
    assert!(n > 40 && n < 120, "{n} of {} lost", lost.len());
    // By hand: from t = D the arm receives the command sent D earlier, or on a loss the last
    // one that arrived (the initial torque if none has).
    let ds = (d / TS).round() as usize;
    let mut held = r.samples[0].tau;
    for (k, s) in r.samples.iter().enumerate() {
        if k < ds {
            continue;
        }
        if !lost[k - ds] {
            held = r.samples[k - ds].tau_cmd;
        }
        assert_eq!(s.tau, held, "sample {k}");
    }
    // The controller is not told: it still tracks (the arm is slow against 20 % losses).
    let err = r.summary.max_err_window.unwrap();
    assert!(err < 1e-2, "{err}");
    // No loss is the plain run.
    cfg.network.as_mut().unwrap().loss = 0.0;
    assert_eq!(run(&cfg).samples, run(&config(d)).samples);
}

#[test]
fn a_measurement_delay_is_the_same_total_delay_at_the_input() {
    let (d, s) = (0.2, 0.1);
    // The controller compensates D + S from the measurement of t − S ...
    let mut cfg = config(d + s);
    cfg.measurement_delay = s;
    cfg.plant_delay = Some(d);
    let measured = run(&cfg);
    // ... so the arm moves as under an input delay of D + S with an undelayed measurement:
    // the controller's steps are the same, S later, and their commands S sooner in transit.
    let at_input = run(&config(d + s));
    assert_eq!(measured.samples.len(), at_input.samples.len());
    for (a, b) in measured.samples.iter().zip(&at_input.samples) {
        assert_eq!((a.q, a.qd, a.tau), (b.q, b.qd, b.tau), "t = {}", a.t);
    }
    // The first command (computed at t = S from the measurement of t = 0) acts at D + S;
    // until then the initial input.
    let (first, m) = (((d + s) / TS).round() as usize, (s / TS).round() as usize);
    let initial = measured.samples[0].tau;
    assert!(measured.samples[..first].iter().all(|x| x.tau == initial));
    assert_eq!(measured.samples[first].tau, measured.samples[m].tau_cmd);
    assert_ne!(measured.samples[first].tau, initial);
    // Against the run without a measurement delay (input delay D), both run to 6 s so that
    // their start transients (e^(−3t) from D and from D + S) are gone: each then rests on the
    // task to the predictor's integration error with an exact model (RK4 at Ts over the
    // buffered inputs against the plant's RK4 at 1 kHz; measured 5.8e-6 and 2.0e-6 rad over the
    // last second, the order of the sweep's 5.7e-6 on Baxter). Each is held to 2e-5 rad of the
    // task (an independent number), so they agree to 4e-5 rad (measured 3.8e-6).
    let long = |mut c: SimConfig<2>| {
        c.duration = 6.0;
        run(&c)
    };
    let (long, plain) = (long(cfg), long(config(d)));
    let mut diff = 0.0_f64;
    for (a, b) in long.samples.iter().zip(&plain.samples) {
        if a.t >= 5.0 {
            for i in 0..2 {
                assert!(a.e1[i].abs() < 2e-5, "t = {}: {:?}", a.t, a.e1);
                assert!(b.e1[i].abs() < 2e-5, "t = {}: {:?}", b.t, b.e1);
                diff = diff.max((a.q[i] - b.q[i]).abs());
            }
        }
    }
    assert!(diff < 4e-5, "{diff}");
}

#[test]
fn a_bad_measurement_delay_is_refused() {
    for (s, needle) in [
        (0.015, "whole number"),
        (-0.01, "non-negative"),
        (f64::NAN, "non-negative"),
        (0.5, "exceeds"),
    ] {
        let mut cfg = config(0.3);
        cfg.measurement_delay = s;
        let e = simulate(&TwoLinkArm::STANDARD, &task(), &cfg).unwrap_err();
        assert!(e.to_string().contains(needle), "{s}: {e}");
    }
}

#[test]
fn the_rate_limit_bounds_every_plant_step() {
    // One plant step per sample (Ts = h = 1 ms), so every step is a sample.
    let gains = Gains::new([3.0; 2], [3.0; 2]).unwrap();
    let cc = ControllerConfig::new(SampledDelay::new(0.1, 1e-3).unwrap(), gains);
    let mut cfg = SimConfig::new(cc, 2.0);
    cfg.plant_substeps = 1;
    let limit = 20.0;
    cfg.command_rate_limit = Some(limit);
    let r = run(&cfg);
    let step = limit * 1e-3;
    let mut at_limit = 0;
    for w in r.samples.windows(2) {
        for i in 0..2 {
            let change = (w[1].tau[i] - w[0].tau[i]).abs();
            // The clamp adds limit·h to the last torque: one rounding of it.
            assert!(change <= step * (1.0 + 1e-9), "t = {}: {change}", w[1].t);
            at_limit += usize::from(change > 0.999 * step);
        }
    }
    assert!(
        at_limit > 10,
        "the limit never acted ({at_limit} steps at it)"
    );
    // The commands themselves jump by more: the limit is the robot's, not the controller's.
    let jump = r
        .samples
        .windows(2)
        .map(|w| (w[1].tau_cmd[0] - w[0].tau_cmd[0]).abs())
        .fold(0.0, f64::max);
    assert!(jump > step, "{jump}");
}

#[test]
fn a_huge_rate_limit_is_the_plain_run() {
    let mut cfg = config(0.3);
    cfg.command_rate_limit = Some(1e12);
    assert_eq!(run(&cfg).samples, run(&config(0.3)).samples);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        cfg.command_rate_limit = Some(bad);
        let e = simulate(&TwoLinkArm::STANDARD, &task(), &cfg).unwrap_err();
        assert!(e.to_string().contains("rate limit"), "{bad}: {e}");
    }
}
