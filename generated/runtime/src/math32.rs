//! Single-precision `sin_cos` for the f32 instantiations of generated code, and the
//! branch-free cores of both precisions that lane types apply lane by lane.
//!
//! The f32 version follows the f64 one: reduction by π/2 with a three-part Cody–Waite split
//! (each part exact in f32 for |k| < 2¹⁵), minimax polynomials on [−π/4, π/4] (Cephes' `sinf`
//! and `cosf` coefficients, ~1 ulp) and a branch-free quadrant fix-up. The quadrant comes from
//! the bits of the rounded multiple itself (adding 1.5·2²³ leaves k in the low mantissa bits),
//! so no float-to-integer conversion is needed: that keeps the lane versions vectorizable on
//! SSE2 and AVX2, which have no packed f64 → i64 conversion.

/// π/2 split in three f32 parts.
const P1: f32 = 1.5703125;
const P2: f32 = 4.837_513e-4;
const P3: f32 = 7.549_79e-8;
/// Adding and subtracting 1.5 · 2²³ rounds an f32 to the nearest integer.
const ROUND: f32 = 12_582_912.0;
/// Beyond this the split loses exactness; the f64 routine takes over.
pub(crate) const F32_LIMIT: f32 = 1.0e4;

/// `(sin x, cos x)` for |x| < 10⁴, without branches.
#[inline(always)]
pub fn sin_cos_f32_core(x: f32) -> (f32, f32) {
    let shifted = x * core::f32::consts::FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let q = shifted.to_bits();
    let r = ((x - k * P1) - k * P2) - k * P3;
    let r2 = r * r;
    let s = r + r * r2 * (-1.666_665_5e-1 + r2 * (8.332_161e-3 + r2 * -1.951_529_6e-4));
    let c =
        1.0 - 0.5 * r2 + r2 * r2 * (4.166_664_6e-2 + r2 * (-1.388_731_6e-3 + r2 * 2.443_315_7e-5));
    let swap = 0u32.wrapping_sub(q & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let s1 = (sb & !swap) | (cb & swap);
    let c1 = (cb & !swap) | (sb & swap);
    let sin_sign = (q & 2) << 30;
    let cos_sign = (q.wrapping_add(1) & 2) << 30;
    (f32::from_bits(s1 ^ sin_sign), f32::from_bits(c1 ^ cos_sign))
}

/// sign with sign(±0) = 0, branch-free, in single precision.
#[inline(always)]
pub fn sign_f32(x: f32) -> f32 {
    f32::from(u8::from(x > 0.0)) - f32::from(u8::from(x < 0.0)) + x * 0.0
}

/// `(sin x, cos x)` in single precision: within 2 ulp of the correctly rounded values for
/// |x| < 10⁴ (joint angles), through the f64 routine beyond and for NaN.
#[inline(always)]
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    if x.is_nan() || x.abs() >= F32_LIMIT {
        let (s, c) = crate::math::sin_cos(f64::from(x));
        return (s as f32, c as f32);
    }
    sin_cos_f32_core(x)
}

/// `(sin x, cos x)` in double precision for |x| < 10⁵, without branches: the f64 routine's
/// reduction and polynomials with the quadrant taken from the bits of the rounded multiple.
#[inline(always)]
pub fn sin_cos_f64_core(x: f64) -> (f64, f64) {
    crate::math::sin_cos_reduced(x)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    extern crate std;
    use super::sin_cos_f32;

    /// Against the f64 values rounded to f32, in units of f32's ulp at magnitude 1.
    #[test]
    fn f32_agrees_with_f64_to_two_ulp() {
        let mut worst: f32 = 0.0;
        let mut check = |x: f32| {
            let (s, c) = sin_cos_f32(x);
            let (s0, c0) = f64::from(x).sin_cos();
            let e = ((f64::from(s) - s0).abs()).max((f64::from(c) - c0).abs());
            worst = worst.max((e / f64::from(f32::EPSILON)) as f32);
        };
        for i in -300_000..=300_000 {
            check(i as f32 * 1.0e-4 * 3.3);
        }
        for k in -64..=64 {
            check(k as f32 * core::f32::consts::FRAC_PI_2);
        }
        for x in [5e3f32, -9_999.0, 2e4, 1e30] {
            check(x);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert!(sin_cos_f32(f32::NAN).0.is_nan());
        assert_eq!(sin_cos_f32(0.0), (0.0, 1.0));
    }
}
