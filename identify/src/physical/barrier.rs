//! The projection onto `{K π = π_b} ∩ {every J ⪰ 0}` as a small semidefinite program, by a
//! log-det barrier method on the affine set's null space (Boyd & Vandenberghe, ch. 11).
//!
//! On the affine set `x = x_p + N z` (N an orthonormal basis of K's null space in J
//! coordinates, x_p the minimum-norm correction), the distance to the nominal parameters is
//! `‖z‖` plus a constant, and each link's J is affine in z. Phase I looks for a strictly
//! consistent z (the smallest t with `J_i(z) + t 1 ≻ 0`, stopped as soon as t < 0); phase II
//! minimizes `½‖z‖²` from there, following the central path to a duality gap of
//! [`GAP`] × scale². The answer is on the affine set to rounding and strictly consistent.

use nalgebra::{DMatrix, DVector, Matrix4};

/// Duality gap of phase II relative to the squared scale of the pseudo-inertias.
const GAP: f64 = 1e-12;
/// Outer (central path) iterations of each phase.
const OUTER: usize = 40;
/// Newton steps per centering.
const INNER: usize = 60;

/// Each link's pseudo-inertia as an affine function of the variables: `J_i(w) = C_i + Σ_k w_k
/// A_ik`.
struct Lmis {
    c: Vec<Matrix4<f64>>,
    a: Vec<Vec<Matrix4<f64>>>,
}

impl Lmis {
    fn vars(&self) -> usize {
        self.a.first().map_or(0, Vec::len)
    }

    /// `−Σ log det J_i(w)`, its gradient and Hessian; `None` outside the open consistent set.
    fn barrier(
        &self,
        w: &DVector<f64>,
        derivatives: bool,
    ) -> Option<(f64, DVector<f64>, DMatrix<f64>)> {
        let m = self.vars();
        let mut value = 0.0;
        let mut g = DVector::zeros(if derivatives { m } else { 0 });
        let mut h = DMatrix::zeros(
            if derivatives { m } else { 0 },
            if derivatives { m } else { 0 },
        );
        for (c, a) in self.c.iter().zip(&self.a) {
            let mut j = *c;
            for (ak, wk) in a.iter().zip(w.iter()) {
                j += ak * *wk;
            }
            let chol = j.cholesky()?;
            let l = chol.l();
            let logdet: f64 = (0..4).map(|i| l[(i, i)].ln()).sum::<f64>() * 2.0;
            if !logdet.is_finite() {
                return None;
            }
            value -= logdet;
            if derivatives {
                let s = chol.inverse();
                let b: Vec<Matrix4<f64>> = a.iter().map(|ak| s * ak).collect();
                for k in 0..m {
                    g[k] -= b[k].trace();
                    for l in k..m {
                        let v = b[k].component_mul(&b[l].transpose()).sum();
                        h[(k, l)] += v;
                        if l != k {
                            h[(l, k)] += v;
                        }
                    }
                }
            }
        }
        Some((value, g, h))
    }
}

/// The objective of a phase: `½ Σ q_k w_k² + Σ c_k w_k`.
struct Quadratic {
    q: DVector<f64>,
    c: DVector<f64>,
}

impl Quadratic {
    fn value(&self, w: &DVector<f64>) -> f64 {
        0.5 * self.q.dot(&w.component_mul(w)) + self.c.dot(w)
    }
}

