//! Property tests over random inputs to the kernel's public functions: every invalid input is an
//! error value, nothing panics, and every `Ok` result holds only finite numbers.
//!
//! The inputs come from strategies that mix ordinary values, the ends of each documented valid
//! range and their floating-point neighbours, zeros of both signs, subnormals, huge values, NaN and
//! infinities. Wherever the validity of an input can be decided from the documented ranges alone,
//! the test decides it first, independently of the code, and then asserts the outcome: an
//! [`Error::InvalidParameter`] naming one of the bad parameters (or [`Error::Storage`] for storage
//! of the wrong length) for invalid inputs, and `Ok` or a [`NoSolution`] for valid ones. A panic
//! fails the property as well: proptest catches it and shrinks the input to a minimal one.
//!
//! Failures are not persisted (the suite writes no files); a failing case is printed with its
//! minimal input. `cargo test --release -p talus-tests --test properties`.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml
// allows unwrap in tests; the lint does not see helper functions of an integration test).
#![allow(clippy::unwrap_used)]

use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::TestCaseError;
use talus_host::steady::numerics::AnyMethod;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::error::check_range;
use talus_kernel::flow::{G, SteadyFlow};
use talus_kernel::limits;
use talus_kernel::material::{EarthPressure, check_k, k_equal_friction};
use talus_kernel::ode::{Dense, DormandPrince, FnOutput, OdeSystem, Rk4, State, Stop, integrate};
use talus_kernel::scalar::nth_root;
use talus_kernel::steady::{HumpPoint, HumpProblem, Overfall, Shooting, SolitaryWave};
use talus_kernel::{Error, NoSolution, Real};

type R = Result<(), TestCaseError>;

/// `cases` random cases, nothing persisted to disk. The seed is fixed so that every run (CI
/// included) tests the same cases; set `PROPTEST_RNG_SEED` to another number, or to `random`, to
/// explore further.
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::with_cases(cases);
    let rng_seed = match std::env::var_os("PROPTEST_RNG_SEED") {
        Some(_) => base.rng_seed,
        None => proptest::test_runner::RngSeed::Fixed(2015),
    };
    ProptestConfig {
        failure_persistence: None,
        rng_seed,
        ..base
    }
}

// ---------------------------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------------------------

