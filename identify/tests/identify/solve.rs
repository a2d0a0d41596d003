//! Least-squares identification on robots whose base parameters are known in closed form.

use crate::support::*;
use symdyn_identify::Warning;
use symdyn_identify::work;
use symdyn_identify::{Friction, Identification, Options, identify};
use symdyn_test_support::Rng;

const BOTH: Friction = Friction {
    viscous: true,
    coulomb: true,
    armature: false,
};

fn truth_2r(robot: &Planar2R) -> Truth {
    // Not the robot file's values: identification must find these, not the nominal ones.
    let base = robot.base_values().iter().map(|v| v * 1.1 + 0.01).collect();
    Truth {
        base,
        viscous: vec![0.8, 0.3],
        coulomb: vec![0.5, 0.2],
    }
}

fn run(robot: &Planar2R, train: &[symdyn_identify::Sample], friction: Friction) -> Identification {
    let opts = Options {
        friction,
        ..Options::default()
    };
    identify(robot, train, &[], &opts, &mut |_| {}).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-3)
}

/// The 2R regressor itself against an independent identity: the power balance τ·q̇ = dE/dt,
/// dE/dt by a central difference of the energy along (q̇, q̈).
#[test]
fn planar_regressor_obeys_the_power_balance() {
    let robot = Planar2R::example();
    let pb = robot.base_values();
    let mut rng = Rng::new(1);
    let mut yb = [0.0; 12];
    for _ in 0..50 {
        let q = rng.array::<2>(-3.0, 3.0);
        let qd = rng.array::<2>(-2.0, 2.0);
        let qdd = rng.array::<2>(-5.0, 5.0);
        robot.base_regressor_for_test(&q, &qd, &qdd, &mut yb);
        let tau = matvec(&yb, &pb, 2);
        let power = tau[0] * qd[0] + tau[1] * qd[1];
        let h = 1e-5;
        let at = |t: f64| {
            let q = [0, 1].map(|j| q[j] + qd[j] * t + 0.5 * qdd[j] * t * t);
            let qd = [0, 1].map(|j| qd[j] + qdd[j] * t);
            robot.energy(&pb, q, qd)
        };
        let de = (at(h) - at(-h)) / (2.0 * h);
        assert!(
            (power - de).abs() < 1e-6 * (1.0 + power.abs()),
            "{power} vs {de}"
        );
    }
}

trait ForTest {
    fn base_regressor_for_test(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]);
}
impl<T: symdyn_identify::BaseRegressor> ForTest for T {
    fn base_regressor_for_test(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        self.base_regressor(q, qd, qdd, out)
    }
}

#[test]
fn noise_free_torques_recover_base_parameters_and_friction() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let mut rng = Rng::new(7);
    // Enough samples for several folds of the streaming QR and for two worker threads.
    let train = torques(
        &robot,
        &truth,
        random_states(2, 3000, &mut rng),
        0.0,
        &mut rng,
    );
    let id = run(&robot, &train, BOTH);
    assert_eq!(id.n_base_parameters, 10);
    assert_eq!(id.rank, 10);
    assert!(id.warnings.is_empty(), "{:?}", id.warnings);
    let c = id.condition_number.unwrap();
    assert!(c > 1.0 && c < 1e3, "{c}");
    for (p, (t, name)) in id
        .base_parameters
        .iter()
        .zip(truth.base.iter().zip(NAMES_2R))
    {
        assert_eq!(p.name, name);
        assert!(p.identified);
        assert!(rel(p.value, *t) < 1e-8, "{name}: {} vs {t}", p.value);
    }
    for (j, f) in id.friction.iter().enumerate() {
        assert_eq!(f.joint, j + 1);
        let v = f.viscous.as_ref().unwrap();
        let cl = f.coulomb.as_ref().unwrap();
        assert!(rel(v.value, truth.viscous[j]) < 1e-8, "{}", v.value);
        assert!(rel(cl.value, truth.coulomb[j]) < 1e-8, "{}", cl.value);
    }
    assert!(id.rms_train < 1e-9, "{}", id.rms_train);
}

