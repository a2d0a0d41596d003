//! Physically consistent parameters, checked on the planar 2R arm: the base parameters are
//! reproduced, every link is consistent by eigenvalues computed here, and the fit is no farther
//! from the nominal parameters than a known consistent solution.

use crate::support::{Planar2R, base_of, link_pi};
use nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};
use symdyn_identify::{FitMethod, PhysicalError, physical_parameters};

/// Mass, centre of mass and inertia about it of one link's π.
fn link_physics(p: &[f64]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m = p[0];
    let io = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    if m == 0.0 {
        return (m, Vector3::zeros(), io);
    }
    let c = Vector3::new(p[1], p[2], p[3]) / m;
    let ic = io - m * (Matrix3::identity() * c.norm_squared() - c * c.transpose());
    (m, c, ic)
}

/// The pseudo-inertia of one link, built here from its definition.
fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let io = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    let sigma = Matrix3::identity() * (0.5 * io.trace()) - io;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for i in 0..3 {
        j[(i, 3)] = p[1 + i];
        j[(3, i)] = p[1 + i];
    }
    j[(3, 3)] = p[0];
    j
}

fn assert_consistent(pi: &[f64]) {
    for (i, p) in pi.chunks(10).enumerate() {
        let (m, _, ic) = link_physics(p);
        assert!(m >= -1e-12, "link {i}: mass {m}");
        let e = SymmetricEigen::new(ic).eigenvalues;
        let scale = ic.abs().max().max(1e-9);
        assert!(e.min() >= -1e-9 * scale, "link {i}: I_c eigenvalues {e}");
        for k in 0..3 {
            let (a, b, c) = (e[k], e[(k + 1) % 3], e[(k + 2) % 3]);
            assert!(a <= b + c + 1e-9 * scale, "link {i}: triangle {a} {b} {c}");
        }
    }
}

fn relative_residual(r: &Planar2R, pi: &[f64], pi_b: &[f64]) -> f64 {
    let got = base_of(r, pi);
    let d: f64 = got.iter().zip(pi_b).map(|(a, b)| (a - b).powi(2)).sum();
    let n: f64 = pi_b.iter().map(|b| b * b).sum();
    (d / n).sqrt()
}

fn j_distance(a: &[f64], b: &[f64]) -> f64 {
    a.chunks(10)
        .zip(b.chunks(10))
        .map(|(x, y)| (pseudo_inertia(x) - pseudo_inertia(y)).norm_squared())
        .sum::<f64>()
        .sqrt()
}

/// A consistent "true" arm different from the nominal one.
fn true_pi() -> Vec<f64> {
    let mut pi = link_pi(2.6, [0.22, 0.03, -0.01], [0.02, 0.05, 0.05]).to_vec();
    pi.extend(link_pi(0.9, [0.26, 0.02, 0.01], [0.003, 0.025, 0.026]));
    pi
}

#[test]
fn consistent_base_parameters_are_reproduced_with_zero_cost() {
    let r = Planar2R::bounded();
    let truth = true_pi();
    let pi_b = base_of(&r, &truth);
    let fit = physical_parameters(&r, &pi_b).unwrap();
    assert!(fit.converged);
    let resid = relative_residual(&r, &fit.pi, &pi_b);
    assert!(resid < 1e-10, "residual {resid}");
    assert!((fit.residual - resid).abs() < 1e-12);
    assert_consistent(&fit.pi);
    assert!(j_distance(&fit.pi, &r.pi) <= j_distance(&truth, &r.pi) + 1e-12);
}

#[test]
fn an_inconsistent_nominal_is_repaired() {
    // Nominal link 2 violates the triangle inequality and link 1 has a negative mass: the
    // minimum-norm correction inherits that, the barrier method must fix it.
    let mut r = Planar2R::bounded();
    r.pi[0] = -0.5;
    r.pi[10 + 4] = 0.0;
    r.pi[10 + 6] = 0.0;
    let truth = true_pi();
    let pi_b = base_of(&r, &truth);
    let fit = physical_parameters(&r, &pi_b).unwrap();
    assert!(fit.links.iter().any(|l| l.adjusted), "{:?}", fit.links);
    assert!(fit.iterations > 0 && fit.converged, "{fit:?}");
    assert_eq!(fit.method, FitMethod::Barrier);
    let resid = relative_residual(&r, &fit.pi, &pi_b);
    assert!(
        resid < 1e-10,
        "residual {resid} after {} iterations",
        fit.iterations
    );
    assert_consistent(&fit.pi);
    for (i, p) in fit.pi.chunks(10).enumerate() {
        let e = SymmetricEigen::new(pseudo_inertia(p)).eigenvalues.min();
        assert!(e >= -1e-12, "link {i}: pseudo-inertia eigenvalue {e}");
    }
    assert!(j_distance(&fit.pi, &r.pi) <= j_distance(&truth, &r.pi) + 1e-12);
    println!("repaired in {} iterations", fit.iterations);
}

#[test]
fn impossible_base_parameters_give_a_consistent_best_effort_with_its_cost() {
    let r = Planar2R::bounded();
    let mut pi_b = base_of(&r, &true_pi());
    // ZZ2 (inertia of link 2 about its joint axis) negative: no mass distribution has it.
    pi_b[1] = -0.05;
    let fit = physical_parameters(&r, &pi_b).unwrap();
    assert!(!fit.converged);
    assert_eq!(fit.method, FitMethod::Projections);
    assert!(fit.pi.iter().all(|v| v.is_finite()));
    assert_consistent(&fit.pi);
    let resid = relative_residual(&r, &fit.pi, &pi_b);
    assert!((fit.residual - resid).abs() < 1e-12 * (1.0 + resid));
    // At least the gap to the nearest feasible ZZ2 (0): |ZZ2| / |π_b|.
    let norm = pi_b.iter().map(|b| b * b).sum::<f64>().sqrt();
    assert!(resid >= 0.05 / norm * 0.99, "residual {resid}");
    assert!(fit.links[1].adjusted);
}

#[test]
fn bad_base_parameters_are_errors() {
    let r = Planar2R::bounded();
    assert!(matches!(
        physical_parameters(&r, &[1.0; 5]),
        Err(PhysicalError::Length {
            found: 5,
            expected: 6
        })
    ));
    let mut b = base_of(&r, &r.pi);
    b[2] = f64::NAN;
    assert!(matches!(
        physical_parameters(&r, &b),
        Err(PhysicalError::NotFinite { index: 2, .. })
    ));
}
