//! Strategies: the inputs of the properties, valid or not, as plain numbers (each property
//! builds them in its own scalar).

use crate::checks::Known;
use proptest::prelude::*;
use proptest::sample::select;
use talus_host::steady::numerics::AnyMethod;
use talus_kernel::Real;
use talus_kernel::flow::G;
use talus_kernel::limits;
use talus_kernel::ode::{DormandPrince, Rk4};

/// The classic traps: zeros of both signs, subnormals (f64 and f32), the ends of the f64 and f32
/// ranges, values next to 1, and the non-finite values.
pub(crate) const EDGES: [f64; 30] = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    1e-300,
    -1e-300,
    1.4e-45,
    f32::MIN_POSITIVE as f64,
    1e-30,
    f64::EPSILON,
    f32::EPSILON as f64,
    0.5,
    1.0,
    -1.0,
    1.0 + f64::EPSILON,
    1.0 - f64::EPSILON / 2.0,
    2.0,
    3.0,
    f32::MAX as f64,
    3.5e38,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    -f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Any f64: ordinary values, edges, negatives, every magnitude, NaN and infinities.
pub(crate) fn any_f64() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        2 => select(EDGES.to_vec()),
        1 => (-320i32..309).prop_map(|e| 10f64.powi(e)),
        1 => (-320i32..309).prop_map(|e| -(10f64.powi(e))),
        1 => proptest::num::f64::ANY,
    ]
    .boxed()
}

/// Values around a documented range from `lo` to `hi`: inside it, just outside it, at its ends
/// and their floating-point neighbours, and anything at all.
pub(crate) fn around(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    let w = hi - lo;
    let ends = vec![
        lo,
        hi,
        lo.next_down(),
        lo.next_up(),
        hi.next_down(),
        hi.next_up(),
        -lo,
        -hi,
    ];
    prop_oneof![
        3 => lo..hi,
        2 => (lo - w)..(hi + w),
        2 => select(ends),
        3 => any_f64(),
    ]
    .boxed()
}

/// Log-uniform in [lo, hi] (0 < lo < hi).
pub(crate) fn log_uniform(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp).boxed()
}

/// A parameter with a typical range [t_lo, t_hi] inside the documented range [lo, hi].
pub(crate) fn param(t_lo: f64, t_hi: f64, lo: f64, hi: f64) -> BoxedStrategy<f64> {
    prop_oneof![3 => t_lo..t_hi, 2 => around(lo, hi)].boxed()
}

/// An integrator and its settings, as plain numbers (built in the scalar of each test).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Spec {
    Rk4 {
        step: f64,
        max_steps: u32,
    },
    Dopri {
        rtol: f64,
        atol: f64,
        h_max: f64,
        h_init: Option<f64>,
        max_steps: u32,
    },
}

pub(crate) fn rk4_spec() -> BoxedStrategy<Spec> {
    (
        prop_oneof![5 => log_uniform(1e-3, 0.5), 1 => 0.5..20.0f64, 2 => any_f64()],
        prop_oneof![5 => Just(1_000_000u32), 1 => 0u32..64],
    )
        .prop_map(|(step, max_steps)| Spec::Rk4 { step, max_steps })
        .boxed()
}

pub(crate) fn dopri_spec() -> BoxedStrategy<Spec> {
    let eps = f64::EPSILON;
    let feps = f32::EPSILON as f64;
    (
        prop_oneof![
            5 => log_uniform(1e-12, 1e-3),
            1 => select(vec![4.0 * eps, 3.9 * eps, 4.0 * feps, 3.9 * feps, 0.1, 0.1f64.next_up()]),
            2 => any_f64(),
        ],
        prop_oneof![5 => log_uniform(1e-14, 1e-3), 2 => any_f64()],
        prop_oneof![6 => Just(f64::MAX), 1 => log_uniform(1e-3, 10.0), 1 => any_f64()],
        prop_oneof![
            6 => Just(None),
            1 => log_uniform(1e-6, 100.0).prop_map(Some),
            1 => any_f64().prop_map(Some),
        ],
        prop_oneof![6 => Just(200_000u32), 1 => 0u32..64],
    )
        .prop_map(|(rtol, atol, h_max, h_init, max_steps)| Spec::Dopri {
            rtol,
            atol,
            h_max,
            h_init,
            max_steps,
        })
        .boxed()
}

/// Any settings, valid or not (the property `method_settings_are_always_validated`).
pub(crate) fn spec() -> BoxedStrategy<Spec> {
    prop_oneof![rk4_spec(), dopri_spec()].boxed()
}