/// The classic traps: zeros of both signs, subnormals (f64 and f32), the ends of the f64 and f32
/// ranges, values next to 1, and the non-finite values.
const EDGES: [f64; 30] = [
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
fn any_f64() -> BoxedStrategy<f64> {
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
fn around(lo: f64, hi: f64) -> BoxedStrategy<f64> {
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
fn log_uniform(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp).boxed()
}

/// A parameter with a typical range [t_lo, t_hi] inside the documented range [lo, hi].
fn param(t_lo: f64, t_hi: f64, lo: f64, hi: f64) -> BoxedStrategy<f64> {
    prop_oneof![3 => t_lo..t_hi, 2 => around(lo, hi)].boxed()
}

/// An integrator and its settings, as plain numbers (built in the scalar of each test).
#[derive(Debug, Clone, Copy)]
enum Spec {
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

fn rk4_spec() -> BoxedStrategy<Spec> {
    (
        prop_oneof![5 => log_uniform(1e-3, 0.5), 1 => 0.5..20.0f64, 2 => any_f64()],
        prop_oneof![5 => Just(1_000_000u32), 1 => 0u32..64],
    )
        .prop_map(|(step, max_steps)| Spec::Rk4 { step, max_steps })
        .boxed()
}

fn dopri_spec() -> BoxedStrategy<Spec> {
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
fn spec() -> BoxedStrategy<Spec> {
    prop_oneof![rk4_spec(), dopri_spec()].boxed()
}

/// Settings that are valid in a scalar whose smallest valid rtol is `rtol_min` (4 ε): every other
/// property runs with these, so that each property tests one thing.
fn valid_spec(rtol_min: f64) -> BoxedStrategy<Spec> {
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

const RTOL_MIN_F64: f64 = 4.0 * f64::EPSILON;
const RTOL_MIN_F32: f64 = 4.0 * f32::EPSILON as f64;

impl Spec {
    fn build<T: Real>(&self) -> AnyMethod<T> {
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
    fn judge<T: Real>(&self, span: T, known: &mut Known, strict_budget: bool) {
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
    fn accurate(&self) -> bool {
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
enum GridSpec {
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

fn grid_spec(max_len: usize) -> BoxedStrategy<GridSpec> {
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
    fn make(&self, x0: f64) -> Vec<f64> {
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
fn len_delta() -> BoxedStrategy<i8> {
    prop_oneof![8 => Just(0i8), 1 => Just(1i8), 1 => Just(-1i8)].boxed()
}

fn with_delta(len: usize, delta: i8) -> usize {
    (len as isize + delta as isize).max(0) as usize
}

// ---------------------------------------------------------------------------------------------
// What the test knows, and the checks of every outcome
// ---------------------------------------------------------------------------------------------

/// What the test decided about the inputs of one call, before making it.
#[derive(Debug, Default)]
struct Known {
    /// Parameters that are certainly invalid: the call must fail naming one of them.
    invalid: Vec<&'static str>,
    /// Parameters that may be reported as invalid (borderline cases the test cannot decide).
    maybe: Vec<&'static str>,
    /// The output storage has the wrong length: the call must fail ([`Error::Storage`] is one
    /// acceptable answer).
    storage: bool,
}

impl Known {
    fn bad(&mut self, name: &'static str) {
        self.invalid.push(name);
    }
    fn bad_if(&mut self, cond: bool, name: &'static str) {
        if cond {
            self.invalid.push(name);
        }
    }
    fn maybe(&mut self, name: &'static str) {
        self.maybe.push(name);
    }
    fn any(&self) -> bool {
        !self.invalid.is_empty() || self.storage
    }
}

/// `v` is finite and inside the range from `lo` to `hi`, each end inclusive or not.
fn inside(v: f64, lo: f64, lo_inc: bool, hi: f64, hi_inc: bool) -> bool {
    v.is_finite()
        && (if lo_inc { v >= lo } else { v > lo })
        && (if hi_inc { v <= hi } else { v < hi })
}

/// `xs` is a valid output grid for an integration from `x0` (the documentation of
/// [`integrate`]): finite, inside [x0, x_end] with x_end its last entry, ordered in the direction
/// of integration.
fn grid_ok(x0: f64, xs: &[f64]) -> bool {
    let Some(&x_end) = xs.last() else {
        return true;
    };
    if !x_end.is_finite() {
        return false;
    }
    let forward = x_end >= x0;
    let mut prev = x0;
    for &x in xs {
        let ordered = if forward {
            x >= prev && x <= x_end
        } else {
            x <= prev && x >= x_end
        };
        if !x.is_finite() || !ordered {
            return false;
        }
        prev = x;
    }
    true
}

/// Every error is well formed: a named parameter with its valid range, storage that differs, or a
/// reason for no solution whose numbers are finite; and it displays without panicking.
fn check_error(e: &Error) -> R {
    match *e {
        Error::InvalidParameter { name, valid, .. } => {
            prop_assert!(!name.is_empty(), "empty name in {:?}", e);
            prop_assert!(!valid.is_empty(), "empty valid range in {:?}", e);
            let text = format!("{e}");
            prop_assert!(text.contains(name), "{text:?} does not name {name}");
        }
        Error::Storage {
            what,
            needed,
            provided,
        } => {
            prop_assert!(!what.is_empty());
            prop_assert_ne!(
                needed,
                provided,
                "storage error with matching sizes: {:?}",
                e
            );
        }
        Error::NoSolution(n) => {
            let numbers: Vec<f64> = match n {
                NoSolution::NoSolitaryWave { froude, k } => vec![froude, k],
                NoSolution::ProfileEnds {
                    at, depth, target, ..
                } => vec![at, depth, target],
                NoSolution::NoTranscriticalFlow {
                    lowest, highest, ..
                } => vec![lowest, highest],
                NoSolution::NoHydrostaticDepth { at } => vec![at],
                NoSolution::NonFinite { time } => vec![time],
            };
            prop_assert!(
                numbers.iter().all(|v| v.is_finite()),
                "non-finite number in {:?}",
                e
            );
        }
    }
    let text = e.to_string();
    prop_assert!(!text.is_empty());
    Ok(())
}

/// Checks the outcome of a call against what the test knows: invalid inputs fail naming one of
/// the bad parameters (or with a storage error for a wrong length); valid inputs succeed or have
/// no solution, never an input error.
fn judge<X: std::fmt::Debug>(r: &Result<X, Error>, known: &Known) -> R {
    match r {
        Err(e) => {
            check_error(e)?;
            match e {
                Error::InvalidParameter { name, .. } => prop_assert!(
                    known.invalid.contains(name) || known.maybe.contains(name),
                    "error names {name:?}, but the test knows {known:?}: {e:?}"
                ),
                Error::Storage { .. } => {
                    prop_assert!(known.storage, "storage error, test knows {known:?}: {e:?}")
                }
                Error::NoSolution(_) => prop_assert!(
                    !known.any(),
                    "invalid inputs {known:?} reported as no solution: {e:?}"
                ),
            }
        }
        Ok(v) => prop_assert!(!known.any(), "invalid inputs {known:?} gave Ok({v:?})"),
    }
    Ok(())
}

fn finite<T: Real>(vals: &[T]) -> bool {
    vals.iter().all(|v| v.is_finite())
}

fn point_finite<T: Real>(p: &HumpPoint<T>) -> bool {
    finite(&[p.x, p.zb, p.h, p.hx, p.hxx, p.eta, p.pb, p.m])
}

fn k_invalid<T: Real>(k: T) -> bool {
    !limits::K.contains(k)
}

fn alpha_invalid<T: Real>(a: T) -> bool {
    !limits::ALPHA.contains(a)
}

/// Relative error `|a/b − 1|` with `b` ≠ 0.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

// ---------------------------------------------------------------------------------------------
// Scalar: nth_root, Real::cbrt, Real::fifth_root
// ---------------------------------------------------------------------------------------------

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

    #[test]
    fn check_range_accepts_exactly_its_range(
        v in any_f64(),
        lo in any_f64(),
        hi in any_f64(),
        lo_inc in any::<bool>(),
        hi_inc in any::<bool>(),
    ) {
        let r = check_range("p", v, lo, lo_inc, hi, hi_inc, "some range");
        if inside(v, lo, lo_inc, hi, hi_inc) {
            prop_assert_eq!(r.map(f64::to_bits), Ok(v.to_bits()));
        } else {
            let mut known = Known::default();
            known.bad("p");
            judge(&r, &known)?;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Material: earth pressure (41), (68), check_k
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Bed: the Gaussian hump (73)
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Flow: SteadyFlow (57), (74), (75)
// ---------------------------------------------------------------------------------------------

fn q_param() -> BoxedStrategy<f64> {
    param(0.01, 1.0, 0.0, 1e4)
}
fn g_param() -> BoxedStrategy<f64> {
    prop_oneof![2 => Just(G), 2 => param(1.0, 20.0, 0.0, 1e3)].boxed()
}
fn k_param() -> BoxedStrategy<f64> {
    param(0.2, 3.0, 0.0, 1e6)
}
fn alpha_param() -> BoxedStrategy<f64> {
    prop_oneof![1 => select(vec![3.0, 4.0]), 2 => param(1.0, 6.0, 0.0, 1e3)].boxed()
}

/// SteadyFlow::new validates q in (0, 1e4], g in (0, 1e3], K in (0, 1e6], α in (0, 1e3]. For a
/// valid flow:
/// * the critical depth is finite, positive and equals (q²/(K g))^(1/3), computed here from
///   logarithms (independent of the kernel's root), to 1e-12 (f64) or 1e-5 (f32) relative;
/// * `hxx` is `None` exactly where h ≤ 0 or h is NaN (its documentation);
/// * `hxx` inverts `momentum` for moderate states (the definition of eq. 74 solved for h_xx).
#[allow(clippy::too_many_arguments)]
fn flow_case<T: Real>(
    q: f64,
    g: f64,
    k: f64,
    alpha: f64,
    state: [f64; 3],
    moderate: [f64; 4],
    bed_x: f64,
) -> R {
    let (qt, gt, kt, at) = (
        T::from_f64(q),
        T::from_f64(g),
        T::from_f64(k),
        T::from_f64(alpha),
    );
    let r = SteadyFlow::new(qt, gt, kt, at);
    let mut known = Known::default();
    known.bad_if(!limits::Q.contains(qt), "q");
    known.bad_if(!limits::G.contains(gt), "g");
    known.bad_if(k_invalid(kt), "k");
    known.bad_if(alpha_invalid(at), "alpha");
    judge(&r, &known)?;
    let Ok(flow) = r else {
        return Ok(());
    };
    let eps = T::EPSILON.to_f64();
    let hc = flow.critical_depth().to_f64();
    let (qv, gv, kv) = (qt.to_f64(), gt.to_f64(), kt.to_f64());
    let truth = ((2.0 * qv.ln() - kv.ln() - gv.ln()) / 3.0).exp();
    prop_assert!(
        hc.is_finite() && hc > 0.0,
        "critical depth {hc} for q {qv:e}, g {gv:e}, K {kv:e} (truth {truth:e})"
    );
    let tol = if T::NAME == "f64" { 1e-12 } else { 1e-5 };
    prop_assert!(
        rel(hc, truth) <= tol,
        "critical depth {hc:e} for q {qv:e}, g {gv:e}, K {kv:e}; truth {truth:e}"
    );

    let bed = GaussianHump::<T>::sivakumaran().at(T::from_f64(bed_x));
    let [h, hx, hxx] = state.map(T::from_f64);
    let inv = flow.hxx(T::from_f64(1.0), h, hx, &bed);
    prop_assert_eq!(
        inv.is_none(),
        !(h > T::ZERO),
        "hxx(h = {:?}) = {:?}",
        h,
        inv
    );
    // Nothing here may panic, whatever the state.
    let _ = (
        flow.momentum(h, hx, hxx, &bed),
        flow.bed_pressure_head(h, hx, hxx, &bed),
        flow.hydrostatic_momentum(h),
        flow.specific_energy(h),
    );

    // Round trip on a moderate state of a moderate flow: M is computed in T and inverted in T;
    // the inversion subtracts the hydrostatic part (relative size g h³/q² ≤ 1e5 here) from M, so
    // the recovered h_xx is good to about 1e5 ε relative to the scale of the terms.
    let [h, hx, hxx, x] = moderate.map(T::from_f64);
    let moderate_flow = (0.01..=1.0).contains(&qv)
        && (0.1..=10.0).contains(&kv)
        && (1.0..=10.0).contains(&at.to_f64())
        && (1.0..=20.0).contains(&gv);
    if moderate_flow {
        let bed = GaussianHump::<T>::sivakumaran().at(x);
        let m = flow.momentum(h, hx, hxx, &bed);
        let back = flow.hxx(m, h, hx, &bed);
        prop_assert!(back.is_some());
        let back = back.map_or(f64::NAN, |v| v.to_f64());
        let scale = 1.0 + hxx.to_f64().abs() + hx.to_f64().powi(2) / h.to_f64() + 10.0;
        let allowed = 1e5 * gv * h.to_f64().powi(3) / qv.powi(2) * eps * scale + 1e3 * eps * scale;
        prop_assert!(
            (back - hxx.to_f64()).abs() <= allowed,
            "hxx round trip: {back} vs {hxx:?} (allowed {allowed:e})"
        );
    }
    Ok(())
}

fn moderate_state() -> BoxedStrategy<[f64; 4]> {
    (0.02..1.0f64, -1.0..1.0f64, -10.0..10.0f64, -1.0..1.0f64)
        .prop_map(|(h, hx, hxx, x)| [h, hx, hxx, x])
        .boxed()
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn steady_flow_f64(
        q in q_param(), g in g_param(), k in k_param(), alpha in alpha_param(),
        state in (any_f64(), any_f64(), any_f64()).prop_map(|(a, b, c)| [a, b, c]),
        moderate in moderate_state(),
        bed_x in any_f64(),
    ) {
        flow_case::<f64>(q, g, k, alpha, state, moderate, bed_x)?;
    }

    #[test]
    fn steady_flow_f32(
        q in q_param(), g in g_param(), k in k_param(), alpha in alpha_param(),
        state in (any_f64(), any_f64(), any_f64()).prop_map(|(a, b, c)| [a, b, c]),
        moderate in moderate_state(),
        bed_x in any_f64(),
    ) {
        flow_case::<f32>(q, g, k, alpha, state, moderate, bed_x)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Solitary wave (66)
// ---------------------------------------------------------------------------------------------

fn froude_param() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => 0.5..3.0f64,
        1 => select(vec![1.0, 1.0f64.next_up(), 1.0f64.next_down(), 1.0 + 1e-9]),
        2 => around(0.0, 1e3),
    ]
    .boxed()
}

/// (F0, K) with K sometimes exactly F0², or its neighbours, in f64.
fn froude_k() -> BoxedStrategy<(f64, f64)> {
    (froude_param(), k_param(), 0u8..8)
        .prop_map(|(f, k, c)| match c {
            0 => (f, f * f),
            1 => (f, (f * f).next_up()),
            2 => (f, (f * f).next_down()),
            _ => (f, k),
        })
        .boxed()
}

/// SolitaryWave::new validates F0 in (0, 1e3], K and α; for valid inputs it is NoSolitaryWave
/// exactly when F0 > 1 or F0² > K is false (in the scalar T), with the inputs in the error; an Ok
/// wave has a finite crest F0²/K ≥ 1, λ and length scale; its profile over any grid with any
/// method is judged like every call, writes only finite depths, starts at the crest at χ = 0.
fn solitary_case<T: Real>(
    fk: (f64, f64),
    alpha: f64,
    grid: &GridSpec,
    delta: i8,
    spec: &Spec,
) -> R {
    let (f, k, a) = (T::from_f64(fk.0), T::from_f64(fk.1), T::from_f64(alpha));
    let r = SolitaryWave::new(f, k, a);
    let mut known = Known::default();
    known.bad_if(!limits::FROUDE.contains(f), "froude");
    known.bad_if(k_invalid(k), "k");
    known.bad_if(alpha_invalid(a), "alpha");
    if known.any() {
        return judge(&r, &known);
    }
    let exists = f > T::ONE && f * f > k;
    let wave = match r {
        Err(Error::NoSolution(NoSolution::NoSolitaryWave { froude, k: kk })) => {
            prop_assert!(!exists, "NoSolitaryWave for F0 = {f:?}, K = {k:?}");
            prop_assert_eq!(froude.to_bits(), f.to_f64().to_bits());
            prop_assert_eq!(kk.to_bits(), k.to_f64().to_bits());
            return Ok(());
        }
        Err(e) => {
            prop_assert!(false, "valid F0 {f:?}, K {k:?}, alpha {a:?} gave {e:?}");
            return Ok(());
        }
        Ok(w) => {
            prop_assert!(exists, "a wave for F0 = {f:?}, K = {k:?}");
            w
        }
    };
    let crest = wave.crest().to_f64();
    prop_assert!(
        crest.is_finite() && crest >= 1.0,
        "crest {crest} for F0 {f:?}, K {k:?}"
    );
    let (lambda, scale) = (wave.lambda().to_f64(), wave.length_scale().to_f64());
    prop_assert!(
        lambda.is_finite() && lambda > 0.0,
        "lambda {lambda} for K {k:?}, alpha {a:?}"
    );
    prop_assert!(scale.is_finite() && scale > 0.0, "length scale {scale}");

    let chi: Vec<T> = grid.make(0.0).into_iter().map(T::from_f64).collect();
    let mut y = vec![T::from_f64(f64::NAN); with_delta(chi.len(), delta)];
    let method = spec.build::<T>();
    let r = wave.profile(&method, &chi, &mut y);
    let mut known = Known::default();
    if let Some(&c0) = chi.first() {
        known.bad_if(!limits::CHI.contains(c0), "chi");
    }
    let chi64: Vec<f64> = chi.iter().map(|c| c.to_f64()).collect();
    // The documentation asks for chi ordered and ≥ 0 (from the crest) and states the symmetry
    // y(−χ) = y(χ): negative abscissae after the crest may be rejected (naming the grid) or
    // integrated; `chi_grid_starting_below_zero_is_rejected` checks the values.
    if chi64.iter().skip(1).any(|&c| c < 0.0) {
        known.maybe("chi");
        known.maybe("xs");
    }
    if !grid_ok(0.0, &chi64) {
        known.bad("chi");
        known.bad("xs");
    }
    known.storage = y.len() != chi.len();
    let span = chi.last().copied().unwrap_or(T::ZERO);
    spec.judge::<T>(span, &mut known, false);
    judge(&r, &known)?;
    match r {
        Ok(_) => {
            prop_assert!(finite(&y), "non-finite depth in {y:?} for chi {chi:?}");
            if chi.first().is_some_and(|&c| c == T::ZERO) {
                // The profile starts at the crest F0²/K, to round-off (a few ε of the crest).
                let eps = T::EPSILON.to_f64();
                prop_assert!(
                    (y[0].to_f64() - crest).abs() <= 8.0 * eps * crest,
                    "y(0) = {:?} is not the crest {crest}",
                    y[0]
                );
            }
        }
        Err(Error::NoSolution(NoSolution::ProfileEnds { at, target, .. })) => {
            prop_assert_eq!(target, span.to_f64());
            prop_assert!(
                at >= 0.0f64.min(target) && at <= 0.0f64.max(target),
                "ends at {at} outside [0, {target}]"
            );
        }
        Err(Error::NoSolution(e)) => prop_assert!(false, "unexpected {e:?}"),
        Err(_) => {}
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn solitary_wave_f64(
        fk in froude_k(), alpha in alpha_param(), grid in grid_spec(12), delta in len_delta(),
        spec in valid_spec(RTOL_MIN_F64),
    ) {
        solitary_case::<f64>(fk, alpha, &grid, delta, &spec)?;
    }

    #[test]
    fn solitary_wave_f32(
        fk in froude_k(), alpha in alpha_param(), grid in grid_spec(12), delta in len_delta(),
        spec in valid_spec(RTOL_MIN_F32),
    ) {
        solitary_case::<f32>(fk, alpha, &grid, delta, &spec)?;
    }
}

/// Waves of the paper's kind: F0 in [1.2, 3], K in [0.5, 1.5] with F0² ≥ 1.2 K, α in [2, 5].
fn paper_like_wave() -> BoxedStrategy<(f64, f64, f64)> {
    (1.2..3.0f64, 0.5..1.5f64, 2.0..5.0f64)
        .prop_filter("F0² > 1.2 K", |(f, k, _)| f * f >= 1.2 * k)
        .boxed()
}

/// Valid settings fine enough for the accuracy property: Dormand-Prince with any valid rtol up to
/// 1e-5 in T and any atol up to rtol, or RK4 with a step up to 0.02.
fn fine_spec(rtol_min: f64) -> BoxedStrategy<Spec> {
    prop_oneof![
        (log_uniform(rtol_min, 1e-5), 0.0..1.0f64, 0u8..4).prop_map(|(rtol, f, c)| {
            // atol from rtol down to 1e-14 (log-uniform), and sometimes the smallest values.
            let atol = match c {
                0 => 1e-30,
                _ => (rtol.ln() + f * (1e-14f64.ln() - rtol.ln())).exp(),
            };
            Spec::Dopri {
                rtol,
                atol,
                h_max: f64::MAX,
                h_init: None,
                max_steps: 200_000,
            }
        }),
        log_uniform(1e-3, 0.02).prop_map(|step| Spec::Rk4 {
            step,
            max_steps: 1_000_000
        }),
    ]
    .boxed()
}

/// A wave that exists is computable: over χ in [0, 2] every valid, fine setting gives `Ok`, and
/// the profile matches the closed form of eq. (66), y = 1 + (F0² − K)/K sech²(κχ) (eq. 67 for
/// K = 1). Errors are amplified along the saddle at y = 1 by at most e^(2κ) ≈ 220 here (κ ≤ 2.7).
/// Error control is local, and in one dimension the embedded estimate vanishes where the pair's
/// principal error term changes sign: a step up to the growth cap (5×) too long is then accepted
/// now and again, and the continuous extension inside it is the weak point (measured: 1.04e3 rtol
/// for F0 2.11, K 1.33, α 4.5, rtol 2.4e-13, in `solitary_wave_dense_output_after_a_blind_step`).
/// So 1e4 × (rtol, or 1e-5 for RK4 with h ≤ 0.02 where h⁴κ⁵ ≲ 2e-5), plus 1e3 ε of round-off,
/// relative to the crest, bounds the error.
fn solitary_accuracy_case<T: Real>(wave: (f64, f64, f64), spec: &Spec, n: usize) -> R {
    let (f, k, a) = wave;
    let w = SolitaryWave::new(T::from_f64(f), T::from_f64(k), T::from_f64(a)).unwrap();
    let chi: Vec<T> = (0..n)
        .map(|i| T::from_f64(2.0 * i as f64 / (n - 1) as f64))
        .collect();
    let mut y = vec![T::ZERO; n];
    let r = w.profile(&spec.build::<T>(), &chi, &mut y);
    prop_assert!(r.is_ok(), "F0 {f}, K {k}, alpha {a}, {spec:?}: {r:?}");
    let tol = match *spec {
        Spec::Dopri { rtol, .. } => 1e4 * rtol,
        Spec::Rk4 { .. } => 1e-5,
    } + 1e3 * T::EPSILON.to_f64();
    let crest = f * f / k;
    for (c, v) in chi.iter().zip(&y) {
        let exact = talus_kernel::exact::solitary(f, k, a, c.to_f64());
        prop_assert!(
            (v.to_f64() - exact).abs() <= tol * crest,
            "chi {:?}: {:?} vs {exact} (tolerance {:e})",
            c,
            v,
            tol * crest
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(600))]

    #[test]
    fn solitary_wave_is_computed_and_accurate_f64(
        wave in paper_like_wave(), spec in fine_spec(RTOL_MIN_F64), n in 2usize..20,
    ) {
        solitary_accuracy_case::<f64>(wave, &spec, n)?;
    }

    #[test]
    fn solitary_wave_is_computed_and_accurate_f32(
        wave in paper_like_wave(), spec in fine_spec(RTOL_MIN_F32), n in 2usize..20,
    ) {
        solitary_accuracy_case::<f32>(wave, &spec, n)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Free overfall (70)
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Hump: HumpProblem::new, solve_saint_venant, solve_boussinesq, shoot
// ---------------------------------------------------------------------------------------------

/// Inputs of a hump problem.
#[derive(Debug, Clone, Copy)]
struct HumpSpec {
    q: f64,
    g: f64,
    k: f64,
    alpha: f64,
    a: f64,
    sigma: f64,
    x_start: f64,
    x_end: f64,
}

fn hump_spec() -> BoxedStrategy<HumpSpec> {
    (
        (q_param(), g_param(), k_param(), alpha_param()),
        (param(0.0, 0.5, 0.0, 1e4), param(0.05, 1.0, 0.0, 1e6)),
        (param(-3.0, -0.1, -1e6, 0.0), param(0.1, 3.0, 0.0, 1e6)),
    )
        .prop_map(
            |((q, g, k, alpha), (a, sigma), (x_start, x_end))| HumpSpec {
                q,
                g,
                k,
                alpha,
                a,
                sigma,
                x_start,
                x_end,
            },
        )
        .boxed()
}

/// Builds the problem in T if every input is valid, asserting the errors of the constructors
/// otherwise.
fn build_hump<T: Real>(
    h: &HumpSpec,
) -> Result<Option<HumpProblem<T, GaussianHump<T>>>, TestCaseError> {
    let c = T::from_f64;
    let flow = SteadyFlow::new(c(h.q), c(h.g), c(h.k), c(h.alpha));
    let bed = GaussianHump::new(c(h.a), c(h.sigma));
    let (Ok(flow), Ok(bed)) = (flow, bed) else {
        // Their own properties are tested above.
        return Ok(None);
    };
    let (xs, xe) = (c(h.x_start), c(h.x_end));
    let r = HumpProblem::new(flow, bed, xs, xe);
    let mut known = Known::default();
    known.bad_if(!inside(xs.to_f64(), -1e6, true, 0.0, false), "x_start");
    known.bad_if(!inside(xe.to_f64(), 0.0, false, 1e6, true), "x_end");
    // A transcritical flow needs a crest higher than both ends of the domain: a flat bed
    // (amplitude 0) has none. Where the ends are so close to the crest (|x/σ| < 1e-3) or the
    // amplitude so small (< 1e-30) that the rise may round to zero, either answer is accepted.
    known.bad_if(bed.amplitude() == T::ZERO, "amplitude");
    let sigma = bed.sigma().to_f64();
    if bed.amplitude().to_f64() < 1e-30
        || (xs.to_f64() / sigma).abs() < 1e-3
        || (xe.to_f64() / sigma).abs() < 1e-3
    {
        known.maybe("amplitude");
    }
    judge(&r, &known)?;
    Ok(r.ok())
}

/// Saint-Venant: storage of the wrong length and non-finite abscissae are errors; an Ok solution
/// is finite everywhere, hydrostatic (p_b = h, η = z_b + h), and — for moderate inputs — conserves
/// the specific energy E = K h + q²/(2 g h²) + z_b (the steady form of eq. 43) to 64 ε E (the depths are bisected to
/// neighbouring numbers, and |E′(h) h| ≤ 2 on both branches near the solution), with the
/// subcritical branch upstream of the crest and the supercritical one downstream.
fn saint_venant_case<T: Real>(h: &HumpSpec, grid: &GridSpec, delta: i8) -> R {
    let Some(problem) = build_hump::<T>(h)? else {
        return Ok(());
    };
    let xs: Vec<T> = grid
        .make(problem.x_start().to_f64())
        .into_iter()
        .map(T::from_f64)
        .collect();
    let mut out = vec![HumpPoint::<T>::default(); with_delta(xs.len(), delta)];
    let r = problem.solve_saint_venant(&xs, &mut out);
    let mut known = Known {
        storage: out.len() != xs.len(),
        ..Known::default()
    };
    let non_finite = xs.iter().any(|x| !x.is_finite());
    known.bad_if(non_finite, "xs");
    match &r {
        // An earlier abscissa may have no hydrostatic depth before the bad one is reached.
        Err(Error::NoSolution(NoSolution::NoHydrostaticDepth { .. }))
            if non_finite && !known.storage => {}
        _ => judge(&r, &known)?,
    }
    let Ok(sol) = r else {
        return Ok(());
    };
    prop_assert!(
        finite(&[sol.upstream_depth, sol.energy]) && point_finite(&sol.crest),
        "{sol:?}"
    );
    for p in &out {
        prop_assert!(point_finite(p), "non-finite point {p:?}");
        prop_assert!(p.h > T::ZERO, "depth {:?}", p.h);
        prop_assert_eq!(p.pb, p.h);
        prop_assert_eq!(p.eta, p.zb + p.h);
    }
    let flow = problem.flow();
    let (q, g, k) = (flow.q().to_f64(), flow.g().to_f64(), flow.k().to_f64());
    let (a, s) = (
        problem.bed().amplitude().to_f64(),
        problem.bed().sigma().to_f64(),
    );
    let moderate = (1e-3..=10.0).contains(&q)
        && (0.1..=100.0).contains(&g)
        && (0.1..=10.0).contains(&k)
        && a <= 1.0
        && (0.01..=10.0).contains(&s);
    if moderate {
        let e = sol.energy.to_f64();
        let hc = flow.critical_depth().to_f64();
        let eps = T::EPSILON.to_f64();
        for p in &out {
            let (x, hv, zb) = (p.x.to_f64(), p.h.to_f64(), p.zb.to_f64());
            if x.abs() > 100.0 {
                continue;
            }
            let ep = k * hv + q * q / (2.0 * g * hv * hv) + zb;
            prop_assert!(
                (ep - e).abs() <= 64.0 * eps * e,
                "energy {ep} vs {e} at x = {x}, h = {hv}"
            );
            if x < 0.0 {
                prop_assert!(hv >= hc * (1.0 - 16.0 * eps), "upstream h {hv} < h_c {hc}");
            } else if x > 0.0 {
                prop_assert!(
                    hv <= hc * (1.0 + 16.0 * eps),
                    "downstream h {hv} > h_c {hc}"
                );
            }
        }
        prop_assert!(sol.upstream_depth.to_f64() >= hc * (1.0 - 16.0 * eps));
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn hump_problem_and_saint_venant_f64(h in hump_spec(), grid in grid_spec(16), delta in len_delta()) {
        saint_venant_case::<f64>(&h, &grid, delta)?;
    }

    #[test]
    fn hump_problem_and_saint_venant_f32(h in hump_spec(), grid in grid_spec(16), delta in len_delta()) {
        saint_venant_case::<f32>(&h, &grid, delta)?;
    }
}

/// Perturbations of the Sivakumaran case (q 0.11197 m²/s, a 0.20 m, σ 0.24 m, K 1, α 3), mostly
/// inside the ranges the physics allows and sometimes outside them.
fn sivakumaran_perturbed() -> BoxedStrategy<HumpSpec> {
    let or_bad = |typical: BoxedStrategy<f64>, bad: Vec<f64>| {
        prop_oneof![6 => typical, 1 => select(bad)].boxed()
    };
    let nan = f64::NAN;
    (
        or_bad((0.06..0.2f64).boxed(), vec![-0.1, 0.0, nan, 1e5]),
        or_bad((0.0..0.3f64).boxed(), vec![-0.1, nan, f64::INFINITY]),
        or_bad((0.12..0.5f64).boxed(), vec![0.0, -0.24, nan]),
        or_bad((0.6..1.6f64).boxed(), vec![0.0, -1.0, nan, 2e6]),
        or_bad((2.0..5.0f64).boxed(), vec![0.0, -3.0, nan]),
    )
        .prop_map(|(q, a, sigma, k, alpha)| {
            let hc = (q * q / G).cbrt();
            HumpSpec {
                q,
                g: G,
                k,
                alpha,
                a,
                sigma,
                x_start: -10.0 * hc,
                x_end: 10.0 * hc,
            }
        })
        .boxed()
}

/// Shooting settings: mostly the defaults, sometimes each setting at or beyond its range.
fn shooting_spec() -> BoxedStrategy<(u32, f64, f64)> {
    let d = Shooting::<f64>::default();
    prop_oneof![
        6 => Just((d.max_shots, d.floor, d.profile_tol)),
        1 => (
            select(vec![0u32, 3, 4, 128, 129, u32::MAX]),
            select(vec![0.0, 1.0, -0.1, f64::NAN, 0.1, 0.5]),
            select(vec![0.0, 1.0, 1.5, f64::NAN, 1e-4, 1e-2]),
        ),
    ]
    .boxed()
}

fn hump_method() -> BoxedStrategy<Spec> {
    prop_oneof![
        8 => Just(Spec::Dopri { rtol: 1e-6, atol: 1e-8, h_max: f64::MAX, h_init: None, max_steps: 200_000 }),
        1 => Just(Spec::Rk4 { step: 2e-3, max_steps: 1_000_000 }),
        1 => dopri_spec(),
    ]
    .boxed()
}

/// The output abscissae of a Boussinesq solve: `n` evenly spaced over the domain, then spoiled
/// by `kind` (1: first before x_start, 2: last beyond x_end, 3: a NaN, 4: reversed).
fn hump_grid(x_start: f64, x_end: f64, n: usize, kind: u8) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 == n {
                x_end
            } else {
                x_start + (x_end - x_start) * i as f64 / (n.max(2) - 1) as f64
            }
        })
        .collect();
    match kind {
        1 if n > 0 => xs[0] = x_start - 0.5,
        2 if n > 0 => xs[n - 1] = x_end + 0.5,
        3 if n > 0 => xs[n / 2] = f64::NAN,
        4 => xs.reverse(),
        _ => {}
    }
    xs
}

/// Boussinesq shooting: invalid settings, storage and grids are errors naming them; an Ok
/// solution has a finite, positive, subcritical upstream depth (h0 > h_c: the flow comes from a
/// subcritical uniform state), a bracket lo ≤ hi with residual hi − lo, no more shots than the
/// budget, a finite crest, and finite points out[..valid] with η = z_b + h.
fn boussinesq_case(
    h: &HumpSpec,
    n: usize,
    kind: u8,
    delta: i8,
    settings: (u32, f64, f64),
    spec: &Spec,
) -> R {
    let Some(problem) = build_hump::<f64>(h)? else {
        return Ok(());
    };
    let xs = hump_grid(problem.x_start(), problem.x_end(), n, kind);
    let mut out = vec![HumpPoint::<f64>::default(); with_delta(xs.len(), delta)];
    let shooting = Shooting {
        max_shots: settings.0,
        floor: settings.1,
        profile_tol: settings.2,
    };
    let method = spec.build::<f64>();
    let r = problem.solve_boussinesq(&method, &shooting, &xs, &mut out);
    let mut known = Known::default();
    known.bad_if(
        !inside(settings.0 as f64, 4.0, true, 128.0, true),
        "max_shots",
    );
    known.bad_if(!inside(settings.1, 0.0, false, 1.0, false), "floor");
    known.bad_if(!inside(settings.2, 0.0, false, 1.0, true), "profile_tol");
    known.storage = out.len() != xs.len() || xs.is_empty();
    let grid_fine = xs.iter().all(|x| x.is_finite())
        && xs.windows(2).all(|w| w[0] <= w[1])
        && xs.first().is_none_or(|&x| x >= problem.x_start())
        && xs.last().is_none_or(|&x| x <= problem.x_end());
    known.bad_if(!grid_fine, "xs");
    spec.judge::<f64>(problem.x_probe() - problem.x_start(), &mut known, false);
    judge(&r, &known)?;
    let Ok(sol) = r else {
        return Ok(());
    };
    let hc = problem.flow().critical_depth();
    prop_assert!(
        sol.upstream_depth.is_finite() && sol.upstream_depth > hc,
        "upstream depth {} (h_c {hc})",
        sol.upstream_depth
    );
    let (lo, hi) = sol.bracket;
    prop_assert!(
        lo.is_finite() && hi.is_finite() && lo <= hi,
        "bracket {lo}, {hi}"
    );
    prop_assert_eq!(sol.upstream_depth, lo);
    prop_assert_eq!(sol.residual, hi - lo);
    prop_assert!(!sol.shots.is_empty() && sol.shots.len() <= settings.0 as usize);
    prop_assert!(point_finite(&sol.crest), "crest {:?}", sol.crest);
    prop_assert!(sol.valid <= out.len());
    prop_assert!(sol.x_valid.is_finite());
    for p in &out[..sol.valid] {
        prop_assert!(point_finite(p), "non-finite point {p:?}");
        prop_assert_eq!(p.eta, p.zb + p.h);
    }
    Ok(())
}

/// One shot (valid settings: see `shoot_validates_its_settings` for invalid ones): h0 must be in
/// (0, 1e6]; a shot reports its own h0 and ends between x_start and the probe end.
fn shoot_case(h: &HumpSpec, h0: f64, floor: f64, spec: &Spec) -> R {
    let Some(problem) = build_hump::<f64>(h)? else {
        return Ok(());
    };
    let settings = Shooting {
        floor,
        ..Shooting::default()
    };
    let method = spec.build::<f64>();
    let r = problem.shoot(&method, &settings, h0);
    let mut known = Known::default();
    known.bad_if(!inside(h0, 0.0, false, 1e6, true), "h0");
    known.bad_if(!inside(floor, 0.0, false, 1.0, false), "floor");
    spec.judge::<f64>(problem.x_probe() - problem.x_start(), &mut known, false);
    judge(&r, &known)?;
    if let Ok((shot, _)) = r {
        prop_assert_eq!(shot.h0.to_bits(), h0.to_bits());
        prop_assert!(
            shot.x_end >= problem.x_start() && shot.x_end <= problem.x_probe(),
            "shot ends at {}",
            shot.x_end
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(200))]

    #[test]
    fn boussinesq_shooting_never_fails_badly(
        h in sivakumaran_perturbed(),
        n in 0usize..8,
        kind in prop_oneof![6 => Just(0u8), 1 => 1u8..5],
        delta in len_delta(),
        settings in shooting_spec(),
        spec in hump_method(),
    ) {
        boussinesq_case(&h, n, kind, delta, settings, &spec)?;
    }

    #[test]
    fn one_shot(
        h in sivakumaran_perturbed(),
        h0 in prop_oneof![4 => 0.05..1.0f64, 1 => any_f64()],
        floor in prop_oneof![4 => Just(0.1), 1 => 0.01..0.99f64],
        spec in prop_oneof![
            4 => Just(Spec::Dopri { rtol: 1e-6, atol: 1e-8, h_max: f64::MAX, h_init: None, max_steps: 200_000 }),
            1 => Just(Spec::Rk4 { step: 2e-3, max_steps: 1_000_000 }),
        ],
    ) {
        shoot_case(&h, h0, floor, &spec)?;
    }
}

// ---------------------------------------------------------------------------------------------
// The ODE driver: integrate with an arbitrary test system
// ---------------------------------------------------------------------------------------------

/// y₁′ = r y₁, y₂′ = 1, so y₁ = y₁(x0) e^(r (x − x0)) and y₂ = y₂(x0) + x − x0, except where
/// the system is broken on purpose: singular (`None`) for y₁ < `none_below`, NaN for
/// x > `nan_beyond`, infinite for x < `inf_below`; the event 7 for y₁ > `event_above`.
#[derive(Debug, Clone, Copy)]
struct Wild<T> {
    rate: T,
    none_below: T,
    nan_beyond: T,
    inf_below: T,
    event_above: T,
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
#[allow(clippy::too_many_arguments)]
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

// ---------------------------------------------------------------------------------------------
// Method settings: validated by every call that takes a method
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Explicit regression cases: the classic traps
// ---------------------------------------------------------------------------------------------

/// The name of an `InvalidParameter` error (its valid range non-empty); panics on anything else.
fn invalid_name<X: std::fmt::Debug>(r: Result<X, Error>) -> &'static str {
    match r {
        Err(Error::InvalidParameter { name, valid, .. }) => {
            assert!(!name.is_empty() && !valid.is_empty());
            name
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn dopri<T: Real>(rtol: f64, atol: f64) -> DormandPrince<T> {
    DormandPrince::new(T::from_f64(rtol), T::from_f64(atol))
}

fn paper_wave<T: Real>() -> SolitaryWave<T> {
    SolitaryWave::new(T::from_f64(1.5), T::ONE, T::from_f64(3.0)).unwrap()
}

fn paper_overfall<T: Real>() -> Overfall<T> {
    let c = T::from_f64;
    Overfall::new(T::ONE, c(3.0), c(-3.5), c(0.958)).unwrap()
}

fn sivakumaran<T: Real>() -> HumpProblem<T, GaussianHump<T>> {
    let c = T::from_f64;
    let flow = SteadyFlow::new(c(0.11197), c(G), T::ONE, c(3.0)).unwrap();
    HumpProblem::new(flow, GaussianHump::sivakumaran(), c(-1.0852), c(1.0852)).unwrap()
}

fn nan_everywhere<T: Real>() {
    let c = T::from_f64;
    let n = c(f64::NAN);
    assert_eq!(
        invalid_name(EarthPressure::from_angles(n, c(0.3))),
        "phi_int"
    );
    assert_eq!(
        invalid_name(EarthPressure::from_angles(c(0.5), n)),
        "phi_bed"
    );
    assert_eq!(invalid_name(EarthPressure::from_angles(n, n)), "phi_int");
    assert_eq!(invalid_name(k_equal_friction(n)), "phi");
    assert_eq!(invalid_name(check_k(n)), "k");
    assert_eq!(invalid_name(GaussianHump::new(n, c(0.24))), "amplitude");
    assert_eq!(invalid_name(GaussianHump::new(c(0.2), n)), "sigma");

    let flow = [c(0.11197), c(G), T::ONE, c(3.0)];
    for (i, name) in ["q", "g", "k", "alpha"].into_iter().enumerate() {
        let mut a = flow;
        a[i] = n;
        assert_eq!(invalid_name(SteadyFlow::new(a[0], a[1], a[2], a[3])), name);
    }
    let wave = [c(1.5), T::ONE, c(3.0)];
    for (i, name) in ["froude", "k", "alpha"].into_iter().enumerate() {
        let mut a = wave;
        a[i] = n;
        assert_eq!(invalid_name(SolitaryWave::new(a[0], a[1], a[2])), name);
    }
    let fall = [T::ONE, c(3.0), c(-3.5), c(0.958)];
    for (i, name) in ["k", "alpha", "bc_s", "bc_y"].into_iter().enumerate() {
        let mut a = fall;
        a[i] = n;
        assert_eq!(invalid_name(Overfall::new(a[0], a[1], a[2], a[3])), name);
    }
    let p = sivakumaran::<T>();
    let (flow, bed) = (*p.flow(), *p.bed());
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, n, c(1.0))),
        "x_start"
    );
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, c(-1.0), n)),
        "x_end"
    );

    // Grids with a NaN first, in the middle and last.
    let m = dopri::<T>(1e-6, 1e-8);
    for at in 0..3 {
        let mut chi = [T::ZERO, c(1.0), c(2.0)];
        chi[at] = n;
        let mut y = [T::ZERO; 3];
        let name = invalid_name(paper_wave::<T>().profile(&m, &chi, &mut y));
        assert!(
            ["chi", "xs"].contains(&name),
            "chi {chi:?}: error names {name:?}"
        );
        let mut s = [c(-3.5), c(-2.0), c(0.0)];
        s[at] = n;
        let name = invalid_name(paper_overfall::<T>().profile(&m, &s, &mut y));
        assert!(["s", "xs"].contains(&name), "s {s:?}: error names {name:?}");
    }
    // NaN in every setting of the methods.
    let chi = [T::ZERO, c(1.0), c(2.0)];
    let mut y = [T::ZERO; 3];
    let wave = paper_wave::<T>();
    let name = invalid_name(wave.profile(&Rk4::new(n), &chi, &mut y));
    assert_eq!(name, "step");
    let settings: [(DormandPrince<T>, &str); 4] = [
        (DormandPrince { rtol: n, ..m }, "rtol"),
        (DormandPrince { atol: n, ..m }, "atol"),
        (DormandPrince { h_max: n, ..m }, "h_max"),
        (
            DormandPrince {
                h_init: Some(n),
                ..m
            },
            "h_init",
        ),
    ];
    for (method, name) in settings {
        assert_eq!(invalid_name(wave.profile(&method, &chi, &mut y)), name);
    }
    // integrate: every argument.
    let sys = Wild {
        rate: -T::ONE,
        none_below: c(f64::NEG_INFINITY),
        nan_beyond: c(f64::INFINITY),
        inf_below: c(f64::NEG_INFINITY),
        event_above: c(f64::INFINITY),
    };
    let y0 = State::<T, 2>::new(T::ONE, T::ZERO);
    let xs = [T::ZERO, T::ONE];
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 2];
    let call = |x0: T, y0: State<T, 2>, x_end: T, xs: &[T], ys: &mut [State<T, 2>]| {
        integrate(&m, &sys, x0, y0, x_end, xs, ys).map(|r| r.stop)
    };
    assert_eq!(invalid_name(call(n, y0, T::ONE, &xs, &mut ys)), "x0");
    assert_eq!(invalid_name(call(T::ZERO, y0, n, &xs, &mut ys)), "x_end");
    let y0n = State::<T, 2>::new(n, T::ZERO);
    assert_eq!(invalid_name(call(T::ZERO, y0n, T::ONE, &xs, &mut ys)), "y0");
    let y0n = State::<T, 2>::new(T::ZERO, n);
    assert_eq!(invalid_name(call(T::ZERO, y0n, T::ONE, &xs, &mut ys)), "y0");
    assert_eq!(
        invalid_name(call(T::ZERO, y0, T::ONE, &[n, T::ONE], &mut ys)),
        "xs"
    );
    assert_eq!(
        invalid_name(call(T::ZERO, y0, T::ONE, &[T::ZERO, n], &mut ys)),
        "xs"
    );

    // The hump solvers.
    let mut out = [HumpPoint::<T>::default(); 2];
    assert_eq!(
        invalid_name(p.solve_saint_venant(&[n, T::ZERO], &mut out)),
        "xs"
    );
    assert_eq!(
        invalid_name(p.solve_saint_venant(&[T::ZERO, n], &mut out)),
        "xs"
    );
    assert_eq!(invalid_name(p.shoot(&m, &Shooting::default(), n)), "h0");
    let floor = Shooting {
        floor: n,
        ..Shooting::default()
    };
    assert_eq!(
        invalid_name(p.solve_boussinesq(&m, &floor, &[T::ZERO], &mut out[..1])),
        "floor"
    );
    let tol = Shooting {
        profile_tol: n,
        ..Shooting::default()
    };
    assert_eq!(
        invalid_name(p.solve_boussinesq(&m, &tol, &[T::ZERO], &mut out[..1])),
        "profile_tol"
    );

    // Roots of NaN are 0, as documented.
    for k in 2..=8 {
        assert_eq!(nth_root(n, k).to_f64(), 0.0);
    }
    assert_eq!(Real::cbrt(n).to_f64(), 0.0);
    assert_eq!(Real::fifth_root(n).to_f64(), 0.0);
}

#[test]
fn nan_in_every_position_is_an_error_naming_it() {
    nan_everywhere::<f64>();
    nan_everywhere::<f32>();
}

#[test]
fn nan_in_the_boussinesq_grid_is_an_error_naming_it() {
    // The first abscissa NaN passes the range test (every comparison with NaN is false); the
    // grid must still be rejected, wherever the NaN is.
    let p = sivakumaran::<f64>();
    let m = dopri::<f64>(1e-6, 1e-8);
    for xs in [
        [f64::NAN, 0.0, 1.0],
        [-1.0, f64::NAN, 1.0],
        [-1.0, 0.0, f64::NAN],
    ] {
        let mut out = [HumpPoint::<f64>::default(); 3];
        let name = invalid_name(p.solve_boussinesq(&m, &Shooting::default(), &xs, &mut out));
        assert_eq!(name, "xs", "{xs:?}");
        // Also when the shooting itself fails (a step budget of 10): the grid is an input and is
        // checked before any work, not reported as "no solution".
        let short = DormandPrince { max_steps: 10, ..m };
        let name = invalid_name(p.solve_boussinesq(&short, &Shooting::default(), &xs, &mut out));
        assert_eq!(name, "xs", "{xs:?} with a step budget of 10");
    }
}

fn negative_zero<T: Real>() {
    let c = T::from_f64;
    let z = c(-0.0);
    // −0 is 0: valid where 0 is, invalid where 0 is.
    assert_eq!(k_equal_friction(z).unwrap().to_f64(), 1.0);
    let ep = EarthPressure::from_angles(c(0.5), z).unwrap();
    let s = 0.5f64.sin();
    let tol = 1e3 * T::EPSILON.to_f64();
    // φ_bed = 0: Rankine, K_act = (1 − sin φ)/(1 + sin φ) and K_pas its inverse.
    assert!(
        rel(ep.active.to_f64(), (1.0 - s) / (1.0 + s)) < tol,
        "{ep:?}"
    );
    assert!(
        rel(ep.passive.to_f64(), (1.0 + s) / (1.0 - s)) < tol,
        "{ep:?}"
    );
    assert_eq!(invalid_name(EarthPressure::from_angles(z, z)), "phi_int");
    assert_eq!(invalid_name(check_k(z)), "k");
    let flat = GaussianHump::new(z, c(0.24)).unwrap();
    assert_eq!(flat.at(T::ZERO).zb.to_f64(), 0.0);
    assert_eq!(invalid_name(GaussianHump::new(c(0.2), z)), "sigma");
    assert_eq!(invalid_name(SteadyFlow::new(z, c(G), T::ONE, c(3.0))), "q");
    assert_eq!(
        invalid_name(SteadyFlow::new(c(0.1), z, T::ONE, c(3.0))),
        "g"
    );
    assert_eq!(invalid_name(SteadyFlow::new(c(0.1), c(G), z, c(3.0))), "k");
    assert_eq!(
        invalid_name(SteadyFlow::new(c(0.1), c(G), T::ONE, z)),
        "alpha"
    );
    assert_eq!(invalid_name(SolitaryWave::new(z, T::ONE, c(3.0))), "froude");
    // χ = −0 is the crest.
    let wave = paper_wave::<T>();
    let mut y = [T::ZERO; 2];
    wave.profile(&dopri::<T>(1e-6, 1e-8), &[z, T::ONE], &mut y)
        .unwrap();
    let eps = T::EPSILON.to_f64();
    assert!((y[0] - wave.crest()).to_f64().abs() <= 8.0 * eps * wave.crest().to_f64());
    // ς_bc = −0 is a boundary point like any other; y_bc = −0 is not a depth.
    assert!(Overfall::new(T::ONE, c(3.0), z, c(0.958)).is_ok());
    assert_eq!(
        invalid_name(Overfall::new(T::ONE, c(3.0), c(-3.5), z)),
        "bc_y"
    );
    // The crest of the hump is at 0: x_start = −0 is not upstream of it, x_end = −0 not downstream.
    let p = sivakumaran::<T>();
    let (flow, bed) = (*p.flow(), *p.bed());
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, z, c(1.0))),
        "x_start"
    );
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, c(-1.0), z)),
        "x_end"
    );
    let chi = [T::ZERO, T::ONE];
    assert_eq!(
        invalid_name(wave.profile(&Rk4::new(z), &chi, &mut y)),
        "step"
    );
    let m = dopri::<T>(1e-6, 1e-8);
    let settings: [(DormandPrince<T>, &str); 4] = [
        (DormandPrince { rtol: z, ..m }, "rtol"),
        (DormandPrince { atol: z, ..m }, "atol"),
        (DormandPrince { h_max: z, ..m }, "h_max"),
        (
            DormandPrince {
                h_init: Some(z),
                ..m
            },
            "h_init",
        ),
    ];
    for (method, name) in settings {
        assert_eq!(invalid_name(wave.profile(&method, &chi, &mut y)), name);
    }
    // An interval from −0 to +0 is empty: the output at 0 is the initial state.
    let sys = Wild {
        rate: -T::ONE,
        none_below: c(f64::NEG_INFINITY),
        nan_beyond: c(f64::INFINITY),
        inf_below: c(f64::NEG_INFINITY),
        event_above: c(f64::INFINITY),
    };
    let y0 = State::<T, 2>::new(T::ONE, T::ZERO);
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 1];
    let run = integrate(&m, &sys, z, y0, T::ZERO, &[T::ZERO], &mut ys).unwrap();
    assert!(run.reached());
    assert_eq!(run.written, 1);
    assert_eq!(ys[0], y0);
    for k in 2..=8 {
        assert_eq!(nth_root(z, k).to_f64(), 0.0);
    }
}

#[test]
fn negative_zero_is_zero() {
    negative_zero::<f64>();
    negative_zero::<f32>();
}

/// A call that must either reject `name` or give a usable result, checked by `ok`.
fn rejected_or<X: std::fmt::Debug>(
    what: &str,
    r: Result<X, Error>,
    name: &str,
    ok: impl FnOnce(X) -> Result<(), String>,
) -> Result<(), String> {
    match r {
        Err(Error::InvalidParameter { name: n, .. }) if n == name => Ok(()),
        Err(e) => Err(format!(
            "{what}: expected Ok or an error naming {name}, got {e:?}"
        )),
        Ok(x) => ok(x).map_err(|m| format!("{what}: {m}")),
    }
}

/// A profile result is usable: Ok with finite depths, or a reason why there is no profile.
fn usable_profile<T: Real>(r: Result<(), Error>, y: &[T]) -> Result<(), String> {
    match r {
        Ok(()) if finite(y) => Ok(()),
        Ok(()) => Err(format!("non-finite depths {y:?}")),
        Err(Error::NoSolution(_)) => Ok(()),
        Err(e) => Err(format!(
            "the profile of a validated problem failed with {e:?}"
        )),
    }
}

/// The smallest positive values of the scalar: accepted parameters must give finite results
/// (or be rejected by the constructor, naming them).
fn subnormal<T: Real>(tiny: f64) -> Vec<String> {
    let c = T::from_f64;
    let t = c(tiny);
    assert!(t > T::ZERO, "{tiny} is zero in {}", T::NAME);
    let mut failures = Vec::new();
    let mut record = |r: Result<(), String>| {
        if let Err(m) = r {
            failures.push(format!("{} {tiny:e}: {m}", T::NAME));
        }
    };
    let m = dopri::<T>(1e-6, 1e-8);
    let chi: Vec<T> = (0..5).map(|i| c(i as f64)).collect();
    let s: Vec<T> = (0..8).map(|i| c(-3.5 + 0.5 * i as f64)).collect();

    let k = k_equal_friction(t).unwrap().to_f64();
    record(if k.is_finite() && k >= 1.0 {
        Ok(())
    } else {
        Err(format!("K = {k}"))
    });
    let ep = EarthPressure::from_angles(t, T::ZERO).unwrap();
    record(if finite(&[ep.active, ep.passive]) && ep.active > T::ZERO {
        Ok(())
    } else {
        Err(format!("{ep:?}"))
    });
    // Tiny K is outside limits::K (1e-4 and up): rejected, naming k.
    assert_eq!(invalid_name(check_k(t)), "k");

    // Tiny K in the solitary wave: the crest F0²/K.
    record(rejected_or(
        "solitary, tiny K",
        SolitaryWave::new(c(1.5), t, c(3.0)),
        "k",
        |w| {
            let mut y = vec![T::ZERO; chi.len()];
            if !w.crest().is_finite() {
                return Err(format!("crest {:?}", w.crest()));
            }
            usable_profile(w.profile(&m, &chi, &mut y).map(|_| ()), &y)
        },
    ));
    // Tiny α in the solitary wave: λ = 3K/α.
    record(rejected_or(
        "solitary, tiny alpha",
        SolitaryWave::new(c(1.5), T::ONE, t),
        "alpha",
        |w| {
            if !(w.lambda().is_finite() && w.length_scale().is_finite()) {
                return Err(format!("lambda {:?}", w.lambda()));
            }
            let mut y = vec![T::ZERO; chi.len()];
            usable_profile(w.profile(&m, &chi, &mut y).map(|_| ()), &y)
        },
    ));
    // Tiny K and α in the overfall.
    for (name, k, a) in [("k", t, c(3.0)), ("alpha", T::ONE, t)] {
        let r = Overfall::new(k, a, c(-3.5), c(0.958));
        record(rejected_or(
            &format!("overfall, tiny {name}"),
            r,
            name,
            |f| {
                let mut y = vec![T::ZERO; s.len()];
                usable_profile(f.profile(&m, &s, &mut y).map(|_| ()), &y)
            },
        ));
    }
    // Tiny q, g in a flow: the critical depth (q²/(K g))^(1/3) is positive and representable.
    for (name, q, g) in [("q", t, c(G)), ("g", c(0.11197), t)] {
        let r = SteadyFlow::new(q, g, T::ONE, c(3.0));
        record(rejected_or(&format!("flow, tiny {name}"), r, name, |f| {
            let hc = f.critical_depth();
            if hc.is_finite() && hc > T::ZERO {
                Ok(())
            } else {
                Err(format!("critical depth {hc:?}"))
            }
        }));
    }
    // Tiny σ in the hump: z_bxx = −a/σ² at the crest.
    record(rejected_or(
        "hump, tiny sigma",
        GaussianHump::new(c(0.2), t),
        "sigma",
        |b| {
            let p = b.at(T::ZERO);
            if finite(&[p.zb, p.zbx, p.zbxx]) {
                Ok(())
            } else {
                Err(format!("at(0) = {p:?}"))
            }
        },
    ));
    // Tiny tolerances and steps: rejected, or a usable profile.
    let wave = paper_wave::<T>();
    let mut y = vec![T::ZERO; chi.len()];
    record(match wave.profile(&dopri::<T>(1e-6, tiny), &chi, &mut y) {
        Err(Error::InvalidParameter { name: "atol", .. }) => Ok(()),
        r => usable_profile(r.map(|_| ()), &y),
    });
    assert_eq!(
        invalid_name(wave.profile(&dopri::<T>(tiny, 1e-8), &chi, &mut y)),
        "rtol"
    );
    assert_eq!(
        invalid_name(wave.profile(&Rk4::new(t), &chi, &mut y)),
        "step"
    );
    for k in 2..=8 {
        let r = nth_root(t, k).to_f64();
        record(if r.is_finite() && r > 0.0 {
            Ok(())
        } else {
            Err(format!("nth_root(tiny, {k}) = {r}"))
        });
    }
    failures
}

#[test]
fn subnormal_parameters_are_rejected_or_give_finite_results() {
    let mut failures = Vec::new();
    for tiny in [5e-324, 1e-310, 1e-200] {
        failures.extend(subnormal::<f64>(tiny));
    }
    for tiny in [1.4e-45, 1e-40] {
        failures.extend(subnormal::<f32>(tiny));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_step_larger_than_the_interval() {
    // RK4 with a step of 10 over χ in [0, 4]: one step; the result is coarse but a result.
    let wave = paper_wave::<f64>();
    let chi: Vec<f64> = (0..9).map(|i| 0.5 * i as f64).collect();
    let mut y = vec![0.0; chi.len()];
    usable_profile(wave.profile(&Rk4::new(10.0), &chi, &mut y).map(|_| ()), &y).unwrap();
    // Dormand-Prince starting with (or allowed) a step of 100: clamped to the interval, and the
    // error control still meets the tolerance. Eq. (66) for K = 1, α = 3, F0 = 1.5 is
    // y = 1 + 1.25 sech²(χ) (eq. 67); with rtol 1e-10 the error, amplified at most e⁴ ≈ 55 along
    // the saddle at y = 1, is ≲ 1e-8, so 1e-6 is safe.
    for m in [
        DormandPrince {
            h_init: Some(100.0),
            ..dopri::<f64>(1e-10, 1e-12)
        },
        DormandPrince {
            h_max: 100.0,
            ..dopri::<f64>(1e-10, 1e-12)
        },
    ] {
        wave.profile(&m, &chi, &mut y).unwrap();
        for (c, v) in chi.iter().zip(&y) {
            let exact = talus_kernel::exact::solitary(1.5, 1.0, 3.0, *c);
            assert!((v - exact).abs() < 1e-6, "chi {c}: {v} vs {exact}");
        }
    }
    // One RK4 step on y' = r y is the Taylor polynomial of degree 4 of e^(r h), exactly.
    let sys = Wild {
        rate: -0.7,
        none_below: f64::NEG_INFINITY,
        nan_beyond: f64::INFINITY,
        inf_below: f64::NEG_INFINITY,
        event_above: f64::INFINITY,
    };
    let mut ys = [State::<f64, 2>::zeros(); 1];
    let run = integrate(
        &Rk4::new(100.0),
        &sys,
        0.0,
        State::<f64, 2>::new(1.0, 0.0),
        1.0,
        &[1.0],
        &mut ys,
    )
    .unwrap();
    assert!(run.reached());
    assert_eq!(run.steps, 1);
    let z: f64 = -0.7;
    let taylor = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
    assert!((ys[0].x - taylor).abs() < 1e-15, "{} vs {taylor}", ys[0].x);
    assert!((ys[0].y - 1.0).abs() < 1e-15);
    // The overfall with one RK4 step of 1000 over [−3.5, 0].
    let fall = paper_overfall::<f64>();
    let s = [-3.5, -2.0, 0.0];
    let mut y = [0.0; 3];
    usable_profile(fall.profile(&Rk4::new(1e3), &s, &mut y).map(|_| ()), &y).unwrap();
}

fn tolerance_floor<T: Real>() {
    // DormandPrince documents rtol in [4 ε, 0.1].
    let eps = T::EPSILON.to_f64();
    let wave = paper_wave::<T>();
    let chi = [T::ZERO, T::from_f64(0.25), T::from_f64(0.5)];
    let mut y = [T::ZERO; 3];
    let four = T::from_f64(4.0 * eps);
    let m = DormandPrince::new(four, T::from_f64(1e-8));
    wave.profile(&m, &chi, &mut y).unwrap();
    assert!(finite(&y));
    for rtol in [3.9 * eps, 2.0 * eps, eps, 0.0] {
        let m = DormandPrince::new(T::from_f64(rtol), T::from_f64(1e-8));
        assert_eq!(
            invalid_name(wave.profile(&m, &chi, &mut y)),
            "rtol",
            "rtol {rtol:e}"
        );
    }
    let below = DormandPrince::new(T::from_f64((4.0 * eps).next_down()), T::from_f64(1e-8));
    if T::from_f64((4.0 * eps).next_down()) < four {
        assert_eq!(invalid_name(wave.profile(&below, &chi, &mut y)), "rtol");
    }
    // The bounds are compared in T: the f32 nearest to 0.1 is valid, the next one above it not.
    let above = DormandPrince::new(T::from_f64(0.1f64.next_up()), T::from_f64(1e-8));
    if T::from_f64(0.1f64.next_up()) > T::from_f64(0.1) {
        assert_eq!(invalid_name(wave.profile(&above, &chi, &mut y)), "rtol");
    }
}

#[test]
fn tolerance_below_four_epsilon_is_rejected() {
    tolerance_floor::<f64>();
    tolerance_floor::<f32>();
}

fn chi_below_zero<T: Real>() {
    let c = T::from_f64;
    let wave = paper_wave::<T>();
    let m = dopri::<T>(1e-6, 1e-8);
    let mut y = [T::ZERO; 3];
    for start in [-1e-300, -5e-324, -1.4e-45, -1e-9, -1.0] {
        let chi = [c(start), c(0.5), c(1.0)];
        if chi[0] == T::ZERO {
            continue; // flushed to −0 in this scalar: the crest
        }
        assert_eq!(
            invalid_name(wave.profile(&m, &chi, &mut y)),
            "chi",
            "start {start:e}"
        );
    }
    // Negative χ after a start at the crest: the documentation asks for chi ≥ 0 and states the
    // symmetry y(−χ) = y(χ). Either the grid is rejected (naming it), or the profile is the
    // mirror image; never "no solution" (the wave exists there). Both runs meet rtol 1e-6: the
    // mirror agrees to 1e-5 of the crest.
    let mut back = [T::ZERO; 3];
    match wave.profile(&m, &[T::ZERO, c(-0.5), c(-1.0)], &mut back) {
        Err(Error::InvalidParameter { name, .. }) => {
            assert!(["chi", "xs"].contains(&name), "{name}")
        }
        Ok(_) => {
            wave.profile(&m, &[T::ZERO, c(0.5), c(1.0)], &mut y)
                .unwrap();
            for (a, b) in back.iter().zip(&y) {
                let d = (a.to_f64() - b.to_f64()).abs();
                assert!(d <= 1e-5 * wave.crest().to_f64(), "{a:?} vs {b:?}");
            }
        }
        Err(e) => panic!("negative chi: {e:?}"),
    }
}

#[test]
fn chi_grid_starting_below_zero_is_rejected() {
    chi_below_zero::<f64>();
    chi_below_zero::<f32>();
}

fn bc_y_limits<T: Real>() {
    let c = T::from_f64;
    let m = dopri::<T>(1e-6, 1e-8);
    let s: Vec<T> = (0..8).map(|i| c(-3.5 + 0.5 * i as f64)).collect();
    let fall = |k: T, y: T| Overfall::new(k, c(3.0), c(-3.5), y);
    // y = 1: the depth must be below critical, for every K.
    for k in [0.6, 1.0, 1.25, 3.0] {
        assert_eq!(invalid_name(fall(c(k), T::ONE)), "bc_y", "K {k}");
    }
    // y = 1/K for K > 1: 1 − K y must be positive. Where K·(1/K) rounds to 1 it is exactly
    // the limit; where it does not, the test decides with the same product.
    for k in [1.25, 3.0, 7.0, 1.1] {
        let (kt, inv) = (c(k), T::ONE / c(k));
        let r = fall(kt, inv);
        if T::ONE - kt * inv > T::ZERO {
            assert!(r.is_ok(), "K {k}, y = 1/K: {r:?}");
        } else {
            assert_eq!(invalid_name(r), "bc_y", "K {k}");
        }
    }
    // Just inside the limits: valid, and the profile is a profile or a reason.
    let just_below_one = T::ONE - T::EPSILON;
    for (k, y) in [(T::ONE, just_below_one), (c(0.6), just_below_one)] {
        let f = fall(k, y).unwrap();
        let mut out = vec![T::ZERO; s.len()];
        usable_profile(f.profile(&m, &s, &mut out).map(|_| ()), &out).unwrap();
        assert!((out[0] - y).to_f64().abs() <= 32.0 * T::EPSILON.to_f64() / k.to_f64());
    }
    let k3 = c(3.0);
    let mut y = T::ONE / k3;
    while !(T::ONE - k3 * y > T::ZERO) {
        y -= T::EPSILON * y;
    }
    let f = fall(k3, y).unwrap();
    let mut out = vec![T::ZERO; s.len()];
    usable_profile(f.profile(&m, &s, &mut out).map(|_| ()), &out).unwrap();
}

#[test]
fn bc_y_at_exactly_one_or_one_over_k() {
    bc_y_limits::<f64>();
    bc_y_limits::<f32>();
}

fn solitary_existence_limits<T: Real>() {
    let c = T::from_f64;
    let a = c(3.0);
    let no_wave = |r: Result<SolitaryWave<T>, Error>| {
        matches!(r, Err(Error::NoSolution(NoSolution::NoSolitaryWave { .. })))
    };
    // F0 = 1: no wave; the next number above 1 with K = 1: a wave (F0² > 1 in T).
    assert!(no_wave(SolitaryWave::new(T::ONE, T::ONE, a)));
    let f = T::ONE + T::EPSILON;
    assert_eq!(no_wave(SolitaryWave::new(f, T::ONE, a)), !(f * f > T::ONE));
    // F0² = K exactly: no wave; K just below F0²: a wave.
    let f = c(1.2);
    assert!(no_wave(SolitaryWave::new(f, f * f, a)));
    let k = f * f * (T::ONE - T::EPSILON);
    assert!(SolitaryWave::new(f, k, a).is_ok());
    // F0 > 1 but F0² < K (the paper's Figure 3 regime needs F0² > K = 1.667).
    assert!(no_wave(SolitaryWave::new(c(1.2), c(1.667), a)));
    assert!(no_wave(SolitaryWave::new(c(0.9), c(0.5), a)));
}

#[test]
fn no_solitary_wave_exactly_at_the_limits() {
    solitary_existence_limits::<f64>();
    solitary_existence_limits::<f32>();
}

#[test]
fn shoot_validates_its_settings() {
    // Shooting documents 0 < floor < 1; `shoot` takes the settings and must reject a bad floor as
    // `solve_boussinesq` does, whatever h0 (a floor of 0 never detects a collapse; NaN makes
    // every shot collapse at once).
    let p = sivakumaran::<f64>();
    let m = dopri::<f64>(1e-6, 1e-8);
    for floor in [0.0, 1.0, -0.1, f64::NAN, f64::INFINITY] {
        let settings = Shooting {
            floor,
            ..Shooting::default()
        };
        for h0 in [0.2, 0.35, 0.5] {
            let r = p.shoot(&m, &settings, h0);
            assert!(
                matches!(r, Err(Error::InvalidParameter { name: "floor", .. })),
                "floor {floor}, h0 {h0}: {r:?}"
            );
        }
    }
}

fn small_atol_from_the_crest<T: Real>(atol: f64) {
    // rtol 1e-6 (the command line's f32 default) and a small atol are both valid; the wave
    // exists. The starting-step heuristic must not propose a first step below the driver's
    // minimum (16 ε max(|x|, 1)), which ends the profile at χ = 0 with StepSizeUnderflow: the
    // slope component starts at 0, so its error scale is atol alone.
    let wave = paper_wave::<T>();
    let chi = [0.0, 0.25, 0.5].map(T::from_f64);
    let mut y = [T::ZERO; 3];
    let r = wave.profile(&dopri::<T>(1e-6, atol), &chi, &mut y);
    assert!(r.is_ok(), "{} atol {atol:e}: {r:?}", T::NAME);
    for (c, v) in chi.iter().zip(&y) {
        // Eq. (67): y = 1 + 1.25 sech²(χ) for F0 = 1.5, α = 3; rtol 1e-6 over χ ≤ 0.5: 1e-4.
        let exact = talus_kernel::exact::solitary_k1(1.5, 3.0, c.to_f64());
        assert!(
            (v.to_f64() - exact).abs() < 1e-4,
            "chi {c:?}: {v:?} vs {exact}"
        );
    }
}

#[test]
fn dormand_prince_with_a_small_atol_leaves_the_crest() {
    small_atol_from_the_crest::<f32>(1e-12);
    small_atol_from_the_crest::<f64>(1e-30);
}

#[test]
fn f32_rk4_reaches_the_end_of_its_interval() {
    // RK4 divides [0, 1] into ceil(1/step) equal steps; in f32 the sum of the steps falls short of
    // the end by a few units in the last place, and the remaining sliver (≈ 1.8e-6) is below the
    // driver's minimum step (16 ε ≈ 1.9e-6), so the profile "ends" at χ = 0.999998. A fixed-step
    // method must land on the end of its interval.
    let wave = paper_wave::<f32>();
    let mut y = [0.0f32; 2];
    for step in [1.001e-4f32, 1.046e-4] {
        let r = wave.profile(&Rk4::new(step), &[0.0, 1.0], &mut y);
        assert!(r.is_ok(), "step {step}: {r:?}");
        // Eq. (67) at χ = 1; RK4 with h ≈ 1e-4 in f32 is limited by round-off: 1e-4.
        let exact = talus_kernel::exact::solitary_k1(1.5, 3.0, 1.0);
        assert!((y[1] as f64 - exact).abs() < 1e-4, "{} vs {exact}", y[1]);
    }
}

#[test]
fn boussinesq_with_valid_tolerances_never_reports_an_input_error() {
    // atol 1e-30 is valid. With it every shot stops at once (StepSizeUnderflow, see
    // `dormand_prince_with_a_small_atol_leaves_the_crest`) and counts as Low, and the bracket
    // grows by 1.25 a shot until h0 leaves (0, 1e6] m: the call then fails with
    // InvalidParameter { name: "h0" } (the command line says "invalid --h0", a flag that does not
    // exist). A valid call must give the solution, which does not depend on atol beyond the
    // tolerance: compare with rtol 1e-8, atol 1e-10 (agreement to 1e-6 m).
    let p = sivakumaran::<f64>();
    let xs: Vec<f64> = (0..5).map(|i| -1.0852 + 0.5 * i as f64).collect();
    let mut out = vec![HumpPoint::<f64>::default(); xs.len()];
    let reference = p
        .solve_boussinesq(
            &dopri::<f64>(1e-8, 1e-10),
            &Shooting::default(),
            &xs,
            &mut out,
        )
        .unwrap();
    let r = p.solve_boussinesq(
        &dopri::<f64>(1e-8, 1e-30),
        &Shooting::default(),
        &xs,
        &mut out,
    );
    match r {
        Ok(sol) => assert!(
            (sol.upstream_depth - reference.upstream_depth).abs() < 1e-6,
            "{} vs {}",
            sol.upstream_depth,
            reference.upstream_depth
        ),
        Err(e) => panic!("valid settings gave {e:?}"),
    }
}

fn first_step_with_a_small_atol<T: Real>(atol: f64) {
    // The oscillator y1' = y2, y2' = −y1 from (1, 0): the second component starts at 0, so its
    // error scale in Hairer's starting-step heuristic is atol alone, and the heuristic proposes
    // h ≈ 100 × 0.01 atol/rtol, far below the driver's minimum step 16 ε max(|x|, 1): the run
    // stops at x = 0 with StepSizeUnderflow. Valid tolerances must integrate a smooth system;
    // the result is (cos x, −sin x) to ≈ rtol (1e-6 over one radian: 1e-4 allowed).
    struct Oscillator;
    impl<T: Real> OdeSystem<T, 2> for Oscillator {
        type Event = ();
        fn rhs(&self, _x: T, y: &State<T, 2>) -> Option<State<T, 2>> {
            Some(State::<T, 2>::new(y.y, -y.x))
        }
    }
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 1];
    let run = integrate(
        &dopri::<T>(1e-6, atol),
        &Oscillator,
        T::ZERO,
        State::<T, 2>::new(T::ONE, T::ZERO),
        T::ONE,
        &[T::ONE],
        &mut ys,
    )
    .unwrap();
    assert!(run.reached(), "{} atol {atol:e}: {run:?}", T::NAME);
    assert!((ys[0].x.to_f64() - 1f64.cos()).abs() < 1e-4, "{:?}", ys[0]);
    assert!((ys[0].y.to_f64() + 1f64.sin()).abs() < 1e-4, "{:?}", ys[0]);
}

#[test]
fn dormand_prince_first_step_is_not_below_the_minimum_step() {
    first_step_with_a_small_atol::<f64>(1e-30);
    first_step_with_a_small_atol::<f32>(1e-12);
}

/// The case that found the blind spot of local error control (see
/// `solitary_accuracy_case`): one step 3.7 times too long is accepted at χ ≈ 0.24 because the
/// embedded estimate happens to vanish there. The error stays inside the stated bound, and a
/// neighbouring atol, which rejects that step, is 1000 times more accurate.
#[test]
fn solitary_wave_dense_output_after_a_blind_step() {
    let (f, k, a) = (2.1125786729725173, 1.3295831278899992, 4.499710514497667);
    let w = SolitaryWave::new(f, k, a).unwrap();
    let chi: Vec<f64> = (0..8).map(|i| 2.0 * f64::from(i) / 7.0).collect();
    let rtol = 2.427036492518012e-13;
    let crest = f * f / k;
    let error = |atol: f64| {
        let mut y = vec![0.0; chi.len()];
        let m = DormandPrince {
            rtol,
            atol,
            h_max: f64::MAX,
            h_init: None,
            max_steps: 200_000,
        };
        w.profile(&m, &chi, &mut y).unwrap();
        chi.iter()
            .zip(&y)
            .map(|(c, v)| (v - talus_kernel::exact::solitary(f, k, a, *c)).abs())
            .fold(0.0, f64::max)
            / (rtol * crest)
    };
    let (blind, normal) = (error(6.449375128217802e-14), error(6.4e-14));
    assert!(blind > 100.0 && blind < 1e4, "blind step: {blind} rtol");
    assert!(normal < 10.0, "normal steps: {normal} rtol");
}
