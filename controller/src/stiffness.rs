//! The gravity stiffness of an arm and what it does to the delay margin without a predictor.
//!
//! Near a pose q, gravity acts like a spring `G(q + δ) ≈ G(q) + K δ` with `K = ∂G/∂q`
//! (symmetric: G is the gradient of the potential energy). The modes of `M δ̈ = −K δ` have
//! rates² `k`, the eigenvalues of `M⁻¹K` (k > 0 restoring, k < 0 toppling with rate `√−k`).
//!
//! Without a predictor the law cancels `G(q(t))` but acts at t + D, where the plant has
//! `G(q(t + D))`: per mode `ë = −(α+β) ė(t−D) − αβ e(t−D) − k (e(t) − e(t−D))`, characteristic
//! `s² + k + ((α+β)s + αβ − k) e^{−sD} = 0` (k = 0 is [`crate::margin`]). At `s = jω`:
//! `|k − ω²| = |αβ − k + j(α+β)ω|`, a quadratic in ω², and the phase gives the smallest D.

use symdyn_runtime::Robot;

/// Eigenvalues of `M⁻¹ ∂G/∂q` at `q` (1/s², ascending), with ∂G/∂q by central differences of G
/// (step 1e-6 rad) and the symmetric-definite problem solved by Cholesky and Jacobi rotations.
pub fn gravity_stiffness<const N: usize, R: Robot<N> + ?Sized>(
    robot: &R,
    q: &[f64; N],
) -> [f64; N] {
    let h = 1e-6;
    let mut k = [[0.0; N]; N];
    for j in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[j] += h;
        qm[j] -= h;
        let (gp, gm) = (robot.gravity(&qp), robot.gravity(&qm));
        for i in 0..N {
            k[i][j] = (gp[i] - gm[i]) / (2.0 * h);
        }
    }
    let m = robot.mass_matrix(q);
    // Cholesky M = L Lᵀ.
    let mut l = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..=i {
            let s: f64 = (0..j).map(|p| l[i][p] * l[j][p]).sum();
            l[i][j] = if i == j {
                (m[i][i] - s).max(0.0).sqrt()
            } else {
                (m[i][j] - s) / l[j][j]
            };
        }
    }
    // A = L⁻¹ K_sym L⁻ᵀ by forward substitution on columns, then rows.
    let ks: [[f64; N]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| 0.5 * (k[i][j] + k[j][i])));
    let solve = |b: [f64; N]| -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            let s: f64 = (0..i).map(|p| l[i][p] * x[p]).sum();
            x[i] = (b[i] - s) / l[i][i];
        }
        x
    };
    let y: [[f64; N]; N] = core::array::from_fn(|j| solve(core::array::from_fn(|i| ks[i][j])));
    // y[j] = L⁻¹ K[:, j]; A[i][j] = (L⁻¹ (L⁻¹ K)ᵀ)…: A = L⁻¹ (L⁻¹ K)ᵀ since K is symmetric.
    let a_cols: [[f64; N]; N] = core::array::from_fn(|i| solve(core::array::from_fn(|j| y[j][i])));
    let mut a: [[f64; N]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| 0.5 * (a_cols[i][j] + a_cols[j][i])));
    jacobi_eigenvalues(&mut a)
}

/// Eigenvalues of a symmetric matrix (ascending) by cyclic Jacobi rotations; `a` is destroyed.
pub fn jacobi_eigenvalues<const N: usize>(a: &mut [[f64; N]; N]) -> [f64; N] {
    for _sweep in 0..100 {
        let off: f64 = (0..N)
            .flat_map(|i| (0..N).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..N {
            for r in p + 1..N {
                if a[p][r].abs() < 1e-300 {
                    continue;
                }
                let theta = 0.5 * (a[r][r] - a[p][p]) / a[p][r];
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akr) = (a[k][p], a[k][r]);
                    a[k][p] = c * akp - s * akr;
                    a[k][r] = s * akp + c * akr;
                }
                for k in 0..N {
                    let (apk, ark) = (a[p][k], a[r][k]);
                    a[p][k] = c * apk - s * ark;
                    a[r][k] = s * apk + c * ark;
                }
            }
        }
    }
    let mut e: [f64; N] = core::array::from_fn(|i| a[i][i]);
    e.sort_by(f64::total_cmp);
    e
}

/// The delay margin (s) of one mode of the loop without a predictor, with gains α, β and
/// gravity stiffness `k` (1/s²): the smallest D > 0 at which
/// `s² + k + ((α+β)s + αβ − k) e^{−sD}` has a root on the imaginary axis (∞ if none; 0 if the
/// loop is unstable already at D = 0).
pub fn delay_margin_with_gravity(alpha: f64, beta: f64, k: f64) -> f64 {
    let (a, p) = (alpha + beta, alpha * beta);
    // D = 0: s² + a s + p, stable for a, p > 0 whatever k.
    // ω⁴ − (2k + a²) ω² + k² − (p − k)² = 0.
    let b = 2.0 * k + a * a;
    let c = k * k - (p - k) * (p - k);
    let disc = b * b - 4.0 * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    let mut best = f64::INFINITY;
    for w2 in [0.5 * (b + disc.sqrt()), 0.5 * (b - disc.sqrt())] {
        if w2 <= 0.0 {
            continue;
        }
        let w = w2.sqrt();
        // e^{−jωD} = (ω² − k) / (p − k + j a ω)  ⇒  ωD = arg(p − k + j a ω) − arg(ω² − k) (mod 2π).
        let phase = (a * w).atan2(p - k) - 0.0f64.atan2(w2 - k);
        let d = phase.rem_euclid(2.0 * std::f64::consts::PI) / w;
        if d > 0.0 {
            best = best.min(d);
        }
    }
    best
}
