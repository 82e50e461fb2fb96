//! Limits: the valid range of a parameter ([`Range`]), which every validated constructor checks
//! its inputs against.

use crate::checks::{Known, inside, judge};
use crate::strategies::any_f64;
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::Real;
use talus_kernel::limits::Range;

/// A range of any bounds, each end inclusive or not, accepts exactly the finite values inside
/// it, compared in the scalar `T` with the bounds rounded to `T` (its documentation), and returns
/// them unchanged; anything else, NaN and infinities included, is an `InvalidParameter` naming
/// the parameter, with the value and the range's own words. The truth is [`inside`], written from
/// the documentation.
fn range_case<T: Real>(v: f64, lo: f64, lo_inc: bool, hi: f64, hi_inc: bool) -> R {
    let range = Range {
        lo,
        lo_inclusive: lo_inc,
        hi,
        hi_inclusive: hi_inc,
        valid: "some range",
    };
    let vt = T::from_f64(v);
    // The bounds as the scalar holds them: f32 rounds to nearest (beyond its range: infinite).
    let (lo_t, hi_t) = (T::from_f64(lo).to_f64(), T::from_f64(hi).to_f64());
    let expected = inside(vt.to_f64(), lo_t, lo_inc, hi_t, hi_inc);
    prop_assert_eq!(
        range.contains(vt),
        expected,
        "{:?} contains {:?}",
        range,
        vt
    );
    let r = range.check("p", vt);
    if expected {
        prop_assert_eq!(r.map(|x| x.to_f64().to_bits()), Ok(vt.to_f64().to_bits()));
    } else {
        let mut known = Known::default();
        known.bad("p");
        judge(&r, &known)?;
        match r {
            Err(talus_kernel::Error::InvalidParameter { value, valid, .. }) => {
                prop_assert_eq!(valid, "some range");
                let same = value.to_bits() == vt.to_f64().to_bits()
                    || (value.is_nan() && vt.to_f64().is_nan());
                prop_assert!(same, "error quotes {value:e}, not {:?}", vt);
            }
            other => prop_assert!(false, "{other:?}"),
        }
    }
    Ok(())
}

/// `v`, or in half the cases one of the range's ends or its neighbour inside, where whether an
/// end is inclusive decides.
fn at_an_end(v: f64, lo: f64, hi: f64, at: u8) -> f64 {
    match at {
        0 => lo,
        1 => hi,
        2 => lo.next_up(),
        3 => hi.next_down(),
        _ => v,
    }
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn range_accepts_exactly_its_range_f64(
        v in any_f64(),
        lo in any_f64(),
        hi in any_f64(),
        lo_inc in any::<bool>(),
        hi_inc in any::<bool>(),
        at in 0u8..8,
    ) {
        range_case::<f64>(at_an_end(v, lo, hi, at), lo, lo_inc, hi, hi_inc)?;
    }

    #[test]
    fn range_accepts_exactly_its_range_f32(
        v in any_f64(),
        lo in any_f64(),
        hi in any_f64(),
        lo_inc in any::<bool>(),
        hi_inc in any::<bool>(),
        at in 0u8..8,
    ) {
        range_case::<f32>(at_an_end(v, lo, hi, at), lo, lo_inc, hi, hi_inc)?;
    }
}
