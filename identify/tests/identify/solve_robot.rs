//! Identification of compiled-in robots from torques of their own generated inverse dynamics
//! (an independent function: τ = M q̈ + C q̇ + G, not the regressor) plus friction.

use crate::support::gaussian;
use symdyn_generated::AnyRobot;
use symdyn_identify::{Compiled, Friction, Options, Sample, identify};
use symdyn_test_support::Rng;

/// States within the joint limits (or ±π without), |q̇| ≤ 1.5, |q̈| ≤ 4, and their torques.
fn samples(
    robot: &dyn AnyRobot,
    count: usize,
    fv: &[f64],
    fc: &[f64],
    sigma: f64,
    rng: &mut Rng,
) -> Vec<Sample> {
    let n = robot.dof();
    (0..count)
        .map(|_| {
            let q: Vec<f64> = robot
                .limits()
                .iter()
                .map(|l| {
                    let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
                        (l.lower, l.upper)
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    rng.uniform(lo, hi)
                })
                .collect();
            let qd = rng.vec(n, -1.5, 1.5);
            let qdd = rng.vec(n, -4.0, 4.0);
            let mut tau = vec![0.0; n];
            robot
                .inverse_dynamics_into(&q, &qd, &qdd, &mut tau)
                .unwrap();
            for j in 0..n {
                tau[j] += fv[j] * qd[j] + fc[j] * qd[j].signum() + sigma * gaussian(rng);
            }
            Sample { q, qd, qdd, tau }
        })
        .collect()
}

#[test]
fn baxter_from_its_inverse_dynamics_recovers_the_robot_files_base_parameters() {
    let robot = symdyn_generated::robot("baxter_left").unwrap();
    let n = robot.dof();
    let fv: Vec<f64> = (0..n).map(|j| 0.5 + 0.1 * j as f64).collect();
    let fc: Vec<f64> = (0..n).map(|j| 0.3 - 0.02 * j as f64).collect();
    let mut rng = Rng::new(21);
    let train = samples(robot, 2000, &fv, &fc, 0.0, &mut rng);
    let test = samples(robot, 500, &fv, &fc, 0.0, &mut rng);
    let opts = Options {
        friction: Friction {
            viscous: true,
            coulomb: true,
            armature: false,
        },
        ..Options::default()
    };
    let id = identify(&Compiled(robot), &train, &test, &opts, &mut |_| {}).unwrap();
    let base = robot.inertial_parameters().base;
    assert_eq!(id.n_base_parameters, base.len() + 2 * n);
    assert_eq!(id.rank, id.n_base_parameters, "{:?}", id.warnings);
    // The largest base parameter sets the scale of "relative" for the tiny ones.
    let scale = base.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (p, t) in id.base_parameters.iter().zip(base) {
        assert_eq!(p.nominal, *t);
        let err = (p.value - t).abs() / t.abs().max(1e-3 * scale);
        assert!(err < 1e-8, "{}: {} vs {t} ({err:.1e})", p.name, p.value);
    }
    for (f, j) in id.friction.iter().zip(0..) {
        let v = f.viscous.as_ref().unwrap().value;
        let c = f.coulomb.as_ref().unwrap().value;
        assert!(
            (v - fv[j]).abs() < 1e-8 && (c - fc[j]).abs() < 1e-8,
            "joint {}: {v} {c}",
            j + 1
        );
    }
    assert!(id.rms_validate.unwrap() < 1e-9, "{:?}", id.rms_validate);
    eprintln!(
        "baxter_left: b = {}, condition {:?}",
        base.len(),
        id.condition_number
    );
}

