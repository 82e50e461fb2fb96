//! Scalar: nth_root, Real::cbrt, Real::fifth_root.

use crate::checks::rel;
use crate::strategies::any_f64;
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::Real;
use talus_kernel::scalar::nth_root;

/// x^(1/n): 0 for x ≤ 0, non-finite x or n outside 2..=8; otherwise positive and finite, and
/// where the documentation promises full range reduction (2^(−128 n) ≤ x < 2^(128 n)) accurate:
/// |r^n / x − 1| ≤ 4 n ε (r to a few units in the last place, and r^n adds n roundings).
fn root_case<T: Real>(x: f64, n: u32) -> R {
    let xt = T::from_f64(x);
    let r = nth_root(xt, n);
    let xv = xt.to_f64();
    if !(xv > 0.0) || !xv.is_finite() || !(2..=8).contains(&n) {
        prop_assert_eq!(r.to_f64(), 0.0, "nth_root({:?}, {}) = {:?}", xt, n, r);
        return Ok(());
    }
    let rv = r.to_f64();
    prop_assert!(rv.is_finite() && rv > 0.0, "nth_root({xv}, {n}) = {rv}");
    // Documented full reduction: 2^(−128 n) ≤ x < 2^(128 n) (the upper end is beyond f64 for n = 8).
    let (lo, hi) = ((-128.0 * n as f64).exp2(), (128.0 * n as f64).exp2());
    if xv >= lo && xv < hi {
        // Compare (r 2^−k)^n with x 2^(−k n), 2^k ≤ r < 2^(k+1): exact scalings, no overflow.
        let eps = T::EPSILON.to_f64();
        let k = rv.log2().floor();
        let back = (rv * (-k).exp2()).powi(n as i32);
        let mut scaled = xv;
        for _ in 0..n {
            scaled *= (-k).exp2();
        }
        prop_assert!(
            rel(back, scaled) <= 4.0 * n as f64 * eps,
            "nth_root({xv:e}, {n}) = {rv:e}: (r/2^k)^n = {back:e}, x/2^(kn) = {scaled:e}"
        );
    }
    if n == 3 {
        prop_assert_eq!(Real::cbrt(xt).to_f64(), rv);
    }
    if n == 5 {
        prop_assert_eq!(Real::fifth_root(xt).to_f64(), rv);
    }
    Ok(())
}

fn positive_magnitude() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => (-1074.0..1024.0f64).prop_map(|e| 2f64.powf(e)),
        1 => any_f64(),
    ]
    .boxed()
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn nth_root_is_zero_or_accurate_f64(x in positive_magnitude(), n in 0u32..11) {
        root_case::<f64>(x, n)?;
    }

    #[test]
    fn nth_root_is_zero_or_accurate_f32(x in positive_magnitude(), n in 0u32..11) {
        root_case::<f32>(x, n)?;
    }

}
