//! Solitary wave (66).

use crate::checks::{Known, alpha_invalid, finite, grid_ok, judge, k_invalid};
use crate::strategies::{
    GridSpec, RTOL_MIN_F32, RTOL_MIN_F64, Spec, alpha_param, around, grid_spec, k_param, len_delta,
    log_uniform, valid_spec, with_delta,
};
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_kernel::steady::SolitaryWave;
use talus_kernel::{Error, NoSolution, Real, limits};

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