/// Settings that are valid in a scalar whose smallest valid rtol is `rtol_min` (4 ε): every other
/// property runs with these, so that each property tests one thing.
pub(crate) fn valid_spec(rtol_min: f64) -> BoxedStrategy<Spec> {
    let rk4 = (
        prop_oneof![
            5 => log_uniform(1e-3, 0.5),
            1 => 0.5..20.0f64,
            1 => select(vec![1e-7, 1e3]),
        ],
        prop_oneof![5 => Just(1_000_000u32), 1 => 0u32..64],
    )
        .prop_map(|(step, max_steps)| Spec::Rk4 { step, max_steps });
    let dopri = (
        prop_oneof![
            5 => log_uniform(rtol_min.max(1e-12), 1e-3),
            // (0.1 itself is above 0.1 once rounded to f32.)
            1 => select(vec![rtol_min, 0.099, 1e-6]),
        ],
        prop_oneof![5 => log_uniform(1e-14, 1e-3), 1 => select(vec![1e-30, 1.0, 1e3])],
        prop_oneof![6 => Just(f64::MAX), 1 => log_uniform(1e-3, 10.0), 1 => Just(f64::INFINITY)],
        prop_oneof![6 => Just(None), 1 => log_uniform(1e-6, 100.0).prop_map(Some)],
        prop_oneof![6 => Just(200_000u32), 1 => 0u32..64],
    )
        .prop_map(|(rtol, atol, h_max, h_init, max_steps)| Spec::Dopri {
            rtol,
            atol,
            h_max,
            h_init,
            max_steps,
        });
    prop_oneof![rk4, dopri].boxed()
}

pub(crate) const RTOL_MIN_F64: f64 = 4.0 * f64::EPSILON;
pub(crate) const RTOL_MIN_F32: f64 = 4.0 * f32::EPSILON as f64;

impl Spec {
    pub(crate) fn build<T: Real>(&self) -> AnyMethod<T> {
        match *self {
            Spec::Rk4 { step, max_steps } => AnyMethod::Rk4(Rk4 {
                step: T::from_f64(step),
                max_steps,
            }),
            Spec::Dopri {
                rtol,
                atol,
                h_max,
                h_init,
                max_steps,
            } => AnyMethod::Dopri(DormandPrince {
                rtol: T::from_f64(rtol),
                atol: T::from_f64(atol),
                h_max: T::from_f64(h_max),
                h_init: h_init.map(T::from_f64),
                max_steps,
            }),
        }
    }

    /// Records the settings that are invalid in the scalar `T` (as the documentation of [`Rk4`]
    /// and [`DormandPrince`] states the ranges) for an integration over `span`. The RK4 step
    /// budget is required only with `strict_budget` (the settings property), and otherwise
    /// accepted either way, so that the other properties test one thing each.
    pub(crate) fn judge<T: Real>(&self, span: T, known: &mut Known, strict_budget: bool) {
        match *self {
            Spec::Rk4 { step, max_steps } => {
                let step = T::from_f64(step).to_f64();
                if !(step.is_finite() && step > 0.0) {
                    known.bad("step");
                    return;
                }
                if max_steps == 0 {
                    known.bad("max_steps");
                    return;
                }
                // The interval is divided into ceil(|span| / step) steps, at least one; more than
                // the budget is an invalid step. Within a relative 1e-9 of the budget either
                // outcome is accepted (the rounding of the division is the code's business).
                let n = (span.to_f64().abs() / step).max(1.0);
                let budget = max_steps as f64;
                if n > budget * (1.0 + 1e-9) + 1.0 && strict_budget {
                    known.bad("step");
                } else if n * (1.0 + 1e-9) + 1.0 > budget {
                    known.maybe("step");
                }
            }
            Spec::Dopri {
                rtol,
                atol,
                h_max,
                h_init,
                max_steps,
            } => {
                known.bad_if(max_steps == 0, "max_steps");
                // Documented: rtol in [4 ε, 0.1], both compared in T (limits::Range::contains).
                let rtol_t = T::from_f64(rtol);
                let four_eps = T::from_f64(4.0) * T::EPSILON;
                if !(rtol_t.is_finite()
                    && rtol_t >= four_eps
                    && rtol_t <= T::from_f64(limits::RTOL_MAX))
                {
                    known.bad("rtol");
                }
                let atol = T::from_f64(atol).to_f64();
                if !(atol.is_finite() && atol > 0.0) {
                    known.bad("atol");
                }
                if !(T::from_f64(h_max).to_f64() > 0.0) {
                    known.bad("h_max");
                }
                if let Some(h) = h_init.map(|h| T::from_f64(h).to_f64())
                    && !(h.is_finite() && h > 0.0)
                {
                    known.bad("h_init");
                }
            }
        }
    }

