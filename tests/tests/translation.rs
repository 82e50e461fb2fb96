//! Translation waves against their closed forms: the solitary wave, eq. (66), against eqs. (67)
//! and (68) and the team's closed form for any K ([`exact::solitary`]); the free overfall, eq.
//! (70), against eqs. (71)-(72); the order of RK4; the earth pressure of eq. (68); and the cases
//! without a wave.
//!
//! Every truth here is a closed form evaluated in f64 by `talus_kernel::exact`, which shares no
//! code with the integrators (it is libm's cosh, log and exp of the formulas).

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use talus_host::steady::linspace;
use talus_kernel::ode::{DormandPrince, Method, Rk4};
use talus_kernel::steady::{Overfall, SolitaryWave};
use talus_kernel::{Error, NoSolution, Real, exact, material};
use talus_tests::{bisect, deg, even_step, loglog_slope, max_abs_error, max_abs_error_opt, to_f64};

/// The overfall's boundary abscissa, ς = −3.5 (Figures 4 and 5).
const BC_S: f64 = -3.5;

/// K = (1 + sin²30°)/(1 − sin²30°) = 5/3 from eq. (68), the paper's 1.667.
fn k30() -> f64 {
    material::k_equal_friction(deg(30.0)).unwrap()
}

/// The solitary-wave cases of Figures 2 and 3 that have a wave: K = 1 with F0 = 1.2, 1.5, 2.0 and
/// K = 1.667 with F0 = 1.5, 2.0 (F0 = 1.2 has F0² = 1.44 < 1.667: no wave, tested below), each with
/// α = 3 and 4.
fn solitary_cases() -> Vec<(f64, f64, f64)> {
    let mut cases = Vec::new();
    for &alpha in &[3.0, 4.0] {
        for &f in &[1.2, 1.5, 2.0] {
            cases.push((f, 1.0, alpha));
        }
        for &f in &[1.5, 2.0] {
            cases.push((f, k30(), alpha));
        }
    }
    cases
}

/// The closed form for a case: eq. (67) for K = 1, the general form (68 for φ = 30°) otherwise.
fn solitary_truth(f: f64, k: f64, alpha: f64, chi: f64) -> f64 {
    if k == 1.0 {
        exact::solitary_k1(f, alpha, chi)
    } else {
        exact::solitary(f, k, alpha, chi)
    }
}

/// Integrates the solitary wave in the scalar `T` over χ ∈ [0, 4] (201 points, spacing 0.02) and
/// returns (χ, y) in f64.
fn solitary_profile<T: Real, M: Method<T>>(
    method: &M,
    f: f64,
    k: f64,
    alpha: f64,
) -> (Vec<f64>, Vec<f64>) {
    let wave = SolitaryWave::new(T::from_f64(f), T::from_f64(k), T::from_f64(alpha)).unwrap();
    let chi = linspace::<T>(0.0, 4.0, 201);
    let mut y = vec![T::ZERO; chi.len()];
    wave.profile(method, &chi, &mut y).unwrap();
    // The profile starts at the crest, y_max = F0²/K (the paper, below eq. 68).
    assert_eq!(y[0], wave.crest());
    (to_f64(&chi), to_f64(&y))
}

/// Integrates the overfall in the scalar `T` over ς ∈ [−3.5, 0] (176 points, spacing 0.02).
fn overfall_profile<T: Real, M: Method<T>>(
    method: &M,
    k: f64,
    alpha: f64,
    bc_y: f64,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let fall = Overfall::new(
        T::from_f64(k),
        T::from_f64(alpha),
        T::from_f64(BC_S),
        T::from_f64(bc_y),
    )?;
    let s = linspace::<T>(BC_S, 0.0, 176);
    let mut y = vec![T::ZERO; s.len()];
    fall.profile(method, &s, &mut y)?;
    Ok((to_f64(&s), to_f64(&y)))
}

