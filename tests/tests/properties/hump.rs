//! Hump: HumpProblem::new, solve_saint_venant, solve_boussinesq, shoot.

use crate::checks::{Known, finite, inside, judge, point_finite};
use crate::strategies::{
    GridSpec, Spec, alpha_param, any_f64, dopri_spec, g_param, grid_spec, k_param, len_delta,
    param, q_param, with_delta,
};
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::TestCaseError;
use talus_kernel::bed::GaussianHump;
use talus_kernel::flow::{G, SteadyFlow};
use talus_kernel::steady::{HumpPoint, HumpProblem, Shooting};
use talus_kernel::{Error, NoSolution, Real};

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
