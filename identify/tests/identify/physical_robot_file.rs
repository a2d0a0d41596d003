//! The identified robot file: it loads, its figures (read back from the loaded model and turned
//! into π here) reproduce the identified base parameters to the residual it states, every link is
//! physically consistent, and everything but the inertial figures is the source's.

use std::path::Path;

use crate::support::base_of;
use nalgebra::{Matrix3, SymmetricEigen};
use symdyn_identify::physical_parameters;
use symdyn_identify::{BaseRegressor, Compiled};
use symdyn_identify::{Provenance, RobotFileError, identified_robot_file};
use symdyn_model::{Model, parse_robot_str};

/// π of a loaded model, from each body's mass, centre of mass and inertia about it.
fn pi_of(model: &Model) -> Vec<f64> {
    let mut pi = Vec::new();
    for j in model.joints() {
        let (m, c, ic) = (j.body.mass, j.body.com, j.body.inertia);
        let io = ic + m * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
        pi.extend([
            m,
            m * c.x,
            m * c.y,
            m * c.z,
            io[(0, 0)],
            io[(0, 1)],
            io[(1, 1)],
            io[(0, 2)],
            io[(1, 2)],
            io[(2, 2)],
        ]);
    }
    pi
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (d / b.iter().map(|y| y * y).sum::<f64>()).sqrt()
}

#[test]
fn identified_puma_file_loads_and_reproduces_the_base_parameters() {
    let any = symdyn_generated::robot("puma560").unwrap();
    let robot = Compiled(any);
    let text = any.source_files()[0].text;
    let nominal = parse_robot_str("puma560.toml", Path::new("."), text).unwrap();
    // A "true" arm: heavier links, smaller inertias about their centres, link 1 made consistent.
    // The generated π is the model's: the frames the test reads the loaded model in.
    assert!(rel(&pi_of(&nominal), robot.parameters()) < 1e-14);
    let mut bodies: Vec<_> = nominal.joints().iter().map(|j| j.body).collect();
    for b in &mut bodies {
        b.mass *= 1.15;
        b.inertia *= 0.9;
    }
    bodies[0].inertia = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.175, 0.35, 0.175));
    let mut pi_true = Vec::new();
    for b in &bodies {
        pi_true.extend(b.standard_parameters());
    }
    let pi_b = base_of(&robot, &pi_true);

    let fit = physical_parameters(&robot, &pi_b).unwrap();
    let adjusted: Vec<usize> = (0..6).filter(|&i| fit.links[i].adjusted).collect();
    let prov = Provenance {
        source: "generated/robots/puma560.toml",
        data: &["train.csv", "validate.csv"],
        adjusted: &adjusted,
    };
    let out = identified_robot_file(text, &robot, &fit.pi, &pi_b, &[], &prov).unwrap();
    assert!(out.residual < 1e-9, "residual {}", out.residual);
    println!(
        "puma: {} Dykstra iterations, adjusted {adjusted:?}, residual {:.2e}\n{}",
        fit.iterations,
        out.residual,
        &out.text[..1500]
    );

    let loaded = parse_robot_str("puma560_identified.toml", Path::new("."), &out.text).unwrap();
    assert_eq!(loaded.name(), "puma560_identified");
    assert_eq!(out.name, "puma560_identified");
    let got = base_of(&robot, &pi_of(&loaded));
    let r = rel(&got, &pi_b);
    assert!(
        r <= out.residual * (1.0 + 1e-6) + 1e-14,
        "{r} vs stated {}",
        out.residual
    );
    // The header states it; the source's comments, limits and drives are kept.
    assert!(out.text.contains("from train.csv, validate.csv"));
    assert!(out.text.contains(&format!("{:.3e}", out.residual)));
    assert!(out.text.contains("# link 2: Jm = 0.0002, G = 107.815"));
    for (a, b) in loaded.joints().iter().zip(nominal.joints()) {
        assert_eq!(
            (a.limits, a.drive, &a.origin, a.axis),
            (b.limits, b.drive, &b.origin, b.axis)
        );
        assert!(a.body.mass >= 0.0);
        let e = SymmetricEigen::new(a.body.inertia).eigenvalues;
        assert!(e.min() >= -1e-12, "{}: I_c eigenvalues {e}", a.name);
    }
}

