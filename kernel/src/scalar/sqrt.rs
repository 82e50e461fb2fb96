//! The square root of an `f32` for Arm hard-float targets (the Cortex-M4F), correctly rounded.
//!
//! `libm::sqrtf` has hardware paths for x86 (SSE) and AArch64 only; on the M4F it is a software
//! routine of integer steps (a fifth of the first-order water scene's count in a per-function
//! QEMU profile). Stable Rust reaches the FPU's `vsqrt` only through
//! `unsafe` inline assembly, which the kernel forbids. [`sqrtf`] takes the FPU's multiplications
//! for an estimate within one unit in the last place and one exact integer product to round it:
//! the same bits as `libm::sqrtf` (both are the IEEE 754 square root; tested over every mantissa
//! of both exponent parities against `libm`), in about half the instructions (the water scene
//! 3,300 → 2,996 instructions per cell update, `scripts/measure-firmware`).

/// √x correctly rounded, for x ≥ 2⁻¹²⁵ and below 2¹²⁷, and +0; `libm::sqrtf` elsewhere
/// (−0, subnormals, the extremes, negative numbers, infinities and NaN).
///
/// With x = m 2^(e − 23), m ∈ [2²³, 2²⁴), write x = N 2^(2k − 46) with N = m 2^s, s ∈ {23, 24}
/// making e − 23 − s even: √x = √N 2^(k − 23) with √N ∈ [2²³, 2²⁴) and k = ⌊e/2⌋, so the
/// result's significand is q = round(√N) (q = 2²⁴ carries into the exponent, exactly). The
/// estimate: 1/√x from the halved exponent (the 0x5f375a86 constant), two Newton steps
/// y ← y (3/2 − x y²/2), then r = x y and one step r ← r + y (x − r²)/2; r's bits counted
/// from 2^k give q within one (measured over [1, 4): −1, 0 or +1). Rounding to nearest is
/// (q − ½)² ≤ N < (q + ½)², for integers −q < N − q² ≤ q (no ties: q² ± q + ¼ is no
/// integer), one step up or down where it fails. |N − q²| ≤ 1.5 · 2²⁵ for q within one of
/// √N, so N − q² is exact in 32-bit wrapping arithmetic, from N's and q²'s low words.
#[cfg_attr(
    not(any(test, all(target_arch = "arm", target_abi = "eabihf"))),
    allow(dead_code)
)]
#[inline]
pub(crate) fn sqrtf(x: f32) -> f32 {
    /// 2⁻¹²⁵: below, x/2 in the first Newton step would be subnormal.
    const LOW: u32 = 0x0100_0000;
    /// 2¹²⁷: from here r² may overflow.
    const HIGH: u32 = 0x7f00_0000;
    /// 2²³, the implicit bit.
    const ONE: u32 = 0x0080_0000;
    let b = x.to_bits();
    if b.wrapping_sub(LOW) >= HIGH - LOW {
        // +0 is common (the celerity of a dry cell) and its own root.
        return if b == 0 { x } else { libm::sqrtf(x) };
    }
    let e = (b >> 23) as i32 - 127;
    let m = (b & (ONE - 1)) | ONE;
    let s = if e & 1 == 0 { 23 } else { 24 };
    // N's low 32 bits: N − q² is small enough to be exact in them.
    let n = m << s;
    let base = ((e >> 1) + 127) as u32;
    let base = base << 23;
    let half = 0.5 * x;
    let mut y = f32::from_bits(0x5f37_5a86_u32.wrapping_sub(b >> 1));
    y *= 1.5 - half * y * y;
    y *= 1.5 - half * y * y;
    let r = x * y;
    let r = r + 0.5 * y * (x - r * r);
    let mut q = r.to_bits().wrapping_add(ONE).wrapping_sub(base);
    let d = n.wrapping_sub(q.wrapping_mul(q)) as i32;
    let qi = q as i32;
    if d > qi {
        q = q.wrapping_add(1);
    } else if d <= -qi {
        q = q.wrapping_sub(1);
    }
    f32::from_bits(base.wrapping_sub(ONE).wrapping_add(q))
}

#[cfg(test)]
mod tests {
    use super::sqrtf;

    fn same(x: f32) {
        let (got, want) = (sqrtf(x), libm::sqrtf(x));
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "sqrtf({x:e}) = {got:e}, libm {want:e}"
        );
    }

    /// Every f32 in [1, 4): every significand with both exponent parities, which is all the
    /// estimate and the rounding see (the exponent only shifts them).
    #[test]
    fn every_significand_of_both_parities_is_libms_to_the_bit() {
        for b in 1.0f32.to_bits()..4.0f32.to_bits() {
            same(f32::from_bits(b));
        }
    }

    /// The ends of every binade, the bounds of the fast range and the values it hands to libm.
    #[test]
    fn every_binade_and_the_special_values_are_libms_to_the_bit() {
        for e in 0u32..256 {
            for k in 0..64 {
                same(f32::from_bits((e << 23) | k));
                same(f32::from_bits((e << 23) | (0x007f_ffff - k)));
            }
        }
        for x in [
            0.0,
            -0.0,
            -1.0,
            f32::MIN_POSITIVE,
            f32::MAX,
            f32::INFINITY,
            f32::NAN,
        ] {
            same(x);
        }
        for b in [0x0100_0000u32, 0x7f00_0000] {
            for d in 0..4 {
                same(f32::from_bits(b - d));
                same(f32::from_bits(b + d));
            }
        }
    }
}
