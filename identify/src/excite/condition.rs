//! The condition number of the stacked, column-scaled base regressor.
//!
//! The regressor W stacks `Y_b(q(tₖ), q̇(tₖ), q̈(tₖ))` over the samples (nN × b). Its columns
//! are scaled to unit norm first, so that the figure measures how well the data separate the
//! parameters, not their units (Gautier & Khalil's criterion with the scaling the solver uses).

use crate::BaseRegressor;

/// Accumulates the Gram matrix `WᵀW` of a stacked regressor one sample at a time (b × b,
/// upper triangle): the search evaluates thousands of trajectories and never needs W itself.
pub(crate) struct Gram {
    b: usize,
    n: usize,
    g: Vec<f64>,
    y: Vec<f64>,
}

impl Gram {
    /// An empty accumulator for a robot with n joints and b base parameters.
    pub(crate) fn new(n: usize, b: usize) -> Gram {
        Gram {
            b,
            n,
            g: vec![0.0; b * b],
            y: vec![0.0; n * b],
        }
    }

    /// Starts over.
    pub(crate) fn clear(&mut self) {
        self.g.fill(0.0);
    }

    /// Adds the rows of `Y_b` at one state.
    pub(crate) fn add(&mut self, robot: &dyn BaseRegressor, q: &[f64], qd: &[f64], qdd: &[f64]) {
        robot.base_regressor(q, qd, qdd, &mut self.y);
        let b = self.b;
        for r in 0..self.n {
            let row = &self.y[r * b..(r + 1) * b];
            for (i, &yi) in row.iter().enumerate() {
                if yi == 0.0 {
                    continue;
                }
                let gi = &mut self.g[i * b..(i + 1) * b];
                for j in i..b {
                    gi[j] += yi * row[j];
                }
            }
        }
    }

    /// The 2-norm condition number of the column-scaled W, `√(λmax/λmin)` of the scaled Gram
    /// matrix; infinite when a column is zero, a value is not finite, or W is rank deficient.
    pub(crate) fn condition(&self) -> f64 {
        let b = self.b;
        let d: Vec<f64> = (0..b).map(|i| self.g[i * b + i].sqrt()).collect();
        if d.iter().any(|&x| !(x > 0.0 && x.is_finite())) {
            return f64::INFINITY;
        }
        let mut s = vec![0.0; b * b];
        for i in 0..b {
            for j in i..b {
                let v = self.g[i * b + j] / (d[i] * d[j]);
                s[i * b + j] = v;
                s[j * b + i] = v;
            }
        }
        let eig = jacobi_eigenvalues(&mut s, b);
        let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        });
        if lo > 0.0 && hi.is_finite() {
            (hi / lo).sqrt()
        } else {
            f64::INFINITY
        }
    }
}

/// The eigenvalues of a symmetric matrix (row-major, overwritten) by cyclic Jacobi rotations:
/// a few milliseconds for fifty parameters, no allocation per sweep, and accurate for the small
/// eigenvalues that make the condition number (relative accuracy, unlike the Gram's QR).
fn jacobi_eigenvalues(a: &mut [f64], n: usize) -> Vec<f64> {
    let off = |a: &[f64]| -> f64 {
        let mut s = 0.0;
        for i in 0..n {
            for j in i + 1..n {
                s += a[i * n + j] * a[i * n + j];
            }
        }
        s
    };
    let diag: f64 = (0..n).map(|i| a[i * n + i] * a[i * n + i]).sum();
    for _sweep in 0..50 {
        if off(a) <= 1e-30 * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (a[p * n + p], a[q * n + q]);
                let theta = (aqq - app) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[i * n + i]).collect()
}

/// The condition number of the column-scaled stacked regressor from its singular values (the
/// figure reported: computed once, on W itself, not on the Gram matrix).
pub(crate) fn condition_svd(
    robot: &dyn BaseRegressor,
    states: impl Iterator<Item = (Vec<f64>, Vec<f64>, Vec<f64>)>,
) -> f64 {
    let (n, b) = (robot.dof(), robot.base_count());
    let mut rows: Vec<f64> = Vec::new();
    let mut y = vec![0.0; n * b];
    for (q, qd, qdd) in states {
        robot.base_regressor(&q, &qd, &qdd, &mut y);
        rows.extend_from_slice(&y);
    }
    let mut w = nalgebra::DMatrix::from_row_slice(rows.len() / b, b, &rows);
    for mut col in w.column_iter_mut() {
        let norm = col.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return f64::INFINITY;
        }
        col /= norm;
    }
    let sv = w.singular_values();
    let (lo, hi) = (sv.min(), sv.max());
    if lo > 0.0 && hi.is_finite() {
        hi / lo
    } else {
        f64::INFINITY
    }
}
