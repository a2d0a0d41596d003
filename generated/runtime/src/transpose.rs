//! The transposition between one array per state and structure-of-arrays lanes, for the
//! batched entry points (`batch::run_soa`).
//!
//! Written with SSE2 shuffles (2 × 2 blocks of f64, 4 × 4 of f32), which every x86-64 CPU has,
//! because the compiler's own code for the strided copy is slow: on AVX-512 it becomes `vgather`
//! instructions (microcoded since the Gather Data Sampling fix) and elsewhere one scalar load
//! and store per value. Measured on an AVX-512 Xeon for Baxter's M, C, G, M⁻¹ (154 results per
//! state), the copy back cost 75 ns per state on eight lanes with the compiler's loop and 45 ns
//! with these blocks. Other architectures and the edges of odd-sized arrays copy one value at a
//! time.

/// A lane element: f64 or f32, with its transposition.
#[doc(hidden)]
pub trait LaneElement: Copy + Default + PartialOrd + core::ops::Neg<Output = Self> {
    /// `dst[c][r] = src[r][c]` for every `r < R`, `c < C`.
    fn transpose<const R: usize, const C: usize>(src: &[[Self; C]; R], dst: &mut [[Self; R]; C]);
}

/// The one-value-at-a-time copy of the block `rows × cols` (the edges, and other targets).
/// Never inlined: inlined into a function compiled for AVX-512, LLVM turns the strided copy into
/// `vgather`/`vscatter` instructions, which are slower than this call.
#[inline(never)]
fn copy_each<T: Copy, const R: usize, const C: usize>(
    src: &[[T; C]; R],
    dst: &mut [[T; R]; C],
    rows: core::ops::Range<usize>,
    cols: core::ops::Range<usize>,
) {
    for r in rows {
        for c in cols.clone() {
            dst[c][r] = src[r][c];
        }
    }
}

impl LaneElement for f64 {
    #[inline(always)]
    fn transpose<const R: usize, const C: usize>(src: &[[f64; C]; R], dst: &mut [[f64; R]; C]) {
        let (r2, c2) = (R / 2 * 2, C / 2 * 2);
        #[cfg(target_arch = "x86_64")]
        {
            use core::arch::x86_64::{
                _mm_loadu_pd, _mm_storeu_pd, _mm_unpackhi_pd, _mm_unpacklo_pd,
            };
            for r in (0..r2).step_by(2) {
                for c in (0..c2).step_by(2) {
                    // SAFETY: r + 1 < R and c + 1 < C, so both two-value loads and stores stay
                    // inside their rows; SSE2 is part of the x86-64 baseline.
                    unsafe {
                        let a = _mm_loadu_pd(src[r][c..].as_ptr());
                        let b = _mm_loadu_pd(src[r + 1][c..].as_ptr());
                        _mm_storeu_pd(dst[c][r..].as_mut_ptr(), _mm_unpacklo_pd(a, b));
                        _mm_storeu_pd(dst[c + 1][r..].as_mut_ptr(), _mm_unpackhi_pd(a, b));
                    }
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        copy_each(src, dst, 0..r2, 0..c2);
        copy_each(src, dst, 0..r2, c2..C);
        copy_each(src, dst, r2..R, 0..C);
    }
}

impl LaneElement for f32 {
    #[inline(always)]
    fn transpose<const R: usize, const C: usize>(src: &[[f32; C]; R], dst: &mut [[f32; R]; C]) {
        let (r4, c4) = (R / 4 * 4, C / 4 * 4);
        #[cfg(target_arch = "x86_64")]
        {
            use core::arch::x86_64::{
                _mm_loadu_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_storeu_ps, _mm_unpackhi_ps,
                _mm_unpacklo_ps,
            };
            for r in (0..r4).step_by(4) {
                for c in (0..c4).step_by(4) {
                    // SAFETY: r + 3 < R and c + 3 < C, so every four-value load and store stays
                    // inside its row; SSE is part of the x86-64 baseline.
                    unsafe {
                        let a0 = _mm_loadu_ps(src[r][c..].as_ptr());
                        let a1 = _mm_loadu_ps(src[r + 1][c..].as_ptr());
                        let a2 = _mm_loadu_ps(src[r + 2][c..].as_ptr());
                        let a3 = _mm_loadu_ps(src[r + 3][c..].as_ptr());
                        let (t0, t1) = (_mm_unpacklo_ps(a0, a1), _mm_unpacklo_ps(a2, a3));
                        let (t2, t3) = (_mm_unpackhi_ps(a0, a1), _mm_unpackhi_ps(a2, a3));
                        _mm_storeu_ps(dst[c][r..].as_mut_ptr(), _mm_movelh_ps(t0, t1));
                        _mm_storeu_ps(dst[c + 1][r..].as_mut_ptr(), _mm_movehl_ps(t1, t0));
                        _mm_storeu_ps(dst[c + 2][r..].as_mut_ptr(), _mm_movelh_ps(t2, t3));
                        _mm_storeu_ps(dst[c + 3][r..].as_mut_ptr(), _mm_movehl_ps(t3, t2));
                    }
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        copy_each(src, dst, 0..r4, 0..c4);
        copy_each(src, dst, 0..r4, c4..C);
        copy_each(src, dst, r4..R, 0..C);
    }
}
