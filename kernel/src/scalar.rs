//! The kernel's scalar: one small trait, implemented for `f64` and `f32` through `libm`, and
//! behind cargo features for fixed point (`Fx32`, `Fx16`, feature `fixed-point`) and for an
//! f32 with micromath's functions (`Mf32`, feature `micromath`, measured and rejected).
//!
//! Everything numerical in the kernel is generic over [`Real`]. The trait asks for what the
//! numerics use and nothing more, so that a fixed-point type (the `fixed` crate's `I16F16` or
//! `I32F32`, which have `sqrt` but no `ln`, `powf` or `tanh`) can implement it:
//!
//! * the four operations, negation and comparison;
//! * `sqrt`, `abs`, `min`, `max` and a finiteness test: the hot loops (ODE right-hand sides,
//!   Riemann fluxes) use only these;
//! * `exp` and `cos`, for set-up code (earth pressure from friction angles, eq. 41) and for analytic
//!   bed shapes such as the Gaussian hump (eq. 73); `cordic` provides both for fixed point.
//!
//! The float implementations call `libm` explicitly rather than the inherent `f64` methods, so a
//! host test and a Cortex-M firmware run the same instructions for the same formula (the results are
//! bit-identical wherever the target's basic float operations are IEEE 754). One exception, of
//! the instructions and not of the bits: on Arm hard-float targets an `f32`'s square root is the
//! kernel's own correctly rounded one (`sqrt`), the same bits as `libm::sqrtf` (which has no
//! hardware path there) in about half its instructions.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

#[cfg(feature = "fixed-point")]
mod fixed_point;
#[cfg(feature = "fixed-point")]
pub use fixed_point::{Fx16, Fx32};
#[cfg(feature = "micromath")]
mod micro;
mod sqrt;
#[cfg(feature = "micromath")]
pub use micro::Mf32;

/// A real number type the kernel computes with.
///
/// Conversions from `f64` are for constants and validated inputs; `to_f64` is for reporting
/// (errors, host comparisons), never for the arithmetic itself.
pub trait Real:
    Copy
    + PartialOrd
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + nalgebra::Scalar
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Machine epsilon: the gap between 1 and the next representable value.
    const EPSILON: Self;
    /// Largest finite value.
    const MAX: Self;
    /// Short name of the type for reports (`"f64"`, `"f32"`, ...).
    const NAME: &'static str;

    /// Nearest representable value to `x` (saturating where the type's range is smaller).
    fn from_f64(x: f64) -> Self;
    /// The value as `f64` (exact for `f32` and `f64`).
    fn to_f64(self) -> f64;
    /// Square root; NaN (floats) for negative input, so callers check the sign first.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Smaller of two values.
    fn min(self, other: Self) -> Self;
    /// Larger of two values.
    fn max(self, other: Self) -> Self;
    /// `false` for NaN and infinities.
    fn is_finite(self) -> bool;
    /// e^x (set-up code and analytic bed shapes only).
    fn exp(self) -> Self;
    /// cos x, x in radians (set-up code only).
    fn cos(self) -> Self;

    /// `x` from a small integer constant, exactly.
    #[inline]
    fn from_u32(x: u32) -> Self {
        Self::from_f64(x as f64)
    }

    /// x².
    #[inline]
    fn sq(self) -> Self {
        self * self
    }

    /// x^(1/5) for x > 0 (0 otherwise), by [`nth_root`]. The adaptive step-size controller uses
    /// it (local error ∝ h⁵).
    #[inline]
    fn fifth_root(self) -> Self {
        nth_root(self, 5)
    }

    /// x^(1/3) for x > 0 (0 otherwise), by [`nth_root`]: critical depths (q²/g)^(1/3), eq. (69).
    #[inline]
    fn cbrt(self) -> Self {
        nth_root(self, 3)
    }
}