/// Minimizes `τ f(w) + barrier(w)` from a strictly feasible `w` by damped Newton steps; stops
/// early when `done(w)`. Returns the steps taken.
fn center(
    lmis: &Lmis,
    f: &Quadratic,
    tau: f64,
    w: &mut DVector<f64>,
    done: &dyn Fn(&DVector<f64>) -> bool,
) -> usize {
    for step in 0..INNER {
        let Some((b, gb, hb)) = lmis.barrier(w, true) else {
            return step;
        };
        let phi = tau * f.value(w) + b;
        let g = (f.q.component_mul(w) + &f.c) * tau + gb;
        let mut h = hb;
        for k in 0..h.nrows() {
            h[(k, k)] += tau * f.q[k];
        }
        let ridge = 1e-14 * h.trace().abs().max(1e-300);
        let chol = h.clone().cholesky().or_else(|| {
            let mut r = h;
            for k in 0..r.nrows() {
                r[(k, k)] += ridge;
            }
            r.cholesky()
        });
        let Some(chol) = chol else {
            return step;
        };
        let dw = chol.solve(&(-&g));
        let decrement = -g.dot(&dw);
        if decrement.is_nan() || decrement <= 1e-12 {
            return step;
        }
        let mut alpha = 1.0;
        loop {
            let trial = &*w + &dw * alpha;
            if let Some((bt, _, _)) = lmis.barrier(&trial, false)
                && tau * f.value(&trial) + bt <= phi - 0.25 * alpha * decrement
            {
                *w = trial;
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-12 {
                return step;
            }
        }
        if done(w) {
            return step + 1;
        }
    }
    INNER
}

/// The projection of x_p onto the consistent part of `x_p + range(N)` for `n` links (J
/// coordinates); `None` if phase I finds no strictly consistent point. Also returns the Newton
/// steps taken.
pub(super) fn interior_projection(
    xp: &DVector<f64>,
    null: &DMatrix<f64>,
    n: usize,
    scale: f64,
) -> Option<(DVector<f64>, usize)> {
    let d = null.ncols();
    let link = |x: &[f64], i: usize| super::link_matrix(&DVector::from_column_slice(x), i);
    let c: Vec<Matrix4<f64>> = (0..n).map(|i| link(xp.as_slice(), i)).collect();
    let columns: Vec<Vec<f64>> = (0..d)
        .map(|k| null.column(k).iter().copied().collect())
        .collect();
    let a: Vec<Vec<Matrix4<f64>>> = (0..n)
        .map(|i| columns.iter().map(|col| link(col, i)).collect())
        .collect();
    let mut steps = 0;

    // Phase I: variables (z, t), J_i(z) + t 1 ≻ 0, minimize t (a small pull on z keeps the
    // centering problems bounded along directions that only add inertia).
    let lmis1 = Lmis {
        c: c.clone(),
        a: a.iter()
            .map(|ai| {
                let mut v = ai.clone();
                v.push(Matrix4::identity());
                v
            })
            .collect(),
    };
    let min_eig = c
        .iter()
        .map(|j| j.symmetric_eigenvalues().min())
        .fold(f64::INFINITY, f64::min);
    let mut w = DVector::zeros(d + 1);
    w[d] = (-min_eig).max(0.0) + 1e-3 * scale;
    let mut q = DVector::from_element(d + 1, 1e-6 / (scale * scale));
    q[d] = 0.0;
    let mut lin = DVector::zeros(d + 1);
    lin[d] = 1.0;
    let f1 = Quadratic { q, c: lin };
    let feasible = |w: &DVector<f64>| w[d] < 0.0;
    let mut tau = 1.0 / scale;
    for _ in 0..OUTER {
        steps += center(&lmis1, &f1, tau, &mut w, &feasible);
        // On the central path t is within (4n + 1)/τ of its infimum: once that is below 1e-9 of
        // the scale and t is still positive, no strictly consistent point exists.
        if feasible(&w) || (4 * n + 1) as f64 / tau <= 1e-9 * scale {
            break;
        }
        tau *= 10.0;
    }
    if !feasible(&w) {
        return None;
    }

    // Phase II: minimize ½‖z‖² on the consistent set.
    let lmis2 = Lmis { c, a };
    let mut z = w.rows(0, d).into_owned();
    let f2 = Quadratic {
        q: DVector::from_element(d, 1.0),
        c: DVector::zeros(d),
    };
    let mut tau = 1.0 / (scale * scale);
    let gap = GAP * scale * scale;
    for _ in 0..OUTER {
        steps += center(&lmis2, &f2, tau, &mut z, &|_| false);
        if 4.0 * n as f64 / tau <= gap {
            break;
        }
        tau *= 10.0;
    }
    Some((xp + null * z, steps))
}
