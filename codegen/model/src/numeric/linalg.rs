//! Dense Cholesky on flat row-major slices.
//!
//! Hand-written rather than nalgebra's `Cholesky`, which takes its matrix by value: these work
//! in the workspace's buffers and never allocate.

use super::NumericError;

/// Overwrites the lower triangle of the symmetric positive definite `a` (n × n, row-major) with
/// its Cholesky factor L, `a = L Lᵀ`. The strict upper triangle is left as it was.
pub fn cholesky_in_place(a: &mut [f64], n: usize) -> Result<(), NumericError> {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        // `is_finite` also rejects NaN, which a plain `d <= 0.0` would let through.
        if !d.is_finite() || d <= 0.0 {
            return Err(NumericError::NotPositiveDefinite { pivot: j });
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place (`x` holds b on entry), with L the lower triangle of `l`.
pub(super) fn solve_cholesky_in_place(l: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[i * n + k] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[k * n + i] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
}

/// `(L Lᵀ)⁻¹` into row-major `out`, using `linv` (n²) for L⁻¹.
///
/// Forming L⁻ᵀ L⁻¹ entry by entry, each from the same sum for (i, j) and (j, i), makes the
/// result exactly symmetric, which solving for columns one at a time would not.
pub(super) fn inverse_from_cholesky(l: &[f64], n: usize, linv: &mut [f64], out: &mut [f64]) {
    // L⁻¹ is lower triangular; column j by forward substitution on e_j.
    linv.fill(0.0);
    for j in 0..n {
        linv[j * n + j] = 1.0 / l[j * n + j];
        for i in j + 1..n {
            let mut s = 0.0;
            for k in j..i {
                s -= l[i * n + k] * linv[k * n + j];
            }
            linv[i * n + j] = s / l[i * n + i];
        }
    }
    for i in 0..n {
        for j in 0..=i {
            let mut s = 0.0;
            for k in i..n {
                s += linv[k * n + i] * linv[k * n + j];
            }
            out[i * n + j] = s;
            out[j * n + i] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed SPD matrix with a known inverse: A = [[4, 2, 0], [2, 5, 3], [0, 3, 10]],
    /// det = 4·41 − 2·20 = 124, adj computed by hand.
    #[test]
    fn inverse_and_solve_of_known_matrix() {
        let mut a = [4.0, 2.0, 0.0, 2.0, 5.0, 3.0, 0.0, 3.0, 10.0];
        let expected_inv =
            [41.0, -20.0, 6.0, -20.0, 40.0, -12.0, 6.0, -12.0, 16.0].map(|v| v / 124.0);
        cholesky_in_place(&mut a, 3).unwrap();
        let mut linv = [0.0; 9];
        let mut inv = [0.0; 9];
        inverse_from_cholesky(&a, 3, &mut linv, &mut inv);
        for (x, y) in inv.iter().zip(&expected_inv) {
            assert!((x - y).abs() < 1e-15, "{inv:?}");
        }
        // A · (1, 1, 1) = (6, 10, 13).
        let mut x = [6.0, 10.0, 13.0];
        solve_cholesky_in_place(&a, 3, &mut x);
        for v in x {
            assert!((v - 1.0).abs() < 1e-14, "{x:?}");
        }
    }

    #[test]
    fn rejects_indefinite_and_nan() {
        let mut a = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(
            cholesky_in_place(&mut a, 2),
            Err(NumericError::NotPositiveDefinite { pivot: 1 })
        );
        let mut b = [f64::NAN, 0.0, 0.0, 1.0];
        assert_eq!(
            cholesky_in_place(&mut b, 2),
            Err(NumericError::NotPositiveDefinite { pivot: 0 })
        );
    }
}