#[test]
fn nominal_values_are_the_robot_files_base_parameters() {
    // Pendulum with Izz = 0.4, mcx = 0.9, mcy = -0.2 (K picks them out of π).
    let mut pi = [0.0; 10];
    pi[0] = 1.5;
    pi[1] = 0.9;
    pi[2] = -0.2;
    pi[9] = 0.4;
    let robot = Pendulum::new(pi);
    let truth = Truth {
        base: vec![0.5, 1.0, -0.1],
        viscous: vec![0.0],
        coulomb: vec![0.0],
    };
    let mut rng = Rng::new(3);
    let train = torques(
        &robot,
        &truth,
        random_states(1, 200, &mut rng),
        0.0,
        &mut rng,
    );
    let id = identify(&robot, &train, &[], &Options::default(), &mut |_| {}).unwrap();
    let nominal: Vec<f64> = id.base_parameters.iter().map(|p| p.nominal).collect();
    assert_eq!(nominal, vec![0.4, 0.9, -0.2]);
    for (p, t) in id.base_parameters.iter().zip(&truth.base) {
        assert!(rel(p.value, *t) < 1e-8);
    }
    assert!(id.friction.is_empty());
    assert_eq!(id.n_base_parameters, 3);
}

/// Noise of known σ: the validation RMS is σ within 10 %, σ̂ is σ within 5 %, and the standard
/// deviations describe the actual errors (mean squared z-score ≈ 1 over many data sets).
#[test]
fn noisy_torques_give_validation_rms_sigma_and_honest_std_devs() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let sigma = 0.05;
    let mut z2 = Vec::new();
    for seed in 0..20 {
        let mut rng = Rng::new(100 + seed);
        let train = torques(
            &robot,
            &truth,
            random_states(2, 500, &mut rng),
            sigma,
            &mut rng,
        );
        let test = torques(
            &robot,
            &truth,
            random_states(2, 500, &mut rng),
            sigma,
            &mut rng,
        );
        let opts = Options {
            friction: BOTH,
            ..Options::default()
        };
        let id = identify(&robot, &train, &test, &opts, &mut |_| {}).unwrap();
        let rv = id.rms_validate.unwrap();
        assert!((rv / sigma - 1.0).abs() < 0.1, "rms_validate {rv}");
        let s = id.sigma.unwrap();
        assert!((s / sigma - 1.0).abs() < 0.05, "sigma {s}");
        for (p, t) in id.base_parameters.iter().zip(&truth.base) {
            z2.push(((p.value - t) / p.std_dev.unwrap()).powi(2));
        }
        for (f, j) in id.friction.iter().zip(0..) {
            let v = f.viscous.as_ref().unwrap();
            z2.push(((v.value - truth.viscous[j]) / v.std_dev.unwrap()).powi(2));
            let c = f.coulomb.as_ref().unwrap();
            z2.push(((c.value - truth.coulomb[j]) / c.std_dev.unwrap()).powi(2));
        }
    }
    let mean = z2.iter().sum::<f64>() / z2.len() as f64;
    // 200 squared z-scores: mean 1, standard error √(2/200) = 0.1.
    assert!((0.7..1.35).contains(&mean), "mean squared z-score {mean}");
}

fn at_rest(states: Vec<[Vec<f64>; 3]>) -> Vec<[Vec<f64>; 3]> {
    states
        .into_iter()
        .map(|[q, qd, qdd]| {
            [
                q,
                qd.iter().map(|_| 0.0).collect(),
                qdd.iter().map(|_| 0.0).collect(),
            ]
        })
        .collect()
}

#[test]
fn samples_at_rest_leave_inertias_and_friction_at_nominal() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let nominal = robot.base_values();
    let mut rng = Rng::new(11);
    let train = torques(
        &robot,
        &truth,
        at_rest(random_states(2, 400, &mut rng)),
        0.0,
        &mut rng,
    );
    let id = run(&robot, &train, BOTH);
    // At rest only gravity acts: MX2, MY2, MX1R, MY1 are determined, ZZ1R, ZZ2 and friction not.
    assert_eq!(id.rank, 4);
    assert!(id.condition_number.is_none());
    let Some(Warning::RankDeficient { not_identified, .. }) = id.warnings.first() else {
        panic!("{:?}", id.warnings)
    };
    assert_eq!(
        not_identified,
        &["ZZ1R", "ZZ2", "fv1", "fv2", "fc1", "fc2"].map(String::from)
    );
    for (k, p) in id.base_parameters.iter().enumerate() {
        if k < 2 {
            assert!(!p.identified);
            assert_eq!(p.std_dev, None);
            assert!(rel(p.value, nominal[k]) < 1e-12, "{}: {}", p.name, p.value);
        } else {
            assert!(p.identified);
            assert!(
                rel(p.value, truth.base[k]) < 1e-8,
                "{}: {}",
                p.name,
                p.value
            );
            assert!(p.std_dev.is_some());
        }
    }
    for f in &id.friction {
        let v = f.viscous.as_ref().unwrap();
        assert!(!v.identified && v.value == 0.0 && v.std_dev.is_none());
    }
    // Undefined figures are null in JSON, never NaN, and the result parses back.
    let json: serde_json::Value = serde_json::to_value(&id).unwrap();
    assert!(json["condition_number"].is_null());
    assert!(json["base_parameters"][0]["std_dev"].is_null());
    assert_eq!(json["base_parameters"][0]["identified"], false);
    let back: Identification = serde_json::from_value(json).unwrap();
    assert_eq!(back.rank, 4);
}

