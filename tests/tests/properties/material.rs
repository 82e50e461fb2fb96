//! Material: earth pressure (41), (68), check_k.

use crate::checks::{Known, inside, judge, k_invalid};
use crate::strategies::{any_f64, around, param};
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_kernel::Real;
use talus_kernel::material::{EarthPressure, check_k, k_equal_friction};

fn angle() -> BoxedStrategy<f64> {
    let half_pi = core::f64::consts::FRAC_PI_2;
    prop_oneof![
        3 => 0.0..half_pi,
        1 => select(vec![half_pi, half_pi.next_down(), half_pi - 1e-9, half_pi - 1e-6, half_pi - 1e-3]),
        2 => around(0.0, half_pi),
    ]
    .boxed()
}

/// Eq. (41): phi_int must be in (0, π/2), then phi_bed in [0, phi_int]; the coefficients are
/// finite, positive, K_act ≤ K_pas, and K_pas ≥ 1 (2 sec²φ (1 + root) − 1 ≥ 2 − 1).
fn earth_pressure_case<T: Real>(phi_int: f64, phi_bed: f64, div: f64) -> R {
    let (pi, pb) = (T::from_f64(phi_int), T::from_f64(phi_bed));
    let r = EarthPressure::from_angles(pi, pb);
    let half_pi = core::f64::consts::FRAC_PI_2;
    let mut known = Known::default();
    if !inside(pi.to_f64(), 0.0, false, half_pi, false) {
        known.bad("phi_int");
    } else if !inside(pb.to_f64(), 0.0, true, pi.to_f64(), true) {
        known.bad("phi_bed");
    }
    judge(&r, &known)?;
    if let Ok(ep) = r {
        let eps = T::EPSILON.to_f64();
        let (a, p) = (ep.active.to_f64(), ep.passive.to_f64());
        prop_assert!(a.is_finite() && p.is_finite(), "{ep:?}");
        prop_assert!(
            a > 0.0,
            "K_act = {a} <= 0 for phi_int {pi:?}, phi_bed {pb:?}"
        );
        prop_assert!(a <= p * (1.0 + 4.0 * eps), "K_act {a} > K_pas {p}");
        prop_assert!(p >= 1.0 - 4.0 * eps, "K_pas {p} < 1");
        let k = ep.for_divergence(T::from_f64(div)).to_f64();
        prop_assert!(k.is_finite() && k > 0.0);
    }
    Ok(())
}

/// Eq. (68): phi in [0, π/2), K = (1 + sin²φ)/cos²φ finite and ≥ 1.
fn k_equal_friction_case<T: Real>(phi: f64) -> R {
    let p = T::from_f64(phi);
    let r = k_equal_friction(p);
    let mut known = Known::default();
    known.bad_if(
        !inside(p.to_f64(), 0.0, true, core::f64::consts::FRAC_PI_2, false),
        "phi",
    );
    judge(&r, &known)?;
    if let Ok(k) = r {
        let k = k.to_f64();
        prop_assert!(
            k.is_finite() && k >= 1.0 - 4.0 * T::EPSILON.to_f64(),
            "K = {k}"
        );
    }
    Ok(())
}

fn check_k_case<T: Real>(k: f64) -> R {
    let kt = T::from_f64(k);
    let r = check_k(kt);
    let mut known = Known::default();
    known.bad_if(k_invalid(kt), "k");
    judge(&r, &known)?;
    if let Ok(v) = r {
        prop_assert_eq!(v.to_f64().to_bits(), kt.to_f64().to_bits());
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn earth_pressure_f64(pi in angle(), pb in angle(), div in any_f64()) {
        earth_pressure_case::<f64>(pi, pb, div)?;
    }

    #[test]
    fn earth_pressure_f32(pi in angle(), pb in angle(), div in any_f64()) {
        earth_pressure_case::<f32>(pi, pb, div)?;
    }

    #[test]
    fn k_equal_friction_f64(phi in angle()) {
        k_equal_friction_case::<f64>(phi)?;
    }

    #[test]
    fn k_equal_friction_f32(phi in angle()) {
        k_equal_friction_case::<f32>(phi)?;
    }

    #[test]
    fn check_k_f64(k in param(0.1, 10.0, 0.0, 1e6)) {
        check_k_case::<f64>(k)?;
    }

    #[test]
    fn check_k_f32(k in param(0.1, 10.0, 0.0, 1e6)) {
        check_k_case::<f32>(k)?;
    }
}
