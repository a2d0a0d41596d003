//! The generated regressor Y and base regressor Y_b of every compiled-in robot against the
//! numeric reference: Y column by column from the numeric RNEA (linear in the parameters),
//! `Y π = τ`, `Y_b K π = Y π` for any π, and the number of base parameters against the rank of
//! the numeric regressor by SVD.

use nalgebra::DMatrix;
use symdyn_generated::AnyRobot;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Inertial, Joint, Model};
use symdyn_tests::*;

/// Step of the parameter differences; RNEA is linear in π, so any step is exact to rounding.
const DELTA: f64 = 0.5;

/// The model with every body replaced by `bodies` and no drives.
fn with_bodies(model: &Model, bodies: &[[f64; 10]]) -> Model {
    let joints: Vec<Joint> = model
        .joints()
        .iter()
        .zip(bodies)
        .map(|(j, p)| Joint {
            body: Inertial::from_standard_parameters(p),
            ..j.clone()
        })
        .collect();
    Model::new(
        "regressor test",
        model.name(),
        model.gravity(),
        joints,
        model.provenance().clone(),
    )
    .unwrap()
    .without_drives()
}

/// Y (row-major n × 10n) by differences of the numeric RNEA in each parameter, about bodies
/// of mass 2 and inertia 1 (so that ±DELTA keeps every body physical).
fn numeric_regressor(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = model.dof();
    let centre = [2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
    let mut ws = Workspace::new(model);
    let mut y = vec![0.0; n * 10 * n];
    for c in 0..10 * n {
        let mut tau = [vec![0.0; n], vec![0.0; n]];
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let mut bodies = vec![centre; n];
            bodies[c / 10][c % 10] += sign * DELTA;
            let m = with_bodies(model, &bodies);
            numeric::rnea(&m, &mut ws, q, qd, qdd, &mut tau[side]).unwrap();
        }
        for j in 0..n {
            y[j * 10 * n + c] = (tau[0][j] - tau[1][j]) / (2.0 * DELTA);
        }
    }
    y
}

fn generated_regressor(r: &dyn AnyRobot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = r.dof();
    let mut y = vec![0.0; n * 10 * n];
    r.regressor_into(q, qd, qdd, &mut y).unwrap();
    y
}

fn generated_base(r: &dyn AnyRobot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = r.dof();
    let mut yb = vec![0.0; n * r.inertial_parameters().base_count()];
    r.base_regressor_into(q, qd, qdd, &mut yb).unwrap();
    yb
}

fn state(rng: &mut Rng, r: &dyn AnyRobot) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let s = random_state(rng, r.limits());
    let qdd = rng.vec(r.dof(), -3.0, 3.0);
    (s.q, s.qd, qdd)
}

#[test]
fn regressor_columns_match_the_numeric_rnea() {
    let mut rng = Rng::new(11);
    for (r, model) in robots() {
        for _ in 0..5 {
            let (q, qd, qdd) = state(&mut rng, r);
            let got = generated_regressor(r, &q, &qd, &qdd);
            let want = numeric_regressor(&model, &q, &qd, &qdd);
            assert_close(&format!("{}: Y", r.name()), &got, &want, 1e-11, 1.0);
        }
    }
}

#[test]
fn regressor_times_parameters_is_inverse_dynamics() {
    let mut rng = Rng::new(12);
    for (r, model) in robots() {
        let n = r.dof();
        let p = r.inertial_parameters();
        assert_eq!(p.standard, model.standard_parameters().as_slice());
        let mut ws = Workspace::new(&model);
        for _ in 0..200 {
            let (q, qd, qdd) = state(&mut rng, r);
            let y = generated_regressor(r, &q, &qd, &qdd);
            let armature: Vec<f64> = model.joints().iter().map(|j| j.drive.armature).collect();
            let y_pi: Vec<f64> = rect_matvec(&y, p.standard)
                .iter()
                .zip(&armature)
                .zip(&qdd)
                .map(|((t, a), a_qdd)| t + a * a_qdd)
                .collect();
            let mut tau = vec![0.0; n];
            numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
            assert_close(
                &format!("{}: Y π + armature q̈", r.name()),
                &y_pi,
                &tau,
                1e-12,
                1.0,
            );
            let mut generated = vec![0.0; n];
            r.inverse_dynamics_into(&q, &qd, &qdd, &mut generated)
                .unwrap();
            assert_close(
                &format!("{}: vs generated ID", r.name()),
                &y_pi,
                &generated,
                1e-12,
                1.0,
            );
        }
    }
}

