//! Fixed-point scalars for chips without an FPU: [`Fx32`] (the `fixed` crate's `I32F32`, the one
//! the kernel is meant to run in) and [`Fx16`] (`I16F16`, kept to show what 32 bits do not buy).
//!
//! # Which format, and why
//!
//! | | [`Fx32`] = I32F32 (i64) | [`Fx16`] = I16F16 (i32) |
//! |---|---|---|
//! | range | ±2.1e9 | ±32768 |
//! | resolution (ε) | 2.3e-10 | 1.5e-5 |
//! | relative resolution at y = 1 (the translation waves) | 2.3e-10 (f32: 6e-8) | 1.5e-5 |
//! | hump: q² = 0.0125 m⁴/s², h_c = 0.1085 m | 2e-8 relative | 1.2e-3 relative: the flow itself is not represented |
//! | 2-D step: g h²/2 at h = 100 m (49 050 m³/s²), h u² at 100 m, 50 m/s (2.5e5) | inside | overflows from h = 81.7 m (g h²/2 = 32 768) |
//! | dry threshold 1e-9 m to 1e-6 m | 4 to 4300 ε | below ε |
//! | multiplication on a 32-bit core | 64 × 64 → 128 bits (library call) | 32 × 32 → 64 bits (one instruction on Cortex-M3/M4) |
//!
//! The steady problems are dimensionless (y = h/h0 ~ 0.1..10 for the solitary wave, up to
//! F0²/K; y = h/h_c ≤ 1 for the overfall) or small in SI units (the hump: h ~ 0.03..0.35 m,
//! M ~ 0.6 m³/s², h_xx up to ~100/m), so the range matters less than the resolution: I16F16 gives
//! them 4 to 5 digits, which is below every error bound of the project (1e-6), and the hump's
//! separatrix, along which a deviation grows like e^(40 x/m), would leave the data range at the
//! crest. The 2-D step needs the range: I16F16 overflows on any deep flow. I32F32 covers both
//! with a margin (the first overflow of the 2-D step is h u² ≥ 2.1e9, e.g. a dam break of
//! 10 km depth; `tests/tests/fixed.rs` checks that it is reported), at the cost of a slow
//! multiplication on 32-bit cores. **The kernel's fixed-point scalar is [`Fx32`].**
//!
//! # Overflow is reported, never wrapped
//!
//! Every operation is checked. A result outside the representable range, a division by zero,
//! the square root of a negative number, exp of too large an argument or a NaN or infinite input
//! to [`Real::from_f64`] gives the *poisoned* value (bit pattern `MIN`, which is not a number of the
//! format: the range is symmetric, ±`MAX`), and every operation with a poisoned operand is
//! poisoned. So the poison behaves like a float NaN: [`Real::is_finite`] is false, every
//! comparison with it is false (so `!(x > 0)` is true and the kernel's validations reject it), it
//! is unequal to itself, and [`Real::to_f64`] returns NaN. `min` and `max` propagate it (unlike
//! a float's, which may drop a NaN), so a clamp never hides an overflow.
//!
//! The kernel's finiteness checks then turn it into an [`Error`](crate::Error):
//!
//! * ODE drivers ([`crate::ode::integrate`]): a right-hand side with a poisoned component is
//!   singular (`ode::eval`), and so is an accepted step whose state is not finite; a fixed step
//!   then stops with `Stop::Singular` and an adaptive one shrinks the step until it underflows.
//!   The translation waves report it as `NoSolution::ProfileEnds { reason: Singular | … }`.
//!   The hump's shooting classifies a singular shot as `Low` (a collapsing depth is singular in
//!   every scalar), and the reported profile ends where its two bracketing shots part.
//! * The 2-D step (`fv::Model::step`): a cell that is not finite after the step undoes the step
//!   and returns `NoSolution::NonFinite`.
//! * Validation: every [`limits::Range`](crate::limits::Range) check rejects a poisoned value.
//!
//! `from_f64` saturates a finite value beyond the range to ±`MAX` (so that the [`limits`] bounds,
//! some of which exceed the range, keep their meaning); every validated input range lies inside
//! the I32F32 range, so a saturated input is rejected by its range check.
//!
//! # Rounding
//!
//! The `fixed` crate's own multiplication rounds down and its division towards zero: a bias of
//! half a unit per operation that adds up linearly over an integration. These types round both
//! to nearest (through the double-width product or dividend), so rounding errors add up like a
//! random walk. `sqrt` is the crate's (rounded down, error < ε), corrected to nearest. `exp` and
//! `cos` are computed here from integer + − × ÷ in 62 fractional bits with bounded loops (range
//! reduction, then Taylor series): within one unit of the last place of the format.
//!
//! [`limits`]: crate::limits