/// The overfall cases of Figures 4 and 5 that reach the brink: (K, α, y(−3.5)).
const OVERFALLS: [(f64, f64, f64); 5] = [
    (1.0, 3.0, 0.958),
    (1.0, 4.0, 0.958),
    (0.6, 3.0, 0.998),
    (0.75, 3.0, 0.998),
    (0.75, 4.0, 0.998),
];

/// Where the closed-form depth of the K = 0.6, α = 4 overfall reaches zero, found from
/// `exact::overfall` alone by bisection (the closed form has no real depth past its singular
/// abscissa, which lies beyond the zero; `None` counts as "past the zero").
fn overfall_zero(k: f64, alpha: f64, bc_y: f64) -> f64 {
    let past = |s: f64| exact::overfall(k, alpha, BC_S, bc_y, s).is_none_or(|y| y <= 0.0);
    assert!(!past(BC_S) && past(0.0));
    bisect(BC_S, 0.0, past)
}

/// Numbers in scientific notation, for the log.
fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|e| format!("{e:.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn f32_round(x: f64) -> f64 {
    x as f32 as f64
}

#[test]
fn solitary_f64_matches_the_closed_forms() {
    // Truth: eq. (67) for K = 1 and the closed form of eq. (66) for K = 1.667 (φ = 30°, eq. 68).
    // Bound 1e-9 (the task's). RK4's global error is C h⁴ with C ≤ 1.2e2 over these cases
    // (`rk4_is_fourth_order_on_the_solitary_wave`), so h = 1e-3 gives ≤ 1.2e-10; Dormand-Prince at
    // rtol 1e-12 (the command line's default) holds a local error of 1e-12 per step. A formulation
    // with a growing mode in the tail (the second-order form y″ = …, see the f32 test) amplifies
    // local errors by up to e^9 ≈ 1e4 at χ = 4, which the bound still admits in f64 (measured:
    // ≤ 2.6e-10 for that formulation, ≤ 7e-12 for the first-order form in s = (F0² − K y)^½).
    let rk4 = Rk4::new(1e-3);
    let dp = DormandPrince::new(1e-12, 1e-14);
    let mut worst: f64 = 0.0;
    for (f, k, alpha) in solitary_cases() {
        for (name, (chi, y)) in [
            ("rk4", solitary_profile::<f64, _>(&rk4, f, k, alpha)),
            ("dopri", solitary_profile::<f64, _>(&dp, f, k, alpha)),
        ] {
            let err = max_abs_error(&chi, &y, |c| solitary_truth(f, k, alpha, c));
            eprintln!("solitary f64 {name} F0 {f} K {k:.4} alpha {alpha}: max error {err:.2e}");
            assert!(err <= 1e-9, "{name} F0 {f} K {k} alpha {alpha}: {err:e}");
            worst = worst.max(err);
        }
    }
    eprintln!("solitary f64 worst {worst:.2e}");
}

