//! Synthetic measurements: noise-free torques are the model's, noisy ones differ from them by
//! zero-mean noise of the stated σ, the seed decides the noise, and bad input names the sample.

use crate::support::{Planar2R, base_of};
use symdyn_identify::BaseRegressor;
use symdyn_identify::{ExciteOptions, TrajectoryPoint, design_excitation};
use symdyn_identify::{FnTorques, SynthesizeError, synthesize};

fn setup() -> (Planar2R, Vec<TrajectoryPoint>) {
    let r = Planar2R::bounded();
    let mut o = ExciteOptions::new(20.0);
    o.evaluations = 100;
    o.rate = 500.0;
    let e = design_excitation(&r, &o).unwrap();
    (r, e.trajectory)
}

/// τ = Y_b π_b of the closed-form arm, written out independently of `synthesize`.
fn torque(r: &Planar2R, p: &TrajectoryPoint) -> [f64; 2] {
    let pb = base_of(r, &r.pi);
    let mut y = [0.0; 12];
    r.base_regressor(&p.q, &p.qd, &p.qdd, &mut y);
    [0, 1].map(|i| (0..6).map(|j| y[i * 6 + j] * pb[j]).sum())
}

#[test]
fn noise_free_torques_are_the_models_and_noise_has_the_stated_sigma() {
    let (r, traj) = setup();
    let pb = base_of(&r, &r.pi);
    let model = FnTorques(2, |q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]| {
        let mut y = [0.0; 12];
        r.base_regressor(q, qd, qdd, &mut y);
        for i in 0..2 {
            tau[i] = (0..6).map(|j| y[i * 6 + j] * pb[j]).sum();
        }
    });
    let clean = synthesize(&model, &traj, 0.0, 1).unwrap();
    for (m, p) in clean.iter().zip(&traj) {
        assert_eq!(m.tau, torque(&r, p).to_vec());
        assert_eq!((&m.q, &m.qd, &m.qdd, m.t), (&p.q, &p.qd, &p.qdd, p.t));
    }
    let sigma = 0.3;
    let noisy = synthesize(&model, &traj, sigma, 1).unwrap();
    let e: Vec<f64> = noisy
        .iter()
        .zip(&clean)
        .flat_map(|(a, b)| [a.tau[0] - b.tau[0], a.tau[1] - b.tau[1]])
        .collect();
    let n = e.len() as f64;
    let mean = e.iter().sum::<f64>() / n;
    let sd = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    // 20 000 deviates: the standard errors of mean and σ are 0.7 % of σ.
    assert!(mean.abs() < 0.03 * sigma, "mean {mean}");
    assert!((sd - sigma).abs() < 0.03 * sigma, "sd {sd}");
    // Gaussian: about 68.3 % within one σ.
    let within = e.iter().filter(|x| x.abs() < sigma).count() as f64 / n;
    assert!((within - 0.6827).abs() < 0.015, "within one σ: {within}");
    assert_eq!(noisy, synthesize(&model, &traj, sigma, 1).unwrap());
    assert_ne!(noisy, synthesize(&model, &traj, sigma, 2).unwrap());
}

#[test]
fn bad_input_names_the_sample_and_field() {
    let (_, mut traj) = setup();
    let zero = FnTorques(2, |_: &[f64], _: &[f64], _: &[f64], t: &mut [f64]| {
        t.fill(0.0)
    });
    for s in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            synthesize(&zero, &traj, s, 0),
            Err(SynthesizeError::Sigma(_))
        ));
    }
    traj[7].qd[1] = f64::NAN;
    let e = synthesize(&zero, &traj, 0.1, 0).unwrap_err();
    // Counted from 1, as humans count and as the CSV columns are named: the eighth sample's
    // second velocity.
    assert!(e.to_string().contains("sample 8: qd2"), "{e}");
    traj[7].qd[1] = 0.0;
    traj[3].qdd.pop();
    let e = synthesize(&zero, &traj, 0.1, 0).unwrap_err();
    assert!(matches!(
        e,
        SynthesizeError::Length {
            row: 3,
            field: "qdd",
            found: 1,
            expected: 2
        }
    ));
    traj[3].qdd.push(0.0);
    let nan = FnTorques(2, |_: &[f64], _: &[f64], _: &[f64], t: &mut [f64]| {
        t.fill(f64::NAN)
    });
    assert!(matches!(
        synthesize(&nan, &traj, 0.0, 0),
        Err(SynthesizeError::Torque {
            row: 0,
            joint: 0,
            ..
        })
    ));
}

#[test]
fn noise_that_overflows_is_an_error_not_an_infinite_torque() {
    let (_, traj) = setup();
    let zero = FnTorques(2, |_: &[f64], _: &[f64], _: &[f64], t: &mut [f64]| {
        t.fill(0.0)
    });
    // σ = 1e308 is finite, but a draw beyond 1.8 σ is not.
    let e = synthesize(&zero, &traj, 1e308, 0).unwrap_err();
    assert!(matches!(e, SynthesizeError::NoiseOverflow { .. }), "{e}");
    assert!(e.to_string().contains("1e308"), "{e}");
}