use super::Real;
use core::cmp::Ordering;
use core::fmt;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Fractional bits of the internal format of `exp` and `cos` (|values| < 2).
const Q: u32 = 62;
/// 1 in Q62.
const ONE_Q: i64 = 1 << Q;
/// ln 2 in Q62, rounded: 0.693147180559945309417… × 2⁶².
const LN2_Q: i64 = 3_196_577_161_300_663_915;
/// 1/ln 2 in Q32, rounded.
const INV_LN2_Q32: i128 = 6_196_328_019;
/// π/2 in Q94, rounded: 1.5707963267948966192313216916… × 2⁹⁴.
const HALF_PI_Q94: i128 = 31_112_826_664_028_885_653_815_243_078;

/// a × b in Q62, rounded to nearest (|a|, |b| < 2⁶³).
#[inline]
fn mul_q(a: i64, b: i64) -> i64 {
    let p = (a as i128) * (b as i128);
    ((p + (1_i128 << (Q - 1))) >> Q) as i64
}

/// e^r in Q62 for |r| ≤ 0.35 (Q62): Taylor series, at most 32 terms (it needs 18).
fn exp_q(r: i64) -> i64 {
    let (mut sum, mut term) = (ONE_Q, ONE_Q);
    for n in 1..32_i64 {
        term = mul_q(term, r) / n;
        if term == 0 {
            break;
        }
        sum += term;
    }
    sum
}

/// (cos r, sin r) in Q62 for |r| ≤ 0.8 (Q62): Taylor series, at most 40 terms (it needs 24).
fn cos_sin_q(r: i64) -> (i64, i64) {
    let r2 = mul_q(r, r);
    let (mut c, mut ct) = (ONE_Q, ONE_Q);
    let (mut s, mut st) = (r, r);
    for n in 1..20_i64 {
        ct = -mul_q(ct, r2) / ((2 * n - 1) * (2 * n));
        st = -mul_q(st, r2) / ((2 * n) * (2 * n + 1));
        if ct == 0 && st == 0 {
            break;
        }
        c += ct;
        s += st;
    }
    (c, s)
}

/// `v` (Q62) shifted to `frac` fractional bits and multiplied by 2^`k`, rounded to nearest;
/// `None` if it does not fit in an i64.
fn scale_q(v: i64, k: i32, frac: u32) -> Option<i64> {
    let shift = Q as i32 - frac as i32 - k;
    let v = v as i128;
    let out = if shift > 0 {
        if shift >= 127 {
            0
        } else {
            (v + (1_i128 << (shift - 1))) >> shift
        }
    } else {
        let left = (-shift) as u32;
        if left >= 64 {
            return None;
        }
        v.checked_mul(1_i128 << left)?
    };
    i64::try_from(out).ok()
}

/// e^x for x = `bits` / 2^`frac`, as bits with `frac` fractional bits; `None` on overflow.
fn exp_bits(bits: i64, frac: u32, int_bits: u32) -> Option<i64> {
    // Below −(frac + 2) (< −(frac + 1) ln 2) it rounds to 0.
    let x = bits as i128;
    let one = 1_i128 << frac;
    // e^x overflows for x > ln 2^int_bits = 0.69 int_bits; beyond int_bits the computation below
    // would need more bits, so give up there (between the two, the scaling reports it).
    if x > (int_bits as i128) * one {
        return None;
    }
    if x < -((frac as i128 + 2) * one) {
        return Some(0);
    }
    // k = round(x / ln 2); r = x − k ln 2 in Q62, |r| ≤ ln 2 / 2 (plus rounding).
    let k = ((x * INV_LN2_Q32 + (1_i128 << (frac + 31))) >> (frac + 32)) as i32;
    let r = (x << (Q - frac)) - (k as i128) * (LN2_Q as i128);
    let r = i64::try_from(r).ok()?;
    scale_q(exp_q(r), k, frac)
}