#[test]
fn urdf_pointer_files_and_mismatched_parameters_are_refused() {
    let baxter = symdyn_generated::robot("baxter_left_urdf").unwrap();
    let robot = Compiled(baxter);
    let pi = robot.parameters().to_vec();
    let pi_b = base_of(&robot, &pi);
    let prov = Provenance {
        source: "baxter_left_urdf.toml",
        data: &["d.csv"],
        adjusted: &[],
    };
    let text = baxter.source_files()[0].text;
    let e = identified_robot_file(text, &robot, &pi, &pi_b, &[], &prov).unwrap_err();
    assert!(matches!(e, RobotFileError::Urdf { .. }), "{e}");
    assert!(e.to_string().contains("baxter_left_urdf.toml"));

    let puma = symdyn_generated::robot("puma560").unwrap();
    let robot = Compiled(puma);
    let text = puma.source_files()[0].text;
    let short = &robot.parameters()[..50];
    let e = identified_robot_file(text, &robot, short, &pi_b, &[], &prov).unwrap_err();
    assert!(matches!(e, RobotFileError::Links { found: 6, .. }), "{e}");
    let mut bad = robot.parameters().to_vec();
    bad[13] = f64::NAN;
    let e = identified_robot_file(text, &robot, &bad, &pi_b, &[], &prov).unwrap_err();
    assert!(
        matches!(e, RobotFileError::NotFinite { index: 13, .. }),
        "{e}"
    );
}

/// Every compiled-in DH robot (standard and modified conventions, revolute and prismatic
/// joints): a consistent "true" arm's base parameters come back from the written file.
#[test]
fn every_compiled_dh_robot_round_trips_through_its_identified_file() {
    for any in symdyn_generated::ROBOTS {
        let text = any.source_files()[0].text;
        if text.lines().any(|l| l.trim_start().starts_with("urdf")) {
            continue;
        }
        let robot = Compiled(*any);
        let nominal = parse_robot_str("r.toml", Path::new("."), text).unwrap();
        assert!(
            rel(&pi_of(&nominal), robot.parameters()) < 1e-14,
            "{}",
            any.name()
        );
        // Heavier links, and each inertia about the centre of mass made to satisfy the
        // triangle inequality with room to spare (I_c + α 1).
        let pi_true: Vec<f64> = nominal
            .joints()
            .iter()
            .flat_map(|j| {
                let mut b = j.body;
                let e = SymmetricEigen::new(b.inertia).eigenvalues;
                let alpha = (2.0 * e.max() - e.sum()).max(0.0) + 0.01 * e.sum().max(1e-4);
                b.mass *= 1.1;
                b.inertia += Matrix3::identity() * alpha;
                b.standard_parameters()
            })
            .collect();
        let pi_b = base_of(&robot, &pi_true);
        let fit = physical_parameters(&robot, &pi_b).unwrap();
        assert!(fit.converged, "{}: {fit:?}", any.name());
        let prov = Provenance {
            source: any.source(),
            data: &["d.csv"],
            adjusted: &[],
        };
        let out = identified_robot_file(text, &robot, &fit.pi, &pi_b, &[], &prov).unwrap();
        let loaded = parse_robot_str("id.toml", Path::new("."), &out.text)
            .unwrap_or_else(|e| panic!("{}: {e}", any.name()));
        let r = rel(&base_of(&robot, &pi_of(&loaded)), &pi_b);
        assert!(
            r < 1e-9 && out.residual < 1e-9,
            "{}: {r}, stated {}",
            any.name(),
            out.residual
        );
        println!(
            "{}: {} iterations, residual {r:.1e}",
            any.name(),
            fit.iterations
        );
    }
}
