//! Bed: the Gaussian hump (73).

use crate::checks::{Known, finite, judge};
use crate::strategies::{any_f64, param};
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::{Real, limits};

/// amplitude in [0, 1e4], sigma in (0, 1e6]; a validated hump gives, at every finite x, finite
/// z_b, z_bx, z_bxx with 0 ≤ z_b ≤ a.
fn hump_case<T: Real>(a: f64, s: f64, xs: &[f64]) -> R {
    let (at, st) = (T::from_f64(a), T::from_f64(s));
    let r = GaussianHump::new(at, st);
    let mut known = Known::default();
    known.bad_if(!limits::AMPLITUDE.contains(at), "amplitude");
    known.bad_if(!limits::SIGMA.contains(st), "sigma");
    judge(&r, &known)?;
    if let Ok(bed) = r {
        prop_assert_eq!(bed.crest().to_f64(), 0.0);
        for &x in xs {
            let x = T::from_f64(x);
            let p = bed.at(x);
            if x.is_finite() {
                prop_assert!(
                    finite(&[p.zb, p.zbx, p.zbxx]),
                    "hump a = {at:?}, sigma = {st:?} at x = {x:?}: {p:?}"
                );
                prop_assert!(p.zb >= T::ZERO && p.zb <= at, "{p:?}");
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn gaussian_hump_f64(
        a in param(0.0, 0.5, 0.0, 1e4),
        s in param(0.05, 1.0, 0.0, 1e6),
        xs in proptest::collection::vec(any_f64(), 0..8),
    ) {
        hump_case::<f64>(a, s, &xs)?;
    }

    #[test]
    fn gaussian_hump_f32(
        a in param(0.0, 0.5, 0.0, 1e4),
        s in param(0.05, 1.0, 0.0, 1e6),
        xs in proptest::collection::vec(any_f64(), 0..8),
    ) {
        hump_case::<f32>(a, s, &xs)?;
    }
}