/// cos x for x = `bits` / 2^`frac`, as bits with `frac` fractional bits.
fn cos_bits(bits: i64, frac: u32) -> Option<i64> {
    // k = round(x / (π/2)), r = x − k π/2 in Q94, then Q62; |r| ≤ π/4.
    let x94 = (bits as i128).checked_mul(1_i128 << (94 - frac))?;
    let k = (x94 + HALF_PI_Q94 / 2).div_euclid(HALF_PI_Q94);
    let r94 = x94 - k * HALF_PI_Q94;
    let r = i64::try_from((r94 + (1_i128 << 31)) >> 32).ok()?;
    let (c, s) = cos_sin_q(r);
    let v = match k.rem_euclid(4) {
        0 => c,
        1 => -s,
        2 => -c,
        _ => s,
    };
    scale_q(v, 0, frac)
}

macro_rules! fixed_scalar {
    (
        $(#[$doc:meta])*
        $name:ident, $fixed:ty, $bits:ty, $wide:ty, $frac:literal, $label:literal
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy)]
        pub struct $name($fixed);

        impl $name {
            /// The poisoned value: the result of an overflow, a division by zero or the square
            /// root of a negative number (module documentation).
            pub const POISON: Self = $name(<$fixed>::MIN);
            /// Fractional bits.
            pub const FRAC_BITS: u32 = $frac;

            /// The value with raw bits `bits` (value = bits / 2^FRAC_BITS); `MIN` is the poison.
            pub const fn from_bits(bits: $bits) -> Self {
                $name(<$fixed>::from_bits(bits))
            }

            /// The raw bits.
            pub const fn to_bits(self) -> $bits {
                self.0.to_bits()
            }

            /// The `fixed` crate's number, or `None` for the poison.
            pub fn to_fixed(self) -> Option<$fixed> {
                if self.is_poisoned() { None } else { Some(self.0) }
            }

            /// `true` for the poisoned value.
            #[inline]
            pub const fn is_poisoned(self) -> bool {
                self.0.to_bits() == <$bits>::MIN
            }

            /// The double-width result `w` (bits), or the poison if it is outside ±MAX.
            #[inline]
            fn narrow(w: $wide) -> Self {
                if w > <$bits>::MAX as $wide || w <= <$bits>::MIN as $wide {
                    Self::POISON
                } else {
                    Self::from_bits(w as $bits)
                }
            }

            /// The i64 bits of an `exp`/`cos` result, or the poison.
            #[inline]
            fn from_i64(v: Option<i64>) -> Self {
                match v {
                    Some(b) => Self::narrow(b as $wide),
                    None => Self::POISON,
                }
            }
        }

        impl Default for $name {
            fn default() -> Self {
                Self::from_bits(0)
            }
        }

        impl PartialEq for $name {
            /// Like a float NaN, the poison is unequal to everything, itself included.
            #[inline]
            fn eq(&self, other: &Self) -> bool {
                !self.is_poisoned() && !other.is_poisoned() && self.0 == other.0
            }
        }

        impl PartialOrd for $name {
            /// Unordered (every comparison false) if either side is the poison.
            #[inline]
            fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
                if self.is_poisoned() || other.is_poisoned() {
                    None
                } else {
                    Some(self.0.cmp(&other.0))
                }
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                if self.is_poisoned() {
                    f.write_str(concat!($label, "(poison)"))
                } else {
                    write!(f, concat!($label, "({})"), self.0)
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                if self.is_poisoned() {
                    f.write_str("poison")
                } else {
                    fmt::Display::fmt(&self.0, f)
                }
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline]
            fn add(self, rhs: Self) -> Self {
                if self.is_poisoned() || rhs.is_poisoned() {
                    return Self::POISON;
                }
                Self::narrow(self.to_bits() as $wide + rhs.to_bits() as $wide)
            }
        }

        impl Sub for $name {
            type Output = Self;
            #[inline]
            fn sub(self, rhs: Self) -> Self {
                if self.is_poisoned() || rhs.is_poisoned() {
                    return Self::POISON;
                }
                Self::narrow(self.to_bits() as $wide - rhs.to_bits() as $wide)
            }
        }

        impl Mul for $name {
            type Output = Self;
            /// The product rounded to nearest (ties upwards).
            #[inline]
            fn mul(self, rhs: Self) -> Self {
                if self.is_poisoned() || rhs.is_poisoned() {
                    return Self::POISON;
                }
                let p = self.to_bits() as $wide * rhs.to_bits() as $wide;
                Self::narrow((p + (1 << ($frac - 1))) >> $frac)
            }
        }

        impl Div for $name {
            type Output = Self;
            /// The quotient rounded to nearest (ties away from zero); poisoned for a zero divisor.
            #[inline]
            fn div(self, rhs: Self) -> Self {
                let d = rhs.to_bits() as $wide;
                if self.is_poisoned() || rhs.is_poisoned() || d == 0 {
                    return Self::POISON;
                }
                let n = (self.to_bits() as $wide) << $frac;
                let (Some(q), Some(r)) = (n.checked_div(d), n.checked_rem(d)) else {
                    return Self::POISON;
                };
                let up = 2 * r.abs() >= d.abs();
                let q = if !up {
                    q
                } else if (n < 0) == (d < 0) {
                    q + 1
                } else {
                    q - 1
                };
                Self::narrow(q)
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                if self.is_poisoned() {
                    return Self::POISON;
                }
                Self::from_bits(-self.to_bits())
            }
        }

        impl AddAssign for $name {
            #[inline]
            fn add_assign(&mut self, rhs: Self) {
                *self = *self + rhs;
            }
        }
        impl SubAssign for $name {
            #[inline]
            fn sub_assign(&mut self, rhs: Self) {
                *self = *self - rhs;
            }
        }
        impl MulAssign for $name {
            #[inline]
            fn mul_assign(&mut self, rhs: Self) {
                *self = *self * rhs;
            }
        }
        impl DivAssign for $name {
            #[inline]
            fn div_assign(&mut self, rhs: Self) {
                *self = *self / rhs;
            }
        }

        impl Real for $name {
            const ZERO: Self = Self::from_bits(0);
            const ONE: Self = Self::from_bits(1 << $frac);
            const EPSILON: Self = Self::from_bits(1);
            const MAX: Self = Self::from_bits(<$bits>::MAX);
            const NAME: &'static str = $label;

            /// Nearest value (ties to even); a finite `x` beyond the range saturates to ±MAX,
            /// NaN and ±∞ are the poison.
            fn from_f64(x: f64) -> Self {
                if !x.is_finite() {
                    return Self::POISON;
                }
                match <$fixed>::checked_from_num(x) {
                    Some(v) if v != <$fixed>::MIN => $name(v),
                    _ if x > 0.0 => Self::MAX,
                    _ => -Self::MAX,
                }
            }

            /// The value (NaN for the poison); exact for |x| < 2^(53 − FRAC_BITS).
            fn to_f64(self) -> f64 {
                if self.is_poisoned() {
                    f64::NAN
                } else {
                    self.0.to_num::<f64>()
                }
            }

            /// √x rounded to nearest; the poison for x < 0.
            fn sqrt(self) -> Self {
                if self.is_poisoned() {
                    return Self::POISON;
                }
                let Some(r) = self.0.checked_sqrt() else {
                    return Self::POISON;
                };
                // r = ⌊√x⌋ in units of ε: round up where x 2^F − r² > r, i.e. √x > r + ½.
                let n = (self.to_bits() as i128) << $frac;
                let rb = r.to_bits() as i128;
                let up = n - rb * rb > rb;
                Self::narrow(rb as $wide + up as $wide)
            }

            fn abs(self) -> Self {
                if self.is_poisoned() {
                    return Self::POISON;
                }
                Self::from_bits(self.to_bits().abs())
            }

            /// The smaller value; the poison if either is.
            fn min(self, other: Self) -> Self {
                if self.is_poisoned() || other.is_poisoned() {
                    Self::POISON
                } else if other.0 < self.0 {
                    other
                } else {
                    self
                }
            }

            /// The larger value; the poison if either is.
            fn max(self, other: Self) -> Self {
                if self.is_poisoned() || other.is_poisoned() {
                    Self::POISON
                } else if other.0 > self.0 {
                    other
                } else {
                    self
                }
            }

            #[inline]
            fn is_finite(self) -> bool {
                !self.is_poisoned()
            }

            /// e^x within one unit of the last place; the poison where it overflows.
            fn exp(self) -> Self {
                if self.is_poisoned() {
                    return Self::POISON;
                }
                Self::from_i64(exp_bits(
                    self.to_bits() as i64,
                    $frac,
                    <$bits>::BITS - $frac - 1,
                ))
            }

            /// cos x (x in radians) within one unit of the last place.
            fn cos(self) -> Self {
                if self.is_poisoned() {
                    return Self::POISON;
                }
                Self::from_i64(cos_bits(self.to_bits() as i64, $frac))
            }
        }
    };
}