/// x^(1/n) for x > 0 and 2 ≤ n ≤ 8; 0 for x ≤ 0, non-finite x or n out of range.
///
/// Range reduction by powers of 2ⁿ into [1, 2ⁿ), then Newton's method on rⁿ = x from r = 1.5.
/// It uses only + − × ÷, so it works for any [`Real`], fixed point included. Every loop is
/// bounded: at most 2 × 128 reduction steps (so inputs beyond 2^(±128 n) are not fully reduced
/// and come out less accurate) and 10 Newton steps.
pub fn nth_root<T: Real>(x: T, n: u32) -> T {
    if !(x > T::ZERO) || !x.is_finite() || !(2..=8).contains(&n) {
        return T::ZERO;
    }
    let one = T::ONE;
    let two = T::from_u32(2);
    let base = T::from_u32(1 << n);
    let (mut x, mut scale) = (x, one);
    for _ in 0..128 {
        if x < base {
            break;
        }
        x /= base;
        scale *= two;
    }
    for _ in 0..128 {
        if x >= one {
            break;
        }
        x *= base;
        scale /= two;
    }
    let nn = T::from_u32(n);
    let n1 = T::from_u32(n - 1);
    let mut r = T::from_f64(1.5);
    for _ in 0..10 {
        let mut p = one; // r^(n-1)
        for _ in 1..n {
            p *= r;
        }
        let next = (n1 * r + x / p) / nn;
        let done = (next - r).abs() <= T::EPSILON * next;
        r = next;
        if done {
            break;
        }
    }
    r * scale
}

macro_rules! impl_real_float {
    ($t:ty, $name:literal, $sqrt:path, $fabs:path, $exp:path, $cos:path) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const EPSILON: Self = <$t>::EPSILON;
            const MAX: Self = <$t>::MAX;
            const NAME: &'static str = $name;

            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline]
            fn abs(self) -> Self {
                $fabs(self)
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
                <$t>::is_finite(self)
            }
            #[inline]
            fn exp(self) -> Self {
                $exp(self)
            }
            #[inline]
            fn cos(self) -> Self {
                $cos(self)
            }
        }
    };
}

impl_real_float!(f64, "f64", libm::sqrt, libm::fabs, libm::exp, libm::cos);
#[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
impl_real_float!(f32, "f32", libm::sqrtf, libm::fabsf, libm::expf, libm::cosf);
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
impl_real_float!(f32, "f32", sqrt::sqrtf, libm::fabsf, libm::expf, libm::cosf);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifth_root_matches_powf() {
        for &x in &[1e-12_f64, 1e-6, 0.03, 0.5, 1.0, 2.0, 77.0, 1e5, 1e10] {
            let r = Real::fifth_root(x);
            let exact = libm::pow(x, 0.2);
            assert!(
                (r - exact).abs() <= 4.0 * f64::EPSILON * exact,
                "x={x} r={r} exact={exact}"
            );
        }
        for &x in &[1e-6_f32, 0.3, 1.0, 10.0, 1e6] {
            let r = Real::fifth_root(x);
            let exact = libm::powf(x, 0.2);
            assert!((r - exact).abs() <= 4.0 * f32::EPSILON * exact);
        }
        assert_eq!(0.0_f64.fifth_root(), 0.0);
        assert_eq!((-1.0_f64).fifth_root(), 0.0);
        assert_eq!(f64::NAN.fifth_root(), 0.0);
    }

    #[test]
    fn cube_roots() {
        for &x in &[1e-100_f64, 1e-9, 0.0012537 / 9.81, 0.7, 8.0, 1e100] {
            let r = Real::cbrt(x);
            assert!((r - libm::cbrt(x)).abs() <= 4.0 * f64::EPSILON * r, "x={x}");
        }
        assert_eq!(nth_root(2.0_f64, 9), 0.0);
    }

    #[test]
    fn min_max_and_finiteness() {
        assert_eq!(Real::min(1.0_f64, 2.0), 1.0);
        assert_eq!(Real::max(1.0_f32, 2.0), 2.0);
        assert!(!Real::is_finite(f64::INFINITY));
        assert!(!Real::is_finite(f32::NAN));
    }
}