    /// Settings fine enough that the integrated profile is accurate (f64): Dormand-Prince with
    /// rtol, atol ≤ 1e-8, or RK4 with a step ≤ 1e-2.
    pub(crate) fn accurate(&self) -> bool {
        match *self {
            Spec::Rk4 { step, max_steps } => step > 0.0 && step <= 1e-2 && max_steps > 0,
            Spec::Dopri {
                rtol,
                atol,
                max_steps,
                ..
            } => {
                (4.0 * f64::EPSILON..=1e-8).contains(&rtol)
                    && atol > 0.0
                    && atol <= 1e-8
                    && max_steps >= 1000
            }
        }
    }
}

/// A grid of output abscissae, built from a start `x0`: ordered from x0 towards x0 + `span`, the
/// same with one entry replaced by anything, or anything at all.
#[derive(Debug, Clone)]
pub(crate) enum GridSpec {
    Ordered {
        span: f64,
        fractions: Vec<f64>,
        from_start: bool,
    },
    Spoiled {
        span: f64,
        fractions: Vec<f64>,
        at: usize,
        value: f64,
    },
    Wild(Vec<f64>),
}

pub(crate) fn grid_spec(max_len: usize) -> BoxedStrategy<GridSpec> {
    let span = || prop_oneof![6 => -6.0..6.0f64, 1 => Just(0.0), 1 => any_f64()];
    let fractions = move || proptest::collection::vec(0.0..=1.0f64, 0..max_len);
    prop_oneof![
        5 => (span(), fractions(), proptest::bool::weighted(0.7)).prop_map(
            |(span, fractions, from_start)| GridSpec::Ordered { span, fractions, from_start }
        ),
        2 => (span(), fractions(), 0usize..16, any_f64()).prop_map(
            |(span, fractions, at, value)| GridSpec::Spoiled { span, fractions, at, value }
        ),
        1 => proptest::collection::vec(any_f64(), 0..6).prop_map(GridSpec::Wild),
    ]
    .boxed()
}

impl GridSpec {
    pub(crate) fn make(&self, x0: f64) -> Vec<f64> {
        let ordered = |span: f64, fractions: &[f64], from_start: bool| {
            let mut t = fractions.to_vec();
            t.sort_by(f64::total_cmp);
            if from_start && let Some(first) = t.first_mut() {
                *first = 0.0;
            }
            if let Some(last) = t.last_mut() {
                *last = 1.0;
            }
            let end = x0 + span;
            t.iter()
                .map(|&t| if t == 1.0 { end } else { x0 + t * (end - x0) })
                .collect::<Vec<f64>>()
        };
        match self {
            GridSpec::Ordered {
                span,
                fractions,
                from_start,
            } => ordered(*span, fractions, *from_start),
            GridSpec::Spoiled {
                span,
                fractions,
                at,
                value,
            } => {
                let mut g = ordered(*span, fractions, true);
                if !g.is_empty() {
                    let i = at % g.len();
                    g[i] = *value;
                }
                g
            }
            GridSpec::Wild(v) => v.clone(),
        }
    }
}

/// How the output storage differs in length from the grid.
pub(crate) fn len_delta() -> BoxedStrategy<i8> {
    prop_oneof![8 => Just(0i8), 1 => Just(1i8), 1 => Just(-1i8)].boxed()
}

pub(crate) fn with_delta(len: usize, delta: i8) -> usize {
    (len as isize + delta as isize).max(0) as usize
}

/// Discharge per unit width q (m²/s): typical values and the range of [`limits::Q`].
pub(crate) fn q_param() -> BoxedStrategy<f64> {
    param(0.01, 1.0, 0.0, 1e4)
}
/// Gravity g (m/s²): the standard value, typical values and values around the range.
pub(crate) fn g_param() -> BoxedStrategy<f64> {
    prop_oneof![2 => Just(G), 2 => param(1.0, 20.0, 0.0, 1e3)].boxed()
}
/// Earth pressure coefficient K: typical values and values around the range.
pub(crate) fn k_param() -> BoxedStrategy<f64> {
    param(0.2, 3.0, 0.0, 1e6)
}
/// Dispersion coefficient α: the paper's 3 and Denlinger & Iverson's 4, typical values and
/// values around the range.
pub(crate) fn alpha_param() -> BoxedStrategy<f64> {
    prop_oneof![1 => select(vec![3.0, 4.0]), 2 => param(1.0, 6.0, 0.0, 1e3)].boxed()
}
