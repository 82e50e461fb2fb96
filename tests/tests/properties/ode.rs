//! The ODE driver: integrate with an arbitrary test system.

use crate::checks::{Known, judge};
use crate::strategies::{
    GridSpec, RTOL_MIN_F32, RTOL_MIN_F64, Spec, any_f64, grid_spec, len_delta, valid_spec,
    with_delta,
};
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::Real;
use talus_kernel::ode::{Dense, FnOutput, OdeSystem, State, Stop, integrate};

/// y₁′ = r y₁, y₂′ = 1, so y₁ = y₁(x0) e^(r (x − x0)) and y₂ = y₂(x0) + x − x0, except where
/// the system is broken on purpose: singular (`None`) for y₁ < `none_below`, NaN for
/// x > `nan_beyond`, infinite for x < `inf_below`; the event 7 for y₁ > `event_above`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wild<T> {
    pub(crate) rate: T,
    pub(crate) none_below: T,
    pub(crate) nan_beyond: T,
    pub(crate) inf_below: T,
    pub(crate) event_above: T,
}

impl<T: Real> OdeSystem<T, 2> for Wild<T> {
    type Event = u8;

    fn rhs(&self, x: T, y: &State<T, 2>) -> Option<State<T, 2>> {
        if y.x < self.none_below {
            return None;
        }
        if x > self.nan_beyond {
            return Some(State::<T, 2>::new(T::from_f64(f64::NAN), T::ONE));
        }
        if x < self.inf_below {
            return Some(State::<T, 2>::new(T::from_f64(f64::INFINITY), T::ONE));
        }
        Some(State::<T, 2>::new(self.rate * y.x, T::ONE))
    }

    fn check(&self, _x: T, y: &State<T, 2>) -> Option<u8> {
        (y.x > self.event_above).then_some(7)
    }
}

fn wild_system() -> BoxedStrategy<[f64; 5]> {
    (
        prop_oneof![4 => -3.0..3.0f64, 1 => any_f64()],
        prop_oneof![3 => Just(f64::NEG_INFINITY), 1 => -5.0..5.0f64, 1 => any_f64()],
        prop_oneof![3 => Just(f64::INFINITY), 1 => -10.0..10.0f64, 1 => any_f64()],
        prop_oneof![3 => Just(f64::NEG_INFINITY), 1 => -10.0..10.0f64, 1 => any_f64()],
        prop_oneof![3 => Just(f64::INFINITY), 1 => -5.0..20.0f64, 1 => any_f64()],
    )
        .prop_map(|(a, b, c, d, e)| [a, b, c, d, e])
        .boxed()
}

/// Where the integration runs: (x0, x_end), forwards, backwards, empty, or anything.
fn interval() -> BoxedStrategy<(f64, f64)> {
    prop_oneof![
        4 => (-10.0..10.0f64, -10.0..10.0f64),
        1 => (-10.0..10.0f64).prop_map(|x| (x, x)),
        1 => (-10.0..10.0f64).prop_map(|x| (x, -x)),
        1 => (any_f64(), any_f64()),
    ]
    .boxed()
}

