//! Controller settings from raw numbers (delay, sample time, gains, plant mismatch, noise,
//! torque lag, disturbance filter, the incremental predictor's tolerance and refresh period)
//! → validation and a short closed-loop run of the Baxter task: an error, or a summary with no
//! NaN in it (the incremental predictor's audited figures included); never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_controller::Noise;
use symdyn_controller::incremental::IncrementalSettings;
use symdyn_controller::{Gains, InitialInput, Scheme};
use symdyn_experiments::RunSettings;
use symdyn_generated::baxter_left::BaxterLeft;

fuzz_target!(|data: &[u8]| {
    let mut words = data
        .chunks(8)
        .map(|c| {
            let mut b = [0u8; 8];
            b[..c.len()].copy_from_slice(c);
            f64::from_le_bytes(b)
        });
    let mut next = || words.next().unwrap_or(0.0);
    let Ok(gains) = Gains::<7>::uniform(next(), next()) else {
        return;
    };
    let mut s = RunSettings::<7>::new(next(), gains);
    s.ts = next();
    // Short runs only: the run time is what the caps bound, the fuzzer wants many executions.
    s.duration = next().clamp(-1.0, 0.3);
    s.mass_scale = next();
    let flags = data.last().copied().unwrap_or(0);
    if flags & 1 != 0 {
        s.plant_delay = Some(next());
    }
    if flags & 2 != 0 {
        s.noise = Some(Noise {
            q_std: next(),
            qd_std: next(),
            seed: 1,
        });
    }
    if flags & 4 != 0 {
        s.torque_lag = Some(next());
    }
    if flags & 8 != 0 {
        s.disturbance_estimate = Some(next());
    }
    s.initial_input = match flags >> 4 & 3 {
        0 => InitialInput::Hold,
        1 => InitialInput::Zero,
        _ => InitialInput::GravityHold,
    };
    if flags & 64 != 0 {
        s.predictor = None;
    } else if flags & 128 != 0 {
        s.predictor = Some(Scheme::Eq9);
    } else if flags >> 4 & 3 == 3 {
        // Saturating: a huge or negative period is the product's to refuse or bound.
        let refresh_every = next().clamp(-1.0, 1e6) as usize;
        s.predictor = Some(Scheme::Incremental {
            midpoint: true,
            settings: IncrementalSettings {
                tolerance: next(),
                refresh_every,
                audit: true,
            },
        });
    }
    // The product refuses runs beyond `symdyn_controller::MAX_STEPS`; the harness keeps
    // to small ones so that the fuzzer explores settings, not long simulations.
    let samples = s.duration / s.ts;
    if !(samples * (s.delay / s.ts).max(1.0) <= 2e4) {
        return;
    }
    let Ok(run) = symdyn_experiments::simulate(&BaxterLeft, &s) else {
        return;
    };
    let m = &run.summary;
    assert!(m.rms_err.is_finite() || m.unstable, "rms_err {} of a stable run", m.rms_err);
    assert!(!m.rms_err.is_nan(), "rms_err is NaN");
    assert!(m.peak_torque.iter().all(|t| !t.is_nan()), "peak torque NaN");
    if let Some(i) = &m.incremental {
        assert!(i.full + i.suspended <= i.steps, "{i:?}");
        for v in [i.max_estimate, i.max_measured].into_iter().chain(i.max_audited) {
            assert!(!v.is_nan(), "an incremental figure is NaN: {i:?}");
        }
    }
    for v in [m.max_err_window, m.settle_time, m.final_err, m.diverged_at].into_iter().flatten() {
        assert!(!v.is_nan(), "a summary field is NaN: {m:?}");
    }
    assert!(!m.saturated_fraction_last_s.is_nan());
});
