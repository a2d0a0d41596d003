//! The math the generated code calls.
//!
//! Joint angles are small, so `sin_cos` reduces by π/2 with a three-part Cody–Waite split of π/2
//! and evaluates Taylor polynomials on [−π/4, π/4], with a branch-free quadrant fix-up: within
//! 2 ulp of the correctly rounded values, inlinable, and with no dependence on std. Arguments beyond ±10⁵ rad (where the split loses exactness) go to the platform's libm
//! through `std`, or to the `libm` crate without it.

/// π/2 truncated to 33 bits, so that `k · P1` is exact for |k| < 2²⁰.
const P1: f64 = 1.5707963267341256;
/// The next 33 bits of π/2.
const P2: f64 = 6.077100506303966e-11;
/// The rest of π/2.
const P3: f64 = 2.0222662487959506e-21;
/// 2/π.
const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
/// Adding and subtracting 1.5 · 2⁵² rounds to the nearest integer (ties to even).
const ROUND: f64 = 6755399441055744.0;

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Written so that NaN takes the fallback too.
    if x.is_nan() || x.abs() >= 1.0e5 {
        return sin_cos_libm(x);
    }
    sin_cos_reduced(x)
}

/// `(sin x, cos x)` for |x| < 10⁵, without branches (lane types apply it lane by lane and fix
/// the rare other lanes afterwards).
#[inline(always)]
pub(crate) fn sin_cos_reduced(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let r2 = r * r;
    // Taylor series of sin (to r¹⁷) and cos (to r¹⁶); truncation error < 1e-18 on [−π/4, π/4].
    let s = r + r
        * r2
        * (-1.6666666666666666e-1
            + r2 * (8.333333333333333e-3
                + r2 * (-1.984126984126984e-4
                    + r2 * (2.7557319223985893e-6
                        + r2 * (-2.505210838544172e-8
                            + r2 * (1.6059043836821613e-10
                                + r2 * (-7.647163731819816e-13 + r2 * 2.8114572543455206e-15)))))));
    let c = 1.0
        + r2 * (-0.5
            + r2 * (4.1666666666666664e-2
                + r2 * (-1.388888888888889e-3
                    + r2 * (2.48015873015873e-5
                        + r2 * (-2.755731922398589e-7
                            + r2 * (2.08767569878681e-9
                                + r2 * (-1.1470745597729725e-11 + r2 * 4.779477332387385e-14)))))));
    // Quadrant fix-up without branches (joint angles land in unpredictable quadrants):
    // odd quadrants swap sin and cos; sin flips sign in quadrants 2, 3 and cos in 1, 2. The
    // quadrant is in the low bits of `shifted` (1.5·2⁵² + k), which needs no conversion.
    let q = shifted.to_bits();
    let swap = 0u64.wrapping_sub(q & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let s1 = (sb & !swap) | (cb & swap);
    let c1 = (cb & !swap) | (sb & swap);
    let sin_sign = (q & 2) << 62;
    let cos_sign = (q.wrapping_add(1) & 2) << 62;
    (f64::from_bits(s1 ^ sin_sign), f64::from_bits(c1 ^ cos_sign))
}

#[cold]
pub(crate) fn sin_cos_libm(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        extern crate std;
        std::primitive::f64::sin_cos(x)
    }
    #[cfg(not(feature = "std"))]
    {
        (libm::sin(x), libm::cos(x))
    }
}

/// `sin x`.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// `cos x`.
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

/// `sign x` with sign(±0) = 0 and sign(NaN) = sign(±∞) = NaN (as the viscous term would be), branch-free (two comparisons turned into
/// numbers), for the Coulomb friction `coulomb · sign(q̇)` of generated code.
#[inline(always)]
pub fn sign(x: f64) -> f64 {
    // (x > 0) − (x < 0) is 1, −1 or 0; adding x · 0 keeps a NaN a NaN.
    f64::from(u8::from(x > 0.0)) - f64::from(u8::from(x < 0.0)) + x * 0.0
}

/// `tanh x`, for the smooth Coulomb friction `coulomb · tanh(q̇ / ε)` of generated code: the
/// platform's through `std`, the `libm` crate's without it.
#[inline]
pub fn tanh(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        extern crate std;
        std::primitive::f64::tanh(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::tanh(x)
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    extern crate std;
    use super::{sign, sin_cos, tanh};

    #[test]
    fn sign_is_zero_at_zero_and_keeps_nan() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(2.5), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
        // An infinite velocity gives NaN (x · 0), as the viscous term does anyway.
        assert!(sign(f64::NAN).is_nan());
        assert!((tanh(0.5) - 0.5f64.tanh()).abs() < 1e-16);
    }

    /// Against the platform's libm over joint-angle ranges and a little beyond, including the
    /// quadrant boundaries where reduction is hardest.
    #[test]
    fn agrees_with_the_platform_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Absolute error in units of 2⁻⁵³ (one ulp at magnitude 1).
            worst = worst.max((s - s0).abs().max((c - c0).abs()) / f64::EPSILON * 2.0);
        };
        for i in -200_000..=200_000 {
            check(i as f64 * 1.0e-4 * 3.3);
        }
        for k in -64..=64 {
            let b = k as f64 * core::f64::consts::FRAC_PI_2;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                check(b + d);
            }
        }
        for x in [1e4, -7.5e4, 99_999.0] {
            check(x);
        }
        assert!(worst <= 4.0, "worst error {worst} half-ulps");
    }

    #[test]
    fn exact_at_zero_and_falls_back_for_huge_or_non_finite_arguments() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(1e10), 1e10f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }
}