#[test]
fn solitary_f32_matches_the_closed_forms() {
    // Truth: the closed forms evaluated at the f32-rounded F0, K and α the kernel computes with
    // (so the rounding of the inputs, ~1e-7, is not counted as an error). Bound 1e-5 (the task's):
    // about 40 ulp of y ≈ 2 in f32. RK4 h = 0.01, whose truncation error is ≤ 1.3e-6 (measured in
    // f64), so the rest is round-off; Dormand-Prince at rtol 1e-6, the command line's f32 default.
    //
    // Why the bound is demanding: the second-order form y″ = c[2(y−1)(F0²−Ky) − K(y−1)²] (the
    // kernel's formulation at commit d6fd7e2) has a growing mode e^(μχ), μ = (2c(F0²−K))^½
    // (= 2(α/3)^½ for K = 1), that the first integral (66) does not have, so f32 round-off near
    // the crest is amplified by up to e^(4μ) ≈ 1e4 (α = 4) at χ = 4. That formulation fails this
    // test for every K = 1 case (1.4e-5 to 5.5e-4) and for K = 1.667, F0 = 2, α = 4 with RK4
    // (1.9e-5), its error growing by e^(0.4μ) = 2.5 per Δχ = 0.4, and smaller steps make it worse.
    // A first-order form, which has no growing mode, holds the bound: ≤ 2.6e-6 on every case.
    let rk4 = Rk4::new(0.01f32);
    let dp = DormandPrince::new(1e-6f32, 1e-8);
    let mut failures = Vec::new();
    for (f, k, alpha) in solitary_cases() {
        for (name, (chi, y)) in [
            ("rk4", solitary_profile::<f32, _>(&rk4, f, k, alpha)),
            ("dopri", solitary_profile::<f32, _>(&dp, f, k, alpha)),
        ] {
            let (fr, kr, ar) = (f32_round(f), f32_round(k), f32_round(alpha));
            let err = max_abs_error(&chi, &y, |c| exact::solitary(fr, kr, ar, c));
            eprintln!("solitary f32 {name} F0 {f} K {k:.4} alpha {alpha}: max error {err:.2e}");
            if !(err <= 1e-5) {
                failures.push(format!("{name} F0 {f} K {k:.4} alpha {alpha}: {err:.2e}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "f32 solitary waves beyond 1e-5:\n{}",
        failures.join("\n")
    );
}

#[test]
fn rk4_is_fourth_order_on_the_solitary_wave() {
    // Truth: the closed forms; the order of classic RK4 is 4. The steps 0.02 … 0.0025 keep the
    // smallest error (≥ 2.5e-11) three orders above the f64 round-off of the profile (~1e-14), and
    // every step divides the output spacing 0.02, so the errors are at step nodes. Bound 4 ± 0.2
    // (the task's): the pre-asymptotic terms measured here shift the slope by < 0.1.
    let steps = [0.02, 0.01, 0.005, 0.0025];
    for &(f, k, alpha) in &[(1.2, 1.0, 3.0), (2.0, 1.0, 4.0), (2.0, k30(), 4.0)] {
        let errs: Vec<f64> = steps
            .iter()
            .map(|&h| {
                let (chi, y) = solitary_profile::<f64, _>(&Rk4::new(h), f, k, alpha);
                max_abs_error(&chi, &y, |c| solitary_truth(f, k, alpha, c))
            })
            .collect();
        let hs: Vec<f64> = steps.iter().map(|&h| even_step(4.0, h)).collect();
        let order = loglog_slope(&hs, &errs);
        eprintln!(
            "RK4 solitary F0 {f} K {k:.4} alpha {alpha}: errors {}, order {order:.3}",
            sci(&errs)
        );
        assert!((order - 4.0).abs() <= 0.2, "order {order}");
    }
}

#[test]
fn rk4_is_fourth_order_on_the_overfall() {
    // Truth: eq. (71) (K = 1) and eq. (72) (K = 0.6); the order of RK4 is 4, bound 4 ± 0.2 as
    // above. Three steps: at h = 0.0025 the K = 1 error (≈ 1e-13 with the first-order form in
    // s = (1 − K y)^½) is too close to the round-off floor (~1e-14), and at h = 0.04 that form is
    // not yet asymptotic for K = 1 (the error falls 80-fold to h = 0.02). Smallest error used
    // ≥ 2e-12.
    let steps = [0.02, 0.01, 0.005];
    for &(k, alpha, bc_y) in &[(1.0, 4.0, 0.958), (0.6, 3.0, 0.998)] {
        let errs: Vec<f64> = steps
            .iter()
            .map(|&h| {
                let (s, y) = overfall_profile::<f64, _>(&Rk4::new(h), k, alpha, bc_y).unwrap();
                max_abs_error_opt(&s, &y, |x| exact::overfall(k, alpha, BC_S, bc_y, x))
            })
            .collect();
        let hs: Vec<f64> = steps.iter().map(|&h| even_step(3.5, h)).collect();
        let order = loglog_slope(&hs, &errs);
        eprintln!(
            "RK4 overfall K {k} alpha {alpha}: errors {}, order {order:.3}",
            sci(&errs)
        );
        assert!((order - 4.0).abs() <= 0.2, "order {order}");
    }
}

#[test]
fn overfall_f64_every_case_of_the_paper() {
    // Truth: eq. (71) for K = 1, eq. (72) for K = 0.6 and 0.75, through y(−3.5) = 0.958 or 0.998.
    // Bound 1e-9 (the task's): the overfall leaves the critical state along its unstable
    // manifold, so the integration errors are not amplified and RK4 h = 1e-3 (C h⁴ ≤ 1e-10 from
    // the order test) and Dormand-Prince rtol 1e-12 both stay far below it (measured ≤ 2e-13 and
    // ≤ 6e-11).
    let rk4 = Rk4::new(1e-3);
    let dp = DormandPrince::new(1e-12, 1e-14);
    for &(k, alpha, bc_y) in &OVERFALLS {
        for (name, run) in [
            ("rk4", overfall_profile::<f64, _>(&rk4, k, alpha, bc_y)),
            ("dopri", overfall_profile::<f64, _>(&dp, k, alpha, bc_y)),
        ] {
            let (s, y) = run.unwrap();
            let err = max_abs_error_opt(&s, &y, |x| exact::overfall(k, alpha, BC_S, bc_y, x));
            eprintln!(
                "overfall f64 {name} K {k} alpha {alpha}: y(0) {:.5}, max error {err:.2e}",
                y[y.len() - 1]
            );
            assert!(err <= 1e-9, "{name} K {k} alpha {alpha}: {err:e}");
        }
    }
}

#[test]
fn overfall_k06_alpha4_ends_before_the_brink_where_the_closed_form_does() {
    // Truth: the zero of the closed form (72), by bisection on exact::overfall. Bound 1e-6 (the
    // task's): the kernel locates the event on its continuous extension, whose error near the
    // zero is that of the profile (≤ 1e-12 here) divided by the slope |y′| = (3/λ)^½ ≈ 2.6.
    let (k, alpha, bc_y) = (0.6, 4.0, 0.998);
    let zero = overfall_zero(k, alpha, bc_y);
    eprintln!("closed-form zero of the K 0.6 alpha 4 overfall: s = {zero:.10}");
    assert!(zero < 0.0);
    for (name, run) in [
        (
            "rk4",
            overfall_profile::<f64, _>(&Rk4::new(1e-3), k, alpha, bc_y),
        ),
        (
            "dopri",
            overfall_profile::<f64, _>(&DormandPrince::new(1e-12, 1e-14), k, alpha, bc_y),
        ),
    ] {
        match run {
            Err(Error::NoSolution(NoSolution::ProfileEnds { at, target, .. })) => {
                eprintln!("{name}: ends at {at:.10} (closed form {zero:.10})");
                assert!(at < 0.0, "{at}");
                assert!((at - zero).abs() <= 1e-6, "{name}: {at} against {zero}");
                assert_eq!(target, 0.0);
            }
            other => panic!("{name}: expected ProfileEnds, got {other:?}"),
        }
    }
}

#[test]
fn overfall_f32_every_case_of_the_paper() {
    // Truth: eqs. (71)-(72) through the f32-rounded K, α and boundary point. Bound 1e-5 (the
    // task's), ~80 ulp of y ≈ 1 in f32. RK4 h = 0.02 keeps the truncation error ≤ 2e-8 (f64
    // measurement), so what remains is the round-off of ~175 steps (≤ 175 × ½ ulp ≈ 5e-6 if it
    // all added up); Dormand-Prince at rtol 1e-6, the command line's f32 default.
    //
    // The demanding cases are K = 0.6 and 0.75 with y(−3.5) = 0.998: the profile starts 0.002
    // from the critical depth and leaves it like e^(rbς), b = (1 − K)^½, so the f32 spacing of the
    // state there (6e-8, 3e-5 of that distance) turns every rounding of the first steps into a
    // shift of the whole profile (~2e-5 in ς each), and the error depends erratically on the step.
    // Measured with RK4 h = 0.04 … 0.005: ≤ 9e-6 when the state is (y, y′) (the kernel at commit
    // d6fd7e2); 1.7e-6 to 6.3e-5 for K = 0.6, α = 3 when it is s = (1 − K y)^½ (commit 7cbb015).
    let rk4 = Rk4::new(0.02f32);
    let dp = DormandPrince::new(1e-6f32, 1e-8);
    let mut failures = Vec::new();
    for &(k, alpha, bc_y) in &OVERFALLS {
        for (name, run) in [
            ("rk4", overfall_profile::<f32, _>(&rk4, k, alpha, bc_y)),
            ("dopri", overfall_profile::<f32, _>(&dp, k, alpha, bc_y)),
        ] {
            let (s, y) = run.unwrap();
            let (kr, ar, yr) = (f32_round(k), f32_round(alpha), f32_round(bc_y));
            let err = max_abs_error_opt(&s, &y, |x| exact::overfall(kr, ar, BC_S, yr, x));
            eprintln!("overfall f32 {name} K {k} alpha {alpha}: max error {err:.2e}");
            if !(err <= 1e-5) {
                failures.push(format!("{name} K {k} alpha {alpha}: {err:.2e}"));
            }
        }
    }
    // K = 0.6, α = 4 ends before the brink in f32 as well, near the zero of the closed form
    // through the f32 inputs. Bound 5e-5: near the boundary point the depth changes slowly,
    // |y′| = (3/λ)^½ (1 − y)(1 − K y)^½ ≈ 3.3e-3, so one f32 ulp of y there (6e-8) moves the whole
    // profile by 1.8e-5 in ς; the bound allows about three such roundings.
    let zero = overfall_zero(f32_round(0.6), 4.0, f32_round(0.998));
    for (name, run) in [
        ("rk4", overfall_profile::<f32, _>(&rk4, 0.6, 4.0, 0.998)),
        ("dopri", overfall_profile::<f32, _>(&dp, 0.6, 4.0, 0.998)),
    ] {
        match run {
            Err(Error::NoSolution(NoSolution::ProfileEnds { at, .. })) => {
                eprintln!("f32 {name}: ends at {at:.8} (closed form {zero:.8})");
                assert!(at < 0.0 && (at - zero).abs() <= 5e-5, "{name}: {at}");
            }
            other => panic!("{name}: expected ProfileEnds, got {other:?}"),
        }
    }
    assert!(
        failures.is_empty(),
        "f32 overfalls beyond 1e-5:\n{}",
        failures.join("\n")
    );
}

#[test]
fn earth_pressure_for_thirty_degrees_and_a_bed_rougher_than_the_material() {
    // Truth: eq. (68), K = (1 + sin²φ)/(1 − sin²φ) = 5/3 for φ = 30°, printed as 1.667 (so 5e-4
    // is the paper's rounding); eq. (41) has both states equal to it for φ_bed = φ_int.
    let k = material::k_equal_friction(deg(30.0)).unwrap();
    assert!((k - 1.667).abs() < 5e-4, "{k}");
    assert!((k - 5.0 / 3.0).abs() < 1e-14, "{k}");
    let ep = material::EarthPressure::from_angles(deg(30.0), deg(30.0)).unwrap();
    assert!((ep.active - 1.667).abs() < 5e-4, "{}", ep.active);
    assert!((ep.passive - 1.667).abs() < 5e-4, "{}", ep.passive);
    // φ_bed > φ_int: the radicand of eq. (41) is negative. An input error naming phi_bed, not NaN.
    for &(int, bed) in &[(30.0, 31.0), (20.0, 45.0), (30.0, 30.0001)] {
        match material::EarthPressure::from_angles(deg(int), deg(bed)) {
            Err(Error::InvalidParameter { name, value, .. }) => {
                assert_eq!(name, "phi_bed");
                assert_eq!(value, deg(bed));
            }
            other => panic!("phi_int {int}, phi_bed {bed}: {other:?}"),
        }
    }
}

#[test]
fn no_solitary_wave_where_f0_squared_is_at_most_k() {
    // Truth: eq. (66) has a real decaying solution only for F0 > 1 and F0² > K (section 5.2: the
    // wave is damped for K = F0²). NoSolitaryWave names the inputs.
    for &(f, k) in &[
        (1.0, 1.0),
        (0.9, 0.5),
        (1.2, 1.44),
        (1.2, 1.5),
        (1.2, k30()),
    ] {
        match SolitaryWave::new(f, k, 3.0) {
            Err(Error::NoSolution(NoSolution::NoSolitaryWave { froude, k: kk })) => {
                assert_eq!((froude, kk), (f, k));
            }
            other => panic!("F0 {f}, K {k}: {other:?}"),
        }
        // The same through the f32 kernel.
        assert!(matches!(
            SolitaryWave::new(f as f32, k as f32, 4.0),
            Err(Error::NoSolution(NoSolution::NoSolitaryWave { .. }))
        ));
    }
    // Just above the limit there is a wave, and its crest is F0²/K.
    let wave = SolitaryWave::new(1.2, 1.43, 3.0).unwrap();
    assert!((wave.crest() - 1.44 / 1.43).abs() < 1e-15);
    for (f, k, alpha) in solitary_cases() {
        let wave = SolitaryWave::new(f, k, alpha).unwrap();
        assert!((wave.crest() - f * f / k).abs() <= 1e-15 * f * f / k);
        assert!((wave.crest() - exact::solitary(f, k, alpha, 0.0)).abs() < 1e-14);
    }
}

#[test]
fn host_layer_solitary_and_overfall() {
    // The host functions add storage and the grid; the numbers must still be the closed forms'.
    // Same bounds and reasons as the kernel tests above.
    let p =
        talus_host::steady::solitary::<f64, _>(1.5, 1.0, 4.0, 4.0, 201, &Rk4::new(1e-3)).unwrap();
    assert_eq!(p.x.len(), 201);
    assert_eq!(p.x[200], 4.0);
    let err = max_abs_error(&p.x, &p.y, |c| exact::solitary_k1(1.5, 4.0, c));
    eprintln!(
        "host solitary F0 1.5 K 1 alpha 4: {err:.2e}, {} steps",
        p.stats.steps
    );
    assert!(err <= 1e-9, "{err:e}");

    let dp = DormandPrince::new(1e-12, 1e-14);
    let p = talus_host::steady::overfall::<f64, _>(0.75, 4.0, BC_S, 0.998, 0.0, 176, &dp).unwrap();
    assert_eq!((p.x[0], p.x[175]), (BC_S, 0.0));
    let err = max_abs_error_opt(&p.x, &p.y, |s| exact::overfall(0.75, 4.0, BC_S, 0.998, s));
    eprintln!("host overfall K 0.75 alpha 4: {err:.2e}");
    assert!(err <= 1e-9, "{err:e}");

    // The host passes the kernel's errors through unchanged.
    assert!(matches!(
        talus_host::steady::solitary::<f64, _>(1.2, 1.5, 3.0, 4.0, 201, &dp),
        Err(Error::NoSolution(NoSolution::NoSolitaryWave { .. }))
    ));
    match talus_host::steady::overfall::<f64, _>(0.6, 4.0, BC_S, 0.998, 0.0, 176, &dp) {
        Err(Error::NoSolution(NoSolution::ProfileEnds { at, .. })) => {
            assert!((at - overfall_zero(0.6, 4.0, 0.998)).abs() <= 1e-6, "{at}");
        }
        other => panic!("{other:?}"),
    }
}
