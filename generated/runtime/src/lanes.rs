//! Fixed-width lane types: `L` states computed at once by the same straight-line code.
//!
//! Plain arrays with element-wise operations, which LLVM turns into vector instructions of the
//! width the enclosing function is compiled for. A portable array was chosen over a SIMD crate
//! because the code is generic over the scalar anyway, stays on stable Rust, and lets the
//! compiler choose SSE2, AVX2 or AVX-512 registers from the function's target features without
//! a type per instruction set. They suit small generic code (a user's own lane loop over
//! `generic::gravity::<F64x4>`, say); the batched entry points do not use them: on functions of
//! thousands of operations LLVM scalarizes the arrays and its SLP vectorizer gives up, so those
//! are emitted as structure-of-arrays loops instead (`symdyn_codegen`'s `emit/soa.rs`).
//!
//! `sin_cos` is computed branch-free in every lane; lanes whose argument is out of the
//! reduction's range (or NaN) are recomputed afterwards, behind one branch that is never taken
//! for joint angles.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Scalar;

/// `L` values of `T`, one per state.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Lanes<T, const L: usize>(pub [T; L]);

/// Four f64 lanes (one AVX2 register).
pub type F64x4 = Lanes<f64, 4>;
/// Eight f64 lanes (one AVX-512 register).
pub type F64x8 = Lanes<f64, 8>;
/// Eight f32 lanes (one AVX2 register).
pub type F32x8 = Lanes<f32, 8>;
/// Sixteen f32 lanes (one AVX-512 register).
pub type F32x16 = Lanes<f32, 16>;
/// Two f64 lanes (one SSE2 register).
pub type F64x2 = Lanes<f64, 2>;
/// Four f32 lanes (one SSE2 register).
pub type F32x4 = Lanes<f32, 4>;

macro_rules! binary {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<T: Copy + $tr<Output = T>, const L: usize> $tr for Lanes<T, L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Lanes(core::array::from_fn(|i| self.0[i] $op o.0[i]))
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl<T: Copy + Neg<Output = T>, const L: usize> Neg for Lanes<T, L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Lanes(core::array::from_fn(|i| -self.0[i]))
    }
}

impl<const L: usize> Scalar for Lanes<f64, L> {
    #[inline(always)]
    fn c(v: f64) -> Self {
        Lanes([v; L])
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let mut s = [0.0; L];
        let mut c = [0.0; L];
        for i in 0..L {
            (s[i], c[i]) = crate::math32::sin_cos_f64_core(self.0[i]);
        }
        if self.0.iter().any(|x| x.is_nan() || x.abs() >= 1.0e5) {
            for i in 0..L {
                (s[i], c[i]) = crate::math::sin_cos(self.0[i]);
            }
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn sign(self) -> Self {
        Lanes(core::array::from_fn(|i| self.0[i].sign()))
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        Lanes(core::array::from_fn(|i| self.0[i].tanh()))
    }
}

impl<const L: usize> Scalar for Lanes<f32, L> {
    #[inline(always)]
    fn c(v: f64) -> Self {
        Lanes([v as f32; L])
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let mut s = [0.0; L];
        let mut c = [0.0; L];
        for i in 0..L {
            (s[i], c[i]) = crate::math32::sin_cos_f32_core(self.0[i]);
        }
        if self
            .0
            .iter()
            .any(|x| x.is_nan() || x.abs() >= crate::math32::F32_LIMIT)
        {
            for i in 0..L {
                (s[i], c[i]) = crate::math32::sin_cos_f32(self.0[i]);
            }
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn sign(self) -> Self {
        Lanes(core::array::from_fn(|i| self.0[i].sign()))
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        Lanes(core::array::from_fn(|i| self.0[i].tanh()))
    }
}
