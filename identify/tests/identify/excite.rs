//! Excitation design, checked against independent numbers: limits on a grid far finer than the
//! design's, velocities by finite differences of q, the condition number by an SVD of a
//! regressor stacked here, the series' derivatives by finite differences.

use crate::support::{G0, Pendulum, Planar2R, base_of};
use nalgebra::DMatrix;
use symdyn_identify::BaseRegressor;
use symdyn_identify::{Excitation, ExciteError, ExciteOptions, design_excitation};

fn design(robot: &dyn BaseRegressor, duration: f64, seed: u64) -> Excitation {
    let mut o = ExciteOptions::new(duration);
    o.seed = seed;
    o.evaluations = 1500;
    design_excitation(robot, &o).expect("design")
}

/// The closed-form 2R regressor obeys the power balance d(T + V)/dt = τ·q̇ (T and V written
/// out here from the base parameters), so the tests below run on a correct robot.
#[test]
fn planar_2r_regressor_obeys_the_power_balance() {
    let r = Planar2R::bounded();
    let p = base_of(&r, &r.pi);
    let (zz1, zz2, mx2, my2, mx1, my1) = (p[0], p[1], p[2], p[3], p[4], p[5]);
    let energy = |q: &[f64], qd: &[f64]| {
        let cq = r.l1 * (mx2 * q[1].cos() - my2 * q[1].sin());
        let w2 = qd[0] + qd[1];
        let t = 0.5 * zz1 * qd[0] * qd[0] + cq * qd[0] * w2 + 0.5 * zz2 * w2 * w2;
        let phi = q[0] + q[1];
        let v = G0 * (q[0].sin() * mx1 + q[0].cos() * my1 + phi.sin() * mx2 + phi.cos() * my2);
        t + v
    };
    let e = design(&r, 4.0, 1);
    let s = &e.series;
    let mut y = vec![0.0; 12];
    let h = 1e-5;
    for k in 0..50 {
        let t = 0.08 * k as f64;
        let (mut q, mut qd, mut qdd) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
        let mut at = |t: f64| {
            s.state_into(t, &mut q, &mut qd, &mut qdd);
            energy(&q, &qd)
        };
        let de = (at(t + h) - at(t - h)) / (2.0 * h);
        s.state_into(t, &mut q, &mut qd, &mut qdd);
        r.base_regressor(&q, &qd, &qdd, &mut y);
        let tau: Vec<f64> = (0..2)
            .map(|i| (0..6).map(|j| y[i * 6 + j] * p[j]).sum())
            .collect();
        let power = tau[0] * qd[0] + tau[1] * qd[1];
        assert!(
            (de - power).abs() < 1e-6 * (1.0 + power.abs()),
            "{de} vs {power}"
        );
    }
}

#[test]
fn limits_hold_on_a_fine_grid_and_by_finite_differences() {
    let r = Planar2R::bounded();
    let e = design(&r, 6.0, 7);
    let s = &e.series;
    let period = s.period();
    let n_fine = 40_000;
    let dt = period / n_fine as f64;
    let (mut q, mut qd, mut qdd) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let mut prev: Option<Vec<f64>> = None;
    for k in 0..=n_fine {
        s.state_into(k as f64 * dt, &mut q, &mut qd, &mut qdd);
        for (i, l) in r.limits.iter().enumerate() {
            let cut = 0.05 * (l.upper - l.lower);
            assert!(q[i] >= l.lower + cut - 1e-12 && q[i] <= l.upper - cut + 1e-12);
            assert!(qd[i].abs() <= 0.95 * l.velocity + 1e-12, "qd {}", qd[i]);
            if let Some(p) = &prev {
                let fd = (q[i] - p[i]) / dt;
                assert!(fd.abs() <= 0.95 * l.velocity + 1e-6, "fd velocity {fd}");
            }
        }
        prev = Some(q.clone());
    }
    // The range is used: some joint reaches at least 90 % of its position range or speed.
    let used = e.ranges.iter().enumerate().any(|(i, rg)| {
        let (lo, hi, vmax) = (0..4000).fold((f64::MAX, f64::MIN, 0.0f64), |acc, k| {
            s.state_into(k as f64 * period / 4000.0, &mut q, &mut qd, &mut qdd);
            (acc.0.min(q[i]), acc.1.max(q[i]), acc.2.max(qd[i].abs()))
        });
        hi - lo > 0.9 * (rg.upper - rg.lower) || vmax > 0.9 * rg.velocity
    });
    assert!(used, "the fitted trajectory should fill a range");
}

