//! Method settings: validated by every call that takes a method.

use crate::checks::{Known, judge};
use crate::ode::Wild;
use crate::regressions::{paper_overfall, paper_wave};
use crate::strategies::{Spec, spec};
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::ode::{State, integrate};
use talus_kernel::{Error, Real};

/// Any settings, with problems whose integration is empty (no output asked for, or an interval of
/// zero length), starts on an event or at a singular point, or is ordinary: invalid settings are
/// an error naming one of them in every case ([`integrate`] documents "invalid method settings"
/// as an error, not as something that depends on the problem); valid settings never are.
fn settings_case<T: Real>(spec: &Spec, target: u8, shape: u8, y0: f64, iv: (f64, f64)) -> R {
    let c = T::from_f64;
    let method = spec.build::<T>();
    let mut known = Known::default();
    let r: Result<(), Error> = match target {
        0 => {
            let (x0, x_end) = (c(iv.0), c(iv.1));
            let sys = Wild {
                rate: -T::ONE,
                none_below: if shape == 1 {
                    c(y0 + 1.0)
                } else {
                    c(f64::NEG_INFINITY)
                },
                nan_beyond: c(f64::INFINITY),
                inf_below: c(f64::NEG_INFINITY),
                event_above: if shape == 2 {
                    c(y0 - 1.0)
                } else {
                    c(f64::INFINITY)
                },
            };
            let xs: Vec<T> = if shape == 3 { vec![] } else { vec![x0, x_end] };
            let mut ys = vec![State::<T, 2>::from_element(T::ZERO); xs.len()];
            spec.judge::<T>(x_end - x0, &mut known, true);
            let y0 = State::<T, 2>::new(c(y0), T::ZERO);
            integrate(&method, &sys, x0, y0, x_end, &xs, ys.as_mut_slice()).map(|_| ())
        }
        1 => {
            let chi: Vec<T> = match shape {
                0 => vec![],
                1 => vec![T::ZERO],
                _ => vec![T::ZERO, c(0.5), c(1.0)],
            };
            let mut y = vec![T::ZERO; chi.len()];
            spec.judge::<T>(chi.last().copied().unwrap_or(T::ZERO), &mut known, true);
            paper_wave::<T>().profile(&method, &chi, &mut y).map(|_| ())
        }
        _ => {
            let s: Vec<T> = match shape {
                0 => vec![],
                1 => vec![c(-3.5)],
                _ => vec![c(-3.5), c(-1.0), T::ZERO],
            };
            let mut y = vec![T::ZERO; s.len()];
            let span = s.last().map_or(T::ZERO, |&e| e - c(-3.5));
            spec.judge::<T>(span, &mut known, true);
            paper_overfall::<T>()
                .profile(&method, &s, &mut y)
                .map(|_| ())
        }
    };
    judge(&r, &known)
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn method_settings_are_always_validated_f64(
        spec in spec(), target in 0u8..3, shape in 0u8..4, y0 in -5.0..5.0f64,
        iv in prop_oneof![(-5.0..5.0f64).prop_map(|x| (x, x)), (-5.0..5.0f64, -5.0..5.0f64)],
    ) {
        settings_case::<f64>(&spec, target, shape, y0, iv)?;
    }

    #[test]
    fn method_settings_are_always_validated_f32(
        spec in spec(), target in 0u8..3, shape in 0u8..4, y0 in -5.0..5.0f64,
        iv in prop_oneof![(-5.0..5.0f64).prop_map(|x| (x, x)), (-5.0..5.0f64, -5.0..5.0f64)],
    ) {
        settings_case::<f32>(&spec, target, shape, y0, iv)?;
    }
}