#[test]
fn every_compiled_robot_is_identified_from_noisy_torques() {
    let sigma = 0.02;
    for robot in symdyn_generated::ROBOTS {
        let n = robot.dof();
        let zero = vec![0.0; n];
        // Armature (q̈ terms outside Y π) is not identified here; skip robots that have it.
        let mut tau = vec![0.0; n];
        let mut reg = vec![0.0; n * 10 * n];
        let (q, qd, qdd) = (vec![0.1; n], vec![0.0; n], vec![1.0; n]);
        robot
            .inverse_dynamics_into(&q, &qd, &qdd, &mut tau)
            .unwrap();
        robot.regressor_into(&q, &qd, &qdd, &mut reg).unwrap();
        let pi = robot.inertial_parameters().standard;
        let ypi: Vec<f64> = (0..n)
            .map(|i| (0..10 * n).map(|k| reg[i * 10 * n + k] * pi[k]).sum())
            .collect();
        if tau
            .iter()
            .zip(&ypi)
            .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + a.abs()))
        {
            eprintln!("{}: has armature, skipped", robot.name());
            continue;
        }
        let mut rng = Rng::new(22);
        let train = samples(*robot, 3000, &zero, &zero, sigma, &mut rng);
        let test = samples(*robot, 1000, &zero, &zero, sigma, &mut rng);
        let id = identify(
            &Compiled(*robot),
            &train,
            &test,
            &Options::default(),
            &mut |_| {},
        )
        .unwrap();
        let rv = id.rms_validate.unwrap();
        assert!(
            (rv / sigma - 1.0).abs() < 0.1,
            "{}: rms_validate {rv}",
            robot.name()
        );
        eprintln!(
            "{}: b = {}, condition {:?}, rms_validate {rv:.4}",
            robot.name(),
            id.n_base_parameters,
            id.condition_number
        );
    }
}

/// The armature of each joint, independently of the robot file's reader: `τ − Y π` at rest
/// with q̈ = eⱼ (the regressor excludes the armature, the inverse dynamics include it).
fn armature(robot: &dyn AnyRobot) -> Vec<f64> {
    let n = robot.dof();
    let pi = robot.inertial_parameters().standard;
    let q = vec![0.3; n];
    let mut tau = vec![0.0; n];
    let mut y = vec![0.0; n * 10 * n];
    (0..n)
        .map(|j| {
            let mut qdd = vec![0.0; n];
            qdd[j] = 1.0;
            robot
                .inverse_dynamics_into(&q, &vec![0.0; n], &qdd, &mut tau)
                .unwrap();
            robot
                .regressor_into(&q, &vec![0.0; n], &qdd, &mut y)
                .unwrap();
            let ypi: f64 = (0..10 * n).map(|k| y[j * 10 * n + k] * pi[k]).sum();
            tau[j] - ypi
        })
        .collect()
}