#[test]
fn unbounded_joints_use_the_documented_defaults() {
    let p = Pendulum::example();
    let e = design(&p, 5.0, 3);
    let r = e.ranges[0];
    assert!(r.default_position && r.default_velocity);
    let pi = std::f64::consts::PI;
    // 5 % of the 2π span off each end.
    assert!((r.lower + 0.9 * pi).abs() < 1e-12 && (r.upper - 0.9 * pi).abs() < 1e-12);
    assert!((r.velocity - 1.9).abs() < 1e-12);
    for pt in &e.trajectory {
        assert!(pt.q[0].abs() <= 0.9 * pi && pt.qd[0].abs() <= 1.9);
    }
}

/// The condition number stacked here over the design's grid, column-scaled, by SVD.
fn independent_condition(robot: &dyn BaseRegressor, e: &Excitation, samples: usize) -> f64 {
    let (n, b) = (robot.dof(), robot.base_count());
    let mut w = DMatrix::<f64>::zeros(n * samples, b);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut y = vec![0.0; n * b];
    for k in 0..samples {
        let t = e.series.period() * k as f64 / samples as f64;
        e.series.state_into(t, &mut q, &mut qd, &mut qdd);
        robot.base_regressor(&q, &qd, &qdd, &mut y);
        for i in 0..n {
            for j in 0..b {
                w[(k * n + i, j)] = y[i * b + j];
            }
        }
    }
    for j in 0..b {
        let norm = w.column(j).norm();
        w.column_mut(j).unscale_mut(norm);
    }
    let sv = w.svd(false, false).singular_values;
    sv.max() / sv.min()
}

#[test]
fn condition_number_improves_and_matches_an_independent_svd() {
    let r = Planar2R::bounded();
    let e = design(&r, 5.0, 11);
    let independent = independent_condition(&r, &e, 200);
    assert!(
        (e.condition - independent).abs() < 1e-8 * independent,
        "{} vs {independent}",
        e.condition
    );
    assert!(
        e.condition < 0.9 * e.initial_condition,
        "search: {} from {}",
        e.condition,
        e.initial_condition
    );
    assert!(e.condition.is_finite() && e.condition >= 1.0);
    println!(
        "2R: condition {:.3} from {:.3} in {} evaluations",
        e.condition, e.initial_condition, e.evaluations
    );
}

#[test]
fn fourier_derivatives_match_finite_differences() {
    let r = Planar2R::bounded();
    let e = design(&r, 3.0, 5);
    let s = &e.series;
    let h = 1e-6;
    let (mut q, mut qd, mut qdd) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let (mut qp, mut qdp, mut qddp) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let (mut qm, mut qdm, mut qddm) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    for k in 0..37 {
        let t = 0.1 * k as f64;
        s.state_into(t, &mut q, &mut qd, &mut qdd);
        s.state_into(t + h, &mut qp, &mut qdp, &mut qddp);
        s.state_into(t - h, &mut qm, &mut qdm, &mut qddm);
        for i in 0..2 {
            let v = (qp[i] - qm[i]) / (2.0 * h);
            let a = (qdp[i] - qdm[i]) / (2.0 * h);
            assert!(
                (v - qd[i]).abs() < 1e-7 * (1.0 + qd[i].abs()),
                "{v} vs {}",
                qd[i]
            );
            assert!(
                (a - qdd[i]).abs() < 1e-6 * (1.0 + qdd[i].abs()),
                "{a} vs {}",
                qdd[i]
            );
        }
    }
    // Periodic: the state one period later is the same.
    s.state_into(s.period(), &mut qp, &mut qdp, &mut qddp);
    s.state_into(0.0, &mut q, &mut qd, &mut qdd);
    for i in 0..2 {
        assert!((qp[i] - q[i]).abs() < 1e-12 && (qdp[i] - qd[i]).abs() < 1e-12);
        assert!((qddp[i] - qdd[i]).abs() < 1e-11);
    }
}

