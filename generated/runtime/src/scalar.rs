//! The scalar types generated code can be instantiated with: `f64`, `f32` and the lane types
//! of [`crate::lanes`] (several states at once).
//!
//! The generic generated functions (the `generic` module of each robot) use only what this
//! trait offers: the four operations and negation, constants, `sin_cos`, `sign` and `tanh`.
//! Everything is `Copy` and allocation-free.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A number generated code can compute with.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The constant `v` (rounded to the type's precision; broadcast to every lane).
    fn c(v: f64) -> Self;
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
    /// sign with sign(0) = 0 (Coulomb friction).
    fn sign(self) -> Self;
    /// Hyperbolic tangent (smooth Coulomb friction).
    fn tanh(self) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn c(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        crate::math::sin_cos(self)
    }
    #[inline(always)]
    fn sign(self) -> f64 {
        crate::math::sign(self)
    }
    #[inline(always)]
    fn tanh(self) -> f64 {
        crate::math::tanh(self)
    }
}

impl Scalar for f32 {
    #[inline(always)]
    fn c(v: f64) -> f32 {
        v as f32
    }
    #[inline(always)]
    fn sin_cos(self) -> (f32, f32) {
        crate::math32::sin_cos_f32(self)
    }
    #[inline(always)]
    fn sign(self) -> f32 {
        crate::math32::sign_f32(self)
    }
    #[inline(always)]
    fn tanh(self) -> f32 {
        crate::math::tanh(f64::from(self)) as f32
    }
}
