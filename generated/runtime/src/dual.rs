//! Dual numbers as a [`Scalar`](crate::Scalar) (feature `dual`): any generic generated
//! function evaluated on `num_dual::Dual64` returns its values and their directional derivative
//! (seed the inputs' `eps` with the direction), exactly, in one pass.

use num_dual::{Dual64, DualNum};

use crate::Scalar;

impl Scalar for Dual64 {
    #[inline(always)]
    fn c(v: f64) -> Self {
        Dual64::from(v)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        // symdyn's own sin_cos for the values, so that the real parts are the f64 code's.
        let (s, c) = crate::math::sin_cos(self.re);
        (Dual64::new(s, c * self.eps), Dual64::new(c, -s * self.eps))
    }
    #[inline(always)]
    fn sign(self) -> Self {
        // Piecewise constant: zero derivative (undefined at 0, where the value is 0 too).
        Dual64::from(crate::math::sign(self.re))
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        DualNum::tanh(&self)
    }
}