#[test]
fn base_regressor_reproduces_the_full_one_for_any_parameters() {
    let mut rng = Rng::new(13);
    for (r, _) in robots() {
        let p = r.inertial_parameters();
        let (cols, b) = (p.standard.len(), p.base_count());
        assert_eq!(p.base_map.len(), b * cols);
        assert_eq!(p.base_names.len(), b);
        // The robot file's π_b is K π.
        assert_close(
            "π_b = K π",
            p.base,
            &rect_matvec(p.base_map, p.standard),
            1e-14,
            1.0,
        );
        for _ in 0..50 {
            let (q, qd, qdd) = state(&mut rng, r);
            // Any π at all, physical or not: Y π = Y_b (K π) is what K means.
            let pi = rng.vec(cols, -1.0, 1.0);
            let y = generated_regressor(r, &q, &qd, &qdd);
            let yb = generated_base(r, &q, &qd, &qdd);
            let want = rect_matvec(&y, &pi);
            let got = rect_matvec(&yb, &rect_matvec(p.base_map, &pi));
            assert_close(&format!("{}: Y_b K π", r.name()), &got, &want, 1e-11, 1.0);
            // Y_b is Y's columns `base_columns`.
            let n = r.dof();
            for j in 0..n {
                for (k, &c) in p.base_columns.iter().enumerate() {
                    assert_eq!(
                        yb[j * b + k],
                        y[j * cols + c],
                        "{}: Y_b column {k}",
                        r.name()
                    );
                }
            }
        }
    }
}

/// Numerical rank by SVD, relative to the largest singular value.
fn rank(w: &DMatrix<f64>) -> usize {
    let s = w.clone().svd(false, false).singular_values;
    let top = s.max();
    s.iter().filter(|&&v| v > 1e-9 * top).count()
}

#[test]
fn base_count_is_the_rank_of_the_numeric_regressor() {
    let mut rng = Rng::new(14);
    for (r, model) in robots() {
        let n = r.dof();
        let cols = 10 * n;
        let states = 40;
        let mut w = DMatrix::zeros(n * states, cols);
        for s in 0..states {
            let (q, qd, qdd) = state(&mut rng, r);
            let y = numeric_regressor(&model, &q, &qd, &qdd);
            for j in 0..n {
                for c in 0..cols {
                    w[(s * n + j, c)] = y[j * cols + c];
                }
            }
        }
        // Unit-norm columns, so that the rank does not depend on the parameters' units.
        for mut c in w.column_iter_mut() {
            let norm = c.norm();
            if norm > 1e-12 {
                c /= norm;
            } else {
                c.fill(0.0);
            }
        }
        let p = r.inertial_parameters();
        assert_eq!(
            p.base_count(),
            rank(&w),
            "{}: base count vs SVD rank",
            r.name()
        );
        let kept = w.select_columns(p.base_columns);
        assert_eq!(
            rank(&kept),
            p.base_count(),
            "{}: base columns independent",
            r.name()
        );
    }
}

/// Counts reported in the literature for the standard models: 36 for the Puma 560 (Khalil and
/// Dombre, *Modeling, Identification and Control of Robots*, 2002: one parameter for a first
/// link about gravity's axis, seven for each further revolute link) and 43 for the Franka
/// Emika Panda (Gaz, Cognetti, Oliva, Robuffo Giordano and De Luca, IEEE RA-L 4(4), 2019).
#[test]
fn base_counts_of_the_standard_arms() {
    let count = |name: &str| {
        symdyn_generated::robot(name)
            .unwrap()
            .inertial_parameters()
            .base_count()
    };
    assert_eq!(count("puma560"), 36);
    assert_eq!(count("panda"), 43);
    assert_eq!(count("baxter_left"), 1 + 7 * 6);
}
