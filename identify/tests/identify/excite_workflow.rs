//! The workflow on a compiled-in arm: excite → synthetic measurements → least squares (solved
//! here, by SVD) → physically consistent π → identified robot file, which loads and reproduces
//! the true base parameters.

use std::path::Path;
use std::time::Instant;

use crate::support::base_of;
use nalgebra::{DMatrix, DVector};
use symdyn_identify::physical_parameters;
use symdyn_identify::{BaseRegressor, Compiled};
use symdyn_identify::{ExciteOptions, design_excitation};
use symdyn_identify::{FnTorques, synthesize};
use symdyn_identify::{Provenance, identified_robot_file};
use symdyn_model::parse_robot_str;

#[test]
fn baxter_from_excitation_to_identified_robot_file() {
    let any = symdyn_generated::robot("baxter_left").unwrap();
    let robot = Compiled(any);
    let (n, b) = (robot.dof(), robot.base_count());
    let mut o = ExciteOptions::new(10.0);
    o.evaluations = 600;
    let t0 = Instant::now();
    let e = design_excitation(&robot, &o).unwrap();
    let t_excite = t0.elapsed().as_secs_f64();

    // The "true" arm: every link 20 % heavier (centres and inertias about them kept), a
    // consistent π different from the robot file's.
    let text = any.source_files()[0].text;
    let nominal = parse_robot_str("baxter_left.toml", Path::new("."), text).unwrap();
    let pi_true: Vec<f64> = nominal
        .joints()
        .iter()
        .flat_map(|j| {
            let mut body = j.body;
            body.mass *= 1.2;
            body.inertia *= 1.2;
            body.standard_parameters()
        })
        .collect();
    let pib_true = base_of(&robot, &pi_true);
    let truth = FnTorques(n, |q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]| {
        let mut y = vec![0.0; n * b];
        robot.base_regressor(q, qd, qdd, &mut y);
        for i in 0..n {
            tau[i] = (0..b).map(|j| y[i * b + j] * pib_true[j]).sum();
        }
    });
    let data = synthesize(&truth, &e.trajectory, 0.0, 0).unwrap();

    // Least squares by SVD, stacked here.
    let mut w = DMatrix::zeros(n * data.len(), b);
    let mut tau = DVector::zeros(n * data.len());
    let mut y = vec![0.0; n * b];
    for (k, m) in data.iter().enumerate() {
        robot.base_regressor(&m.q, &m.qd, &m.qdd, &mut y);
        for i in 0..n {
            tau[k * n + i] = m.tau[i];
            for j in 0..b {
                w[(k * n + i, j)] = y[i * b + j];
            }
        }
    }
    let pib: Vec<f64> = w
        .svd(true, true)
        .solve(&tau, 1e-14)
        .unwrap()
        .iter()
        .copied()
        .collect();
    let err = pib
        .iter()
        .zip(&pib_true)
        .map(|(a, t)| (a - t).abs() / (1.0 + t.abs()))
        .fold(0.0, f64::max);
    assert!(err < 1e-8, "π_b recovered to {err}");

    let t1 = Instant::now();
    let fit = physical_parameters(&robot, &pib).unwrap();
    let t_physical = t1.elapsed().as_secs_f64();
    assert!(fit.residual < 1e-8, "{fit:?}");
    let adjusted: Vec<usize> = (0..n).filter(|&i| fit.links[i].adjusted).collect();
    let prov = Provenance {
        source: "baxter_left",
        data: &["data.csv"],
        adjusted: &adjusted,
    };
    let file = identified_robot_file(text, &robot, &fit.pi, &pib, &[], &prov).unwrap();
    let loaded = parse_robot_str("id.toml", Path::new("."), &file.text).unwrap();
    let pi_loaded = loaded.standard_parameters();
    let back = base_of(&robot, &pi_loaded);
    let rel = back
        .iter()
        .zip(&pib_true)
        .map(|(a, t)| (a - t).abs() / (1.0 + t.abs()))
        .fold(0.0, f64::max);
    assert!(rel < 1e-8, "loaded file's π_b differs by {rel}");
    println!(
        "baxter: condition {:.3} (start {:.3}) in {t_excite:.2} s; physical fit {} iterations, \
         {t_physical:.3} s, adjusted {adjusted:?}, residual {:.1e}",
        e.condition, e.initial_condition, fit.iterations, file.residual
    );
}

#[test]
fn baxter_noisy_and_impossible_base_parameters_stay_consistent() {
    let any = symdyn_generated::robot("baxter_left").unwrap();
    let robot = Compiled(any);
    let pib = base_of(&robot, robot.parameters());
    // Noise of 5 % on every base parameter, then one made impossible outright.
    let mut rng = symdyn_test_support::Rng::new(4);
    let mut noisy: Vec<f64> = pib.iter().map(|p| p * rng.uniform(0.95, 1.05)).collect();
    for case in 0..2 {
        if case == 1 {
            // The first base parameter whose name is a lone Izz: an inertia about an axis < 0.
            let k = (0..robot.base_count())
                .find(|&k| robot.base_name(k).starts_with("Izz"))
                .unwrap();
            noisy[k] = -1.0;
        }
        let t = Instant::now();
        let fit = physical_parameters(&robot, &noisy).unwrap();
        let s = t.elapsed().as_secs_f64();
        assert!(fit.pi.iter().all(|v| v.is_finite()));
        for (i, p) in fit.pi.chunks(10).enumerate() {
            assert!(p[0] >= 0.0, "link {i} mass {}", p[0]);
        }
        println!(
            "baxter case {case}: residual {:.2e}, converged {}, {} iterations, {s:.3} s",
            fit.residual, fit.converged, fit.iterations
        );
        assert!(s < 10.0);
    }
}