fixed_scalar!(
    /// I32F32 (the `fixed` crate's `FixedI64<U32>`): range ±2.1e9, resolution 2.3e-10, with
    /// checked arithmetic that poisons on overflow (module documentation). The kernel's
    /// fixed-point scalar.
    Fx32,
    fixed::types::I32F32,
    i64,
    i128,
    32,
    "i32f32"
);

fixed_scalar!(
    /// I16F16 (the `fixed` crate's `FixedI32<U16>`): range ±32768, resolution 1.5e-5, with
    /// checked arithmetic that poisons on overflow. Too coarse and too short for the kernel's
    /// physics (module documentation); kept to measure that.
    Fx16,
    fixed::types::I16F16,
    i32,
    i64,
    16,
    "i16f16"
);

#[cfg(test)]
mod tests {
    use super::*;

    fn fx(x: f64) -> Fx32 {
        Fx32::from_f64(x)
    }

    #[test]
    fn constants_are_exact() {
        assert_eq!(LN2_Q as f64 / ONE_Q as f64, core::f64::consts::LN_2);
        assert_eq!(
            HALF_PI_Q94 as f64 / 2f64.powi(94),
            core::f64::consts::FRAC_PI_2
        );
        assert!((INV_LN2_Q32 as f64 / 2f64.powi(32) - 1.0 / core::f64::consts::LN_2).abs() < 1e-9);
    }

