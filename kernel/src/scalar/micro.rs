//! [`Mf32`]: f32 with micromath's `sqrt`, `exp` and `cos` in place of libm's.
//!
//! micromath trades accuracy for size and speed (its sqrt is a bit trick with a documented
//! average error of about 5 %). This type exists to measure what that does to the physics, not
//! to run it: `talus report scalar` and `tests/tests/fixed.rs` put its error next to libm's, and
//! the conclusion (README, "Fixed point and micromath") is that it is rejected for every formula
//! of the kernel.
//!
//! The functions are called as `micromath::F32Ext::sqrt(x)`, never as methods: in a build that
//! links std (host tests), std's inherent `f32::sqrt` would otherwise shadow micromath's and the
//! measurement would silently measure std.

use super::Real;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// f32 whose `sqrt`, `exp` and `cos` are micromath's; everything else is IEEE f32.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
pub struct Mf32(pub f32);

macro_rules! binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl $tr for Mf32 {
            type Output = Self;
            #[inline]
            fn $f(self, rhs: Self) -> Self {
                Mf32(self.0 $op rhs.0)
            }
        }
        impl $tra for Mf32 {
            #[inline]
            fn $fa(&mut self, rhs: Self) {
                self.0 = self.0 $op rhs.0;
            }
        }
    };
}
binop!(Add, add, AddAssign, add_assign, +);
binop!(Sub, sub, SubAssign, sub_assign, -);
binop!(Mul, mul, MulAssign, mul_assign, *);
binop!(Div, div, DivAssign, div_assign, /);

impl Neg for Mf32 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Mf32(-self.0)
    }
}

impl Real for Mf32 {
    const ZERO: Self = Mf32(0.0);
    const ONE: Self = Mf32(1.0);
    const EPSILON: Self = Mf32(f32::EPSILON);
    const MAX: Self = Mf32(f32::MAX);
    const NAME: &'static str = "f32-micromath";

    #[inline]
    fn from_f64(x: f64) -> Self {
        Mf32(x as f32)
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self.0 as f64
    }
    /// micromath's sqrt.
    #[inline]
    fn sqrt(self) -> Self {
        Mf32(micromath::F32Ext::sqrt(self.0))
    }
    #[inline]
    fn abs(self) -> Self {
        Mf32(libm::fabsf(self.0))
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    /// micromath's exp.
    #[inline]
    fn exp(self) -> Self {
        Mf32(micromath::F32Ext::exp(self.0))
    }
    /// micromath's cos.
    #[inline]
    fn cos(self) -> Self {
        Mf32(micromath::F32Ext::cos(self.0))
    }
}
