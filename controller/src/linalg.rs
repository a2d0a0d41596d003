//! Small fixed-size vector helpers (no allocation), NaN-aware where they reduce.

/// `m · v` for a row-major matrix.
#[inline]
pub(crate) fn mat_vec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let mut s = 0.0;
        for j in 0..N {
            s += m[i][j] * v[j];
        }
        out[i] = s;
    }
    out
}

/// Largest absolute entry, or NaN if any entry is NaN (`f64::max` would drop it).
#[inline]
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, x| {
        if m.is_nan() || x.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    })
}

/// Whether every entry is finite.
#[inline]
pub fn all_finite(a: &[f64]) -> bool {
    a.iter().all(|x| x.is_finite())
}