#[test]
fn trajectory_is_the_series_sampled_at_the_rate() {
    let r = Planar2R::bounded();
    let mut o = ExciteOptions::new(2.0);
    o.rate = 250.0;
    o.evaluations = 200;
    let e = design_excitation(&r, &o).unwrap();
    assert_eq!(e.trajectory.len(), 500);
    let (mut q, mut qd, mut qdd) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    for (k, p) in e.trajectory.iter().enumerate() {
        assert!((p.t - k as f64 / 250.0).abs() < 1e-12);
        e.series.state_into(p.t, &mut q, &mut qd, &mut qdd);
        assert_eq!((&p.q, &p.qd, &p.qdd), (&q, &qd, &qdd));
    }
}

#[test]
fn the_seed_decides_the_result() {
    let r = Planar2R::bounded();
    let (a, b, c) = (design(&r, 4.0, 2), design(&r, 4.0, 2), design(&r, 4.0, 3));
    assert_eq!(a, b);
    assert_ne!(a.series, c.series);
}

#[test]
fn bad_options_name_the_field() {
    let r = Planar2R::bounded();
    type Edit = Box<dyn Fn(&mut ExciteOptions)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|o| o.duration = 0.0), "duration"),
        (Box::new(|o| o.duration = -1.0), "duration"),
        (Box::new(|o| o.duration = f64::NAN), "duration"),
        (Box::new(|o| o.duration = f64::INFINITY), "duration"),
        (Box::new(|o| o.rate = 0.0), "rate"),
        (Box::new(|o| o.harmonics = 0), "harmonics"),
        (Box::new(|o| o.condition_samples = 3), "condition_samples"),
        (Box::new(|o| o.base_frequency = Some(0.5)), "period"),
        (Box::new(|o| o.margin = 0.5), "margin"),
        (Box::new(|o| o.rate = 1e9), "samples"),
    ];
    for (edit, field) in cases {
        let mut o = ExciteOptions::new(5.0);
        edit(&mut o);
        let err = design_excitation(&r, &o).expect_err(field).to_string();
        assert!(err.contains(field), "{err} should name {field}");
    }
    let mut p = Pendulum::example();
    p.limits[0].lower = 1.0;
    p.limits[0].upper = 1.0;
    let err = design_excitation(&p, &ExciteOptions::new(5.0)).unwrap_err();
    assert!(
        matches!(err, ExciteError::EmptyRange { joint: 0, .. }),
        "{err}"
    );
}

#[test]
fn an_acceleration_limit_holds_between_the_samples_too() {
    let r = Planar2R::bounded();
    let mut o = ExciteOptions::new(3.0);
    o.evaluations = 300;
    o.acceleration_limit = Some(4.0);
    let e = design_excitation(&r, &o).unwrap();
    let s = &e.series;
    let (mut q, mut qd, mut qdd) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let (mut q2, mut qd2, mut qdd2) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let dt = s.period() / 30_000.0;
    let mut peak = 0.0f64;
    for k in 0..30_000 {
        s.state_into(k as f64 * dt, &mut q, &mut qd, &mut qdd);
        s.state_into((k + 1) as f64 * dt, &mut q2, &mut qd2, &mut qdd2);
        for i in 0..2 {
            // The velocity's finite difference, not the series' own q̈.
            let fd = (qd2[i] - qd[i]) / dt;
            assert!(fd.abs() <= 4.0 + 1e-4, "joint {i}: {fd}");
            peak = peak.max(qdd[i].abs());
        }
    }
    assert!(peak > 0.5 * 4.0, "the limit should be used: peak {peak}");
}