/// Puma 560's robot file has armature (reflected rotor inertias), which its inverse dynamics
/// include. With armature columns, joints 1 and 2's armature columns q̈₁, q̈₂ equal the base
/// columns of `Izz1 + …` and `Izz2 + …`: only the sums are identifiable, those four are
/// flagged, the sums are recovered, and the rest is recovered on its own.
#[test]
fn puma_with_armature_columns_flags_the_inseparable_ones() {
    let robot = symdyn_generated::robot("puma560").unwrap();
    let n = robot.dof();
    let zero = vec![0.0; n];
    let ia = armature(robot);
    assert!(ia.iter().all(|a| *a > 0.01), "{ia:?}");
    let mut rng = Rng::new(23);
    let train = samples(robot, 3000, &zero, &zero, 0.0, &mut rng);
    let test = samples(robot, 500, &zero, &zero, 0.0, &mut rng);
    let opts = Options {
        friction: Friction {
            viscous: false,
            coulomb: false,
            armature: true,
        },
        ..Options::default()
    };
    let id = identify(&Compiled(robot), &train, &test, &opts, &mut |_| {}).unwrap();
    let base = robot.inertial_parameters().base;
    assert_eq!(
        (id.rank, id.n_base_parameters),
        (base.len() + n - 2, base.len() + n)
    );
    let scale = train
        .iter()
        .flat_map(|s| s.tau.iter())
        .fold(0.0f64, |m, t| m.max(t.abs()));
    let rv = id.rms_validate.unwrap();
    assert!(
        rv < 1e-9 * scale,
        "rms_validate {rv} (torques up to {scale})"
    );
    let flagged: Vec<&str> = id
        .base_parameters
        .iter()
        .filter(|p| !p.identified)
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(flagged.len(), 2, "{flagged:?}");
    assert!(
        flagged[0].starts_with("Izz1") && flagged[1].starts_with("Izz2"),
        "{flagged:?}"
    );
    for p in id.base_parameters.iter().filter(|p| p.identified) {
        let err = (p.value - p.nominal).abs() / p.nominal.abs().max(1e-3);
        assert!(err < 1e-8, "{}: {} vs {}", p.name, p.value, p.nominal);
    }
    for (f, j) in id.friction.iter().zip(0..) {
        let a = f.armature.as_ref().unwrap();
        assert!(f.viscous.is_none() && f.coulomb.is_none());
        if j < 2 {
            assert!(!a.identified && a.std_dev.is_none());
            let p = id
                .base_parameters
                .iter()
                .find(|p| p.name.starts_with(&format!("Izz{}", j + 1)))
                .unwrap();
            assert!(p.std_dev.is_none());
            let (sum, truth) = (p.value + a.value, p.nominal + ia[j]);
            assert!(
                (sum - truth).abs() < 1e-8 * truth,
                "joint {}: {sum} vs {truth}",
                j + 1
            );
        } else {
            assert!(
                a.identified && (a.value - ia[j]).abs() < 1e-8 * ia[j],
                "ia{}: {} vs {}",
                j + 1,
                a.value,
                ia[j]
            );
        }
    }
}

/// The Puma 560's robot file has armature, viscous and Coulomb terms on every joint. Torques
/// from its generated inverse dynamics (armature included) plus its friction, identified with
/// no drive columns: the known drive terms are subtracted, and π_b is the robot file's to 1e-8.
#[test]
fn known_drive_terms_that_are_not_identified_are_subtracted() {
    use symdyn_identify::DriveTerms;
    let robot = symdyn_generated::robot("puma560").unwrap();
    let model = symdyn_model::load_robot_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots/puma560.toml"),
    )
    .unwrap();
    let drives: Vec<DriveTerms> = model
        .joints()
        .iter()
        .map(|j| DriveTerms {
            armature: j.drive.armature,
            viscous: j.drive.viscous,
            coulomb: j.drive.coulomb,
        })
        .collect();
    assert!(drives.iter().all(|d| d.armature > 0.0 && d.coulomb > 0.0));
    let fv: Vec<f64> = drives.iter().map(|d| d.viscous).collect();
    let fc: Vec<f64> = drives.iter().map(|d| d.coulomb).collect();
    let mut rng = Rng::new(33);
    let train = samples(robot, 2000, &fv, &fc, 0.0, &mut rng);
    let test = samples(robot, 500, &fv, &fc, 0.0, &mut rng);
    let known = Options {
        known_drive: drives,
        ..Options::default()
    };
    let id = identify(&Compiled(robot), &train, &test, &known, &mut |_| {}).unwrap();
    let want = robot.inertial_parameters().base;
    for (p, w) in id.base_parameters.iter().zip(want) {
        assert!(
            (p.value - w).abs() <= 1e-8 * w.abs().max(1.0),
            "{}: {} vs {w}",
            p.name,
            p.value
        );
    }
    // Without them, the unexplained armature and friction torques bias the fit.
    let id = identify(
        &Compiled(robot),
        &train,
        &test,
        &Options::default(),
        &mut |_| {},
    )
    .unwrap();
    let worst = id
        .base_parameters
        .iter()
        .zip(want)
        .map(|(p, w)| (p.value - w).abs())
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-3,
        "the drive terms must matter here (worst {worst})"
    );
}