/// integrate: storage of the wrong length, non-finite x0, x_end or y0, an unordered or outside
/// grid, and invalid settings are errors naming them; with valid inputs it never errs, and the
/// run is consistent: at most max_steps attempts, a finite stop point inside the interval, exactly
/// the first `written` entries written (each at its abscissa, finite, and passed), all of them on
/// `Reached`; for accurate settings the written values match the exact solution.
#[allow(clippy::too_many_arguments)] // one generated case: the system, its interval and start, the grid, the settings
fn integrate_case<T: Real>(
    sys: [f64; 5],
    interval: (f64, f64),
    y0: [f64; 2],
    grid: &GridSpec,
    delta: i8,
    spec: &Spec,
    slice_output: bool,
) -> R {
    let c = T::from_f64;
    let sys = Wild {
        rate: c(sys[0]),
        none_below: c(sys[1]),
        nan_beyond: c(sys[2]),
        inf_below: c(sys[3]),
        event_above: c(sys[4]),
    };
    let (x0, x_end) = (c(interval.0), c(interval.1));
    let y0 = State::<T, 2>::new(c(y0[0]), c(y0[1]));
    let xs: Vec<T> = grid
        .make(x0.to_f64())
        .into_iter()
        .map(T::from_f64)
        .collect();
    // The grid is built towards x0 + span; the interval ends at x_end. Entries beyond x_end are
    // part of what is tested.
    let len = with_delta(xs.len(), delta);
    let method = spec.build::<T>();
    let sentinel = State::<T, 2>::new(c(12345.0), c(-12345.0));
    let mut slice = vec![sentinel; len];
    let mut writes: Vec<(usize, T, State<T, 2>)> = Vec::new();
    let r = if slice_output {
        integrate(&method, &sys, x0, y0, x_end, &xs, slice.as_mut_slice())
    } else {
        let mut out = FnOutput {
            len,
            f: |i: usize, x: T, y: &State<T, 2>| writes.push((i, x, *y)),
        };
        integrate(&method, &sys, x0, y0, x_end, &xs, &mut out)
    };

    let mut known = Known {
        storage: len != xs.len(),
        ..Known::default()
    };
    known.bad_if(!x0.is_finite(), "x0");
    known.bad_if(!x_end.is_finite(), "x_end");
    known.bad_if(!(y0.x.is_finite() && y0.y.is_finite()), "y0");
    let (a, b) = (x0.to_f64(), x_end.to_f64());
    let forward = b >= a;
    let mut prev = a;
    let mut grid_fine = true;
    for x in xs.iter().map(|x| x.to_f64()) {
        let ordered = if forward {
            x >= prev && x <= b
        } else {
            x <= prev && x >= b
        };
        grid_fine &= x.is_finite() && ordered;
        prev = x;
    }
    known.bad_if(!grid_fine, "xs");
    spec.judge::<T>(x_end - x0, &mut known, false);
    judge(&r, &known)?;
    let Ok(run) = r else {
        return Ok(());
    };

    let max_steps = match *spec {
        Spec::Rk4 { max_steps, .. } | Spec::Dopri { max_steps, .. } => max_steps,
    };
    prop_assert!(run.steps as u64 + run.rejected as u64 <= max_steps as u64);
    prop_assert!(run.evaluations >= 1);
    prop_assert!(run.written <= xs.len());
    prop_assert!(
        run.x.is_finite() && run.y.x.is_finite() && run.y.y.is_finite(),
        "{run:?}"
    );
    let (lo, hi) = (a.min(b), a.max(b));
    let rx = run.x.to_f64();
    prop_assert!(rx >= lo && rx <= hi, "stopped at {rx} outside [{lo}, {hi}]");
    if run.reached() {
        prop_assert_eq!(rx, b);
        prop_assert_eq!(run.written, xs.len());
    }
    if let Stop::Event(e) = run.stop {
        prop_assert_eq!(e, 7);
    }
    let values: Vec<(T, State<T, 2>)> = if slice_output {
        for s in &slice[run.written..] {
            prop_assert_eq!(*s, sentinel, "an entry past `written` was written");
        }
        xs.iter()
            .zip(&slice)
            .take(run.written)
            .map(|(x, y)| (*x, *y))
            .collect()
    } else {
        prop_assert_eq!(writes.len(), run.written, "writes {:?}", writes);
        for (n, (i, x, _)) in writes.iter().enumerate() {
            prop_assert_eq!(*i, n, "out of order");
            prop_assert_eq!(*x, xs[n]);
        }
        writes.iter().map(|(_, x, y)| (*x, *y)).collect()
    };
    for (x, y) in &values {
        prop_assert!(
            y.x.is_finite() && y.y.is_finite(),
            "non-finite output {y:?}"
        );
        let xv = x.to_f64();
        prop_assert!(
            if forward {
                xv >= a && xv <= rx
            } else {
                xv <= a && xv >= rx
            },
            "output at {xv} not passed (from {a} to {rx})"
        );
    }
    // Accuracy on the exact solution (f64): |r (x − x0)| ≤ 5 bounds the growth of errors by
    // e⁵ ≈ 150; with rtol, atol ≤ 1e-8 (or an RK4 step ≤ 1e-2, global error ≲ 1e-7 here) the
    // error is ≲ 1e-5 (1 + |y|), and 1e-4 (1 + |y|) leaves a factor 10 for the estimate.
    let rate = sys.rate.to_f64();
    if T::NAME == "f64" && spec.accurate() && rate.abs() <= 3.0 && y0.x.to_f64().abs() <= 1e3 {
        for (x, y) in &values {
            let d = x.to_f64() - a;
            if (rate * d).abs() > 5.0 {
                continue;
            }
            let e1 = y0.x.to_f64() * (rate * d).exp();
            let e2 = y0.y.to_f64() + d;
            prop_assert!(
                (y.x.to_f64() - e1).abs() <= 1e-4 * (1.0 + e1.abs()),
                "y1({}) = {:?}, exact {e1}",
                x.to_f64(),
                y.x
            );
            prop_assert!(
                (y.y.to_f64() - e2).abs() <= 1e-4 * (1.0 + e2.abs()),
                "y2({}) = {:?}, exact {e2}",
                x.to_f64(),
                y.y
            );
        }
    }
    Ok(())
}

fn y0_strategy() -> BoxedStrategy<[f64; 2]> {
    (
        prop_oneof![4 => -5.0..5.0f64, 1 => any_f64()],
        prop_oneof![4 => -5.0..5.0f64, 1 => any_f64()],
    )
        .prop_map(|(a, b)| [a, b])
        .boxed()
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn integrate_f64(
        sys in wild_system(), iv in interval(), y0 in y0_strategy(), grid in grid_spec(10),
        delta in len_delta(), spec in valid_spec(RTOL_MIN_F64), slice in any::<bool>(),
    ) {
        integrate_case::<f64>(sys, iv, y0, &grid, delta, &spec, slice)?;
    }

    #[test]
    fn integrate_f32(
        sys in wild_system(), iv in interval(), y0 in y0_strategy(), grid in grid_spec(10),
        delta in len_delta(), spec in valid_spec(RTOL_MIN_F32), slice in any::<bool>(),
    ) {
        integrate_case::<f32>(sys, iv, y0, &grid, delta, &spec, slice)?;
    }

    /// The continuous extension starts exactly at y0 and ends at y1 to round-off.
    #[test]
    fn hermite_extension_interpolates(
        x in -10.0..10.0f64, h in -2.0..2.0f64,
        v in proptest::collection::vec(-10.0..10.0f64, 8),
    ) {
        let s = |i: usize| State::<f64, 2>::new(v[i], v[i + 1]);
        let (y0, f0, y1, f1) = (s(0), s(2), s(4), s(6));
        let d = Dense::hermite(x, h, &y0, &f0, &y1, &f1);
        prop_assert_eq!(d.at(0.0), y0);
        prop_assert!((d.at(1.0) - y1).abs().max() <= 64.0 * f64::EPSILON * 100.0);
        prop_assert_eq!(d.x_at(0.0), x);
    }
}