    #[test]
    fn arithmetic_rounds_to_nearest() {
        let eps = Fx32::EPSILON.to_f64();
        for &(a, b) in &[(0.1, 0.3), (-1.7, 2.9), (1234.5, -0.001), (3.0, 7.0)] {
            let (x, y) = (fx(a), fx(b));
            let (xa, ya) = (x.to_f64(), y.to_f64());
            assert!(((x * y).to_f64() - xa * ya).abs() <= 0.5 * eps + 1e-15 * (xa * ya).abs());
            assert!(((x / y).to_f64() - xa / ya).abs() <= 0.5 * eps + 1e-15 * (xa / ya).abs());
            assert_eq!((x + y).to_f64(), xa + ya);
        }
        assert_eq!(
            (fx(2.0).sqrt() - fx(core::f64::consts::SQRT_2)).to_bits(),
            0
        );
    }

    #[test]
    fn overflow_and_poison() {
        let big = fx(2e9);
        assert!(!(big + big).is_finite());
        assert!(!(big * fx(2.0)).is_finite());
        assert!(!(fx(1.0) / Fx32::ZERO).is_finite());
        assert!(!fx(-1.0).sqrt().is_finite());
        assert!(!fx(22.0).exp().is_finite());
        assert!(fx(21.0).exp().is_finite());
        let p = Fx32::POISON;
        assert!(p != p);
        assert!(!(p > Fx32::ZERO) && !(p < Fx32::ZERO) && !(p == Fx32::ZERO));
        assert!(!(p + Fx32::ONE).is_finite());
        assert!(!Fx32::ONE.max(p).is_finite() && !p.min(Fx32::ONE).is_finite());
        assert!(p.to_f64().is_nan());
        assert!(!Fx32::from_f64(f64::NAN).is_finite());
        assert_eq!(Fx32::from_f64(1e300), Fx32::MAX);
        assert_eq!(Fx32::from_f64(-1e300), -Fx32::MAX);
        assert!(!(-Fx32::MAX - Fx32::EPSILON).is_finite());
        let small = Fx16::from_f64(200.0);
        assert!(!(small * small).is_finite());
    }
}