/// Joint 1 never moves: ZZ1R has a zero column, and MX1R, MY1 enter only through
/// `cos q1·MX1R − sin q1·MY1` at the one q1 — that combination is identified, not each.
#[test]
fn a_joint_that_never_moves_is_flagged_and_its_combination_still_fits() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let nominal = robot.base_values();
    let q1 = 0.7;
    let mut rng = Rng::new(12);
    let states = random_states(2, 400, &mut rng)
        .into_iter()
        .map(|[q, qd, qdd]| [vec![q1, q[1]], vec![0.0, qd[1]], vec![0.0, qdd[1]]])
        .collect();
    let train = torques(&robot, &truth, states, 0.0, &mut rng);
    let id = run(&robot, &train, BOTH);
    let Some(Warning::RankDeficient {
        not_identified,
        rank,
        unknowns,
    }) = id.warnings.first()
    else {
        panic!("{:?}", id.warnings)
    };
    assert_eq!((*rank, *unknowns), (6, 10));
    assert_eq!(
        not_identified,
        &["ZZ1R", "MX1R", "MY1", "fv1", "fc1"].map(String::from)
    );
    let v: Vec<f64> = id.base_parameters.iter().map(|p| p.value).collect();
    assert_eq!(v[0], nominal[0]);
    for k in 1..4 {
        assert!(rel(v[k], truth.base[k]) < 1e-8, "{}: {}", NAMES_2R[k], v[k]);
    }
    let comb = |x: &[f64]| q1.cos() * x[4] - q1.sin() * x[5];
    assert!(rel(comb(&v), comb(&truth.base)) < 1e-8);
    let f = &id.friction;
    assert!(f[1].viscous.as_ref().unwrap().identified);
    assert!(rel(f[1].viscous.as_ref().unwrap().value, truth.viscous[1]) < 1e-8);
    assert!(id.rms_train < 1e-9);
}

/// Joint 1 swings through ±1e-5 rad only: MX1R and MY1 are barely told apart (condition
/// number ~1e5). The warning names them, and noise-free data still give π_b to 1e-8: the
/// error of the QR/SVD solve grows like κ·ε (~1e-11), where normal equations (κ²·ε, ~1e-6)
/// would fail this test.
#[test]
fn poorly_exciting_data_warn_and_name_the_worst_parameters() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let mut rng = Rng::new(13);
    let states = random_states(2, 400, &mut rng)
        .into_iter()
        .map(|[q, qd, qdd]| [vec![0.3 + 1e-5 * q[0], q[1]], qd, qdd])
        .collect();
    let train = torques(&robot, &truth, states, 0.0, &mut rng);
    let id = run(&robot, &train, BOTH);
    assert_eq!(id.rank, 10);
    let c = id.condition_number.unwrap();
    let [
        Warning::PoorExcitation {
            worst,
            condition_number,
            threshold,
        },
    ] = &id.warnings[..]
    else {
        panic!("{:?}", id.warnings)
    };
    assert_eq!((*condition_number, *threshold), (c, 1e3));
    assert!(c > 1e4, "{c}");
    assert!(
        worst.contains(&"MX1R".into()) && worst.contains(&"MY1".into()),
        "{worst:?}"
    );
    for (p, t) in id.base_parameters.iter().zip(&truth.base) {
        assert!(
            rel(p.value, *t) < 1e-8,
            "{}: {} vs {t} (condition {c:.1e})",
            p.name,
            p.value
        );
    }
}

#[test]
fn progress_counts_up_to_the_work() {
    let robot = Planar2R::example();
    let truth = truth_2r(&robot);
    let mut rng = Rng::new(14);
    let train = torques(
        &robot,
        &truth,
        random_states(2, 1000, &mut rng),
        0.0,
        &mut rng,
    );
    let test = torques(
        &robot,
        &truth,
        random_states(2, 300, &mut rng),
        0.0,
        &mut rng,
    );
    let mut seen = Vec::new();
    identify(&robot, &train, &test, &Options::default(), &mut |k| {
        seen.push(k)
    })
    .unwrap();
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert_eq!(seen.last(), Some(&work(&train, &test)));
    assert_eq!(work(&train, &test), 2300);
}
