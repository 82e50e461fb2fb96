//! Free overfall (70).

use crate::checks::{Known, alpha_invalid, finite, grid_ok, judge, k_invalid};
use crate::strategies::{
    GridSpec, RTOL_MIN_F32, RTOL_MIN_F64, Spec, alpha_param, around, grid_spec, k_param, len_delta,
    valid_spec, with_delta,
};
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_kernel::steady::Overfall;
use talus_kernel::{Error, NoSolution, Real, limits};

/// (K, y_bc) with y_bc sometimes exactly 1, 1/K, or their neighbours.
fn k_bc_y() -> BoxedStrategy<(f64, f64)> {
    (
        prop_oneof![2 => 0.3..3.0f64, 1 => select(vec![0.6, 0.75, 1.0, 1.25, 3.0]), 1 => k_param()],
        prop_oneof![3 => 0.5..1.0f64, 1 => select(vec![0.958, 0.998]), 2 => around(0.0, 1.0)],
        0u8..10,
    )
        .prop_map(|(k, y, c)| match c {
            0 => (k, 1.0 / k),
            1 => (k, (1.0 / k).next_down()),
            2 => (k, (1.0 / k).next_up()),
            3 => (k, 1.0),
            4 => (k, 1.0f64.next_down()),
            _ => (k, y),
        })
        .boxed()
}

/// Overfall::new validates K, α, bc_s in [−1e4, 1e4], bc_y in (0, 1) and 1 − K y_bc > 0 (all in
/// T); its profile over any grid, any method, is judged like every call; Ok profiles are finite
/// and start at the boundary point; a profile that ends early ends between bc_s and the target.
fn overfall_case<T: Real>(
    ky: (f64, f64),
    alpha: f64,
    bc_s: f64,
    grid: &GridSpec,
    delta: i8,
    spec: &Spec,
) -> R {
    let (k, y_bc) = (T::from_f64(ky.0), T::from_f64(ky.1));
    let (a, s_bc) = (T::from_f64(alpha), T::from_f64(bc_s));
    let r = Overfall::new(k, a, s_bc, y_bc);
    let mut known = Known::default();
    known.bad_if(k_invalid(k), "k");
    known.bad_if(alpha_invalid(a), "alpha");
    known.bad_if(!limits::BC_S.contains(s_bc), "bc_s");
    known.bad_if(
        !limits::BC_Y.contains(y_bc) || !(T::ONE - k * y_bc > T::ZERO),
        "bc_y",
    );
    judge(&r, &known)?;
    let Ok(fall) = r else {
        return Ok(());
    };
    prop_assert!(fall.lambda().is_finite() && fall.lambda() > T::ZERO);

    let s: Vec<T> = grid
        .make(s_bc.to_f64())
        .into_iter()
        .map(T::from_f64)
        .collect();
    let mut y = vec![T::from_f64(f64::NAN); with_delta(s.len(), delta)];
    let method = spec.build::<T>();
    let r = fall.profile(&method, &s, &mut y);
    let mut known = Known::default();
    let s64: Vec<f64> = s.iter().map(|v| v.to_f64()).collect();
    if !grid_ok(s_bc.to_f64(), &s64) {
        known.bad("s");
        known.bad("xs");
    }
    known.storage = y.len() != s.len();
    let span = s.last().map_or(T::ZERO, |&e| e - s_bc);
    spec.judge::<T>(span, &mut known, false);
    judge(&r, &known)?;
    match r {
        Ok(_) => {
            prop_assert!(finite(&y), "non-finite depth in {y:?} for s {s:?}");
            if s.first().is_some_and(|&v| v == s_bc) {
                // The profile starts at the boundary point, to round-off: 16 ε, and 16 ε / K for
                // small K, where y is recovered from 1 − K y.
                let eps = T::EPSILON.to_f64();
                let tol = 16.0 * eps * (1.0 + 1.0 / k.to_f64());
                prop_assert!(
                    (y[0].to_f64() - y_bc.to_f64()).abs() <= tol,
                    "y(bc_s) = {:?}, not {:?}",
                    y[0],
                    y_bc
                );
            }
        }
        Err(Error::NoSolution(NoSolution::ProfileEnds { at, target, .. })) => {
            let b = s_bc.to_f64();
            prop_assert!(
                at >= b.min(target) && at <= b.max(target),
                "ends at {at} outside [{b}, {target}]"
            );
        }
        Err(Error::NoSolution(e)) => prop_assert!(false, "unexpected {e:?}"),
        Err(_) => {}
    }
    Ok(())
}

fn bc_s_param() -> BoxedStrategy<f64> {
    prop_oneof![3 => Just(-3.5), 2 => -6.0..0.0f64, 2 => around(-1e4, 1e4)].boxed()
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn overfall_f64(
        ky in k_bc_y(), alpha in alpha_param(), bc_s in bc_s_param(), grid in grid_spec(12),
        delta in len_delta(), spec in valid_spec(RTOL_MIN_F64),
    ) {
        overfall_case::<f64>(ky, alpha, bc_s, &grid, delta, &spec)?;
    }

    #[test]
    fn overfall_f32(
        ky in k_bc_y(), alpha in alpha_param(), bc_s in bc_s_param(), grid in grid_spec(12),
        delta in len_delta(), spec in valid_spec(RTOL_MIN_F32),
    ) {
        overfall_case::<f32>(ky, alpha, bc_s, &grid, delta, &spec)?;
    }
}
